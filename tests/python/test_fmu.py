"""The packaged FMU (`cargo xtask fmu`, run by `cargo xtask test` before pytest): FMPy validates
it, steps it and round-trips its state, and the co-simulation example (FMPy controller + MuJoCo
plant) walks and reproduces `slipwalk walk`'s in-process run."""

import csv
import importlib.util
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

ROOT = Path(__file__).resolve().parents[2]
FMU = ROOT / "target" / "fmu" / "SlipwalkController.fmu"
TARGET = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
SLIPWALK = ROOT / TARGET / "release" / "slipwalk"
SCENES = ROOT / "models" / "plant"
POSE = [-0.512045, 0.764686, -0.25264, 0.764686, 0, 0, 0, 0, 0, 0, 0, 9.81]


def load_example():
    spec = importlib.util.spec_from_file_location("cosim", ROOT / "examples" / "cosim_fmpy_mujoco.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["cosim"] = module  # dataclasses resolve annotations through sys.modules
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def fmu_path():
    if not FMU.exists():
        pytest.fail(f"{FMU} is missing: run `cargo xtask fmu`")
    return FMU


@pytest.fixture(scope="module")
def cosim():
    return load_example()


def test_fmpy_validation_reports_nothing(fmu_path):
    assert validate_fmu(str(fmu_path)) == []


def test_model_description_as_fmpy_reads_it(fmu_path):
    md = read_model_description(str(fmu_path))
    assert md.fmiVersion == "2.0"
    assert md.defaultExperiment.stepSize == "0.002" or float(md.defaultExperiment.stepSize) == 0.002
    cs = md.coSimulation
    assert cs.canHandleVariableCommunicationStepSize
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    reals = [v for v in md.modelVariables if v.type == "Real"]
    assert all(v.unit for v in reals)
    names = {v.name: v for v in md.modelVariables}
    assert names["contact_r"].type == "Boolean" and names["status"].type == "Integer"
    assert names["hqp_failed_levels"].type == "Integer"
    assert names["hqp_failed_levels"].causality == "output"


def test_simulate_fmu_steps_at_the_control_period(fmu_path):
    start = {n: v for n, v in zip(
        ["hip_r_angle", "knee_r_angle", "hip_l_angle", "knee_l_angle"], POSE[:4])}
    start.update(imu_accel_z=9.81, contact_r=True, contact_l=True)
    r = simulate_fmu(str(fmu_path), stop_time=0.2, step_size=0.002, output_interval=0.002,
                     start_values=start)
    assert len(r) == 101
    assert np.all(np.isfinite(r["hip_r_torque"]))
    assert np.any(r["hip_r_torque"] != 0)
    assert set(r["status"]) <= {0, 1}
    assert set(r["hqp_failed_levels"]) == {0}


def slave(fmu_path, name="s"):
    md = read_model_description(str(fmu_path))
    unzipped = extract(str(fmu_path))
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.instantiate()
    return s, md


def test_state_round_trip_through_fmpy(fmu_path):
    s, md = slave(fmu_path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    inputs = list(range(vr["hip_r_angle"], vr["hip_r_angle"] + 12))
    torques = [vr["hip_r_torque"], vr["knee_r_torque"], vr["hip_l_torque"], vr["knee_l_torque"]]
    s.setReal(inputs, POSE)
    s.setBoolean([vr["contact_r"], vr["contact_l"]], [True, True])
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()

    def advance(t0, n):
        out = []
        for k in range(n):
            pose = list(POSE)
            pose[0] += 0.01 * math.sin(7 * (t0 + 0.002 * k))
            s.setReal(inputs, pose)
            s.doStep(t0 + 0.002 * k, 0.002)
            out.append(s.getReal(torques))
        return out

    advance(0.0, 50)
    state = s.getFMUstate()
    data = s.serializeFMUstate(state)
    ahead = advance(0.1, 50)
    s.setFMUstate(state)
    assert advance(0.1, 50) == ahead
    restored = s.deSerializeFMUstate(data)
    s.setFMUstate(restored)
    assert advance(0.1, 50) == ahead
    s.freeFMUstate(state)
    s.freeFMUstate(restored)
    s.terminate()
    s.freeInstance()


def test_illegal_calls_return_an_error(fmu_path):
    from fmpy.fmi1 import FMICallException

    s, _ = slave(fmu_path)
    with pytest.raises(FMICallException):
        s.doStep(0.0, 0.002)  # before initialization
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    with pytest.raises(FMICallException):
        s.doStep(1.0, 0.002)  # not the slave's time
    with pytest.raises(FMICallException):
        s.setReal([0], [float("nan")])
    s.reset()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.doStep(0.0, 0.002)
    s.terminate()
    s.freeInstance()


@pytest.mark.parametrize("scene", ["flat", "course"])
def test_cosimulation_walks_20_s_without_falling(fmu_path, cosim, scene):
    r = cosim.run(SCENES / f"{scene}.xml", 20.0, fmu_path)
    assert r.fall is None, f"fell ({r.fall}) at {r.fall_time} s after {r.distance:.3f} m"
    assert len(r.t) == 10000
    # At least half the desired 0.3 m/s on average.
    assert r.distance > 0.5 * 0.3 * 20.0, r.distance


@pytest.mark.parametrize("duration, changes", [
    (2.0, []),
    (4.0, [(1.5, 0.1), (3.0, 0.4)]),
    (5.5, [(1.5, 0.0), (3.5, 0.3)]),  # a stop, standing at 3 s, and a new start
])
def test_cosimulation_matches_slipwalk_walk(fmu_path, cosim, tmp_path, duration, changes):
    """The same ticks as `slipwalk walk --inprocess`, with the tunable speed changed between
    steps as `--speed-change` changes it."""
    if not SLIPWALK.exists():
        pytest.fail(f"{SLIPWALK} is missing: cargo build --release -p slipwalk-sim")
    flags = [a for t, v in changes for a in ("--speed-change", f"{t},{v}")]
    subprocess.run([str(SLIPWALK), "walk", "--inprocess", "--scene", "flat", "--duration",
                    str(duration), "--ground-truth", "--out", str(tmp_path), *flags], check=True,
                   cwd=ROOT, capture_output=True)
    with open(tmp_path / "log.csv") as f:
        rows = list(csv.DictReader(f))
    r = cosim.run(SCENES / "flat.xml", duration, fmu_path, speed_changes=changes)
    assert len(rows) == len(r.t) == round(duration / 0.002)
    speeds = {float(row["speed_desired"]) for row in rows}
    assert speeds == {0.3, *(v for _, v in changes)}, speeds
    if (1.5, 0.0) in changes:
        assert rows[1500]["status"] == "standing" and rows[-1]["status"] == "walking"
    # log.csv prints 6 decimals (±5e-7), so 1e-6 leaves at most 5e-7 of actual difference.
    worst = 0.0
    for k, row in enumerate(rows):
        assert abs(float(row["t"]) - r.t[k]) < 1e-4
        ours = list(r.torque[k]) + list(r.force[k]) + [r.com[k][0], r.com[k][1], r.pitch[k]]
        theirs = [float(row[c]) for c in ("tau_hip_r", "tau_knee_r", "tau_hip_l", "tau_knee_l",
                                          "force_r_x", "force_r_z", "force_l_x", "force_l_z",
                                          "true_com_x", "true_com_z", "true_pitch")]
        worst = max(worst, max(abs(a - b) for a, b in zip(ours, theirs)))
    assert worst <= 1e-6, worst
