"""Issue 6: the slipwalk.walker MuJoCo plugin from Python (conftest.py loads the library)."""

import re
from pathlib import Path

import mujoco
import numpy as np
import pytest

MODELS = Path(__file__).resolve().parents[2] / "models"


def start(m):
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, m.key("walk_start").id)
    return d


def test_plugin_is_registered():
    m = mujoco.MjModel.from_xml_path(str(MODELS / "scenes/flat.xml"))
    assert m.nplugin == 1 and (m.actuator_plugin >= 0).sum() == 4


def walk_20_s(scene: str, min_x: float) -> None:
    m = mujoco.MjModel.from_xml_path(str(MODELS / scene))
    d = start(m)
    while d.time < 20.0:
        mujoco.mj_step(m, d)
        assert d.qpos[1] > 0.3, f"fell at t = {d.time:.3f} s, x = {d.qpos[0]:.3f} m"
    assert d.qpos[0] > min_x, f"ended at x = {d.qpos[0]:.3f} m"


def test_flat_20_s_no_fall():
    walk_20_s("scenes/flat.xml", 5.0)


def test_course_20_s_no_fall():
    # Past the undulating ground into the rough one, as sim/tests/walk_acceptance.rs asks.
    walk_20_s("scenes/course.xml", 5.0)


def plugin_scene(config: str) -> str:
    return f"""<mujoco>
  <include file="{MODELS / 'biped.xml'}"/>
  <extension><plugin plugin="slipwalk.walker"><instance name="walker">{config}</instance></plugin></extension>
  <actuator>
    <plugin name="w1" joint="hip_r" plugin="slipwalk.walker" instance="walker"/>
    <plugin name="w2" joint="knee_r" plugin="slipwalk.walker" instance="walker"/>
    <plugin name="w3" joint="hip_l" plugin="slipwalk.walker" instance="walker"/>
    <plugin name="w4" joint="knee_l" plugin="slipwalk.walker" instance="walker"/>
  </actuator>
  <worldbody><geom type="plane" size="0 0 0.05"/></worldbody>
</mujoco>"""


BAD = [
    ("speed", "fast"),
    ("speed", "9"),
    ("height", "-0.1"),
    ("height", "0.9"),
    ("posture_kp", "-5"),
    ("torque_limit", "0"),
    ("noise", "loud"),
    ("robot", "huge"),
    ("qp", "osqp"),
    ("placement", "capture"),
    ("joints", "hip_r knee_r"),
    ("joints", "hip_r knee_r hip_l ankle"),
    ("imu_gyro", "no_such_gyro"),
    ("imu_acc", "imu_gyro"),
    ("touch_l", "missing_touch"),
]


@pytest.mark.parametrize("key,value", BAD)
def test_bad_config_raises_value_error_naming_key_and_value(key, value, capfd):
    with pytest.raises(ValueError) as e:
        mujoco.MjModel.from_xml_string(plugin_scene(f'<config key="{key}" value="{value}"/>'))
    text = str(e.value) + capfd.readouterr().err
    assert f"config key '{key}' = '{value}'" in text, text


@pytest.mark.parametrize("timestep", ["0.0007", "0.00125", "0.004"])
def test_a_timestep_that_does_not_divide_the_control_period_is_refused(timestep, capfd):
    scene = plugin_scene("").replace("<extension>", f'<option timestep="{timestep}"/><extension>')
    with pytest.raises(ValueError) as e:
        mujoco.MjModel.from_xml_string(scene)
    text = str(e.value) + capfd.readouterr().err
    assert f'<option timestep="{timestep}"> must divide the 2 ms' in text, text


def test_a_rewound_clock_restarts_the_controller_instead_of_freezing_it():
    """mj_setState back to 1 s after walking to 2 s: the controller's state is from the
    future; it starts over (with a warning) rather than holding its last torque."""
    m = mujoco.MjModel.from_xml_path(str(MODELS / "scenes/flat.xml"))
    d = start(m)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    walk_to(m, d, 1.0)
    saved = np.empty(mujoco.mj_stateSize(m, spec))
    mujoco.mj_getState(m, d, saved, spec)
    walk_to(m, d, 2.0)
    warnings = []
    previous = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(warnings.append)
    try:
        mujoco.mj_setState(m, d, saved, spec)
        forces = []
        for _ in range(100):
            mujoco.mj_step(m, d)
            forces.append(tuple(d.actuator_force[m.actuator_plugin >= 0]))
    finally:
        mujoco.set_mju_user_warning(previous)
    assert len(warnings) == 1 and "time went back" in warnings[0], warnings
    # 100 physics steps are 50 control ticks: the torque follows them.
    assert len(set(forces)) > 10, len(set(forces))


def test_a_timestep_changed_after_compile_stops_the_walker_until_it_divides_again():
    """A viewer's physics panel can set opt.timestep after compile: at 3 ms the walker stops
    (zero torque, status stopped, one warning); back at 0.5 ms it starts over."""
    m = mujoco.MjModel.from_xml_path(str(MODELS / "scenes/flat.xml"))
    d = start(m)
    walk_to(m, d, 1.0)
    plugin = m.actuator_plugin >= 0
    status = d.plugin_state[m.plugin_stateadr[0]]
    assert np.abs(d.actuator_force[plugin]).max() > 0.1
    warnings = []
    previous = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(warnings.append)
    try:
        m.opt.timestep = 0.003
        for _ in range(20):
            mujoco.mj_step(m, d)
        stopped = (d.plugin_state[m.plugin_stateadr[0]], d.actuator_force[plugin].copy())
        m.opt.timestep = 0.0005
        walk_to(m, d, d.time + 0.5)
    finally:
        mujoco.set_mju_user_warning(previous)
    assert len(warnings) == 2, warnings
    assert "does not divide the 2 ms" in warnings[0] and "starts over" in warnings[1], warnings
    assert stopped[0] == 3 and not stopped[1].any(), stopped
    assert status == 1 and d.plugin_state[m.plugin_stateadr[0]] != 3
    assert np.abs(d.actuator_force[plugin]).max() > 0.1


def two_walkers(group_b: int) -> str:
    joints = ["hip_r", "knee_r", "hip_l", "knee_l"]
    actuators = "".join(
        f'<plugin name="{w}_{j}" joint="{j}" plugin="slipwalk.walker" instance="{w}" '
        f'group="{group}"/>'
        for w, group in [("a", 1), ("b", group_b)]
        for j in joints
    )
    return f"""<mujoco>
  <include file="{MODELS / 'biped.xml'}"/>
  <extension><plugin plugin="slipwalk.walker"><instance name="a"/><instance name="b"/></plugin></extension>
  <actuator>{actuators}</actuator>
  <worldbody><geom type="plane" size="0 0 0.05"/></worldbody>
</mujoco>"""


def test_two_walkers_on_one_robot_are_refused(capfd):
    with pytest.raises(ValueError) as e:
        mujoco.MjModel.from_xml_string(two_walkers(group_b=1))
    text = str(e.value) + capfd.readouterr().err
    assert "is also driven by actuator" in text and "one walker per robot" in text, text


def test_two_walkers_in_separate_actuator_groups_compile():
    """Disabling one group leaves one walker: a host may switch between them."""
    m = mujoco.MjModel.from_xml_string(two_walkers(group_b=2))
    m.opt.disableactuator = 1 << 2
    d = start(m)
    for _ in range(1000):
        mujoco.mj_step(m, d)
    assert d.qpos[1] > 0.3  # walker a alone keeps the robot up


def test_good_config_compiles():
    m = mujoco.MjModel.from_xml_string(plugin_scene('<config key="speed" value="0.2"/>'))
    start(m)


def test_compute_is_idempotent_across_forward_calls():
    m = mujoco.MjModel.from_xml_path(str(MODELS / "scenes/flat.xml"))
    a, b = start(m), start(m)
    for _ in range(400):
        mujoco.mj_forward(m, a)
        mujoco.mj_forward(m, a)
        mujoco.mj_forward(m, b)
        mujoco.mj_step(m, a)
        mujoco.mj_step(m, b)
    np.testing.assert_array_equal(a.qpos, b.qpos)


def test_reset_restarts_the_controller():
    m = mujoco.MjModel.from_xml_path(str(MODELS / "scenes/flat.xml"))
    d = start(m)
    first = []
    for _ in range(200):
        mujoco.mj_step(m, d)
        first.append(d.qpos.copy())
    mujoco.mj_resetDataKeyframe(m, d, m.key("walk_start").id)
    for q in first:
        mujoco.mj_step(m, d)
        np.testing.assert_array_equal(d.qpos, q)


def test_copydata_is_independent():
    m = mujoco.MjModel.from_xml_path(str(MODELS / "scenes/flat.xml"))
    d = start(m)
    c = mujoco.MjData(m)
    mujoco.mj_copyData(c, m, d)  # at the start: same state, separate controllers
    ref = start(m)
    for _ in range(400):
        mujoco.mj_step(m, c)
        mujoco.mj_step(m, ref)
    np.testing.assert_array_equal(c.qpos, ref.qpos)
    np.testing.assert_array_equal(d.qpos, m.key("walk_start").qpos)  # the source is untouched
    del c


def walk_to(m, d, t: float) -> None:
    while d.time < t - 0.5 * m.opt.timestep:
        mujoco.mj_step(m, d)


def test_copydata_mid_walk_continues_identically_and_independently():
    """A copy at 3 s carries the whole controller (estimator, gait, spring, held torque): it
    walks on exactly as the source does; perturbing one copy changes nothing in the other."""
    m = mujoco.MjModel.from_xml_path(str(MODELS / "scenes/flat.xml"))
    d, ref = start(m), start(m)
    walk_to(m, d, 3.0)
    walk_to(m, ref, 3.0)
    assert d.qpos[0] > 0.3 and d.qpos[1] > 0.3  # walking, not standing
    same, perturbed = mujoco.MjData(m), mujoco.MjData(m)
    walk_to(m, same, 0.5)  # a destination whose own controller has state of its own
    mujoco.mj_copyData(same, m, d)
    mujoco.mj_copyData(perturbed, m, d)
    perturbed.qvel[0] += 0.1  # a forward shove of the base
    diverged = False
    while d.time < 4.0:
        for data in (d, ref, same, perturbed):
            mujoco.mj_step(m, data)
        np.testing.assert_array_equal(same.qpos, d.qpos)
        np.testing.assert_array_equal(same.qvel, d.qvel)
        np.testing.assert_array_equal(same.actuator_force, d.actuator_force)
        np.testing.assert_array_equal(d.qpos, ref.qpos)  # the copies never act on the source
        diverged |= not np.array_equal(perturbed.actuator_force, d.actuator_force)
    assert diverged, "the perturbed copy's controller did not react"
    assert np.abs(perturbed.qpos - d.qpos).max() > 1e-3
    assert perturbed.qpos[1] > 0.3 and d.qpos[1] > 0.3


def two_robots() -> str:
    robot = (MODELS / "biped.xml").read_text()
    robot = re.sub(r"<!--.*?-->", "", robot, flags=re.S)
    keys = re.search(r'<key name="walk_start" qpos="([^"]+)"', robot).group(1)
    robot = re.sub(r"<keyframe>.*?</keyframe>", "", robot, flags=re.S)
    body = lambda p: re.search(r"<worldbody>(.*)</worldbody>", p, re.S).group(1)
    section = lambda tag, p: re.search(rf"<{tag}>(.*?)</{tag}>", p, re.S).group(1)
    b = re.sub(r'(?<![a-z])name="([^"]+)"', r'name="b_\1"', robot)
    b = re.sub(r'(joint|site|objname)="([^"]+)"', r'\1="b_\2"', b)
    b = b.replace('class="b_link"', 'class="link"').replace('class="b_foot"', 'class="foot"')
    b = b.replace('<body name="b_torso" pos="0 0 ', '<body name="b_torso" pos="0 1 ')
    head = robot[: robot.index("<worldbody>")]
    inst = lambda n, p, extra: f'<instance name="{n}">{extra}</instance>'
    plug = lambda n, p: "".join(
        f'<plugin name="{p}w_{j}" joint="{p}{j}" plugin="slipwalk.walker" instance="{n}"/>'
        for j in ("hip_r", "knee_r", "hip_l", "knee_l")
    )
    names = ('<config key="joints" value="b_hip_r b_knee_r b_hip_l b_knee_l"/>'
             '<config key="imu_quat" value="b_imu_quat"/><config key="imu_gyro" value="b_imu_gyro"/>'
             '<config key="imu_acc" value="b_imu_acc"/><config key="touch_r" value="b_foot_r_touch"/>'
             '<config key="touch_l" value="b_foot_l_touch"/>')
    return (head.replace('<mujoco model="slipwalk_biped">', '<mujoco model="two">')
            + f"<worldbody>{body(robot)}{body(b)}<geom type='plane' size='0 0 0.05'/></worldbody>"
            + f"<actuator>{section('actuator', robot)}{section('actuator', b)}{plug('a', '')}{plug('b', 'b_')}</actuator>"
            + f"<sensor>{section('sensor', robot)}{section('sensor', b)}</sensor>"
            + '<extension><plugin plugin="slipwalk.walker">'
            + inst("a", "", "") + inst("b", "b_", names) + "</plugin></extension>"
            + f'<keyframe><key name="walk_start" qpos="{keys} {keys}"/></keyframe></mujoco>')


def test_two_robots_walk_independently():
    m = mujoco.MjModel.from_xml_string(two_robots())
    assert m.nplugin == 2
    d = start(m)
    single = mujoco.MjModel.from_xml_path(str(MODELS / "scenes/flat.xml"))
    s = start(single)
    while d.time < 2.0:
        mujoco.mj_step(m, d)
        mujoco.mj_step(single, s)
    # Both walked, each like the robot alone (the robots do not touch each other).
    np.testing.assert_allclose(d.qpos[:7], s.qpos, atol=1e-6)
    np.testing.assert_allclose(d.qpos[7:], s.qpos, atol=1e-6)
    assert d.qpos[0] > 0.05 and d.qpos[7] > 0.05 and d.qpos[1] > 0.3 and d.qpos[8] > 0.3


# slipwalk::packed's layout of the diagnostics each instance publishes in plugin_state.
STATUS, STEP, STANCE, SPRING, COM_ESTIMATE = 0, 5, 6, slice(8, 12), slice(12, 16)
HQP_FAILED_LEVELS, PACKED_LEN = 38, 39
# After them, the desired speed: an input the host may write.
SPEED = PACKED_LEN


def test_diagnostics_are_published_in_plugin_state():
    m = mujoco.MjModel.from_xml_path(str(MODELS / "scenes/flat.xml"))
    assert m.npluginstate == PACKED_LEN + 1 and m.plugin_stateadr[0] == 0
    d = start(m)
    mujoco.mj_forward(m, d)
    assert d.plugin_state[STATUS] == 0 and d.plugin_state[STEP] == 0  # standing
    steps, failed = [], []
    while d.time < 3.0:
        mujoco.mj_step(m, d)
        steps.append(d.plugin_state[STEP])
        failed.append(d.plugin_state[HQP_FAILED_LEVELS])
    s = d.plugin_state
    assert s[STATUS] == 1, s[STATUS]  # walking
    assert steps == sorted(steps) and s[STEP] >= 8, s[STEP]
    assert s[STANCE] in (0.0, 1.0)
    assert set(failed) == {0.0}  # no level of the whole-body QP failed
    assert np.all(s[SPRING][:2] > 100.0) and np.all(s[SPRING][2:] >= 0.0)
    # The CoM estimate (frame of the first stance foot) moved forward with the robot.
    assert s[COM_ESTIMATE][0] > 0.4 and 0.3 < s[COM_ESTIMATE][1] < 0.5
    # Reset writes the standing state.
    mujoco.mj_resetData(m, d)
    assert d.plugin_state[STATUS] == 0 and d.plugin_state[STEP] == 0


def test_the_desired_speed_is_commanded_through_plugin_state():
    """0.3 m/s as configured; 0.1 written at 6 s; a refused 5 m/s written back with a warning
    (once, however often it is written), and another refused value warned of again;
    a controller that starts over (the clock set back) keeps 0.1; mj_resetData restores the
    configured speed."""
    m = mujoco.MjModel.from_xml_path(str(MODELS / "scenes/flat.xml"))
    d = start(m)
    assert d.plugin_state[SPEED] == 0.3  # reset wrote the configured speed

    def hip_speed(t0, t1):
        walk_to(m, d, t0)
        x0 = d.qpos[0]
        walk_to(m, d, t1)
        return (d.qpos[0] - x0) / (t1 - t0)

    assert hip_speed(4.0, 6.0) == pytest.approx(0.3, abs=0.03)
    d.plugin_state[SPEED] = 0.1
    assert hip_speed(10.0, 12.0) == pytest.approx(0.1, abs=0.05)
    assert d.plugin_state[SPEED] == 0.1
    warnings = []
    previous = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(warnings.append)
    try:
        for _ in range(3):  # a host writing it on every step is warned once
            d.plugin_state[SPEED] = 5.0
            mujoco.mj_step(m, d)
        mujoco.mj_step(m, d)
        assert d.plugin_state[SPEED] == 0.1
        assert len(warnings) == 1 and "speed 5 refused" in warnings[0], warnings
        d.plugin_state[SPEED] = -1.0  # another value: warned again
        mujoco.mj_step(m, d)
    finally:
        mujoco.set_mju_user_warning(previous)
    assert d.plugin_state[SPEED] == 0.1
    assert len(warnings) == 2 and "speed -1 refused" in warnings[1], warnings
    assert d.qpos[1] > 0.3  # still walking upright
    d.time = 0.0  # a hand-made episode reset: the clock goes back, the controller starts over
    warnings.clear()
    mujoco.set_mju_user_warning(warnings.append)
    try:
        mujoco.mj_step(m, d)
    finally:
        mujoco.set_mju_user_warning(previous)
    assert len(warnings) == 1 and "time went back" in warnings[0], warnings
    assert d.plugin_state[SPEED] == 0.1
    mujoco.mj_resetDataKeyframe(m, d, m.key("walk_start").id)
    assert d.plugin_state[SPEED] == 0.3
    assert hip_speed(4.0, 6.0) == pytest.approx(0.3, abs=0.03)
