"""
Tests of skate_ros.ros_io.trajectory: what sim_node does with a /joint_trajectory, without rclpy.

validate() refuses every malformed trajectory with a TrajectoryError naming the problem
and reorders a good one into the follower's joint order; TrajectoryFollower holds, then
interpolates (linear without velocities, cubic Hermite with them), holds the last point,
and takes over a new trajectory from wherever the command is, without a jump.
"""

import math

import numpy as np
import pytest

from skate_ros.ros_io.trajectory import Trajectory, TrajectoryError, TrajectoryFollower, validate

ORDER = ('a', 'b', 'c')
ZERO = (0.0, 0.0, 0.0)


def points(*positions, dt=1.0, velocities=None):
    """Return (positions, velocities, time_from_start) points spaced by ``dt`` from dt."""
    vel = velocities or [()] * len(positions)
    return [(p, v, dt * (k + 1)) for k, (p, v) in enumerate(zip(positions, vel))]


# -- validate(): refusals ----------------------------------------------------------------

@pytest.mark.parametrize('names, pts, words', [
    (('a', 'b', 'c', 'z'), points((0, 0, 0, 0)), ['unknown', "'z'"]),
    (('a', 'b'), points((0, 0)), ['missing', "'c'"]),
    (('a', 'b', 'c', 'a'), points((0, 0, 0, 0)), ['more than once', "'a'"]),
    (('a', 'a', 'b'), points((0, 0, 0)), ['more than once', "'a'"]),
    (ORDER, [], ['no points']),
    (ORDER, points((0, 0, 0), (0, 0)), ['point 1', '2 positions', '3 joints']),
    (ORDER, points((0, 0, 0, 0)), ['point 0', '4 positions']),
    (ORDER, points((0, 0, 0), (0, 0, 0), velocities=[(0, 0, 0), (0, 0)]),
     ['point 1', '2 velocities']),
    (ORDER, points((0, 0, 0), (0, 0, 0), velocities=[(0, 0, 0), ()]),
     ['point 1', '0 velocities', 'or none']),
    (ORDER, points((0, 0, 0), (0, 0, 0), velocities=[(), (0, 0, 0)]),
     ['point 1', '3 velocities']),
    (ORDER, points((0, math.nan, 0)), ['point 0', 'non-finite position']),
    (ORDER, points((0, 0, 0), (math.inf, 0, 0)), ['point 1', 'non-finite position']),
    (ORDER, points((0, 0, 0), (0, 0, -math.inf)), ['point 1', 'non-finite position']),
    (ORDER, points((0, 0, 0), velocities=[(0, 0, math.nan)]),
     ['point 0', 'non-finite velocity']),
    (ORDER, points((0, 0, 0), (1, 1, 1), velocities=[ZERO, (0, math.inf, 0)]),
     ['point 1', 'non-finite velocity']),
    (ORDER, [((0, 0, 0), (), 1.0), ((1, 1, 1), (), 1.0)], ['point 1', 'does not increase']),
    (ORDER, [((0, 0, 0), (), 2.0), ((1, 1, 1), (), 1.0)], ['point 1', 'does not increase']),
    (ORDER, [((0, 0, 0), (), -0.5)], ['point 0', '>= 0']),
    (ORDER, [((0, 0, 0), (), math.nan)], ['point 0', 'finite']),
])
def test_validate_refuses_a_bad_trajectory_naming_the_problem(names, pts, words):
    """Each malformed trajectory raises TrajectoryError whose message says what is wrong."""
    with pytest.raises(TrajectoryError) as err:
        validate(names, pts, ORDER, 0.0)
    for w in words:
        assert w in str(err.value), (w, str(err.value))


def test_trajectory_error_is_a_value_error():
    """Callers that catch ValueError also catch a refused trajectory."""
    assert issubclass(TrajectoryError, ValueError)


def test_validate_refuses_a_non_finite_start():
    """A NaN start time (a corrupt stamp) is refused too."""
    with pytest.raises(TrajectoryError, match='start time'):
        validate(ORDER, points((0, 0, 0)), ORDER, math.nan)


# -- validate(): good trajectories -------------------------------------------------------

def test_validate_reorders_joints_given_in_another_order():
    """Joints named c, a, b come back in the follower's order a, b, c, values included."""
    tr = validate(('c', 'a', 'b'),
                  [((3.0, 1.0, 2.0), (30.0, 10.0, 20.0), 0.5),
                   ((6.0, 4.0, 5.0), (60.0, 40.0, 50.0), 1.5)], ORDER, 7.0)
    assert isinstance(tr, Trajectory)
    np.testing.assert_array_equal(tr.positions, [[1, 2, 3], [4, 5, 6]])
    np.testing.assert_array_equal(tr.velocities, [[10, 20, 30], [40, 50, 60]])
    np.testing.assert_array_equal(tr.times, [0.5, 1.5])
    assert tr.start_s == 7.0


def test_validate_without_velocities_has_none():
    """Empty velocity sequences on every point mean a trajectory without velocities."""
    tr = validate(ORDER, points((1, 2, 3), (4, 5, 6)), ORDER, 0.0)
    assert tr.velocities is None
    assert tr.positions.shape == (2, 3)


def test_validate_accepts_a_point_at_time_zero():
    """time_from_start 0 is allowed for the first point (only later ones must increase)."""
    tr = validate(ORDER, [((1, 2, 3), (), 0.0), ((1, 2, 3), (), 0.1)], ORDER, 0.0)
    np.testing.assert_array_equal(tr.times, [0.0, 0.1])


# -- TrajectoryFollower ------------------------------------------------------------------

HOLD = np.array([0.1, -0.2, 0.3])


def test_follower_holds_before_any_trajectory():
    """Without a trajectory the command is the hold pose at zero velocity, at any time."""
    given = HOLD.copy()
    f = TrajectoryFollower(given)
    given[:] = 99.0     # the follower keeps its own copy
    for t in (0.0, 1.0, 1e6):
        pos, vel = f.sample(t)
        np.testing.assert_array_equal(pos, HOLD)
        np.testing.assert_array_equal(vel, np.zeros(3))


def test_follower_moves_from_the_hold_to_the_first_point():
    """Before the first point the command goes linearly from the hold to that point."""
    f = TrajectoryFollower(HOLD)
    p0 = np.array([1.0, 2.0, 3.0])
    f.replace(validate(ORDER, [(p0, (), 2.0)], ORDER, 10.0), 10.0)
    np.testing.assert_allclose(f.sample(10.0)[0], HOLD)
    pos, vel = f.sample(11.0)
    np.testing.assert_allclose(pos, (HOLD + p0) / 2)
    np.testing.assert_allclose(vel, (p0 - HOLD) / 2.0)
    np.testing.assert_allclose(f.sample(12.0)[0], p0)


def test_follower_interpolates_linearly_without_velocities():
    """Between points without velocities the command is linear, its velocity the slope."""
    p = [np.array([0.0, 1.0, -1.0]), np.array([1.0, 3.0, -2.0]), np.array([-1.0, 3.0, 0.0])]
    times = [1.0, 1.5, 2.5]
    f = TrajectoryFollower(p[0])
    f.replace(validate(ORDER, [(pk, (), t) for pk, t in zip(p, times)], ORDER, 0.0), 0.0)
    for pk, t in zip(p, times):
        np.testing.assert_allclose(f.sample(t)[0], pk, atol=1e-12)
    for k in range(2):
        h = times[k + 1] - times[k]
        for s in (0.25, 0.5, 0.9):
            pos, vel = f.sample(times[k] + s * h)
            np.testing.assert_allclose(pos, p[k] + s * (p[k + 1] - p[k]), atol=1e-12)
            np.testing.assert_allclose(vel, (p[k + 1] - p[k]) / h, atol=1e-12)


def cubic_follower():
    """Return a follower on a three-point trajectory with velocities, and the points."""
    p = [np.array([0.0, 1.0, -1.0]), np.array([1.0, 0.5, -2.0]), np.array([0.5, 0.0, 0.0])]
    v = [np.array([0.0, 2.0, 1.0]), np.array([-1.0, 0.5, 3.0]), np.zeros(3)]
    times = [0.5, 1.0, 2.0]
    f = TrajectoryFollower(p[0])
    f.replace(validate(ORDER, list(zip(p, v, times)), ORDER, 3.0), 3.0)
    return f, p, v, [3.0 + t for t in times]


def test_follower_cubic_hits_points_and_their_velocities():
    """With velocities the command passes each point at its time with the given velocity."""
    f, p, v, times = cubic_follower()
    for pk, vk, t in zip(p, v, times):
        pos, vel = f.sample(t)
        np.testing.assert_allclose(pos, pk, atol=1e-12)
        np.testing.assert_allclose(vel, vk, atol=1e-12)


def test_follower_cubic_is_not_linear_and_its_velocity_is_the_derivative():
    """Between points the cubic departs from the chord; its velocity is d(position)/dt."""
    f, p, v, times = cubic_follower()
    mid = 0.5 * (times[0] + times[1])
    assert np.max(np.abs(f.sample(mid)[0] - 0.5 * (p[0] + p[1]))) > 1e-3
    eps = 1e-6
    for t in np.linspace(times[0] + 0.01, times[-1] - 0.01, 23):
        numeric = (f.sample(t + eps)[0] - f.sample(t - eps)[0]) / (2 * eps)
        np.testing.assert_allclose(f.sample(t)[1], numeric, atol=1e-6)


def test_follower_cubic_is_continuous_across_points():
    """Position and velocity do not jump at an interior point."""
    f, p, v, times = cubic_follower()
    eps = 1e-9
    before, after = f.sample(times[1] - eps), f.sample(times[1] + eps)
    np.testing.assert_allclose(before[0], after[0], atol=1e-7)
    np.testing.assert_allclose(before[1], after[1], atol=1e-6)


def test_follower_holds_the_last_point_after_the_end():
    """After the last point the command is that point at zero velocity, and stays so."""
    f, p, v, times = cubic_follower()
    for t in (times[-1], times[-1] + 0.1, times[-1] + 100.0):
        pos, vel = f.sample(t)
        np.testing.assert_allclose(pos, p[-1])
        np.testing.assert_array_equal(vel, np.zeros(3))


def linear_follower():
    """Return a follower on a two-point trajectory without velocities, started at 3 s."""
    f = TrajectoryFollower(HOLD)
    f.replace(validate(ORDER, points((1, 1, 1), (2, -1, 0), dt=0.75), ORDER, 3.0), 3.0)
    return f


@pytest.mark.parametrize('with_velocities', [False, True])
@pytest.mark.parametrize('replace_at', [3.2, 3.75, 4.5, 6.0])
def test_a_new_trajectory_takes_over_from_the_current_command_without_a_jump(
        with_velocities, replace_at):
    """Replacing mid-way (before, inside, after the old one) starts from the old command."""
    f = cubic_follower()[0] if with_velocities else linear_follower()
    before = f.sample(replace_at)[0]
    q = [np.array([-1.0, 0.0, 2.0]), np.array([0.0, 0.0, 0.0])]
    vel = [(0.5, 0.5, 0.5), ZERO] if with_velocities else None
    new = validate(ORDER, points(*q, dt=0.2, velocities=vel), ORDER, replace_at)
    f.replace(new, replace_at)
    np.testing.assert_allclose(f.sample(replace_at)[0], before, atol=1e-12)
    # ...and it moves on continuously toward the new first point, reaching it on time.
    np.testing.assert_allclose(f.sample(replace_at + 1e-6)[0], before, atol=1e-4)
    np.testing.assert_allclose(f.sample(replace_at + 0.2)[0], q[0], atol=1e-12)
    np.testing.assert_allclose(f.sample(replace_at + 10.0)[0], q[1], atol=1e-12)


def test_replacing_with_a_stamp_in_the_future_waits_at_the_current_command():
    """A trajectory stamped later starts from the command at arrival, without a jump."""
    f = TrajectoryFollower(HOLD)
    f.replace(validate(ORDER, points((1, 1, 1)), ORDER, 5.0), 2.0)
    np.testing.assert_allclose(f.sample(2.0)[0], HOLD, atol=1e-12)
    np.testing.assert_allclose(f.sample(6.0)[0], [1, 1, 1], atol=1e-12)
