"""
gait_node's /joint_trajectory points (skate_ros.ros_io.trajectory.command_points), without rclpy.

What sim_node's follower makes of them: the command itself at the trajectory's start, and
between the points a motion that keeps the command's rates (no wiggle, no reversal). The
points gait_node sent before (one position held over three points with non-zero rates)
fail the same check.
"""

import numpy as np
import pytest

from skate_ros.ros_io.trajectory import (command_points, TrajectoryError, TrajectoryFollower,
                                         validate)

ORDER = ('a', 'b', 'c')
POSITIONS = (0.2, -0.4, 1.0)        # rad
RATES = (0.8, -1.5, 0.0)            # rad/s
PERIOD = 0.005                       # s, the gait's control period at 200 Hz
START = 3.0                          # s, the trajectory's stamp


def follow(points, times):
    """Return the follower's (positions, rates) at ``START + times`` for ``points``."""
    follower = TrajectoryFollower(np.zeros(3))
    follower.replace(validate(ORDER, points, ORDER, START), START)
    samples = [follower.sample(START + t) for t in times]
    return np.array([s[0] for s in samples]), np.array([s[1] for s in samples])


def wiggle(points, span_s):
    """Return the largest rate reversal [rad/s] and overshoot [rad] over ``span_s``."""
    times = np.linspace(0.0, span_s, 401)[:-1]
    pos, vel = follow(points, times)
    rates = np.asarray(RATES)
    reversal = float(np.max(np.maximum(-vel * np.sign(rates), 0.0)))
    straight = np.asarray(POSITIONS) + np.outer(times, rates)
    return reversal, float(np.max(np.abs(pos - straight)))


def test_the_first_point_is_the_command_itself():
    points = command_points(POSITIONS, RATES, PERIOD)
    assert points[0] == (list(POSITIONS), list(RATES), 0.0)
    pos, vel = follow(points, [0.0])
    np.testing.assert_allclose(pos[0], POSITIONS, atol=1e-12)
    np.testing.assert_allclose(vel[0], RATES, atol=1e-9)


@pytest.mark.parametrize('periods', [1, 2, 3])
def test_the_follower_moves_straight_along_the_command_between_the_points(periods):
    points = command_points(POSITIONS, RATES, PERIOD, periods)
    assert [t for _, _, t in points] == pytest.approx([k * PERIOD for k in range(periods + 1)])
    reversal, overshoot = wiggle(points, periods * PERIOD)
    assert reversal == pytest.approx(0.0, abs=1e-9)
    assert overshoot < 1e-9


def test_after_the_last_point_the_command_is_held():
    points = command_points(POSITIONS, RATES, PERIOD, 1)
    pos, vel = follow(points, [2 * PERIOD, 5 * PERIOD])
    np.testing.assert_allclose(pos, [points[-1][0]] * 2)
    np.testing.assert_allclose(vel, 0.0)


def test_the_points_sent_before_wiggled():
    """Three points holding one position with non-zero rates: the check sees the wiggle."""
    held = [(list(POSITIONS), list(RATES), k * PERIOD) for k in range(3)]
    reversal, overshoot = wiggle(held, 2 * PERIOD)
    assert reversal > 0.1 * max(abs(r) for r in RATES)
    assert overshoot > 1e-4


def test_bad_arguments_are_refused():
    with pytest.raises(ValueError, match='period'):
        command_points(POSITIONS, RATES, 0.0)
    with pytest.raises(ValueError, match='velocities'):
        command_points(POSITIONS, RATES[:2], PERIOD)


def test_a_trajectory_stamped_with_the_sample_s_time_starts_with_the_command():
    """
    Stamped in whole nanoseconds, the start may read a little after the sample's time.

    Sampled at the sample's time the follower must still give the command, its rates
    included (it gave zero rates, as if before the first point, for 0.4 % of the samples
    of a 200 Hz run, and over ROS the skater then drifted off and fell).
    """
    points = command_points(POSITIONS, RATES, PERIOD)
    late = 0
    for k in range(1, 4001):
        sample_s = k * 5 * 0.001                          # the world's time, 5 ms steps
        stamp_s = round(sample_s * 1e9) * 1e-9            # as a ROS stamp carries it
        late += stamp_s > sample_s
        follower = TrajectoryFollower(np.zeros(3))
        follower.replace(validate(ORDER, points, ORDER, stamp_s), sample_s)
        pos, vel = follower.sample(sample_s)
        np.testing.assert_allclose(pos, POSITIONS, atol=1e-9)
        np.testing.assert_allclose(vel, RATES, atol=1e-6)
    assert late > 0, 'no stamp read later than its sample: the test shows nothing'


def test_a_joint_order_seen_before_is_checked_in_bulk_with_the_same_verdicts():
    """The second time a joint order comes, the same trajectory and the same refusals."""
    names = ('c', 'a', 'b')
    points = command_points((1.0, 2.0, 3.0), (0.1, 0.2, 0.3), PERIOD, 2)
    first = validate(names, points, ORDER, START)
    again = validate(names, points, ORDER, START)
    np.testing.assert_array_equal(first.positions, again.positions)
    np.testing.assert_array_equal(again.positions[0], (2.0, 3.0, 1.0))
    np.testing.assert_array_equal(again.velocities[0], (0.2, 0.3, 0.1))
    np.testing.assert_array_equal(first.times, again.times)
    (p0, v0, t0), (p1, v1, t1) = points[:2]
    bad = [
        ([(p0, v0, t0), ([1.0, float('nan'), 3.0], v1, t1)], 'non-finite position'),
        ([(p0, v0, t0), (p1, [0.1, 0.2], t1)], '2 velocities'),
        ([(p1, v1, t1), (p0, v0, t0)], 'does not increase'),
        ([(p0, (), t0), (p1, v1, t1)], 'or none'),
    ]
    for pts, words in bad:
        with pytest.raises(TrajectoryError, match=words):
            validate(names, pts, ORDER, START)
