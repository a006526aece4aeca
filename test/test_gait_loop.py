"""
gait_node's logic without rclpy (skate_ros.nodes.gait_loop): samples, restart, live tuning.

Fed the same readouts, a loop restarted after a run answers exactly as a fresh one does
(phase clock, crouch, ramp and filters all start again); a gait retuned live answers as one
built with the new values does, for the values gait_node once accepted without applying
(the tilt loop's gains and filter, the load-sharing loop's); values out of range, out of
the legs' reach or read-only are refused and change nothing.
"""

import math

import numpy as np
import pytest

from skate_ros.drive.command import DriveCommand, DriveLimits
from skate_ros.gait.params import with_changes
from skate_ros.gait.skating import DShapeGait
from skate_ros.nodes.gait_loop import GaitLoop, PERIODS_AHEAD, retune, SOURCES
from skate_ros.robot.config import ConfigError
from skate_ros.robot.description import load_robot
from skate_ros.robot.readouts import ImuSample
from skate_ros.sim.world import SkateWorld

FORCES = {'left': 30.0, 'right': 12.0}     # vertical contact forces [N], unequal
SPEED = 0.3                                 # m/s


@pytest.fixture(scope='module')
def robot():
    return load_robot()


@pytest.fixture(scope='module')
def joints(robot):
    with SkateWorld(robot) as w:
        return w.joint_state()


def imu_at(t):
    """
    Return a raw IMU sample of a torso whose roll sways 0.08 rad at 3 Hz, pitched 0.05 rad.

    The gyro reads the roll's rate, the accelerometer gravity in the tilted torso; the
    part reports no orientation (NaN), as sim_node's.
    """
    w = 2 * math.pi * 3.0
    roll, pitch = 0.08 * math.sin(w * t), 0.05
    g = 9.81
    accel = np.array([-g * math.sin(pitch), g * math.sin(roll) * math.cos(pitch),
                      g * math.cos(roll) * math.cos(pitch)])
    return ImuSample(stamp_s=t, orientation=np.full(4, np.nan),
                     angular_velocity=np.array([0.08 * w * math.cos(w * t), 0.0, 0.0]),
                     linear_acceleration=accel, accel_window_s=0.005)


def feed(loop, joints, stamps):
    """Feed one complete sample per stamp; return the commanded positions, one row each."""
    out = []
    for t in stamps:
        for source in SOURCES:
            what = loop.on_stamp(source, t)
        assert what is not None, 'a complete sample must be answered'
        if what:
            loop.compute(t, imu_at(t), joints, FORCES, SPEED)
        out.append(loop.command.positions.copy())
    return np.array(out)


def stamps(start, seconds, dt):
    return start + dt * np.arange(int(round(seconds / dt)))


# -- samples and answers -------------------------------------------------------------------
def test_a_complete_sample_is_answered_and_its_points_continue_the_command(robot, joints):
    loop = GaitLoop(DShapeGait(robot))
    for source in SOURCES[:-1]:
        assert loop.on_stamp(source, 1.0) is None
    assert loop.on_stamp(SOURCES[-1], 1.0) is True
    cmd = loop.compute(1.0, imu_at(1.0), joints, FORCES, SPEED)
    assert len(loop.points) == PERIODS_AHEAD + 1
    pos, vel, t0 = loop.points[0]
    assert t0 == 0.0
    np.testing.assert_array_equal(pos, cmd.positions)
    np.testing.assert_array_equal(vel, cmd.velocities)
    assert loop.on_stamp(SOURCES[0], 1.0) is None, 'a repeated sample is not new'


# -- ~/reset -------------------------------------------------------------------------------
def test_a_restarted_loop_answers_as_a_fresh_one(robot, joints):
    """After 3 s of skating, restart: crouch, ramp, phase and filters all start again."""
    dt = 1.0 / robot.config.raw['gait']['control_rate_hz']
    used = GaitLoop(DShapeGait(robot))
    feed(used, joints, stamps(0.0, 3.0, dt))
    used.restart()
    after = feed(used, joints, stamps(10.0, 1.5, dt))
    fresh = feed(GaitLoop(DShapeGait(robot)), joints, stamps(10.0, 1.5, dt))
    np.testing.assert_array_equal(after, fresh)


def test_a_loop_that_runs_on_does_not_start_again(robot, joints):
    """What restart changes: without it the gait carries on crouched, mid-stroke."""
    dt = 1.0 / robot.config.raw['gait']['control_rate_hz']
    used = GaitLoop(DShapeGait(robot))
    feed(used, joints, stamps(0.0, 3.0, dt))
    on = feed(used, joints, stamps(10.0, 0.1, dt))
    fresh = feed(GaitLoop(DShapeGait(robot)), joints, stamps(10.0, 0.1, dt))
    assert np.max(np.abs(on - fresh)) > 0.05


def test_restart_keeps_the_gait_disabled(robot, joints):
    gait = DShapeGait(robot)
    gait.enabled = False
    loop = GaitLoop(gait)
    loop.restart()
    assert gait.enabled is False


# -- /cmd_vel -----------------------------------------------------------------------------
def test_the_loop_gives_the_gait_the_cmd_vel_speed_and_yaw_rate(robot, joints):
    """
    Each sample hands the gait the drive's targets for its stamp, as gait_node runs it.

    Before any command: the configured speed, straight on. A command (0.4 m/s, 0.3 rad/s
    to the left): both, until it times out (0.5 s of stamps): then stop, straight (0, 0).
    """
    dt = 1.0 / robot.config.raw['gait']['control_rate_hz']
    gait = DShapeGait(robot)
    drive = DriveCommand(DriveLimits(0.6, 0.5, 0.5), idle_speed_mps=0.55)
    loop = GaitLoop(gait, drive)
    feed(loop, joints, stamps(0.0, 0.1, dt))
    assert (gait.target_speed_mps, gait.target_yaw_rate_radps) == (0.55, 0.0)
    assert drive.receive(0.4, 0.3, now_s=0.1) is None
    feed(loop, joints, stamps(0.1, 0.45, dt))
    assert (gait.target_speed_mps, gait.target_yaw_rate_radps) == (0.4, 0.3)
    drive.receive(0.2, -0.9, now_s=0.55)           # clamped to -max_yaw_rate_radps
    feed(loop, joints, stamps(0.55, 0.1, dt))
    assert (gait.target_speed_mps, gait.target_yaw_rate_radps) == (0.2, -0.5)
    feed(loop, joints, stamps(0.65, 0.5, dt))
    assert (gait.target_speed_mps, gait.target_yaw_rate_radps) == (0.0, 0.0)


def test_restart_forgets_the_cmd_vel_command(robot, joints):
    dt = 1.0 / robot.config.raw['gait']['control_rate_hz']
    gait = DShapeGait(robot)
    drive = DriveCommand(DriveLimits(0.6, 0.5, 0.5), idle_speed_mps=0.55)
    loop = GaitLoop(gait, drive)
    drive.receive(0.3, 0.2, now_s=1.0)
    loop.restart()
    feed(loop, joints, stamps(1.0, 0.05, dt))
    assert (gait.target_speed_mps, gait.target_yaw_rate_radps) == (0.55, 0.0)


# -- live tuning ---------------------------------------------------------------------------
LIVE_CHANGES = [
    {'balance.tilt_gain': 1.2},
    {'balance.single_support_roll_gain': -0.5},
    {'gait.stroke_period_s': 0.8},
    {'gait.push_splay_rad': 0.2},
    {'gait.speed_margin_mps': 0.3, 'balance.turn_lead_m': 0.5},
    {'gait.push_width_m': 0.05, 'balance.capture_gain': 0.5},
    {'gait.speed_effort_gain': 1.0},
    {'gait.speed_effort_integral': 1.0, 'gait.speed_effort_gain': 1.0},
]


@pytest.mark.parametrize('changes', LIVE_CHANGES, ids=lambda c: ','.join(c))
def test_a_gait_retuned_live_answers_as_one_built_with_the_values(robot, joints, changes):
    dt = 1.0 / robot.config.raw['gait']['control_rate_hz']
    # At a target the speed loop regulates (0.4 m/s, SPEED fed): at the default 1.0 m/s its
    # effort is held at 1 and its gains would change nothing.
    base = with_changes(DShapeGait(robot).params, target_speed_mps=0.4)
    tuned = DShapeGait(robot, base)
    g = {k[5:]: v for k, v in changes.items() if k.startswith('gait.')}
    b = {k[8:]: v for k, v in changes.items() if k.startswith('balance.')}
    built = DShapeGait(robot, with_changes(base, **g), with_changes(tuned.balance, **b))
    loop = GaitLoop(tuned)      # the loop resets the gait: tune it after, as the node does
    retune(tuned, changes)
    times = stamps(0.0, 3.0, dt)
    a = feed(loop, joints, times)
    b = feed(GaitLoop(built), joints, times)
    c = feed(GaitLoop(DShapeGait(robot, base)), joints, times)
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-12)
    assert np.max(np.abs(a - c)) > 1e-4, f'{changes} changed nothing'


def test_a_live_change_keeps_the_loops_state(robot, joints):
    """The tilt filter carries on through a change of the tilt loop's gains."""
    dt = 1.0 / robot.config.raw['gait']['control_rate_hz']
    gait = DShapeGait(robot)
    loop = GaitLoop(gait)
    feed(loop, joints, stamps(0.0, 1.0, dt))
    filtered = gait.tilt.filter.value.copy()
    retune(gait, {'balance.tilt_gain': 0.8, 'balance.single_support_roll_gain': 0.2})
    np.testing.assert_array_equal(gait.tilt.filter.value, filtered)
    assert (gait.tilt.gain, gait.tilt.single_gain) == (0.8, 0.2)


def test_a_live_change_keeps_the_speed_loops_state(robot, joints):
    """The speed loop's filtered speed, integral and lever carry on through a gain change."""
    dt = 1.0 / robot.config.raw['gait']['control_rate_hz']
    gait = DShapeGait(robot)
    loop = GaitLoop(gait)
    feed(loop, joints, stamps(0.0, 1.0, dt))
    speed = gait.speed_loop
    speed.integral, speed.lever = 0.3, 0.6
    filtered = speed.filter.value
    retune(gait, {'gait.speed_effort_gain': 2.0, 'gait.speed_effort_integral': 1.0})
    assert gait.speed_loop is not speed and gait.speed_loop.gain == 2.0
    assert gait.speed_loop.filter.value == filtered
    assert (gait.speed_loop.integral, gait.speed_loop.lever) == (0.3, 0.6)


@pytest.mark.parametrize('changes, words', [
    ({'balance.tilt_gain': 5.0}, 'balance.tilt_gain'),
    ({'balance.tilt_filter_hz': 20.0}, 'tilt_filter_hz'),
    ({'balance.capture_min_m': 0.1}, 'capture_min_m.*stance_width_m'),
    ({'gait.push_splay_rad': 0.0}, 'push_splay_rad'),
    ({'balance.turn_lead_m': -1.0}, 'turn_lead_m'),
    ({'gait.stroke_period_fast_s': 0.6}, 'stroke_period_fast_s'),
    ({'gait.push_width_m': 0.15, 'gait.hip_height_m': 0.3}, 'beyond the leg'),
    ({'gait.control_rate_hz': 100.0}, 'read-only'),
    ({'balance.no_such_gain': 1.0}, 'no_such_gain'),
])
def test_a_refused_change_says_why_and_changes_nothing(robot, changes, words):
    gait = DShapeGait(robot)
    params, balance, tilt, speed = gait.params, gait.balance, gait.tilt, gait.speed_loop
    with pytest.raises(ConfigError, match=words):
        retune(gait, changes)
    after = (gait.params, gait.balance, gait.tilt, gait.speed_loop)
    assert after == (params, balance, tilt, speed)
