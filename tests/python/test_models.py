"""models/: every robot and scene compiles in the pinned MuJoCo, with the layout, names, masses
and physics settings that the controller, the adapters and the runner rely on."""

import importlib.util
import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

MODELS = Path(__file__).resolve().parents[2] / "models"
ROBOTS = {"biped.xml": (4.874, 100.0), "biped_large.xml": (65.0, 2500.0)}
SCENES = {
    "scenes/flat.xml": "biped.xml",
    "scenes/push.xml": "biped.xml",
    "scenes/course.xml": "biped.xml",
    "scenes/large/flat.xml": "biped_large.xml",
    "scenes/large/push.xml": "biped_large.xml",
    "scenes/large/course.xml": "biped_large.xml",
    "plant/flat.xml": "biped.xml",
    "plant/course.xml": "biped.xml",
}
ALL = {**{r: r for r in ROBOTS}, **SCENES}
JOINTS = [
    ("x", mujoco.mjtJoint.mjJNT_SLIDE),
    ("z", mujoco.mjtJoint.mjJNT_SLIDE),
    ("pitch", mujoco.mjtJoint.mjJNT_HINGE),
    ("hip_r", mujoco.mjtJoint.mjJNT_HINGE),
    ("knee_r", mujoco.mjtJoint.mjJNT_HINGE),
    ("hip_l", mujoco.mjtJoint.mjJNT_HINGE),
    ("knee_l", mujoco.mjtJoint.mjJNT_HINGE),
]
S = mujoco.mjtSensor
SENSORS = {
    **{f"{j}_pos": (S.mjSENS_JOINTPOS, j) for j in ("hip_r", "knee_r", "hip_l", "knee_l")},
    **{f"{j}_vel": (S.mjSENS_JOINTVEL, j) for j in ("hip_r", "knee_r", "hip_l", "knee_l")},
    "imu_quat": (S.mjSENS_FRAMEQUAT, "imu"),
    "imu_gyro": (S.mjSENS_GYRO, "imu"),
    "imu_acc": (S.mjSENS_ACCELEROMETER, "imu"),
    "foot_r_touch": (S.mjSENS_TOUCH, "foot_r"),
    "foot_l_touch": (S.mjSENS_TOUCH, "foot_l"),
}


def load(rel):
    """The model with the slipwalk.walker plugin actuators (group 1, models/walker.xml) disabled:
    the motors alone drive the robot, as for `slipwalk walk --inprocess`."""
    m = mujoco.MjModel.from_xml_path(str(MODELS / rel))
    m.opt.disableactuator |= 2 if m.nplugin else 0
    return m


def test_every_scene_file_is_listed():
    on_disk = {
        str(p.relative_to(MODELS))
        for folder in ("scenes", "plant")
        for p in (MODELS / folder).rglob("*.xml")
    }
    assert on_disk == set(SCENES)


@pytest.mark.parametrize("rel", sorted(ALL))
def test_compiles_with_mass_and_timestep(rel):
    m = load(rel)
    mass, _ = ROBOTS[ALL[rel]]
    assert mujoco.mj_getTotalmass(m) == pytest.approx(mass, abs=0.01)
    assert m.opt.timestep <= 0.0005


@pytest.mark.parametrize("rel", sorted(ALL))
def test_dof_layout_actuators_and_sensors(rel):
    m = load(rel)
    _, torque = ROBOTS[ALL[rel]]
    assert (m.nq, m.nv, m.njnt) == (7, 7, 7)
    assert [(m.joint(j).name, m.jnt_type[j]) for j in range(m.njnt)] == JOINTS
    assert m.nu == (8 if m.nplugin else 4)
    assert m.nplugin == (1 if rel.startswith('scenes/') else 0)
    for a, name in enumerate(["hip_r", "knee_r", "hip_l", "knee_l"]):
        act = m.actuator(a)
        assert act.name == name
        assert m.joint(act.trnid[0]).name == name
        assert act.gear[0] == 1.0
        assert list(act.ctrlrange) == [-torque, torque]
        assert list(act.forcerange) == [-torque, torque]
        assert act.ctrllimited and act.forcelimited
    for name, (kind, obj) in SENSORS.items():
        s = m.sensor(name)
        assert s.type[0] == kind, name
        obj_type = s.objtype[0]
        assert mujoco.mj_id2name(m, obj_type, s.objid[0]) == obj, name
    assert m.body("torso").id == 1
    for site in ("foot_r", "foot_l", "imu"):
        m.site(site)


@pytest.mark.parametrize("rel", sorted(ALL))
def test_robot_geoms_never_collide_with_each_other(rel):
    m = load(rel)
    robot = [g for g in range(m.ngeom) if m.geom_bodyid[g] != 0]
    for i in robot:
        for j in robot:
            hit = (m.geom_contype[i] & m.geom_conaffinity[j]) or (m.geom_contype[j] & m.geom_conaffinity[i])
            assert not hit, (m.geom(i).name, m.geom(j).name)
    for foot in ("foot_r", "foot_l"):
        g = m.geom(foot)
        assert g.size[0] < 0.05 and g.friction[0] == 0.7 and g.priority[0] > 0


@pytest.mark.parametrize("rel", ["scenes/flat.xml", "scenes/large/flat.xml"])
def test_standing_keyframe_is_balanced_and_the_touch_sensors_carry_the_weight(rel):
    m = load(rel)
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, m.key("stand").id)
    mujoco.mj_forward(m, d)
    assert d.qpos[1] == pytest.approx(d.body("torso").xpos[2])  # q_z is the hip height
    feet_x = 0.5 * (d.site("foot_r").xpos[0] + d.site("foot_l").xpos[0])
    assert d.subtree_com[1][0] == pytest.approx(feet_x, abs=1e-5)  # CoM above the feet
    q0 = d.qpos[3:].copy()
    _, torque = ROBOTS[SCENES[rel]]
    kp, kd = 2.0 * torque, 0.05 * torque  # a stiff joint servo, scaled with the robot
    for _ in range(1000):  # 0.5 s
        d.ctrl[:4] = kp * (q0 - d.qpos[3:]) - kd * d.qvel[3:]
        mujoco.mj_step(m, d)
    weight = mujoco.mj_getTotalmass(m) * 9.81
    right, left = d.sensor("foot_r_touch").data[0], d.sensor("foot_l_touch").data[0]
    assert right > 0.3 * weight and left > 0.3 * weight
    assert right + left == pytest.approx(weight, rel=0.02)
    assert abs(d.qpos[2]) < 0.05  # still upright


def test_user_scene_includes_the_robot_and_adds_terrain(tmp_path):
    """What models/README.md tells users to write: include the robot, add terrain."""
    scene = tmp_path / "my_scene.xml"
    scene.write_text(
        f"""<mujoco model="mine">
  <include file="{MODELS / 'biped.xml'}"/>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 0.05"/>
    <geom name="block" type="box" pos="1 0 0.02" size="0.1 0.3 0.02"/>
  </worldbody>
</mujoco>"""
    )
    m = mujoco.MjModel.from_xml_path(str(scene))
    assert m.nq == 7 and m.geom("block").id >= 0
    assert mujoco.mj_getTotalmass(m) == pytest.approx(4.874)
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    d.qpos[0] = 1.0  # stand on the block
    d.qpos[1] += 0.04
    for _ in range(100):
        mujoco.mj_step(m, d)
    contacts = {m.geom(c.geom2).name for c in d.contact[: d.ncon]} | {
        m.geom(c.geom1).name for c in d.contact[: d.ncon]
    }
    assert "block" in contacts and "floor" not in contacts


def test_readme_scene_example_compiles(tmp_path):
    readme = (MODELS / "README.md").read_text()
    example = readme.split("```xml\n", 1)[1].split("```", 1)[0]
    scene = tmp_path / "example.xml"
    scene.write_text(example.replace("../biped.xml", str(MODELS / "biped.xml")))
    m = mujoco.MjModel.from_xml_path(str(scene))
    assert m.nq == 7 and m.geom("kerb").id >= 0


def _course_module():
    spec = importlib.util.spec_from_file_location("make_course", MODELS / "terrain" / "make_course.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_committed_course_is_what_the_generator_writes():
    assert (MODELS / "terrain" / "course.xml").read_text() == _course_module().xml()


def _height(m, d, x):
    geom = np.zeros(1, dtype=np.int32)
    dist = mujoco.mj_ray(m, d, np.array([x, 0.0, 2.0]), np.array([0.0, 0.0, -1.0]), None, 1, 1, geom)
    return 2.0 - dist


def test_course_meets_fig6_features_at_the_paper_times():
    m = load("scenes/course.xml")
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    x = _course_module().x_at  # hip x at time t for 0.3 m/s (documented in the generator)
    h = lambda t: _height(m, d, x(t))  # noqa: E731
    assert h(1.7) == pytest.approx(0.0)
    assert h(2.0) == pytest.approx(0.05)  # stairs up 1.8–3.0 s
    assert h(2.8) == pytest.approx(0.10)
    assert h(3.4) == pytest.approx(0.05)  # stairs down 3.0–4.4 s
    assert h(4.2) == pytest.approx(0.0)
    # 21° up-ramp from 4.4 s, plateau, 21° down-ramp from 8.2 s
    slope_up = (_height(m, d, x(4.4) + 0.4) - _height(m, d, x(4.4) + 0.1)) / 0.3
    slope_down = (_height(m, d, x(8.2) + 0.4) - _height(m, d, x(8.2) + 0.1)) / 0.3
    assert math.degrees(math.atan(slope_up)) == pytest.approx(21.0, abs=1e-5)
    assert math.degrees(math.atan(-slope_down)) == pytest.approx(21.0, abs=1e-5)
    assert h(7.0) == pytest.approx(0.5 * math.tan(math.radians(21.0)))
    assert h(12.5) == pytest.approx(0.0)
    wave = [_height(m, d, x(12.7) + s) for s in np.linspace(0.0, x(17.0) - x(12.7), 400)]
    assert max(wave) == pytest.approx(0.06, abs=1e-4) and min(wave) >= -1e-9
    rough = [_height(m, d, x(17.0) + s) for s in np.linspace(0.02, x(20.0) - x(17.0) - 0.02, 200)]
    assert 0.02 < max(rough) <= 0.03 and np.std(rough) > 0.005
    assert h(20.5) == pytest.approx(0.0)
