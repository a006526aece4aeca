"""
Tests of the equation-(17) monitor's estimators on controlled scenes in a real SkateWorld.

No mocks: every scene is a pybullet world (DIRECT) held in a known state, sampled at the
control period (the gait's rate, 5 physics steps per sample) through
:meth:`Eq17Monitor.update`, with the gait step taken from ``phase_at``. The expected
numbers come from the scene's known inputs (the applied force, the commanded joint
angles, C_rr·g), not from the code under test:

* **F_p and α**: a skater standing in a V (hip yaws ±s) on wheels without rolling
  resistance can take a horizontal force on each skate only across that skate's long
  axis, so a known push P splits as f_L·n_L + f_R·n_R = −P with n the skates' normals at
  the commanded angles: a 2×2 solve. (With C_rr > 0 a wheel at rest also holds up to
  C_rr·N along its axis, which makes the split indeterminate by ~0.1 N.) In the default
  world the parallel stance's split is indeterminate; there the right skate's measured
  force is the reference, grounded by Newton: both skates together balance the push.
* **β**: the commanded hip yaw (at rest, against the torso's heading); while rolling, 0
  (wheels roll along their axes), however the torso is turned.
* **θ̈ and ÿ**: Bullet's rolling friction is a torque C_rr·r·N on each wheel, so a robot
  of mass M with 4 wheels of inertia I rolls at ÿ = (F − C_rr·M·g) / (M + 4·I/r²) under
  a forward push F, and its wheels at θ̈ = ÿ / r.

The scenes check the estimators against physics, not the sensor model: the worlds whose
readouts are compared with known inputs have ideal sensors (``ideal_world``,
``free_wheel_world``), and :func:`watch` gives the monitor the torso's true attitude as
the IMU orientation (the raw IMU reports none).
"""

from dataclasses import replace
import math
import re

import numpy as np
import pytest

from skate_ros.eq17.compare import compare
from skate_ros.eq17.monitor import Eq17Monitor
from skate_ros.gait.params import gait_params
from skate_ros.gait.phase import GaitPhase, phase_at
from skate_ros.robot.description import load_robot, Robot, SIDES
from skate_ros.robot.resources import default_config_path
from skate_ros.robot.sensors import SensorSpec
from skate_ros.run.runner import RunOptions, SkateRun
from skate_ros.sim.world import SkateWorld

# Sampled after the low-pass (10 Hz: time constant 16 ms) and the start-up transient of a
# reset world (its contacts settle in ~0.35 s) have died out.
SETTLE_S = 0.5


# -- fixtures and helpers -------------------------------------------------------------------

@pytest.fixture(scope='module')
def free_wheel_world(tmp_path_factory):
    """
    Yield a world whose configuration differs from the default only in C_rr = 0.

    Its sensors are ideal: the statics it is used for check the physics, not the sensor
    model.
    """
    text = default_config_path().read_text()
    text, n = re.subn(r'(?m)^(\s*c_rr:\s*)[0-9.eE+-]+', r'\g<1>0.0', text)
    assert n == 1
    text, n = re.subn(r'(?m)^(\s*urdf:\s*)\S+', rf'\g<1>{load_robot().urdf_path}', text)
    assert n == 1
    path = tmp_path_factory.mktemp('free_wheels') / 'free_wheels.yaml'
    path.write_text(text)
    w = SkateWorld(load_robot(path), sensors=SensorSpec.ideal())
    assert w.robot.c_rr == 0.0
    yield w
    w.close()


def control_period(robot: Robot) -> tuple:
    """Return the gait's control period [s] and the physics steps in one."""
    params = gait_params(robot.config.raw)
    ratio = robot.config.world.physics_rate_hz / params.control_rate_hz
    assert ratio == round(ratio)
    return 1.0 / params.control_rate_hz, int(round(ratio))


def phase_of(robot: Robot, step: int) -> GaitPhase:
    """Return a gait phase (from ``phase_at``) in which the gait is in ``step`` (1-6)."""
    p = gait_params(robot.config.raw)
    fg = p.ground_fraction
    within = {1: fg / 4, 2: 3 * fg / 4, 3: (1 + fg) / 2}[(step - 1) % 3 + 1]
    stroke = 0 if step <= 3 else 1
    phase = phase_at(p, (stroke + within) * p.stroke_period_s)
    assert phase.step == step
    return phase


def weight(w: SkateWorld) -> float:
    """Return M_t·g [N]."""
    return w.robot.total_mass_kg * w.robot.gravity_mps2


def effective_mass(robot: Robot) -> float:
    """Return M_t + 4·I/r² [kg]: the robot's mass plus its four rolling wheels' inertia."""
    return robot.total_mass_kg + 4 * robot.wheel_inertia_kgm2 / robot.wheel_radius_m ** 2


def watch(w: SkateWorld, monitors, seconds: float, targets=None) -> dict:
    """
    Step ``w`` for ``seconds``, feeding each (monitor, phase) pair every control period.

    ``targets(k)`` may return leg targets for sample k. Returns per sample: the time [s],
    each monitor's terms, both skates' contact forces [N] and the torso's state. The
    monitor's IMU orientation is the torso's true one (the world's raw IMU reports none):
    these scenes test the estimators on the physics, not an attitude estimate.
    """
    dt, steps = control_period(w.robot)
    out = {'t': [], 'terms': [[] for _ in monitors], 'force': {s: [] for s in SIDES},
           'torso': []}
    for k in range(int(round(seconds / dt))):
        if targets is not None:
            cmd = targets(k)
            if cmd:
                w.set_joint_targets(cmd)
        w.step(steps)
        torso, joints, feet = w.torso_state(), w.joint_state(), w.foot_states()
        imu = replace(w.imu(), orientation=torso.orientation)
        for i, (monitor, phase) in enumerate(monitors):
            out['terms'][i].append(monitor.update(phase, torso, joints, feet, imu,
                                                  w.com_state()))
        for s in SIDES:
            out['force'][s].append(feet[s].force.copy())
        out['torso'].append(torso)
        out['t'].append(w.time_s)
    out['t'] = np.array(out['t'])
    out['force'] = {s: np.array(f) for s, f in out['force'].items()}
    return out


def series(record: dict, key: str, i: int = 0) -> np.ndarray:
    """Return monitor ``i``'s term ``key`` over the record's samples."""
    return np.array([terms[key] for terms in record['terms'][i]])


def new_monitor(w: SkateWorld) -> Eq17Monitor:
    """Return a monitor sampled at the gait's control period."""
    return Eq17Monitor(w.robot, control_period(w.robot)[0])


# -- F_p and α: pushed sideways with a known force ------------------------------------------

def test_sideways_push_reads_the_right_skates_force_and_alpha_90(ideal_world):
    """
    A sideways push of 0.15·μ_f·M_t·g on the standing skater: F_p within 5%, α 90° ± 5°.

    Step 1: the right skate pushes. The standing skater rocks for about a second under
    the push (a damped sway, period ~0.3 s) before it holds still; the window is
    1.2-1.5 s into the push. Both skates' horizontal forces then balance the push within
    5% (so the right skate's measured force is a grounded reference), and the monitor's
    F_p is that force's magnitude within 5%. It checks the physics (a momentum balance),
    not the sensor model: ideal sensors.
    """
    world = ideal_world
    world.reset()
    world.step(500)
    push = np.array([0.0, 0.15 * world.robot.mu_f * weight(world), 0.0])
    world.push_torso(push, 1.8)
    monitor = new_monitor(world)
    r = watch(world, [(monitor, phase_of(world.robot, 1))], 1.5)
    win = r['t'] - r['t'][0] >= 1.2 - 1e-9
    total = r['force']['left'][win, :2] + r['force']['right'][win, :2]
    np.testing.assert_allclose(np.mean(total, axis=0), -push[:2],
                               atol=0.05 * np.linalg.norm(push))
    reference = float(np.mean(np.hypot(r['force']['right'][win, 0],
                                       r['force']['right'][win, 1])))
    assert reference > 0.2 * push[1], 'the right skate takes a real share'
    f_p = series(r, 'F_p')[win]
    assert float(np.mean(f_p)) == pytest.approx(reference, rel=0.05)
    np.testing.assert_allclose(np.degrees(series(r, 'alpha')[win]), 90.0, atol=5.0)
    assert max(t.tilt_rad for t in r['torso']) < math.radians(3.0), 'it must not tip'


# (push along x, push along y) as shares of μ_f·M_t·g, and the gait step (which skate).
V_PUSHES = [((0.0, 0.10), 1), ((0.0, 0.10), 4), ((0.05, 0.0), 1), ((0.023, 0.092), 1),
            ((-0.023, 0.092), 4)]


@pytest.mark.parametrize('share, step', V_PUSHES)
def test_v_stance_push_reads_the_share_statics_gives(free_wheel_world, share, step):
    """
    Skates in a V at hip yaw ±0.3 rad, a known push: F_p as statics splits it, α = 90°.

    Wheels without rolling resistance take force only across their skate, so the push
    P splits as f_L·n_L + f_R·n_R = −P, n at the commanded angles; F_p must read the
    pushing skate's |f| within 5% and α 90° within 5°, 1.2-1.5 s into the push.
    It checks the statics, not the sensor model: ``free_wheel_world``'s sensors are ideal.
    """
    w = free_wheel_world
    s = 0.3
    w.reset()
    w.set_joint_targets({'left_hip_yaw': s, 'right_hip_yaw': -s})
    w.step(500)
    push = np.array([share[0], share[1], 0.0]) * w.robot.mu_f * weight(w)
    normals = np.array([[-math.sin(s), math.cos(s)], [math.sin(s), math.cos(s)]]).T
    f_left, f_right = np.linalg.solve(normals, -push[:2])
    phase = phase_of(w.robot, step)
    expected = abs(f_right if phase.pushing == 'right' else f_left)
    assert expected > 1.0
    w.push_torso(push, 1.8)
    r = watch(w, [(new_monitor(w), phase)], 1.5)
    win = r['t'] - r['t'][0] >= 1.2 - 1e-9
    total = r['force']['left'][win, :2] + r['force']['right'][win, :2]
    np.testing.assert_allclose(np.mean(total, axis=0), -push[:2],
                               atol=0.05 * np.linalg.norm(push))
    assert float(np.mean(series(r, 'F_p')[win])) == pytest.approx(expected, rel=0.05)
    np.testing.assert_allclose(np.degrees(series(r, 'alpha')[win]), 90.0, atol=5.0)


# -- β: a skate turned by a known splay ------------------------------------------------------

@pytest.mark.parametrize('side, yaw', [('right', -0.3), ('right', -0.6), ('left', 0.3),
                                       ('left', 0.1)])
def test_splayed_skate_at_rest_reads_beta_as_its_hip_yaw(ideal_world, side, yaw):
    """
    One hip yawed by a known angle, the rest of the standing pose held: β = |yaw| ± 2°.

    At rest (below 0.05 m/s) the travel direction is the torso's heading. It checks the
    kinematics, not the sensor model: ideal sensors, the torso's true attitude.
    """
    world = ideal_world
    world.reset()
    world.set_joint_targets({f'{side}_hip_yaw': yaw})
    world.step(500)
    step = 1 if side == 'right' else 4
    r = watch(world, [(new_monitor(world), phase_of(world.robot, step))], 0.1)
    assert max(np.hypot(*t.linear_velocity[:2]) for t in r['torso']) < 0.05
    np.testing.assert_allclose(np.degrees(series(r, 'beta')), math.degrees(abs(yaw)),
                               atol=2.0)


def test_rolling_beta_follows_the_travel_not_the_torso_heading(world):
    """
    Rolling at 0.5 m/s, both hip yaws turned to −0.2 rad: β = 0 ± 2° for both skates.

    The wheels hold the skates on their line, so the torso turns instead (by ~0.15 rad):
    the skates then point 0.2 rad off the torso's heading but along the travel, which is
    the torso's velocity above 0.05 m/s.
    """
    yaw = -0.2
    world.reset(forward_speed=0.5)
    monitors = [(new_monitor(world), phase_of(world.robot, 1)),
                (new_monitor(world), phase_of(world.robot, 4))]

    def turn(k):
        return {'left_hip_yaw': yaw * min(1.0, k / 100), 'right_hip_yaw': yaw * min(1.0, k / 100)}
    r = watch(world, monitors, 1.0, turn)
    late = r['t'] >= 0.8
    torso = r['torso'][-1]
    feet = world.foot_states()
    for side in SIDES:
        assert abs(feet[side].yaw_rad - torso.yaw_rad) == pytest.approx(abs(yaw), abs=0.035)
    assert abs(torso.yaw_rad) > 0.1, 'the torso turned away from the travel'
    assert np.hypot(*torso.linear_velocity[:2]) > 0.3
    for i in range(2):
        np.testing.assert_allclose(np.degrees(series(r, 'beta', i)[late]), 0.0, atol=2.0)


# -- θ̈ and the measured ÿ: wheels at a known rate ------------------------------------------

@pytest.fixture(scope='module')
def free_roll(ideal_world):
    """
    Return a 1.5 s free roll from 0.5 m/s holding the standing pose, watched in step 1 and 4.

    The roll's tests check the physics (C_rr·g), not the sensor model: ideal sensors.

    0.5 m/s: below the band of roll speeds (about 0.7-0.87 m/s) in which Bullet's rolling
    friction brakes a skater by only 70-100 % of C_rr·g (docs/contact.md; test_world.py
    tests the drift). Here the whole roll decelerates at the rolling-resistance figure.
    """
    world = ideal_world
    world.reset(forward_speed=0.5)
    monitors = [(new_monitor(world), phase_of(world.robot, 1)),
                (new_monitor(world), phase_of(world.robot, 4))]
    record = watch(world, monitors, 1.5)
    record['monitors'] = [m for m, _ in monitors]
    return record


def test_free_roll_theta_ddot_is_minus_c_rr_g_over_r(ideal_world, free_roll):
    """
    Left (step 1) and right (step 4) stationary wheels: θ̈ = −C_rr·g/r within 5%.

    Exactly, −C_rr·M_t·g / ((M_t + 4·I/r²)·r); C_rr·g/r is 1.4% more. It checks the
    physics, not the sensor model: the roll's sensors are ideal.
    """
    rb = ideal_world.robot
    exact = -rb.c_rr * rb.total_mass_kg * rb.gravity_mps2 / (
        effective_mass(rb) * rb.wheel_radius_m)
    paper = -rb.c_rr * rb.gravity_mps2 / rb.wheel_radius_m
    settled = free_roll['t'] >= SETTLE_S
    for i in range(2):
        theta_ddot = series(free_roll, 'theta_ddot', i)[settled]
        np.testing.assert_allclose(theta_ddot, exact, rtol=0.05)
        assert float(np.mean(theta_ddot)) == pytest.approx(paper, rel=0.05)


def test_free_roll_measured_y_ddot_is_minus_c_rr_g_and_the_contact_force_agrees(
        ideal_world, free_roll):
    """
    In the free roll the measured ÿ is −C_rr·g within 10%, and so is the contact force / M_t.

    The net contact force along travel over M_t and the torso's acceleration agree within
    5% of C_rr·g at every sample (no external force acts). It checks the physics (a free
    roll), not the sensor model: the roll's sensors are ideal.
    """
    rb = ideal_world.robot
    expected = -rb.c_rr * rb.gravity_mps2
    settled = free_roll['t'] >= SETTLE_S
    measured = series(free_roll, 'y_ddot_measured')[settled]
    contact = series(free_roll, 'y_ddot_contact')[settled]
    np.testing.assert_allclose(measured, expected, rtol=0.10)
    np.testing.assert_allclose(contact, expected, rtol=0.10)
    np.testing.assert_allclose(contact, measured, atol=0.05 * abs(expected))


@pytest.mark.parametrize('share', [0.07, 0.14])
def test_push_along_travel_spins_the_wheels_up_at_the_known_rate(ideal_world, share):
    """
    A forward push F from rest: θ̈ = (F − C_rr·M_t·g) / ((M_t + 4·I/r²)·r) within 5%.

    The measured ÿ is then r·θ̈ within 5%; the floor's force takes no part of the push,
    so the contact force / M_t reads ÿ − F/M_t. It checks the physics, not the sensor
    model: ideal sensors.
    """
    world = ideal_world
    rb = world.robot
    world.reset()
    world.step(500)
    f = share * rb.mu_f * weight(world)
    y_ddot = (f - rb.c_rr * rb.total_mass_kg * rb.gravity_mps2) / effective_mass(rb)
    theta_ddot = y_ddot / rb.wheel_radius_m
    world.push_torso([f, 0.0, 0.0], 1.5)
    r = watch(world, [(new_monitor(world), phase_of(world.robot, 1))], 1.2)
    settled = r['t'] - r['t'][0] >= SETTLE_S
    np.testing.assert_allclose(series(r, 'theta_ddot')[settled], theta_ddot, rtol=0.05)
    measured = series(r, 'y_ddot_measured')[settled]
    np.testing.assert_allclose(measured, y_ddot, rtol=0.05)
    np.testing.assert_allclose(series(r, 'y_ddot_contact')[settled] + f / rb.total_mass_kg,
                               measured, atol=0.05 * y_ddot)


# -- the measured ÿ is the centre of mass's, not the torso's ----------------------------------

def glide(w: SkateWorld, swing_rad: float, seconds: float = 1.5) -> dict:
    """
    Glide from 0.5 m/s on both skates, the legs held (``swing_rad`` 0) or swinging.

    A swing tilts both legs forward and back about the ankles at 2 Hz by ``swing_rad``
    (hip pitch +d, ankle pitch −d: the knee and the torso's pitch stay), so the torso
    moves fore and aft over the rolling skates while the floor's forces, and so the CoM's
    acceleration, stay those of the glide.
    """
    pose = dict(zip(w.robot.leg_joint_names, w.joint_targets.tolist()))
    w.reset(forward_speed=0.5)

    def swing(k):
        t = k * control_period(w.robot)[0]
        d = swing_rad * math.sin(2 * math.pi * 2.0 * t) * min(1.0, t / 0.3)
        return {f'{s}_{j}': pose[f'{s}_{j}'] + sign * d for s in SIDES
                for j, sign in (('hip_pitch', 1.0), ('ankle_pitch', -1.0))}
    return watch(w, [(new_monitor(w), phase_of(w.robot, 1))], seconds,
                 swing if swing_rad else None)


def test_legs_still_the_torso_and_the_centre_of_mass_accelerate_alike(ideal_world):
    """
    A glide with the legs held: the torso's ÿ equals the CoM's within 0.01 m/s².

    Both are −C_rr·g within 5% (the rigid robot rolls out). Ideal sensors: the physics.
    """
    r = glide(ideal_world, 0.0)
    settled = r['t'] >= SETTLE_S
    measured = series(r, 'y_ddot_measured')[settled]
    np.testing.assert_allclose(series(r, 'y_ddot_torso')[settled], measured, atol=0.01)
    rb = ideal_world.robot
    np.testing.assert_allclose(measured, -rb.c_rr * rb.gravity_mps2, rtol=0.05)


def test_legs_swinging_the_measured_y_ddot_follows_the_centre_of_mass(ideal_world):
    """
    The same glide with the legs swinging 0.12 rad at 2 Hz: the torso's ÿ swings, the CoM's not.

    The torso's ÿ varies with a spread (σ) above 0.5 m/s², the measured one (the CoM's)
    with less than a tenth of it, on a mean of −C_rr·g within 10%; the contact forces
    over M_t follow the measured within 0.01 m/s² at every sample (Newton), and the
    torso's do not. Ideal sensors: the physics.
    """
    r = glide(ideal_world, 0.12)
    settled = r['t'] >= SETTLE_S
    measured = series(r, 'y_ddot_measured')[settled]
    torso = series(r, 'y_ddot_torso')[settled]
    assert np.std(torso) > 0.5
    assert np.std(measured) < 0.1 * np.std(torso)
    rb = ideal_world.robot
    assert float(np.mean(measured)) == pytest.approx(-rb.c_rr * rb.gravity_mps2, rel=0.10)
    contact = series(r, 'y_ddot_contact')[settled]
    np.testing.assert_allclose(contact, measured, atol=0.01)
    assert np.max(np.abs(contact - torso)) > 0.5
    assert max(t.tilt_rad for t in r['torso']) < math.radians(5.0), 'it must not tip'


# -- which skate's wheels: the stationary one, whatever came before -------------------------

def wheel_ramp(monitor: Eq17Monitor, step: int, n: int, rates: dict) -> list:
    """Feed ``n`` samples at rest in ``step``; wheel rates [rad/s] grow by ``rates`` a sample."""
    out = []
    for k in range(n):
        wheels = {s: (rates[s] * k, rates[s] * k) for s in SIDES}
        forces = {s: (0.0, 0.0, 20.0) for s in SIDES}
        axes = {s: (1.0, 0.0, 0.0) for s in SIDES}
        out.append(monitor.estimate(step, forces, axes, wheels, (0.0, 0.0, 0.0),
                                    (0.0, 0.0, 0.0), 0.0))
    return out


@pytest.mark.parametrize('step, stationary', [(3, 'left'), (6, 'right')])
def test_between_strokes_theta_ddot_reads_the_skate_the_gait_calls_stationary(
        world, step, stationary):
    """
    In steps 3 and 6, θ̈ is the skate still on the floor (phase_at's ``stationary``).

    Also for a monitor that starts there (the monitor node joining a run mid-stroke)
    or was reset after a stroke of the other leg.
    """
    assert phase_of(world.robot, step).stationary == stationary
    dt = control_period(world.robot)[0]
    rates = {'left': 0.0, 'right': 0.0}
    rates[stationary] = 5.0 * dt  # 5 rad/s² on the stationary skate, 0 on the other
    fresh = new_monitor(world)
    assert wheel_ramp(fresh, step, 60, rates)[-1]['theta_ddot'] == pytest.approx(5.0)
    used = new_monitor(world)
    other = 1 if stationary == 'right' else 4  # the other leg's stroke: other stationary
    wheel_ramp(used, other, 20, {'left': 0.1, 'right': -0.1})
    used.reset()
    assert wheel_ramp(used, step, 60, rates)[-1]['theta_ddot'] == pytest.approx(5.0)


def test_stroke_change_does_not_difference_one_skates_wheels_against_the_others(world):
    """
    Steps 1-6 with the skates' wheels at different rates: θ̈ jumps by no rate difference.

    Left wheels at 10 rad/s falling at 2 rad/s², right at 20 rad/s falling at 3 rad/s²:
    θ̈ reads −2 in steps 1-3 and −3 in steps 4-6, and between the two only a blend of
    them (the low-pass), never the (20 − 10) rad/s / dt a cross-skate difference makes.
    """
    dt = control_period(world.robot)[0]
    monitor = new_monitor(world)
    per_step = 40
    out = []
    for k in range(6 * per_step):
        step = k // per_step + 1
        t = k * dt
        wheels = {'left': (10.0 - 2.0 * t,) * 2, 'right': (20.0 - 3.0 * t,) * 2}
        forces = {s: (0.0, 0.0, 20.0) for s in SIDES}
        axes = {s: (1.0, 0.0, 0.0) for s in SIDES}
        out.append(monitor.estimate(step, forces, axes, wheels, (0.0, 0.0, 0.0),
                                    (0.0, 0.0, 0.0), 0.0))
    theta_ddot = np.array([o['theta_ddot'] for o in out])[per_step:]
    assert np.all((theta_ddot >= -3.0 - 1e-3) & (theta_ddot <= -2.0 + 1e-3))
    assert theta_ddot[2 * per_step - 1] == pytest.approx(-2.0)
    assert theta_ddot[-1] == pytest.approx(-3.0)


# -- summary ---------------------------------------------------------------------------------

def test_summary_reads_known_values_from_a_controlled_history(world):
    """
    Fed samples whose ÿ are known by hand, summary() reports their RMSE, bias and count.

    Step 1 (the right skate pushes), the CoM and the torso rolling at a steady 0.5 m/s
    along x (so the measured ÿ is 0 at every sample), both skates along x, the wheels at a
    steady rate (θ̈ = 0), and the right skate's horizontal force across its axis, F_p
    alternately 10 N and 30 N, the left skate (stationary) loaded with 23 N: α = 90° and
    β = 0, so by (17)-(20) (docs/equation17.md) the paper's ÿ is
    F_p·(1 − μ_f)/M_t − μ_f·g·(3 − C_rr/μ_f + C_rr), and the consistent model's
    (F_t − C_rr·N_s)/(M_t + 2·I/r²) with F_t = 0 (the push is square to the travel) and
    N_s = 23 N. The run is shorter than 10 s: its second half is compared. Against a
    measured 0, the bias is the models' mean, the RMSE their root mean square, and the
    correlation undefined (the measured series does not vary); one step only: no stroke.
    """
    rb = world.robot
    m, g, mu, crr = rb.total_mass_kg, rb.gravity_mps2, rb.mu_f, rb.c_rr
    monitor = new_monitor(world)
    pushes = [10.0, 30.0] * 20
    for f_p in pushes:
        monitor.estimate(1, {'right': (0.0, f_p, 20.0), 'left': (0.0, 0.0, 23.0)},
                         {s: (1.0, 0.0, 0.0) for s in SIDES},
                         {s: (25.0, 25.0) for s in SIDES}, (0.5, 0.0, 0.0), (0.5, 0.0, 0.0),
                         0.0)
    c = mu * g * (3.0 - crr / mu + crr)
    compared = pushes[len(pushes) // 2:]
    paper = [f * (1.0 - mu) / m - c for f in compared]
    consistent = -crr * 23.0 / (m + 2 * rb.wheel_inertia_kgm2 / rb.wheel_radius_m ** 2)
    s = monitor.summary()
    assert s['samples'] == len(compared)
    assert s['strokes'] == 0 and s['stroke_table'] == []
    tick = s['paper']['tick']
    assert tick['bias_mps2'] == pytest.approx(sum(paper) / len(paper), rel=1e-9)
    assert tick['rmse_mps2'] == pytest.approx(
        math.sqrt(sum(y * y for y in paper) / len(paper)), rel=1e-9)
    assert tick['correlation'] is None
    tick = s['consistent']['tick']
    assert tick['samples'] == len(compared)
    assert tick['bias_mps2'] == pytest.approx(consistent, rel=1e-9)
    assert tick['rmse_mps2'] == pytest.approx(abs(consistent), rel=1e-9)
    assert tick['correlation'] is None


def test_real_gait_history_pushes_only_in_the_pushing_steps():
    """
    Over 2.5 s of the real gait the monitor keeps one sample per tick, in every step.

    The gait runs as ``skate run`` runs it (SkateRun.tick). In steps 3 and 6 (the air
    return) nothing pushes: F_p = 0 and α is undefined (NaN).
    """
    run = SkateRun(RunOptions(duration_s=2.5))
    try:
        run.start()
        steps_fed = []
        while True:
            going = run.tick()
            steps_fed.append(run.last_command.phase.step)
            if not going:
                break
        assert run.fell_at is None
        n = run.tick_index
        h = run.monitor.history
    finally:
        run.close()
    assert n == run.n_ticks == len(steps_fed)
    assert set(steps_fed) == {1, 2, 3, 4, 5, 6}
    assert all(len(v) == n for v in h.values())
    assert len(run.monitor.steps) == n
    assert run.monitor.summary()['samples'] == n - n // 2, 'a short run: its second half'
    between = np.isin(steps_fed, (3, 6))
    assert np.all(np.array(h['F_p'])[between] == 0.0), 'steps 3 and 6: nothing pushes'
    assert np.all(np.isnan(np.array(h['alpha'])[between]))
    pushing = ~between & (np.array(h['F_p']) > 1.0)
    assert pushing.sum() > 0.3 * n, 'the pushing steps push'


class _Tee:
    """Feeds each tick's readouts to a monitor that keeps them and to one that estimates."""

    def __init__(self, kept: Eq17Monitor, kept_no_legs: Eq17Monitor, live: Eq17Monitor):
        self.kept, self.kept_no_legs, self.live = kept, kept_no_legs, live
        self.terms = []

    def reset(self):
        for m in (self.kept, self.kept_no_legs, self.live):
            m.reset()

    def observe_readouts(self, phase, torso, joints, feet, imu, com, legs=None):
        self.kept.observe_readouts(phase, torso, joints, feet, imu, com, legs)
        self.kept_no_legs.observe_readouts(phase, torso, joints, feet, imu, com)
        self.terms.append(self.live.update(phase, torso, joints, feet, imu, com))


def test_kept_readouts_give_the_terms_estimating_each_sample_gives():
    """
    The batched estimators (observe_readouts, then history) equal estimate's, sample by sample.

    Over 6 s of the real gait (more samples than one batch holds, so the estimators' state
    is carried from batch to batch), with and without the gait's leg frames; and estimate
    called after the batches goes on from where they left off.
    """
    run = SkateRun(RunOptions(duration_s=6.0))
    dt = run.monitor.dt
    tee = _Tee(run.monitor, Eq17Monitor(run.robot, dt), Eq17Monitor(run.robot, dt))
    run.monitor = tee
    try:
        run.start()
        while run.tick():
            pass
        n = run.tick_index
        feet, torso = run.world.foot_states(), run.world.torso_state()
        # The attitude the monitor sees in a run: the gait's estimate (the IMU reports none).
        imu = replace(run.world.imu(), orientation=run.gait.attitude.quaternion.copy())
        joints = run.world.joint_state()
        com = run.world.com_state()
    finally:
        run.close()
    assert n > 1024
    phase = run.last_command.phase
    after = tee.live.update(phase, torso, joints, feet, imu, com)
    for monitor in (tee.kept, tee.kept_no_legs):
        h = monitor.history
        for key in tee.terms[0]:
            live = np.array([t[key] for t in tee.terms])
            assert len(h[key]) == n
            np.testing.assert_allclose(h[key], live, rtol=1e-9, atol=1e-9, err_msg=key)
        # One more sample, estimated at once: the same terms as the live monitor's.
        terms = monitor.update(phase, torso, joints, feet, imu, com)
        for key in after:
            assert terms[key] == pytest.approx(after[key], rel=1e-9, abs=1e-9, nan_ok=True)


def test_a_windowed_summary_compares_only_the_last_samples():
    """
    summary(last_s) is the comparison of the last last_s seconds of samples alone.

    The live monitor reports over a window (monitor_node's /diagnostics), so that its cost
    does not grow with the run: the same as comparing the tail of the whole history.
    """
    run = SkateRun(RunOptions(duration_s=12.0, seed=1000))
    try:
        run.start()
        while run.tick():
            pass
        monitor = run.monitor
        n = int(round(8.0 / monitor.dt))
        tail = {k: v[-n:] for k, v in monitor.history.items()}
        expected = compare(tail, monitor.steps[-n:], monitor.dt, monitor.consts)
        got = monitor.summary(last_s=8.0)
        whole = monitor.summary()
    finally:
        run.close()
    assert got['samples'] == n - int(round(4.0 / monitor.dt)) == expected['samples']
    for model in ('paper', 'consistent', 'sensed'):
        assert got[model]['tick'] == pytest.approx(expected[model]['tick'], nan_ok=True)
    assert whole['samples'] > got['samples']
