#!/usr/bin/env python3
"""Co-simulation of the slipwalk controller FMU with MuJoCo as the plant.

The paper ran its controller in Simulink against an Adams plant (Shi et al. 2021, §4.1); this
is the same arrangement with open tools: FMPy's ``FMU2Slave`` runs
``SlipwalkController.fmu`` (``cargo xtask fmu``) and the MuJoCo Python bindings simulate the
robot. Every 2 ms the script reads the scene's sensors, sets them as the FMU's inputs, calls
``doStep(t, 0.002)`` and writes the four torques to the actuators, held for the physics steps of
the tick. The sensors map exactly as ``slipwalk walk`` maps them (sim/src/sensor_map.rs), so on
the same scene both produce the same trajectory.

What the scene needs (models/plant/*.xml, or any scene that includes models/biped.xml without
the actuator plugin): sensors ``hip_r_pos`` … ``knee_l_pos`` (jointpos), ``hip_r_vel`` …
(jointvel), ``imu_quat`` (framequat), ``imu_gyro``, ``imu_acc``, ``foot_r_touch``,
``foot_l_touch``; motors ``hip_r`` … ``knee_l``; joints ``x``, ``z``, ``pitch``; body and geom
``torso``; sites ``foot_r``, ``foot_l``; keyframe ``walk_start``; a timestep dividing 2 ms.

    python examples/cosim_fmpy_mujoco.py --scene models/plant/flat.xml --duration 20

Copy it: ``run()`` returns the per-tick log, ``main()`` prints a summary.
"""

from __future__ import annotations

import argparse
import math
import shutil
import sys
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

CONTROL_PERIOD = 0.002
JOINTS = ("hip_r", "knee_r", "hip_l", "knee_l")
# Contact when a foot's touch force exceeds this fraction of the robot's weight (sensor_map.rs).
CONTACT_THRESHOLD_WEIGHTS = 0.05
# Fall detection on the true state (sim/src/fall.rs).
MAX_PITCH = 1.0
MIN_CLEARANCE_RATIO = 0.5
ROOT = Path(__file__).resolve().parent.parent
DEFAULT_FMU = ROOT / "target" / "fmu" / "SlipwalkController.fmu"


def pitch_from_quat(q) -> float:
    """Pitch about world y of a quaternion [w, x, y, z] (slipwalk::io::pitch_from_quat)."""
    w, x, y, z = q
    return math.atan2(2.0 * (x * z + w * y), 1.0 - 2.0 * (x * x + y * y))


class Sensors:
    """The scene's sensors by name → the FMU's inputs (sim/src/sensor_map.rs)."""

    def __init__(self, model: mujoco.MjModel):
        def adr(name, kind, dim):
            i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, name)
            if i < 0 or model.sensor_type[i] != kind or model.sensor_dim[i] != dim:
                raise ValueError(f"the scene needs a {kind.name} sensor {name!r} of dim {dim}")
            return int(model.sensor_adr[i])

        s = mujoco.mjtSensor
        self.pos = [adr(f"{j}_pos", s.mjSENS_JOINTPOS, 1) for j in JOINTS]
        self.vel = [adr(f"{j}_vel", s.mjSENS_JOINTVEL, 1) for j in JOINTS]
        self.quat = adr("imu_quat", s.mjSENS_FRAMEQUAT, 4)
        self.gyro = adr("imu_gyro", s.mjSENS_GYRO, 3)
        self.acc = adr("imu_acc", s.mjSENS_ACCELEROMETER, 3)
        self.touch = [adr(n, s.mjSENS_TOUCH, 1) for n in ("foot_r_touch", "foot_l_touch")]
        g = np.linalg.norm(model.opt.gravity)
        self.threshold = CONTACT_THRESHOLD_WEIGHTS * model.body_subtreemass[0] * g

    def read(self, data: mujoco.MjData):
        """(12 Real inputs in the FMU's order, 2 contact flags)."""
        d = data.sensordata
        q = d[self.quat : self.quat + 4]
        real = [d[a] for a in self.pos] + [d[a] for a in self.vel]
        real += [pitch_from_quat(q), d[self.gyro + 1], d[self.acc], d[self.acc + 2]]
        contact = [bool(d[a] > self.threshold) for a in self.touch]
        return real, contact


@dataclass
class TrueState:
    com: tuple
    pitch: float
    hip: tuple
    feet: tuple
    torso_contact: bool


class GroundTruth:
    """MuJoCo's true state, for metrics and fall detection only (sim/src/ground_truth.rs)."""

    def __init__(self, model):
        name = lambda kind, n: mujoco.mj_name2id(model, kind, n)  # noqa: E731
        o = mujoco.mjtObj
        self.torso = name(o.mjOBJ_BODY, "torso")
        self.torso_geom = name(o.mjOBJ_GEOM, "torso")
        self.feet = [name(o.mjOBJ_SITE, n) for n in ("foot_r", "foot_l")]
        self.base = [int(model.jnt_qposadr[name(o.mjOBJ_JOINT, j)]) for j in ("x", "z", "pitch")]
        self.model = model

    def read(self, data) -> TrueState:
        mujoco.mj_subtreeVel(self.model, data)
        com = data.subtree_com[self.torso]
        c = data.contact
        geoms = np.concatenate([c.geom1, c.geom2]) if len(c.geom1) else np.array([])
        return TrueState(
            com=(float(com[0]), float(com[2])),
            pitch=float(data.qpos[self.base[2]]),
            hip=(float(data.qpos[self.base[0]]), float(data.qpos[self.base[1]])),
            feet=tuple((float(data.site_xpos[s][0]), float(data.site_xpos[s][2])) for s in self.feet),
            torso_contact=bool(np.any(geoms == self.torso_geom)),
        )


def clearance(s: TrueState) -> float:
    return s.hip[1] - min(s.feet[0][1], s.feet[1][1])


@dataclass
class Run:
    """One row per tick: time, torques, the WBC's contact forces, status and the true state."""

    t: list = field(default_factory=list)
    torque: list = field(default_factory=list)
    force: list = field(default_factory=list)
    status: list = field(default_factory=list)
    com: list = field(default_factory=list)
    pitch: list = field(default_factory=list)
    fall: str | None = None
    fall_time: float | None = None

    @property
    def distance(self) -> float:
        return self.com[-1][0] - self.com[0][0] if self.com else 0.0


def run(scene: Path, duration: float, fmu_path: Path = DEFAULT_FMU, speed: float | None = None,
        speed_changes: Sequence[tuple[float, float]] = ()) -> Run:
    """Co-simulate `duration` s of the controller FMU on the MuJoCo `scene`. `speed_changes`:
    (time s, speed m/s) in order of time; each sets the tunable `speed` before the first step
    that starts at or after its time (within 1 µs), as `slipwalk walk --speed-change` does."""
    if any(b[0] < a[0] for a, b in zip(speed_changes, speed_changes[1:])):
        raise ValueError(f"speed_changes must be in order of time: {speed_changes}")
    description = read_model_description(str(fmu_path))
    vr = {v.name: v.valueReference for v in description.modelVariables}
    inputs = [vr[f"{j}_angle"] for j in JOINTS] + [vr[f"{j}_rate"] for j in JOINTS]
    inputs += [vr["imu_pitch"], vr["imu_pitch_rate"], vr["imu_accel_x"], vr["imu_accel_z"]]
    contacts = [vr["contact_r"], vr["contact_l"]]
    torques = [vr[f"{j}_torque"] for j in JOINTS]
    forces = [vr[f"force_{foot}_{axis}"] for foot in "rl" for axis in "xz"]

    model = mujoco.MjModel.from_xml_path(str(scene))
    data = mujoco.MjData(model)
    substeps = round(CONTROL_PERIOD / model.opt.timestep)
    if abs(substeps * model.opt.timestep - CONTROL_PERIOD) > 1e-9:
        raise ValueError(f"the timestep {model.opt.timestep} s does not divide 2 ms")
    sensors = Sensors(model)
    truth = GroundTruth(model)
    actuators = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, j) for j in JOINTS]
    key = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, "walk_start")
    mujoco.mj_resetDataKeyframe(model, data, key)
    mujoco.mj_forward(model, data)
    standing = clearance(truth.read(data))

    unzipped = extract(str(fmu_path))
    fmu = FMU2Slave(
        guid=description.guid,
        unzipDirectory=unzipped,
        modelIdentifier=description.coSimulation.modelIdentifier,
        instanceName="slipwalk",
    )
    out = Run()
    try:
        fmu.instantiate()
        if speed is not None:
            fmu.setReal([vr["speed"]], [speed])
        fmu.setupExperiment(startTime=0.0, stopTime=duration)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        t = 0.0
        pending = list(speed_changes)
        for _ in range(round(duration / CONTROL_PERIOD)):
            while pending and pending[0][0] <= data.time + 1e-6:
                fmu.setReal([vr["speed"]], [pending.pop(0)[1]])
            mujoco.mj_forward(model, data)
            real, contact = sensors.read(data)
            fmu.setReal(inputs, real)
            fmu.setBoolean(contacts, contact)
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=CONTROL_PERIOD)
            tau = fmu.getReal(torques)
            status = fmu.getInteger([vr["status"]])[0]
            state = truth.read(data)
            out.t.append(data.time)
            out.torque.append(tau)
            out.force.append(fmu.getReal(forces))
            out.status.append(status)
            out.com.append(state.com)
            out.pitch.append(state.pitch)
            data.ctrl[actuators] = tau
            if state.torso_contact:
                out.fall = "torso_contact"
            elif abs(state.pitch) > MAX_PITCH:
                out.fall = "pitch"
            elif clearance(state) < MIN_CLEARANCE_RATIO * standing:
                out.fall = "height"
            elif status == 2:
                out.fall = "controller_fault"
            if out.fall:
                out.fall_time = data.time
                break
            for _ in range(substeps):
                mujoco.mj_step(model, data)
            t += CONTROL_PERIOD
        fmu.terminate()
    finally:
        fmu.freeInstance()
        shutil.rmtree(unzipped, ignore_errors=True)
    return out


def speed_change(text: str) -> tuple[float, float]:
    """`--speed-change T,SPEED_MPS`."""
    try:
        time, speed = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected T,SPEED_MPS, got {text!r}") from None
    return time, speed


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scene", type=Path, default=ROOT / "models" / "plant" / "flat.xml")
    p.add_argument("--duration", type=float, default=20.0)
    p.add_argument("--fmu", type=Path, default=DEFAULT_FMU)
    p.add_argument("--speed", type=float, default=None, help="desired speed (m/s)")
    p.add_argument("--speed-change", action="append", default=[], metavar="T,SPEED_MPS",
                   type=speed_change,
                   help="set the tunable speed at T s (repeatable, in order of time)")
    a = p.parse_args()
    if not a.fmu.exists():
        print(f"{a.fmu} not found: run `cargo xtask fmu` first", file=sys.stderr)
        return 1
    r = run(a.scene, a.duration, a.fmu, a.speed, a.speed_change)
    end = r.t[-1] if r.t else 0.0
    if r.fall:
        print(f"fell ({r.fall}) at {r.fall_time:.3f} s after {r.distance:.3f} m")
        return 2
    print(f"walked {end:.3f} s, {r.distance:.3f} m ({r.distance / max(end, 1e-9):.3f} m/s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
