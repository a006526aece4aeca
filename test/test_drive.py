"""The /cmd_vel logic (skate_ros.drive.command), plain Python: limits, refusals, the timeout."""

import math

import pytest

from skate_ros.drive.command import DriveCommand, DriveLimits

LIMITS = DriveLimits(max_speed_mps=0.6, max_yaw_rate_radps=0.5, timeout_s=0.5)


def test_before_any_command_the_gait_holds_its_configured_speed():
    drive = DriveCommand(LIMITS, idle_speed_mps=0.6)
    assert drive.target(3.0) == (0.6, 0.0, False)


def test_a_command_is_held_until_it_times_out_then_it_stops():
    drive = DriveCommand(LIMITS, idle_speed_mps=0.6)
    assert drive.receive(0.4, 0.2, now_s=10.0) is None
    assert drive.target(10.4) == (0.4, 0.2, True)
    assert drive.target(10.51) == (0.0, 0.0, False)       # silent publisher: stop
    assert drive.receive(0.3, 0.0, now_s=11.0) is None    # a new command drives again
    assert drive.target(11.1) == (0.3, 0.0, True)


@pytest.mark.parametrize('x, z, speed, yaw', [
    (2.0, 0.0, 0.6, 0.0),     # too fast: the largest speed
    (-0.5, 0.0, 0.0, 0.0),    # backwards: it does not skate backwards
    (0.2, -3.0, 0.2, -0.5),   # too sharp a turn
])
def test_out_of_range_commands_are_clamped_with_a_reason(x, z, speed, yaw):
    drive = DriveCommand(LIMITS, idle_speed_mps=0.6)
    reason = drive.receive(x, z, now_s=1.0)
    assert reason is not None and 'clamped' in reason
    assert drive.target(1.0) == (speed, yaw, True)


@pytest.mark.parametrize('x, z', [(math.nan, 0.0), (0.3, math.inf), (-math.inf, 0.0)])
def test_non_finite_commands_are_refused_and_the_last_good_one_stands(x, z):
    drive = DriveCommand(LIMITS, idle_speed_mps=0.6)
    drive.receive(0.4, 0.1, now_s=1.0)
    reason = drive.receive(x, z, now_s=1.2)
    assert reason is not None and 'refused' in reason and 'finite' in reason
    assert drive.target(1.3) == (0.4, 0.1, True)
    assert drive.target(1.6) == (0.0, 0.0, False)          # its timeout ran on from 1.0


def test_reset_forgets_the_command():
    drive = DriveCommand(LIMITS, idle_speed_mps=0.6)
    drive.receive(0.2, 0.0, now_s=1.0)
    drive.reset()
    assert drive.target(1.1) == (0.6, 0.0, False)


@pytest.mark.parametrize('field', DriveLimits._fields)
def test_bad_limits_are_refused_by_name(field):
    values = LIMITS._asdict()
    values[field] = -1.0
    with pytest.raises(ValueError, match=field):
        DriveCommand(DriveLimits(**values), idle_speed_mps=0.6)
