"""
Tests of skate_ros.nodes.conversions: what goes into each message field, without rclpy.

Covariance shapes, time stamps, the odometry quaternion, and the two halves of the foot
wrench path: sim_node turns a world readout into a foot-frame wrench (what an ankle F/T
sensor reads); gait_node and monitor_node turn it back into odom with the encoders' leg
FK and the torso's attitude (the gait's estimate, or monitor_node's truth: the raw IMU
reports none). Readouts come from a real SkateWorld (pybullet DIRECT).
"""

import math

import numpy as np
import pytest

from skate_ros.gait.kinematics import LegKinematics
from skate_ros.nodes import conversions as cv
from skate_ros.robot.readouts import quat_to_matrix
from skate_ros.robot.sensors import SensorSpec
from skate_ros.sim.world import SkateWorld


# -- covariances -------------------------------------------------------------------------

@pytest.mark.parametrize('variances', [(1.0,), (1.0, 2.0, 3.0), (1, 2, 3, 4, 5, 6)])
def test_diagonal_is_a_flat_square_matrix_with_the_variances_on_its_diagonal(variances):
    """Give n·n floats for n variances, row-major, zero off the diagonal."""
    n = len(variances)
    out = cv.diagonal(variances)
    assert isinstance(out, list) and len(out) == n * n
    assert all(isinstance(v, float) for v in out)
    m = np.array(out).reshape(n, n)
    np.testing.assert_array_equal(np.diag(m), variances)
    np.testing.assert_array_equal(m - np.diag(np.diag(m)), np.zeros((n, n)))


@pytest.mark.parametrize('variances, size', [
    (cv.ODOM_POSE_VARIANCE, 36), (cv.ODOM_TWIST_VARIANCE, 36), (cv.TRUTH_VARIANCE, 36),
    (cv.imu_variances(SensorSpec())[0], 9), (cv.imu_variances(SensorSpec())[1], 9),
])
def test_the_node_covariances_fit_their_message_arrays(variances, size):
    """Odometry covariances are 6×6 (36 floats), Imu covariances 3×3 (9), all positive."""
    out = cv.diagonal(variances)
    assert len(out) == size
    assert all(v > 0 for v in variances)


# -- time --------------------------------------------------------------------------------

@pytest.mark.parametrize('t', [0.0, 1e-9, 0.005, 1.5, 0.9999999999, 59.999999999, 123456.789])
def test_stamp_and_seconds_round_trip(t):
    """stamp() gives (sec, nanosec) with 0 <= nanosec < 1e9; seconds() gives t back to 1 ns."""
    sec, nanosec = cv.stamp(t)
    assert isinstance(sec, int) and isinstance(nanosec, int)
    assert sec >= 0 and 0 <= nanosec < 1_000_000_000
    assert cv.seconds(sec, nanosec) == pytest.approx(t, abs=1e-9)


def test_stamp_carries_a_rounded_up_second():
    """0.9999999999 s rounds to exactly 1 s, not to 0 s and 1e9 ns."""
    assert cv.stamp(0.9999999999) == (1, 0)
    assert cv.stamp(2.5) == (2, 500_000_000)


@pytest.mark.parametrize('bad', [-1e-9, -1.0, math.nan, math.inf, -math.inf])
def test_stamp_refuses_negative_or_non_finite_times(bad):
    """builtin_interfaces/Time cannot hold them: ValueError naming the value."""
    with pytest.raises(ValueError, match='finite and >= 0'):
        cv.stamp(bad)


# -- orientation -------------------------------------------------------------------------

@pytest.mark.parametrize('yaw', [0.0, 0.3, -0.3, math.pi / 2, -2.5, math.pi - 1e-6, 4.0])
def test_yaw_quaternion_is_unit_and_turns_by_yaw_about_z(yaw):
    """The quaternion is unit length, rotates about z only, and its heading is ``yaw``."""
    q = np.array(cv.yaw_quaternion(yaw))
    assert np.linalg.norm(q) == pytest.approx(1.0, abs=1e-12)
    assert q[0] == 0.0 and q[1] == 0.0
    rot = quat_to_matrix(q)
    np.testing.assert_allclose(rot[:, 2], [0, 0, 1], atol=1e-12)
    heading = math.atan2(rot[1, 0], rot[0, 0])
    assert math.remainder(heading - yaw, 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
    np.testing.assert_allclose(rot @ [1, 0, 0], [math.cos(yaw), math.sin(yaw), 0], atol=1e-12)


# -- the foot wrench path, on a real world -----------------------------------------------

@pytest.fixture(scope='module')
def kin(world):
    """Return the leg kinematics the nodes use, from the same robot."""
    return LegKinematics(world.robot)


def at_rest(w: SkateWorld) -> None:
    """Reset and stand for 1 s: both skates flat on the floor."""
    w.reset()
    w.step(int(round(1.0 / w.dt)))


def moving(w: SkateWorld) -> None:
    """Roll at 1 m/s while two leg joints move: feet tilted and turning, one may lift."""
    w.reset(forward_speed=1.0)
    targets = w.joint_targets
    names = list(w.robot.leg_joint_names)
    targets[names.index('left_hip_roll')] += 0.1
    targets[names.index('right_knee_pitch')] += 0.3
    w.set_joint_targets(targets)
    w.step(120)


def node_path(w: SkateWorld, kin: LegKinematics):
    """
    Return the world's foot states and the world-frame forces the nodes recover.

    sim_node: world readout → foot-frame force (``wrench_in_foot``); gait_node and
    monitor_node: /joint_states + the torso's attitude → odom (``foot_forces_world``).
    The raw IMU reports no attitude (the gait estimates one; monitor_node falls back to
    the truth): here it is the world's true torso orientation, so that the check is of
    the frames' arithmetic, not of an attitude estimate.
    """
    feet = w.foot_states()
    js = w.joint_state()
    legs = dict(zip(js.names, js.positions.tolist()))
    in_foot = {s: cv.wrench_in_foot(f)[0] for s, f in feet.items()}
    recovered = cv.foot_forces_world(kin, legs, w.torso_state().orientation, in_foot)
    return feet, recovered


def test_wrench_in_foot_at_rest_reads_the_normal_force_along_the_foot_z(world):
    """Feet flat at rest: the foot-frame force's z is the foot's normal force."""
    at_rest(world)
    weight = world.robot.total_mass_kg * world.robot.gravity_mps2
    for side, foot in world.foot_states().items():
        assert foot.normal_force > 0.2 * weight, side
        force, torque = cv.wrench_in_foot(foot)
        assert force.shape == (3,) and torque.shape == (3,)
        assert force[2] == pytest.approx(foot.normal_force, rel=1e-3), side
        assert np.linalg.norm(force) == pytest.approx(np.linalg.norm(foot.force), rel=1e-12)


@pytest.mark.parametrize('state', [at_rest, moving])
def test_wrench_in_foot_rotated_back_with_the_foot_orientation_is_the_world_wrench(
        world, state):
    """Foot frame → odom with the foot's own orientation recovers force and torque."""
    state(world)
    for side, foot in world.foot_states().items():
        force, torque = cv.wrench_in_foot(foot)
        rot = quat_to_matrix(foot.orientation)
        # 1e-7 N: a float quaternion's rotation, applied and undone, on forces of ~40 N.
        np.testing.assert_allclose(cv.wrench_in_world(force, rot), foot.force, atol=1e-7)
        np.testing.assert_allclose(rot @ torque, foot.torque, atol=1e-7)


def test_foot_forces_world_recovers_the_world_forces_at_rest(ideal_world, kin):
    """
    Encoder FK + torso orientation gives back foot_states()' forces within 1e-6 N.

    This checks that the path the nodes use (leg FK from /joint_states, the torso's
    attitude) equals pybullet's foot link orientation used by sim_node. It checks the
    readouts' arithmetic, not the sensor model: ideal sensors, the true torso attitude.
    """
    world = ideal_world
    at_rest(world)
    feet, recovered = node_path(world, kin)
    assert set(recovered) == set(feet)
    for side, foot in feet.items():
        np.testing.assert_allclose(recovered[side], foot.force, rtol=0, atol=1e-6,
                                   err_msg=side)


def test_foot_forces_world_walks_both_legs_once_for_the_gait_to_find_cached(
        world, kin, monkeypatch):
    """
    One forward kinematics of both legs, which the gait's own walk of the same angles finds.

    Each leg's chain is its own: the forces equal those from one leg at a time
    (``forward``) exactly.
    """
    moving(world)
    js = world.joint_state()
    legs = dict(zip(js.names, js.positions.tolist()))
    in_foot = {s: cv.wrench_in_foot(f)[0] for s, f in world.foot_states().items()}
    orientation = world.torso_state().orientation     # the raw IMU reports none
    q = [[legs[n] for n in kin.robot.leg_joints(s)] for s in ('left', 'right')]
    torso = quat_to_matrix(np.asarray(orientation, dtype=float))
    one_leg = {side: torso @ kin.forward(side, q[k])[1] @ in_foot[side]
               for k, side in enumerate(('left', 'right'))}
    walks = []
    for name in ('_frames_principal', '_frames_general'):
        walk = getattr(kin, name)
        monkeypatch.setattr(kin, name, lambda *a, w=walk: walks.append(1) or w(*a))
    recovered = cv.foot_forces_world(kin, legs, orientation, in_foot)
    kin.frames(*q)          # the gait's walk of the same sample
    assert len(walks) == 1
    for side in ('left', 'right'):
        np.testing.assert_array_equal(recovered[side], one_leg[side], err_msg=side)


def test_foot_forces_world_recovers_the_world_forces_while_moving(ideal_world, kin):
    """
    Same check with feet tilting and turning: within 1e-6 of the force's magnitude.

    A foot orientation one physics step older than the encoders (pybullet's cached link
    state) is off here by about 1e-3 of the force. It checks the readouts' arithmetic, not
    the sensor model: ideal sensors, the true torso attitude.
    """
    world = ideal_world
    moving(world)
    feet, recovered = node_path(world, kin)
    loaded = [s for s, f in feet.items() if np.linalg.norm(f.force) > 1.0]
    assert loaded, 'at least one skate must be on the floor'
    for side, foot in feet.items():
        tol = 1e-6 * max(1.0, float(np.linalg.norm(foot.force)))
        np.testing.assert_allclose(recovered[side], foot.force, rtol=0, atol=tol,
                                   err_msg=side)


def test_the_imu_variances_say_the_parts_noise_and_bias():
    """A raw BMI088-class gyro: (noise density² × rate + turn-on bias²) per axis; ideal: 0."""
    spec = SensorSpec()
    gyro, accel = cv.imu_variances(spec)
    assert gyro[0] == pytest.approx(2.4e-4 ** 2 * 200.0 + 0.0087 ** 2)
    assert accel[0] == pytest.approx(1.7e-3 ** 2 * 200.0 + 0.049 ** 2)
    assert cv.imu_variances(SensorSpec.ideal()) == ((0.0,) * 3, (0.0,) * 3)
    assert cv.NO_ESTIMATE[0] == -1.0 and len(cv.NO_ESTIMATE) == 9
