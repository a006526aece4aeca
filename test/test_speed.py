"""
The speed loop: the gait holds the speed it is asked for (``skate run --speed V``).

Real runs from rest (pybullet, free torso); floors of behaviour, not timings.
"""

from dataclasses import replace
import json
import math

import numpy as np
import pytest

from skate_ros.app.cli import main
from skate_ros.gait.laws import (design_speed_mps, highest_lift_m, plough_share,
                                 shortest_air_s, stroke_for)
from skate_ros.gait.paths import d_offset, FootOffset, push_splay
from skate_ros.gait.skating import DShapeGait
from skate_ros.gait.speed import SpeedLoop
from skate_ros.robot.config import ConfigError
from skate_ros.robot.description import load_robot
from skate_ros.run.runner import run_skating, RunOptions


def last_window_speed(record, window_s: float) -> float:
    """Return the torso's mean forward speed [m/s] over the record's last ``window_s``."""
    t, x = record.array('time_s'), record.array('x_m')
    k = int(np.searchsorted(t, t[-1] - window_s))
    return float((x[-1] - x[k]) / (t[-1] - t[k]))


def test_speed_0_4_is_held_over_the_last_10_s():
    """Asked for 0.4 m/s, a 30 s run from rest holds 0.36-0.44 m/s over its last 10 s."""
    summary, record = run_skating(RunOptions(duration_s=30.0, seed=1001, target_speed_mps=0.4))
    assert not summary['fell']
    assert summary['target_speed_mps'] == 0.4
    assert 0.36 <= last_window_speed(record, 10.0) <= 0.44
    assert summary['speed_error_mps'] < 0.1
    # The lifted return stays: it does not hold the speed by shuffling.
    assert summary['air_fraction'] >= 0.1


def test_speed_0_2_is_held_over_the_last_10_s():
    """
    Asked for 0.2 m/s, seed 1000 holds 0.18-0.22 m/s over the last 10 s of 30 s.

    With the least stroke at half size (effort_min_scale 0.5) it held 0.225 m/s: even the
    least stroke gave more than a glide takes off (0.210 since, at 0.4).
    """
    summary, record = run_skating(RunOptions(duration_s=30.0, seed=1000, target_speed_mps=0.2))
    assert not summary['fell']
    assert 0.18 <= last_window_speed(record, 10.0) <= 0.22


@pytest.fixture(scope='module')
def default_30s():
    """Run 30 s from rest at the default settings, seed 1000; return the summary and record."""
    return run_skating(RunOptions(duration_s=30.0, seed=1000))


def test_thirty_seconds_at_the_default_settings_reach_0_8_mps(default_30s):
    """
    At the default settings a seeded 30 s run from rest reaches 0.8 m/s sustained.

    The issue's floor: its last 5 s at 0.8 m/s or more, the lifted return (air fraction at
    least 0.1), no fall. The default target is 1.0 m/s (docs/gait.md).
    """
    summary, _ = default_30s
    assert not summary['fell'], f'fell at {summary["fell_at_s"]} s'
    assert summary['sustained_speed_mps'] >= 0.8
    assert summary['air_fraction'] >= 0.1


def test_at_the_default_target_the_speed_settles_and_does_not_swing(default_30s):
    """
    Asked for 1.0 m/s, from 18 s on every second's mean speed is within 0.98-1.03 m/s.

    With the slow targets' gains at the fast target the loop swung: seed 0's second means
    ran 0.95-1.04 m/s over 18-30 s, the last 5 s at 0.988 (the integral wound up on the
    way, then overshot). With the gains set by the effort's lever (laws.effort_lever: where
    the D is full size only the push's margin is left to the effort) it settles by about
    15 s (docs/gait.md).
    """
    summary, record = default_30s
    assert not summary['fell']
    t, x = record.array('time_s'), record.array('x_m')
    means = []
    for start in range(18, 30):
        k0, k1 = np.searchsorted(t, [start, start + 1.0 - 1e-9])
        k1 = min(k1, len(t) - 1)
        means.append((x[k1] - x[k0]) / (t[k1] - t[k0]))
    assert 0.98 <= min(means) and max(means) <= 1.03, [round(m, 3) for m in means]
    assert summary['sustained_speed_mps'] >= 0.99


@pytest.mark.parametrize('seed', [1000, 17])
def test_thirty_seconds_asked_for_0_8_mps(seed):
    """
    Asked for 0.8 m/s (full-size strokes), a seeded 30 s run holds it: no fall, lifted return.

    Seed 17 fell at 27.5 s before a push waited for the stationary skate's load
    (balance.push_hold_share, docs/balance.md): kept as that fix's regression case; 1000 is
    a seed no tuning used. The floor is the target less 10 %.
    """
    summary, _ = run_skating(RunOptions(duration_s=30.0, seed=seed, target_speed_mps=0.8))
    assert not summary['fell'], f'fell at {summary["fell_at_s"]} s'
    assert summary['sustained_speed_mps'] >= 0.9 * 0.8
    assert summary['air_fraction'] >= 0.1


def test_the_least_stroke_grows_with_the_target_without_a_step():
    """
    The least D grows with the target, continuously, to full size at the design speed.

    At effort_min_scale for slow targets, in proportion to the target (target / v*) up to
    the design speed v* (about 0.69 m/s), full size from there; no step anywhere between
    0.1 and 1.3 m/s asked.
    """
    gait = DShapeGait(load_robot())
    p = gait.params
    v_star = design_speed_mps(p)
    assert 0.5 < v_star < 0.9
    small = p.effort_min_scale
    for target, least in ((0.1, small), (0.5, 0.5 / v_star), (v_star, 1.0), (1.0, 1.0)):
        gait.reset()
        gait.target_speed_mps = target
        gait._phase(0.0, 0.0)
        assert gait._stroke_least == pytest.approx(least)
    leasts = [stroke_for(p, 0.1 + 0.01 * k).least for k in range(121)]
    assert np.all(np.diff(leasts) >= 0.0)
    assert np.max(np.diff(leasts)) < 0.02


def test_above_the_target_it_glides():
    """Asked for 0.2 m/s, it does not run away: a 20 s run stays well below the default's."""
    slow, rec_slow = run_skating(RunOptions(duration_s=20.0, seed=1002, target_speed_mps=0.2))
    assert not slow['fell']
    assert last_window_speed(rec_slow, 5.0) < 0.3


@pytest.mark.parametrize('speed', ['-0.1', 'nan', '5'])
def test_a_bad_speed_is_refused_naming_the_parameter(speed, capsys):
    """``skate run --speed`` out of gait.target_speed_mps's range exits 2 and names it."""
    assert main(['run', '--duration', '1', '--speed', speed]) == 2
    assert 'target_speed_mps' in capsys.readouterr().err


def test_the_speed_loop_parameters_are_checked():
    """A run asked for a speed out of range is refused with a ConfigError."""
    with pytest.raises(ConfigError, match='target_speed_mps'):
        run_skating(RunOptions(duration_s=1.0, target_speed_mps=-1.0))


def test_summary_reports_the_target(capsys):
    """The JSON summary carries the target and the steady-state error."""
    assert main(['run', '--duration', '3', '--speed', '0.3', '--json']) == 0
    s = json.loads(capsys.readouterr().out)
    assert s['target_speed_mps'] == 0.3
    assert s['speed_error_mps'] is not None and s['speed_error_mps'] >= 0.0


def test_asked_to_stop_it_ploughs_to_a_stop_standing():
    """
    At 0.5 m/s, asked for 0, it is below 0.05 m/s within 4 s and has not fallen.

    Gliding alone it took 4.1-5.6 s from 0.5 m/s (seeds 1-4); ploughing, 2.1-3.0 s.
    """
    from skate_ros.gait.params import with_changes
    from skate_ros.run.runner import SkateRun
    run = SkateRun(RunOptions(duration_s=22.0, seed=1002, target_speed_mps=0.5))
    try:
        run.start()
        world, gait = run.world, run.gait
        while run.tick() and world.time_s < 14.0:
            pass
        assert world.torso_state().linear_velocity[0] > 0.35       # it was skating
        gait.params = with_changes(gait.params, 'test', target_speed_mps=0.0)
        while run.tick() and world.time_s < 18.0:
            pass
        assert run.fell_at is None
        assert abs(world.torso_state().linear_velocity[0]) < 0.05
        feet = world.foot_states()
        assert feet['left'].contacts > 0 and feet['right'].contacts > 0   # both skates down
    finally:
        run.close()


# -- the loop alone (skate_ros/gait/speed.py) ----------------------------------------------
def _loop(lever=1.0, **kw):
    args = {'gain': 8.0, 'integral_gain': 5.0, 'filter_hz': 0.5, 'dt': 0.005}
    args.update(kw)
    loop = SpeedLoop(**args)
    loop.lever = lever
    return loop


def test_the_effort_answers_the_error_at_once_in_proportion():
    """0.05 m/s too slow, from a zero integral: the effort is the gain times the error."""
    loop = _loop()
    assert loop.update(0.45, 0.4) == pytest.approx(8.0 * 0.05 + 0.5 * 0.5 * 0.005)


def test_the_integral_holds_the_effort_a_speed_needs():
    """At the target the proportional part is 0 and the integral's effort remains."""
    loop = _loop()
    for _ in range(400):                    # 2 s at 0.02 m/s too slow
        loop.update(0.42, 0.4)
    held = loop.integral
    assert held == pytest.approx(0.2 * 0.5 * 2.0, rel=0.02)
    assert loop.update(0.4, 0.4) == pytest.approx(held)


def test_the_integral_does_not_wind_up_while_the_effort_is_full():
    """10 s far too slow (effort 1) leaves the integral at 0: at the target it glides."""
    loop = _loop()
    for _ in range(2000):
        assert loop.update(0.6, 0.1) == 1.0
    assert loop.integral == 0.0
    loop.filter.value = 0.6
    assert loop.update(0.6, 0.6) == 0.0


def test_the_plough_needs_both_skates_loaded():
    """Full at an even share, half at 1 : 3, a quarter at 1 : 7, none on one skate."""
    assert plough_share(22.0, 22.0) == 1.0
    assert plough_share(33.0, 11.0) == pytest.approx(0.5)
    assert plough_share(35.0, 5.0) == pytest.approx(0.25)
    assert plough_share(44.0, 0.0) == plough_share(0.0, 0.0) == 0.0
    assert plough_share(44.0, -0.1) == 0.0        # a noisy reading of an unloaded skate


def test_the_demand_is_what_the_loop_asks_before_the_clip():
    """Far too slow the effort is 1 and the demand above it; at the target both are equal."""
    loop = _loop()
    assert loop.update(0.6, 0.1) == 1.0
    assert loop.demand == pytest.approx(8.0 * 0.5)     # the integral stays 0 meanwhile
    loop.filter.value = 0.6
    assert loop.update(0.6, 0.6) == loop.demand == loop.integral
    loop.update(0.0, 0.6)                           # asked to stop: a brake, below -1
    assert loop.effort == 0.0 and loop.demand == pytest.approx(-1.0 - 8.0 * 0.6)


def test_too_fast_the_integral_goes_below_0_and_a_stroke_waits_for_a_slower_speed():
    """
    Gliding too fast winds the integral below 0, to -1 at most.

    The next stroke then starts only once the speed is below the target by
    -integral / gain, so that a sawtooth of glides and least-D strokes averages the
    target, not above it.
    """
    loop = _loop()
    for _ in range(400):                    # 2 s at 0.05 m/s too fast
        assert loop.update(0.10, 0.15) == 0.0
    assert loop.integral == pytest.approx(-5.0 * 0.05 * 2.0, rel=0.05)
    loop.filter.value = 0.10
    assert loop.update(0.10, 0.10) == 0.0   # at the target it still glides
    for _ in range(4000):
        loop.update(0.10, 0.5)
    assert loop.integral == -1.0


def test_asked_to_stop_the_effort_is_0_at_once_and_the_brake_full_while_fast():
    """Asked for 0 the integral drops to its floor: the brake is the speed times the gain."""
    loop = _loop()
    loop.integral = 0.7
    loop.filter.value = 0.5
    assert loop.update(0.0, 0.5) == 0.0
    assert loop.integral == -1.0
    assert loop.brake == 1.0                     # 8 s/m x 0.5 m/s, clipped
    loop.filter.value = 0.05
    loop.update(0.0, 0.05)
    assert loop.brake == pytest.approx(8.0 * 0.05)
    loop.filter.value = 0.0
    loop.update(0.0, 0.0)
    assert loop.brake == 0.0


def test_the_brake_acts_only_once_a_glide_cannot_slow_the_skater():
    """
    Too fast, the integral falls to -1 (gliding) before the loop brakes at all.

    Then the brake is the speed above the target times the gain: a glide on the flat
    (the integral above -1) never brakes.
    """
    loop = _loop()
    loop.filter.value = 0.55
    for _ in range(200):                    # 1 s at 0.05 m/s too fast: the integral -0.25
        loop.update(0.5, 0.55)
        assert loop.brake == 0.0
    for _ in range(2000):                   # held too fast by a slope: at its floor
        loop.update(0.5, 0.55)
    assert loop.integral == -1.0
    assert loop.brake == pytest.approx(8.0 * 0.05)


def test_the_push_aims_the_margin_ahead_and_the_stroke_is_timed_for_that_speed():
    """
    The splay asks for the measured speed plus effort x speed_margin_mps, at every speed.

    The stroke that starts is timed for the measured (low-passed) speed plus the same
    effort x margin: at 1.0 m/s, an effort of 1 makes the strokes shorter than one of 0,
    and the least D stays the target's.
    """
    robot = load_robot()
    gait = DShapeGait(robot)
    params = gait.params
    offset = FootOffset(back=0.0, out=0.5 * params.push_width_m, up=0.0, back_rate=0.01,
                        out_rate=0.2, up_rate=0.0)
    m0 = params.speed_margin_mps
    for speed in (0.0, 0.5, 0.8, 1.0, 1.3):
        for effort in (1.0, 0.5, 0.0):
            expected = min(math.atan2(0.2, speed + m0 * effort - 0.01), params.splay_max_rad)
            assert push_splay(params, offset, speed, effort) == pytest.approx(expected)
    rate = robot.joints['left_hip_roll'].velocity
    periods = {}
    for effort in (0.0, 1.0):
        gait.reset()
        gait.speed_loop.effort = effort
        gait.speed_loop.speed_mps = 1.0
        gait.target_speed_mps = 1.0
        gait._phase(0.0, 1.0)
        periods[effort] = gait.clock.stroke_params.stroke_period_s
        assert periods[effort] == pytest.approx(
            stroke_for(params, 1.0 + effort * m0, rate).period_s)
        assert gait._stroke_least == pytest.approx(stroke_for(params, 1.0).least)
    assert periods[1.0] < 0.9 * periods[0.0]


def test_the_lift_asks_no_joint_for_more_than_its_velocity_limit():
    """
    The lifted skate rises and falls no faster than its leg's joints can move it.

    The gait's foot speed limit is the IK's: a foot under the hip raised at that speed
    turns one joint of the leg (the knee) at its URDF velocity limit and none faster. At
    every speed up to 2 m/s the air return's peak vertical speed stays within it, and
    where the air time allows, the skate rises the whole ``lift_height_m``.
    """
    robot = load_robot()
    gait = DShapeGait(robot)
    p, kin, rise = gait.params, gait.kin, gait._rise_mps
    level = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    hx, hy, hz = kin.hip['left'].tolist()
    z = hz - (p.hip_height_m - gait._ankle_z())
    dt = 1e-4
    q0 = kin.inverse_list('left', (hx, hy, z), level)
    q1 = kin.inverse_list('left', (hx, hy, z + rise * dt), level)
    rates = [abs(b - a) / dt / robot.joints[n].velocity
             for n, a, b in zip(robot.leg_joints('left'), q0, q1)]
    assert max(rates) == pytest.approx(1.0, rel=1e-3), rates
    rate = robot.joints['left_hip_roll'].velocity
    lifts = []
    for v in [0.1 + 0.01 * k for k in range(191)]:
        plan = stroke_for(p, v, rate)
        sp = replace(p, stroke_period_s=plan.period_s, ground_fraction=plan.ground_fraction)
        lift = highest_lift_m(sp, rise)
        ups = [d_offset(sp, 1.0, u, True, lift_m=lift).up_rate for u in np.linspace(0, 1, 401)]
        assert max(abs(u) for u in ups) <= rise * (1 + 1e-3), v
        lifts.append(lift)
    assert max(lifts) <= p.lift_height_m
    # Long air returns lift the whole height; at 1 m/s the air time is the limit.
    assert highest_lift_m(replace(p, stroke_period_s=5.0), rise) == p.lift_height_m
    assert min(lifts) < p.lift_height_m


def test_the_stroke_law_keeps_the_push_in_pace_and_the_return_within_the_hip():
    """
    Above the design speed the push keeps pace, and the return stays within the hip.

    The air return never asks the hip roll for more than its velocity limit.
    The full D's mean outward speed, push_width / (ground_fraction T), is
    tan(push_splay_rad) times the speed aimed at, at every speed up to 2 m/s. The air
    return takes the configured share of the stroke until that is shorter than the
    hip can swing the foot back (laws.shortest_air_s); from there the ground fraction
    falls. Period and ground fraction change without a step.
    """
    robot = load_robot()
    p = DShapeGait(robot).params
    rate = robot.joints['left_hip_roll'].velocity
    v_star = design_speed_mps(p)
    tan = math.tan(p.push_splay_rad)
    speeds = [0.1 + 0.01 * k for k in range(191)]
    plans = [stroke_for(p, v, rate) for v in speeds]
    for v, plan in zip(speeds, plans):
        air = (1.0 - plan.ground_fraction) * plan.period_s
        assert air >= shortest_air_s(p, rate, plan.ground_fraction) - 1e-4  # 3 passes: 0.05 ms
        if v <= v_star:
            assert plan.period_s == p.stroke_period_s
            assert plan.ground_fraction == p.ground_fraction
        else:
            u = p.push_width_m / (plan.ground_fraction * plan.period_s)
            assert u == pytest.approx(tan * v, rel=1e-6)
    fractions = [plan.ground_fraction for plan in plans]
    assert fractions[-1] < p.ground_fraction - 0.1      # the hip limit binds by 2 m/s
    assert np.all(np.diff(fractions) <= 1e-12)
    periods = np.array([plan.period_s for plan in plans])
    assert np.all(np.diff(periods) <= 1e-12) and np.max(-np.diff(periods)) < 0.01


def test_where_the_effort_no_longer_sizes_the_d_the_loop_is_stiffer_and_slower():
    """
    The loop's gains follow the effort's lever (laws.effort_lever), set at a stroke's start.

    Where the effort sizes the whole D (slow targets) the configured gains; where the least
    D is full size (from the design speed) the effort sets only the push's margin, half the
    lever: the proportional gain doubles, the integral's rate halves. Between, no step.
    """
    dt = 0.005
    loop = _loop(gain=4.0, integral_gain=5.0, lever=0.5)
    loop.filter.value = 0.95
    # 0.05 m/s too slow: the proportional gain 8, the integral's 2.5 per m/s per s.
    assert loop.update(1.0, 0.95) == pytest.approx(8.0 * 0.05 + 2.5 * 0.05 * dt)
    gait = DShapeGait(load_robot())
    levers = []
    for k in range(121):
        gait.reset()
        gait.target_speed_mps = 0.1 + 0.01 * k
        gait._phase(0.0, 0.0)
        levers.append(gait.speed_loop.lever)
    assert levers[0] == pytest.approx(1.0) and levers[-1] == pytest.approx(0.5)
    assert np.all(np.diff(levers) <= 0.0) and np.max(-np.diff(levers)) < 0.02


def test_the_speed_fed_back_is_low_passed():
    """A 0.3 m/s jump moves the filtered speed by 1 - exp(-2 pi f dt) of it in one tick."""
    loop = _loop()
    loop.update(0.4, 0.4)
    loop.update(0.4, 0.7)
    assert loop.speed_mps == pytest.approx(0.4 + 0.3 * (1 - math.exp(-2 * math.pi * 0.5 * 0.005)))


def test_strokes_quicken_with_the_target_and_the_phase_carries_on():
    """
    A target changed mid-stroke changes the period from the next stroke on, with no jump.

    Rolling at 0.5 m/s, asked for 0.3 m/s (the effort falls to 0: the longest stroke,
    0.7 s), then for
    1.0 m/s at 1.0 s, in the second stroke (0.7-1.4 s): that stroke keeps its 0.7 s; the
    next ones last what the law gave at their start (laws.stroke_for, for the measured
    speed plus the effort's margin), each shorter than the longest.
    """
    gait = DShapeGait(load_robot())
    p = gait.params
    gait.reset()
    gait.target_speed_mps = 0.3
    starts, periods, last = [], [], None
    for k in range(int(round(2.65 / gait.dt))):
        t = k * gait.dt
        if t >= 1.0:
            gait.target_speed_mps = 1.0
        ph, _ = gait._phase(t, 0.5)
        if ph.stroke != last:
            starts.append(round(t, 3))
            periods.append(gait.clock.stroke_params.stroke_period_s)
            last = ph.stroke
    assert len(starts) >= 4
    assert starts[:3] == pytest.approx([0.0, 0.7, 1.4], abs=gait.dt + 1e-9)
    assert periods[0] == periods[1] == p.stroke_period_s
    assert all(period < 0.95 * p.stroke_period_s for period in periods[2:])
    for k in range(2, len(starts) - 1):
        assert starts[k + 1] - starts[k] == pytest.approx(periods[k], abs=gait.dt + 1e-9)
