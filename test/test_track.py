"""
What a run's track shows against its targets (skate_ros.drive.track), on synthetic records.

Each record is made by hand (a turn, a circle, a stop), so the answer is known: no
simulation. The same functions give ``skate run``'s summary keys.
"""

import math

import numpy as np
import pytest

from skate_ros.drive.course import COURSE, COURSE_DURATION_S
from skate_ros.drive.track import drive_summary, TRACK_COLUMNS
from skate_ros.run.runner import RunRecord

DT = 0.01


def record(t, x, y, heading, vx, vy, target_speed, target_yaw, as_run_record=False):
    """Return a record with the track columns (a mapping, or a runner's RunRecord)."""
    n = len(t)
    cols = {'time_s': t, 'x_m': x, 'y_m': y, 'qx': np.zeros(n), 'qy': np.zeros(n),
            'qz': np.sin(np.asarray(heading) / 2), 'qw': np.cos(np.asarray(heading) / 2),
            'vx_mps': vx, 'vy_mps': vy,
            'target_speed_mps': np.broadcast_to(target_speed, (n,)).astype(float),
            'target_yaw_rate_radps': np.broadcast_to(target_yaw, (n,)).astype(float)}
    if not as_run_record:
        return cols
    rec = RunRecord(TRACK_COLUMNS[:-2], n)
    for k in range(n):
        rec.row()[:] = [cols[name][k] for name in TRACK_COLUMNS[:-2]]
    for name in TRACK_COLUMNS[-2:]:
        rec.set_column(name, cols[name])
    return rec


def circle(radius, yaw_rate, seconds, start_yaw=0.0):
    """Return a record of a skater going round a circle to the left (yaw_rate > 0)."""
    t = np.arange(0.0, seconds, DT)
    speed = abs(radius * yaw_rate)
    heading = start_yaw + yaw_rate * t
    sign = math.copysign(1.0, yaw_rate)
    x = sign * radius * (np.sin(heading) - math.sin(start_yaw))
    y = -sign * radius * (np.cos(heading) - math.cos(start_yaw))
    return record(t, x, y, heading, speed * np.cos(heading), speed * np.sin(heading),
                  speed, yaw_rate)


@pytest.mark.parametrize('as_run_record', [False, True])
def test_a_turn_from_0_to_90_degrees_is_a_heading_change_of_90(as_run_record):
    t = np.arange(0.0, 10.0 + DT / 2, DT)
    heading = np.radians(90.0) * t / t[-1]
    rec = record(t, 0.3 * t, np.zeros_like(t), heading, np.full_like(t, 0.3),
                 np.zeros_like(t), 0.3, math.radians(9.0), as_run_record)
    assert drive_summary(rec)['heading_change_deg'] == pytest.approx(90.0)


def test_the_heading_is_unwrapped_past_half_a_turn():
    """Three quarters of a circle to the left is +270°, not -90°; to the right -270°."""
    left = circle(1.0, 0.5, 1.5 * math.pi / 0.5 + DT / 2)
    right = circle(1.0, -0.5, 1.5 * math.pi / 0.5 + DT / 2, start_yaw=3.0)
    assert drive_summary(left)['heading_change_deg'] == pytest.approx(270.0, abs=0.5)
    assert drive_summary(right)['heading_change_deg'] == pytest.approx(-270.0, abs=0.5)


@pytest.mark.parametrize('radius, yaw_rate', [(1.5, 0.3), (0.8, -0.45)])
def test_a_circle_has_its_turn_radius(radius, yaw_rate):
    """Round a circle of 1.5 m at 0.3 rad/s (and 0.8 m to the right): the radius, in m."""
    s = drive_summary(circle(radius, yaw_rate, 30.0))
    assert s['turn_radius_m'] == pytest.approx(radius, rel=1e-3)
    assert s['speed_error_mps'] == pytest.approx(0.0, abs=1e-9)


def test_no_turn_radius_for_a_turn_under_20_degrees_or_changing_targets():
    """0.02 rad/s turns 11° in the steady 10 s: too little to tell a radius from."""
    assert drive_summary(circle(20.0, 0.02, 30.0))['turn_radius_m'] is None
    straight = circle(1.5, 0.3, 30.0)
    straight['target_yaw_rate_radps'] = np.zeros(len(straight['time_s']))
    assert drive_summary(straight)['turn_radius_m'] is None
    changing = circle(1.5, 0.3, 30.0)
    changing['target_speed_mps'][:500] = 0.2
    assert drive_summary(changing)['turn_radius_m'] is None


def stop_record(speed_after):
    """0.5 m/s for 10 s, then the target is 0 and the speed is ``speed_after(t)``."""
    t = np.arange(0.0, 20.0, DT)
    v = np.where(t < 10.0, 0.5, speed_after(t))
    target = np.where(t < 10.0 - 1e-9, 0.5, 0.0)
    return t, record(t, np.cumsum(v) * DT, np.zeros_like(t), np.zeros_like(t), v,
                     np.zeros_like(t), target, 0.0)


def test_stopped_at_is_when_the_speed_stays_below_5_cm_per_s():
    """Braking evenly from 0.5 m/s at 10 s to 0 at 15 s: below 0.05 m/s after 14.5 s."""
    t, rec = stop_record(lambda t: np.clip(0.5 * (15.0 - t) / 5.0, 0.0, None))
    assert drive_summary(rec)['stopped_at_s'] == pytest.approx(14.5, abs=1.5 * DT)


def test_stopped_at_counts_from_after_the_last_bump_and_none_while_moving():
    """A roll back to 0.06 m/s at 16 s restarts it; still rolling at the end: None."""
    def bump(t):
        return np.where(np.abs(t - 16.0) < 0.2, 0.06, np.clip(0.5 * (15.0 - t) / 5.0, 0, None))
    _, rec = stop_record(bump)
    assert drive_summary(rec)['stopped_at_s'] == pytest.approx(16.2, abs=1.5 * DT)
    _, rolling = stop_record(lambda t: np.full_like(t, 0.1))
    assert drive_summary(rolling)['stopped_at_s'] is None


def test_stopped_at_is_none_without_a_stop_target():
    t = np.arange(0.0, 5.0, DT)
    rec = record(t, np.zeros_like(t), np.zeros_like(t), np.zeros_like(t), np.zeros_like(t),
                 np.zeros_like(t), 0.4, 0.0)
    assert drive_summary(rec)['stopped_at_s'] is None


def test_constant_targets_speed_error_is_over_the_last_10_s():
    """0.1 m/s off for the first 20 s, 0.02 m/s over for the last 10 s: 0.02."""
    t = np.arange(0.0, 30.0, DT)
    v = np.where(t < t[-1] - 10.0 - DT / 2, 0.3, 0.42)
    rec = record(t, np.cumsum(v) * DT, np.zeros_like(t), np.zeros_like(t), v,
                 np.zeros_like(t), 0.4, 0.0)
    assert drive_summary(rec)['speed_error_mps'] == pytest.approx(0.02)
    # Along the heading: going at 45° with vx = vy, the forward speed is their norm.
    rec = record(t, t, t, np.full_like(t, math.pi / 4), v / math.sqrt(2), v / math.sqrt(2),
                 0.4, 0.0)
    assert drive_summary(rec)['speed_error_mps'] == pytest.approx(0.02)


def test_changing_targets_speed_error_is_3_s_after_each_change_and_not_the_stop():
    """Off by 0.3 m/s for 3 s after each change, by 0.05 m/s after; the stop is left out."""
    t = np.arange(0.0, 30.0, DT)
    target = np.select([t < 10.0 - 1e-9, t < 20.0 - 1e-9], [0.5, 0.3], 0.0)
    settling = (t % 10.0) < 3.0 - 1e-9
    v = np.where(settling, target + 0.3, target + 0.05)
    v[t >= 20.0 - 1e-9] = 0.4            # not stopping at all: the stop is not its business
    rec = record(t, np.cumsum(v) * DT, np.zeros_like(t), np.zeros_like(t), v,
                 np.zeros_like(t), target, 0.0)
    assert drive_summary(rec)['speed_error_mps'] == pytest.approx(0.05)


def test_the_end_error_is_the_distance_to_where_the_course_puts_it():
    """A track that follows the course exactly ends 0 m off; one that ends 1 m left, 1 m."""
    t = np.arange(0.0, COURSE_DURATION_S, 0.05)
    poses = np.array([COURSE.pose_at(tk) for tk in t])
    speed, yaw = COURSE.targets(t)
    rec = record(t, poses[:, 0], poses[:, 1], poses[:, 2], speed * np.cos(poses[:, 2]),
                 speed * np.sin(poses[:, 2]), speed, yaw)
    s = drive_summary(rec, COURSE)
    assert s['end_error_m'] == pytest.approx(0.0, abs=1e-9)
    assert s['heading_change_deg'] == pytest.approx(0.0, abs=1e-9)
    assert s['speed_error_mps'] == pytest.approx(0.0, abs=1e-9)
    assert s['stopped_at_s'] == pytest.approx(COURSE.last_change_s, abs=0.05)
    rec['y_m'][-1] += 1.0
    assert drive_summary(rec, COURSE)['end_error_m'] == pytest.approx(1.0)
    assert drive_summary(rec)['end_error_m'] is None


def test_an_empty_record_gives_none_everywhere():
    empty = {name: np.zeros(0) for name in TRACK_COLUMNS}
    assert set(drive_summary(empty, COURSE).values()) == {None}
