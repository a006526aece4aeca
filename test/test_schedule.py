"""
Driving targets over time and the scripted course (skate_ros.drive.schedule, .course).

Plain Python: which segment is in force when, and where the targets put a unicycle, checked
against geometry worked out by hand (a quarter circle of radius v / ω turns the heading by
90° and moves the skater R along and R across).
"""

import math

import numpy as np
import pytest

from skate_ros.drive.course import (COURSE, COURSE_DURATION_S, COURSE_LENGTH_S, COURSE_SPEED_MPS,
                                    COURSE_TURN_RATE_RADPS, STOP_TIME_S, TURN_S)
from skate_ros.drive.schedule import advance, DriveSchedule, expected_path, Pose, Segment

R = COURSE_SPEED_MPS / COURSE_TURN_RATE_RADPS      # the course's turn radius [m]


def test_the_course_is_straight_left_straight_right_straight_stop():
    """Its segments: the speed from rest, 90° left, on, 90° right, on, then 0 for ever."""
    turns = [s.yaw_rate_radps * s.duration_s for s in COURSE.segments[:-1]]
    assert np.degrees(turns) == pytest.approx([0.0, 90.0, 0.0, -90.0, 0.0])
    assert TURN_S == pytest.approx(math.pi / 2 / 0.3)
    assert [s.speed_mps for s in COURSE.segments] == [0.5] * 5 + [0.0]
    assert COURSE.segments[-1].duration_s == math.inf
    assert 40.0 <= COURSE_LENGTH_S <= 50.0
    assert COURSE_DURATION_S == pytest.approx(COURSE_LENGTH_S + STOP_TIME_S)
    assert STOP_TIME_S == pytest.approx(6.0)


@pytest.mark.parametrize('time_s, index', [
    (0.0, 0), (11.99, 0), (12.0, 1), (12.0 - 1e-12, 1), (12.0 + TURN_S / 2, 1),
    (12.0 + TURN_S + 0.01, 2), (COURSE_LENGTH_S - 0.01, 4), (COURSE_LENGTH_S, 5), (1e6, 5),
    (-1.0, 0)])
def test_the_segment_in_force_at_a_time(time_s, index):
    """A change takes effect at its start (to within a rounding of the sim clock)."""
    assert COURSE.index_at(time_s) == index
    assert COURSE.target_at(time_s) == COURSE.segments[index]
    speed, yaw = COURSE.targets(np.array([time_s]))
    assert (speed[0], yaw[0]) == COURSE.segments[index][1:]


def test_the_course_ends_where_its_geometry_puts_it_heading_as_it_started():
    """12 s on, a quarter circle left, 10 s on, a quarter right, 12 s on: worked by hand."""
    end = COURSE.pose_at(COURSE_DURATION_S)
    assert end.x_m == pytest.approx(6.0 + 2 * R + 6.0, abs=1e-9)      # (15.33, 8.33) m
    assert end.y_m == pytest.approx(2 * R + 5.0, abs=1e-9)
    assert end.yaw_rad == pytest.approx(0.0, abs=1e-12)
    after_left = COURSE.pose_at(12.0 + TURN_S)
    assert after_left == pytest.approx((6.0 + R, R, math.pi / 2), abs=1e-9)
    # The stop: the targets leave it where the course ended.
    assert COURSE.pose_at(COURSE_LENGTH_S + 100.0) == pytest.approx(end, abs=1e-9)


def test_a_full_circle_comes_back_to_its_start():
    """At 0.4 m/s and 0.25 rad/s, 2π / 0.25 s go round a circle of 1.6 m once."""
    start = Pose(1.0, -2.0, 0.7)
    half = advance(start, 0.4, 0.25, math.pi / 0.25)
    # Half way round it is a diameter (3.2 m) to the left of the start heading.
    assert math.hypot(half.x_m - start.x_m, half.y_m - start.y_m) == pytest.approx(3.2)
    assert half.x_m - start.x_m == pytest.approx(-3.2 * math.sin(0.7))
    assert advance(start, 0.4, 0.25, 2 * math.pi / 0.25) == pytest.approx(
        (1.0, -2.0, 0.7 + 2 * math.pi))


def test_sampled_targets_lead_where_the_schedule_does():
    """
    Targets sampled at 200 Hz, integrated sample by sample, follow the schedule.

    Exactly where its changes fall on samples; the course's turns (5.236 s) do not, and
    a turn held to the next sample turns up to 0.3 rad/s · 5 ms more or less: the end is
    then within 2 cm (that heading error over the 10 m after it), the heading within 2 mrad.
    """
    t = np.arange(0.0, 20.0, 0.005)
    aligned = DriveSchedule([(1.0, 0.5, 0.0), (3.0, 0.4, 0.3), (2.0, 0.4, -0.5),
                             (math.inf, 0.2, 0.0)])
    path = expected_path(t, *aligned.targets(t), Pose(0.5, 0.0, 0.1))
    assert path[0] == pytest.approx((0.5, 0.0, 0.1))
    for k in (0, 199, 200, 801, 1200, len(t) - 1):
        assert path[k] == pytest.approx(aligned.pose_at(t[k], Pose(0.5, 0.0, 0.1)), abs=1e-9)
    t = np.arange(0.0, COURSE_DURATION_S, 0.005)
    path = expected_path(t, *COURSE.targets(t))
    end = COURSE.pose_at(t[-1])
    assert path[-1, :2] == pytest.approx(end[:2], abs=0.02)
    assert path[-1, 2] == pytest.approx(0.0, abs=0.002)


def test_a_constant_schedule_holds_for_ever():
    """--speed/--yaw-rate: one segment; no change; its heading grows at the yaw rate."""
    s = DriveSchedule.constant(0.4, -0.2)
    assert s.is_constant and s.change_times() == () and s.last_change_s == 0.0
    assert s.target_at(1e9) == Segment(math.inf, 0.4, -0.2)
    assert s.pose_at(10.0).yaw_rad == pytest.approx(-2.0)
    assert not COURSE.is_constant
    assert COURSE.change_times() == pytest.approx(COURSE.starts[1:])


@pytest.mark.parametrize('segments, match', [
    ([], 'at least one'),
    ([(0.0, 0.5, 0.0)], 'segment 0: duration'),
    ([(math.inf, 0.5, 0.0), (1.0, 0.5, 0.0)], 'segment 0: duration'),
    ([(1.0, -0.1, 0.0)], 'segment 0: speed'),
    ([(1.0, 0.5, 0.0), (1.0, 0.5, math.nan)], 'segment 1: yaw rate'),
])
def test_bad_segments_are_refused_by_name(segments, match):
    with pytest.raises(ValueError, match=match):
        DriveSchedule(segments)
