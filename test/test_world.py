"""
Tests of SkateWorld: real pybullet (DIRECT), no mocks, no display.

Statics at rest, free roll against C_rr·g, wheel odometry against the ground truth,
grip against μ_f·N, bit-identical determinism, refusal of bad commands, and two
worlds in one process. Pybullet's combine rules: the contact's lateral friction is the
product of both bodies' ``lateralFriction`` (floor 1.0, wheel μ_f) and a wheel's
rolling friction is its ``rollingFriction`` (C_rr·r) times the floor's 1.0.
"""

import math
import re

import numpy as np
import pybullet as pb
import pytest

from skate_ros.robot.description import load_robot
from skate_ros.robot.resources import default_config_path
from skate_ros.robot.sensors import SensorSpec
from skate_ros.sim.world import SkateWorld

# Friction low enough that μ_f·M·g (2.2 N) is below the push that tips the standing
# skater over (about 5 N at the torso): grip is then measured without a fall.
LOW_MU = 0.05


@pytest.fixture(autouse=True)
def fresh(request):
    """Reset the module's worlds (realistic and ideal sensors) before each test that uses one."""
    for name in ('world', 'ideal_world'):
        if name in request.fixturenames:
            request.getfixturevalue(name).reset()


@pytest.fixture(scope='module')
def low_mu_world(tmp_path_factory):
    """
    Yield a world whose configuration differs from the default only in μ_f.

    Its sensors are ideal: the grip test that uses it checks the physics, not the sensor
    model.
    """
    text = default_config_path().read_text()
    text, n = re.subn(r'(?m)^(\s*mu_f:\s*)[0-9.eE+-]+', rf'\g<1>{LOW_MU}', text)
    assert n == 1
    urdf = load_robot().urdf_path
    text, n = re.subn(r'(?m)^(\s*urdf:\s*)\S+', rf'\g<1>{urdf}', text)
    assert n == 1
    path = tmp_path_factory.mktemp('low_mu') / 'low_mu.yaml'
    path.write_text(text)
    w = SkateWorld(load_robot(path), sensors=SensorSpec.ideal())
    assert w.robot.mu_f == LOW_MU
    yield w
    w.close()


def weight(w: SkateWorld) -> float:
    """Return M_t·g [N]."""
    return w.robot.total_mass_kg * w.robot.gravity_mps2


def settle(w: SkateWorld, seconds: float = 1.0) -> None:
    """Reset the world and let it stand for ``seconds``."""
    w.reset()
    w.step(int(round(seconds / w.dt)))


def ankles(w: SkateWorld) -> np.ndarray:
    """Return both ankles' positions [m] as a 2×3 array (left, right)."""
    fs = w.foot_states()
    return np.array([fs['left'].ankle_position, fs['right'].ankle_position])


def full_state(w: SkateWorld) -> np.ndarray:
    """Return joints (positions, velocities) and torso (pose, twist) as one vector."""
    js = w.joint_state()
    t = w.torso_state()
    return np.concatenate([js.positions, js.velocities, t.position, t.orientation,
                           t.linear_velocity, t.angular_velocity])


# -- at rest -----------------------------------------------------------------------------

def test_contact_forces_at_rest_carry_the_weight(world):
    """After 1 s standing, the skates' normal forces sum to M_t·g within 2%."""
    settle(world)
    fs = world.foot_states()
    total = fs['left'].force + fs['right'].force
    assert total[2] == pytest.approx(weight(world), rel=0.02)
    assert np.hypot(total[0], total[1]) < 0.02 * weight(world)
    for side, f in fs.items():
        assert f.contacts > 0 and f.normal_force > 0.2 * weight(world), side
    assert world.other_contacts() == 0, 'only the wheels may touch the floor'


def linear_momentum(w: SkateWorld) -> np.ndarray:
    """Return the whole robot's linear momentum [kg·m/s], odom frame, from pybullet's links."""
    import pybullet as pb
    c, body = w._cid, w.body
    p = pb.getDynamicsInfo(body, -1, physicsClientId=c)[0] * np.array(
        pb.getBaseVelocity(body, physicsClientId=c)[0])
    links = range(pb.getNumJoints(body, physicsClientId=c))
    states = pb.getLinkStates(body, list(links), computeLinkVelocity=1, physicsClientId=c)
    for j, state in zip(links, states):
        p = p + pb.getDynamicsInfo(body, j, physicsClientId=c)[0] * np.array(state[6])
    return p


def test_foot_forces_are_the_mean_over_the_control_period():
    """
    Skating, the skates' forces read once per 5 physics steps account for the momentum.

    The floor's forces and gravity are the only forces on the robot, so the reported
    forces, each the mean over its 5 steps, times 5 dt, plus M·g·t, must add up to the
    change of the robot's linear momentum. The last step's contact alone, sampled like
    this, missed it by about 0.7 N along x. The gait runs as ``skate run`` runs it
    (SkateRun.tick); the forces are read after each tick's 5 steps.
    It checks the physics (a momentum balance), not the sensor model: ideal sensors.
    """
    from skate_ros.run.runner import RunOptions, SkateRun
    ticks = 600
    run = SkateRun(RunOptions(duration_s=ticks * 0.005, sensors='ideal'))
    try:
        run.start()
        w = run.world
        assert run.steps_per_tick == 5
        mass = w.robot.total_mass_kg
        start = linear_momentum(w)
        impulse = np.zeros(3)
        n = 0
        while True:
            going = run.tick()
            if run.tick_index > n:      # the tick stepped the physics
                n = run.tick_index
                impulse += sum(f.force for f in w.foot_states().values()) * 5 * w.dt
            if not going:
                break
        assert n == ticks and run.fell_at is None
        impulse[2] -= mass * w.robot.gravity_mps2 * ticks * 5 * w.dt
        change = linear_momentum(w) - start
    finally:
        run.close()
    assert change[0] > 0.2, 'the gait must have got the robot going'
    assert np.all(np.abs(impulse - change) < 0.01), (impulse, change)


def test_imu_reads_plus_g_up_at_rest(ideal_world):
    """
    At rest the IMU's specific force is +g along z within 1% and ~0 along x and y.

    It checks the readout (ideal sensors), not the sensor model. The sample is the mean
    over the IMU's sample period; the part reports no orientation (NaN), so the torso's
    level attitude is the world's truth.
    """
    world = ideal_world
    settle(world)
    world.step(20)
    imu = world.imu()
    g = world.robot.gravity_mps2
    assert imu.accel_window_s == pytest.approx(1.0 / world.sensors.imu_rate_hz)
    assert imu.linear_acceleration[2] == pytest.approx(g, rel=0.01)
    assert np.all(np.abs(imu.linear_acceleration[:2]) < 0.01 * g)
    assert np.all(np.abs(imu.angular_velocity) < 0.01)
    assert np.all(np.isnan(imu.orientation)), 'a raw IMU reports no orientation'
    assert abs(world.torso_state().orientation[3]) == pytest.approx(1.0, abs=1e-4)


def test_torso_and_imu_body_frame_readouts_are_the_odom_ones_turned_by_the_attitude(
        ideal_world):
    """
    Moving, turning and tilted, the body-frame twist and gyro are Rᵀ of the odom twist.

    It checks the readouts' frames (ideal sensors), not the sensor model. R is pybullet's
    own matrix of the torso quaternion; the arrays equal ``values``. The IMU's sample is
    the mean over its period, turned by R at the period's end: the gyro is Rᵀ of the
    mean odom rate, the accelerometer Rᵀ of the velocity change over the period minus
    gravity; it reports no orientation (NaN).
    """
    world = ideal_world
    world.reset(perturbation=(0.04, -0.03, 0.08))
    world.push_torso((0.0, 40.0, 0.0), 0.05)        # a sideways shove: the torso rolls
    n = int(round(1.0 / (world.sensors.imu_rate_hz * world.dt)))   # steps per IMU sample
    assert 60 % n == 0
    world.step(60 - n)
    v0 = world.torso_state().linear_velocity.copy()
    rates = []
    for _ in range(n):
        world.step(1)
        rates.append(world.torso_state().angular_velocity.copy())
    t = world.torso_state()
    imu = world.imu()
    rot = np.array(pb.getMatrixFromQuaternion(t.values[3:7])).reshape(3, 3)
    assert t.tilt_rad > 1e-3 and abs(t.angular_velocity[2]) > 1e-3
    np.testing.assert_array_equal(np.concatenate([t.position, t.orientation, t.linear_velocity,
                                                  t.angular_velocity]), t.values)
    np.testing.assert_allclose(t.linear_velocity_body, rot.T @ t.linear_velocity, atol=1e-12)
    np.testing.assert_allclose(t.angular_velocity_body, rot.T @ t.angular_velocity,
                               atol=1e-12)
    np.testing.assert_allclose(t.rotation, rot, atol=1e-12)
    assert imu.stamp_s == pytest.approx(world.time_s) and \
        imu.accel_window_s == pytest.approx(n * world.dt), 'the sample just closed'
    np.testing.assert_allclose(imu.angular_velocity, rot.T @ np.mean(rates, axis=0),
                               atol=1e-12)
    gravity = np.array([0.0, 0.0, -world.robot.gravity_mps2])
    np.testing.assert_allclose(imu.linear_acceleration,
                               rot.T @ ((t.linear_velocity - v0) / (n * world.dt) - gravity),
                               atol=1e-9)
    assert np.all(np.isnan(imu.orientation)), 'a raw IMU reports no orientation'
    feet = world.foot_states()
    for foot in feet.values():
        np.testing.assert_array_equal(np.concatenate([
            foot.force, foot.torque, foot.cop, foot.ankle_position, foot.orientation,
            foot.axis]), foot.values)
        assert foot.normal_force == foot.force[2]


# -- free roll ---------------------------------------------------------------------------

def free_roll(w: SkateWorld, speed: float, seconds: float) -> dict:
    """Roll freely from ``speed`` [m/s] holding the standing pose; record the torso."""
    w.reset(forward_speed=speed)
    start = w.torso_state().position.copy()
    n = int(round(seconds / w.dt))
    t = np.empty(n)
    vx = np.empty(n)
    z = np.empty(n)
    tilt = np.empty(n)
    contacts = []
    for k in range(n):
        w.step(1)
        s = w.torso_state()
        t[k], vx[k], z[k], tilt[k] = w.time_s, s.linear_velocity[0], s.position[2], s.tilt_rad
        if k % 10 == 0:
            fs = w.foot_states()
            contacts.append(min(fs['left'].contacts, fs['right'].contacts))
    return {'t': t, 'vx': vx, 'z': z, 'z0': start[2], 'tilt': tilt, 'start': start,
            'end': w.torso_state().position.copy(), 'odom': w.odometry(),
            'wheel_rates': w.joint_state().velocities[12:], 'contacts': contacts}


@pytest.fixture(scope='module')
def roll_1mps(world):
    """
    Return the record of a 4 s free roll from 1 m/s (the world is reset after).

    It slows to about 0.6 m/s, through the band of speeds (about 0.7-0.87 m/s) in which,
    with several points per wheel, the rolling friction braked less than C_rr·g
    (docs/contact.md).
    """
    record = free_roll(world, 1.0, 4.0)
    world.reset()
    return record


def deceleration(record: dict, t0: float, t1: float) -> float:
    """Return -slope of a line fitted to the torso's x velocity over [t0, t1] [m/s²]."""
    m = (record['t'] >= t0) & (record['t'] <= t1)
    return -float(np.polyfit(record['t'][m], record['vx'][m], 1)[0])


def rolling_deceleration(w: SkateWorld) -> float:
    """
    Return C_rr·g·M_t / (M_t + 4·I/r²) [m/s²]: a free roll's deceleration.

    Bullet's rolling friction is a torque C_rr·r·N on each wheel, so the floor holds the
    robot back by C_rr·M_t·g, and the four spinning wheels add 4·I/r² to the mass it
    slows: 1.4 % less than C_rr·g.
    """
    rb = w.robot
    m = rb.total_mass_kg
    spin = 4 * rb.wheel_inertia_kgm2 / rb.wheel_radius_m ** 2
    return rb.c_rr * rb.gravity_mps2 * m / (m + spin)


def test_free_roll_stays_upright_on_both_skates(roll_1mps):
    """From 1 m/s, holding the pose: tilt < 10°, torso height within 2 cm, for 4 s."""
    assert roll_1mps['t'][-1] >= 4.0 - 1e-9
    assert np.max(roll_1mps['tilt']) < math.radians(10.0)
    assert np.max(np.abs(roll_1mps['z'] - roll_1mps['z0'])) < 0.02
    assert min(roll_1mps['contacts']) > 0, 'a skate left the floor'


def test_free_roll_decelerates_at_c_rr_g_at_every_speed(world, roll_1mps):
    """
    From 1 m/s to 0.6 m/s over 4 s, every 0.4 s window decelerates at C_rr·g (2 %).

    The whole roll (0.2 s on: the first 0.2 s are the reset's contacts settling) is one
    record, each window's deceleration :func:`rolling_deceleration` within 2 %. With
    Bullet's default contact breaking threshold (0.02 m) a wheel kept up to four contact
    points from about 0.7 m/s on, and between 0.87 and 0.7 m/s the braking fell to 0.77
    of C_rr·g (docs/contact.md).
    """
    exact = rolling_deceleration(world)
    t = roll_1mps['t']
    for t0 in np.arange(0.2, t[-1] - 0.4 + 1e-9, 0.1):
        a = deceleration(roll_1mps, t0, t0 + 0.4)
        assert a == pytest.approx(exact, rel=0.02), (t0, a / exact)


@pytest.mark.parametrize('speed', [0.3, 1.0, 2.5])
def test_a_rolling_wheel_touches_the_floor_at_one_point(world, speed):
    """
    Rolling at ``speed`` [m/s] each wheel's contact manifold holds one point, its lowest.

    A sphere touches a plane at one point. Bullet caches a manifold's points from step to
    step; with its default breaking threshold a fast wheel kept up to four, the older ones
    rotated away from the bottom with the wheel (a patch, not a sphere).
    """
    world.reset(forward_speed=speed)
    c = world.client_id
    wheels = [world._index[n] for n in world.robot.wheel_joint_names]
    for k in range(300):
        world.step(1)
        if k % 20:
            continue
        for link in wheels:
            points = pb.getContactPoints(world.body, world.floor, linkIndexA=link,
                                         physicsClientId=c)
            assert len(points) == 1, (speed, k, link, len(points))
            centre_z = pb.getLinkState(world.body, link, physicsClientId=c)[0][2]
            assert points[0][5][2] == pytest.approx(centre_z - world.robot.wheel_radius_m,
                                                    abs=1e-3)
    world.reset()


def test_wheel_odometry_agrees_with_the_true_displacement(roll_1mps):
    """In the free roll the odometry's distance and x match the truth within 5%."""
    true = roll_1mps['end'] - roll_1mps['start']
    true_distance = float(np.hypot(true[0], true[1]))
    assert true_distance > 1.5
    odom = roll_1mps['odom']
    assert odom.distance == pytest.approx(true_distance, rel=0.05)
    assert odom.x == pytest.approx(true[0], rel=0.05)
    assert abs(odom.y - true[1]) < 0.05 * true_distance


def test_fast_free_roll_wheels_keep_up(world):
    """
    At 3 m/s (150 rad/s, under the URDF's wheel limit) the wheels roll without skidding.

    The roll decelerates at :func:`rolling_deceleration` within 2 %.

    Bullet clamps a multibody's joint rates at 100 rad/s unless told otherwise, which
    would make these wheels skid above 2 m/s.
    """
    limit = min(world.robot.joints[n].velocity for n in world.robot.wheel_joint_names)
    speed = 3.0
    assert speed / world.robot.wheel_radius_m < limit
    record = free_roll(world, speed, 0.6)
    v_end = record['vx'][-1]
    np.testing.assert_allclose(record['wheel_rates'], v_end / world.robot.wheel_radius_m,
                               rtol=0.02)
    # The whole roll after the reset's first 0.1 s.
    assert deceleration(record, 0.1, record['t'][-1]) == pytest.approx(
        rolling_deceleration(world), rel=0.02)


# -- grip --------------------------------------------------------------------------------

def push_and_watch(w: SkateWorld, force, push_s: float, watch_s: float) -> dict:
    """
    Push the settled torso with ``force`` [N] for ``push_s``; watch ``watch_s`` in all.

    Returns, per step: the ankles' displacement [m] (steps × 2 × 3), each skate's ratio of
    horizontal contact force to μ_f·N (NaN when N ≤ 1 N), the same ratio for both skates
    together, and the floor's horizontal force on the skater [N]; also the largest tilt.
    """
    mu = w.robot.mu_f
    start = ankles(w)
    w.push_torso(force, push_s)
    n = int(round(watch_s / w.dt))
    disp = np.empty((n, 2, 3))
    ratio = np.full((n, 2), np.nan)
    total_ratio = np.empty(n)
    floor_force = np.empty((n, 3))
    tilt = 0.0
    for k in range(n):
        w.step(1)
        fs = w.foot_states()
        disp[k] = ankles(w) - start
        for i, f in enumerate((fs['left'], fs['right'])):
            if f.normal_force > 1.0:
                ratio[k, i] = np.hypot(f.force[0], f.force[1]) / (mu * f.normal_force)
        total = fs['left'].force + fs['right'].force
        total_ratio[k] = np.hypot(total[0], total[1]) / (mu * total[2])
        floor_force[k] = total
        tilt = max(tilt, w.torso_state().tilt_rad)
    return {'disp': disp, 'largest': np.max(np.abs(disp), axis=0), 'final': disp[-1],
            'ratio': ratio, 'total_ratio': total_ratio, 'floor_force': floor_force,
            'tilt': tilt}


def test_grip_sideways_push_below_the_limit_does_not_slide_the_skates(ideal_world):
    """
    A sideways push of 0.2·μ_f·M_t·g for 0.3 s moves neither skate by 5 mm.

    0.2, not 0.3: a sideways push at the torso tips the standing skater (stance 9 cm,
    centre of mass 0.26 m high) at about 5 N ≈ 0.24·μ_f·M_t·g, long before its skates
    could slide; a grip test must stay below that. It checks the physics (Coulomb grip),
    not the sensor model: ideal sensors.
    """
    world = ideal_world
    settle(world, 0.5)
    push = 0.2 * world.robot.mu_f * weight(world)
    r = push_and_watch(world, [0.0, push, 0.0], 0.3, 0.6)
    assert np.max(r['largest'][:, 1]) < 0.005
    assert np.nanmax(r['ratio']) <= 1.02


def test_grip_a_much_smaller_push_rolls_the_skates_along_their_long_axis(world):
    """0.05·μ_f·M_t·g along x rolls the skater; the same force along y does not move it."""
    push = 0.05 * world.robot.mu_f * weight(world)
    settle(world, 0.5)
    along = push_and_watch(world, [push, 0.0, 0.0], 0.3, 0.6)
    settle(world, 0.5)
    across = push_and_watch(world, [0.0, push, 0.0], 0.3, 0.6)
    x = float(np.mean(along['final'][:, 0]))
    y = float(np.max(np.abs(across['final'][:, 1])))
    assert x > 0.005
    assert x > 10 * y
    # Rolling under the push: a = (F - C_rr M g) / M while pushed, then -C_rr g.
    g, crr = world.robot.gravity_mps2, world.robot.c_rr
    a = push / world.robot.total_mass_kg - crr * g
    v = a * 0.3
    coast = min(0.3, v / (crr * g))
    expected = 0.5 * a * 0.3 ** 2 + v * coast - 0.5 * crr * g * coast ** 2
    assert x == pytest.approx(expected, rel=0.15)


def test_grip_contact_force_never_exceeds_mu_f_times_normal_force(world):
    """Under a push of 2·μ_f·M_t·g, each skate's horizontal force stays ≤ μ_f·N (+2%)."""
    settle(world, 0.5)
    push = 2.0 * world.robot.mu_f * weight(world)
    r = push_and_watch(world, [0.0, push, 0.0], 0.05, 0.4)
    assert np.sum(np.isfinite(r['ratio'])) > 400
    assert np.nanmax(r['ratio']) <= 1.02


def test_grip_low_friction_holds_below_mu_f_n_and_slides_above(low_mu_world):
    """
    μ_f = 0.05: 0.6·μ_f·M_t·g holds the skates; 2·μ_f·M_t·g slides them at μ_f·N.

    While both skates slide sideways the floor's horizontal force is μ_f·N (Coulomb,
    saturated), never more; once the skater stops, the floor has taken back the push's
    whole impulse. It checks the physics, not the sensor model: ``low_mu_world``'s
    sensors are ideal.
    """
    w = low_mu_world
    capacity = w.robot.mu_f * weight(w)
    settle(w, 0.5)
    hold = push_and_watch(w, [0.0, 0.6 * capacity, 0.0], 0.3, 0.6)
    assert np.max(hold['largest'][:, 1]) < 0.001
    assert np.nanmax(hold['ratio']) <= 1.02
    settle(w, 0.5)
    push_s = 0.3
    slide = push_and_watch(w, [0.0, 2.0 * capacity, 0.0], push_s, 1.0)
    assert slide['tilt'] < math.radians(2.0), 'tipped instead of sliding'
    assert np.all(slide['final'][:, 1] > 0.02), 'the skates did not slide sideways'
    assert np.nanmax(slide['ratio']) <= 1.02
    # Clearly sliding: both ankles faster sideways than the legs' own give can move them
    # (after the wheels stop, the legs straighten at up to about 2 cm/s).
    lateral_speed = np.gradient(slide['disp'][:, :, 1], w.dt, axis=0)
    sliding = np.all(lateral_speed > 0.03, axis=1)
    assert np.sum(sliding) > 300
    np.testing.assert_allclose(slide['total_ratio'][sliding], 1.0, atol=0.03)
    floor_impulse = np.sum(slide['floor_force'][:, 1]) * w.dt
    assert -floor_impulse == pytest.approx(2.0 * capacity * push_s, rel=0.05)


# -- determinism -------------------------------------------------------------------------

def command_sequence(w: SkateWorld) -> np.ndarray:
    """Run a fixed sequence of 1500 steps with target changes and a push; return state."""
    pose = w.joint_targets
    w.step(300)
    w.set_joint_targets({'left_hip_roll': 0.08, 'right_hip_roll': -0.08})
    w.step(300)
    w.set_joint_targets(pose + np.linspace(-0.05, 0.05, 12))
    w.push_torso([0.5, 0.3, 0.0], 0.1)
    w.step(400)
    w.set_joint_targets({'left_knee_pitch': 1.0, 'right_knee_pitch': 1.0},
                        velocities={'left_knee_pitch': 0.1})
    w.step(500)
    o = w.odometry()
    return np.concatenate([full_state(w), [o.x, o.y, o.yaw, o.distance]])


def test_same_commands_give_bit_identical_states():
    """Two fresh worlds, and one world after reset(), end in exactly the same state."""
    with SkateWorld() as a, SkateWorld() as b:
        first = command_sequence(a)
        assert a.steps == 1500
        assert np.array_equal(command_sequence(b), first)
        a.reset()
        assert np.array_equal(command_sequence(a), first)
        a.reset(forward_speed=0.7)
        a.step(250)
        a.reset()
        assert np.array_equal(command_sequence(a), first)


def test_reset_forgets_the_previous_run_contacts():
    """
    reset() after a run that ends standing near the start steps like a fresh world.

    Such a run leaves Bullet's contact caches holding points close to the restored
    ones; their warm-start impulses must not leak into the next run.
    """
    with SkateWorld() as used, SkateWorld() as fresh:
        used.push_torso([0.0, 0.2 * used.robot.mu_f * weight(used), 0.0], 0.3)
        used.step(600)
        used.reset()
        assert np.array_equal(full_state(used), full_state(fresh))
        assert np.array_equal(command_sequence(used), command_sequence(fresh))


def test_two_worlds_in_one_process_do_not_interfere():
    """Stepping and commanding one world leaves the other exactly as it was."""
    with SkateWorld() as a, SkateWorld() as b:
        before = full_state(b)
        targets = b.joint_targets
        a.set_joint_targets({'left_hip_pitch': -0.6})
        a.push_torso([0.0, 1.0, 0.0], 0.2)
        a.step(600)
        assert not np.array_equal(full_state(a), before)
        assert np.array_equal(full_state(b), before)
        assert np.array_equal(b.joint_targets, targets)
        b.set_joint_targets({'left_hip_pitch': -0.6})
        b.push_torso([0.0, 1.0, 0.0], 0.2)
        b.step(600)
        assert np.array_equal(full_state(b), full_state(a))
        a.close()
        b.step(10)  # the other client survives the first's disconnect


# -- bad input ---------------------------------------------------------------------------

NAN, INF = float('nan'), float('inf')


@pytest.mark.parametrize('positions, velocities, words', [
    ([NAN] + [0.0] * 11, None, ['non-finite', 'left_hip_yaw']),
    ([0.0] * 11 + [INF], None, ['non-finite', 'right_ankle_roll']),
    (np.full(12, -INF), None, ['non-finite']),
    ({'left_knee_pitch': NAN}, None, ['left_knee_pitch', 'finite']),
    ({'right_hip_pitch': INF}, None, ['right_hip_pitch', 'finite']),
    ({'left_elbow': 0.1}, None, ['unknown', 'left_elbow']),
    ({'left_knee_pitch': 0.5, 'nose': 0.1}, None, ['unknown', 'nose']),
    ({'left_front_wheel': 1.0}, None, ['unknown', 'left_front_wheel']),
    ([0.0] * 11, None, ['12']),
    ([0.0] * 16, None, ['12']),
    (np.zeros((12, 1)), None, ['12']),
    ({'left_hip_yaw': 'up'}, None, ['left_hip_yaw', 'number']),
    (['a'] * 12, None, ['number']),
    ('twelve', None, ['number']),
    (None, None, ['positions']),
    ([0.0] * 12, [NAN] * 12, ['velocities', 'non-finite']),
    ([0.0] * 12, {'left_knee': 1.0}, ['velocities', 'unknown', 'left_knee']),
    ([0.0] * 12, [0.0] * 3, ['velocities', '12']),
])
def test_bad_joint_targets_are_refused_and_change_nothing(world, positions,
                                                          velocities, words):
    """NaN, inf, unknown names, wrong lengths, non-numbers: ValueError; targets kept."""
    world.set_joint_targets({'left_knee_pitch': 1.1, 'right_hip_roll': -0.1})
    before = world.joint_targets
    with pytest.raises(ValueError) as err:
        world.set_joint_targets(positions, velocities)
    for word in words:
        assert word in str(err.value), (word, str(err.value))
    assert np.array_equal(world.joint_targets, before)


def test_good_joint_targets_set_only_the_named_joints_within_limits(world):
    """A mapping changes only its joints; angles beyond the URDF limits are clipped."""
    before = world.joint_targets
    names = world.robot.leg_joint_names
    world.set_joint_targets({'left_knee_pitch': 5.0, 'right_hip_yaw': -0.1})
    after = world.joint_targets
    k, y = names.index('left_knee_pitch'), names.index('right_hip_yaw')
    assert after[k] == world.robot.joints['left_knee_pitch'].upper
    assert after[y] == -0.1
    others = [i for i in range(12) if i not in (k, y)]
    assert np.array_equal(after[others], before[others])


def test_a_refused_command_leaves_the_physics_untouched(world):
    """After refused targets and pushes, the world evolves exactly as if never asked."""
    world.step(200)
    reference = full_state(world)
    world.reset()
    for bad in ([NAN] * 12, {'left_elbow': 0.0}, [0.0] * 5):
        with pytest.raises(ValueError):
            world.set_joint_targets(bad)
    with pytest.raises(ValueError):
        world.push_torso([NAN, 0.0, 0.0], 0.1)
    with pytest.raises(ValueError):
        world.push_torso([100.0, 0.0, 0.0], -1.0)
    world.step(200)
    assert np.array_equal(full_state(world), reference)


@pytest.mark.parametrize('force, duration', [
    ([NAN, 0.0, 0.0], 0.1),
    ([0.0, INF, 0.0], 0.1),
    ([1.0, 2.0], 0.1),
    ([1.0, 2.0, 3.0, 4.0], 0.1),
    ([[1.0, 2.0, 3.0]], 0.1),
    (None, 0.1),
    ([1.0, 0.0, 0.0], 0.0),
    ([1.0, 0.0, 0.0], -0.1),
    ([1.0, 0.0, 0.0], NAN),
    ([1.0, 0.0, 0.0], INF),
])
def test_bad_push_is_refused(world, force, duration):
    """A force that is not 3 finite numbers, or a duration that is not > 0: ValueError."""
    with pytest.raises(ValueError):
        world.push_torso(force, duration)


def test_push_with_non_number_is_refused(world):
    """Strings for the force or the duration are refused too."""
    with pytest.raises((ValueError, TypeError)):
        world.push_torso(['a', 'b', 'c'], 0.1)
    with pytest.raises((ValueError, TypeError)):
        world.push_torso([1.0, 0.0, 0.0], 'long')


# -- the centre of mass (ground truth) -------------------------------------------------------

def test_centre_of_mass_weighs_every_link_and_its_velocity_is_its_positions_rate(world):
    """
    com_state: the robot's mass, a point between the skates, a velocity that moves it.

    Standing, the CoM is midway between the skates (|y| < 5 mm) above the floor, at rest;
    its mass is the URDF's M_t. With the legs swinging, the CoM's position changes by its
    velocity over each step (semi-implicit Euler: x' = x + v'·dt) to 1 mm/s, and its
    velocity equals the links' momentum over M_t (an independent sum).
    """
    settle(world)
    com = world.com_state()
    assert com.mass_kg == pytest.approx(world.robot.total_mass_kg, rel=1e-9)
    assert abs(com.position[1]) < 0.005 and 0.05 < com.position[2] < 0.4
    assert np.linalg.norm(com.velocity) < 0.01
    world.set_joint_targets({'left_hip_pitch': -0.5, 'right_knee_pitch': 1.2})
    for _ in range(40):
        before = world.com_state().position.copy()
        world.step(1)
        after = world.com_state()
        np.testing.assert_allclose((after.position - before) / world.dt, after.velocity,
                                   atol=1e-3)
    np.testing.assert_allclose(after.velocity, linear_momentum(world) / com.mass_kg,
                               atol=1e-9)
    assert np.linalg.norm(after.velocity) > 0.05, 'the swing moved the CoM'


def test_centre_of_mass_counts_a_payload():
    """A 0.2 kg payload on the torso: the CoM's mass is M_t + 0.2 kg."""
    with SkateWorld(payload_kg=0.2) as w:
        assert w.com_state().mass_kg == pytest.approx(w.robot.total_mass_kg + 0.2, rel=1e-9)
