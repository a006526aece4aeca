"""The six-step D-shape gait: phases, paths, IK, parameters, and real skating runs."""

from dataclasses import replace

import numpy as np
import pytest

from skate_ros.gait.attitude import START_S
from skate_ros.gait.kinematics import LegKinematics
from skate_ros.gait.laws import design_speed_mps
from skate_ros.gait.params import balance_params, gait_params, with_changes
from skate_ros.gait.paths import d_offset
from skate_ros.gait.phase import phase_at
from skate_ros.gait.skating import DShapeGait
from skate_ros.robot.config import ConfigError
from skate_ros.robot.description import load_robot
from skate_ros.run.runner import run_skating, RunOptions, SkateRun
from skate_ros.sim.world import SkateWorld

# A run has fallen when the torso tilts beyond fall.tilt_rad (0.6 rad = 34°) or
# its origin drops below fall.height_m (0.25 m; standing it is at 0.345 m), or a
# link other than the skates touches the floor (config/skater.yaml).


@pytest.fixture(scope='module')
def robot():
    return load_robot()


@pytest.fixture(scope='module')
def params(robot):
    return gait_params(robot.config.raw)


def test_six_steps_per_cycle_three_per_leg(params):
    times = np.arange(0.0, params.cycle_period_s, 0.005)
    steps = [phase_at(params, t).step for t in times]
    changes = [steps[0]] + [b for a, b in zip(steps, steps[1:]) if a != b]
    assert changes == [1, 2, 3, 4, 5, 6]
    for t in times:
        ph = phase_at(params, t)
        assert ph.pushing == ('right' if ph.step <= 3 else 'left')
        assert ph.in_air == (ph.step in (3, 6))


def test_d_path_continuous_at_step_boundaries(params):
    period = params.stroke_period_s
    eps = 1e-7
    for boundary in (params.ground_fraction * period / 2, params.ground_fraction * period,
                     period):
        before = phase_at(params, boundary - eps)
        after = phase_at(params, boundary + eps)
        a = d_offset(params, before.ground_phase, before.air_phase, before.in_air)
        b = d_offset(params, after.ground_phase, after.air_phase, after.in_air)
        for field in ('back', 'out', 'up'):
            assert getattr(a, field) == pytest.approx(getattr(b, field), abs=1e-5)
            rate = field + '_rate'
            assert getattr(a, rate) == pytest.approx(getattr(b, rate), abs=1e-3)


def _swaying_readouts(robot, gait):
    """
    Return per-tick readouts (IMU, encoders, normal forces) of a skater swaying sideways.

    A standing world (its servos holding the standing pose; the gait's commands are not
    applied) is pushed sideways, 4 N for 0.1 s, alternately left and right 0.1 s before
    each of three role swaps of the gait fed from index 20 on: its CoM then moves sideways
    at up to about 0.08 m/s, as it does when a returning skate lands.
    """
    swaps = int(round(gait.params.stroke_period_s / gait.dt))
    out = []
    with SkateWorld(robot) as w:
        w.step(300)
        for k in range(3 * swaps + 40):
            if k % swaps == 0:
                w.push_torso([0.0, 4.0 if (k // swaps) % 2 == 0 else -4.0, 0.0], 0.1)
            w.step(5)
            feet = w.foot_states()
            out.append((w.imu(), w.joint_state(),
                        {s: f.normal_force for s, f in feet.items()}))
    return out


def test_planned_feet_do_not_jump_when_the_skates_swap_roles(robot):
    """
    Where the skates are planned relative to the CoM is continuous across strokes.

    At a stroke's end the returning skate comes to rest beside the stationary one and the
    next push starts from rest, so neither skate's level-frame target may move 1 mm in the
    tick the roles swap. The gait is fed the readouts of a skater swaying sideways (a
    standing readout alone would hide the landing offset, which follows the CoM's
    sideways speed).
    """
    # Strokes of stroke_period_s, as the sway is timed: a target below the design speed
    # (laws.stroke_for; faster targets get shorter strokes).
    gait = DShapeGait(robot, with_changes(DShapeGait(robot).params, target_speed_mps=0.6))
    p = gait.params
    readouts = _swaying_readouts(robot, gait)
    t, prev, jumps = p.start_ramp_s + p.stroke_period_s - 20 * gait.dt, None, []
    for imu, joints, forces in readouts:
        cmd = gait.command(t, imu, joints, forces, 0.5)
        if prev is not None and cmd.phase.stroke != prev.phase.stroke:
            jumps.append(max(float(np.linalg.norm(cmd.feet_level[s] - prev.feet_level[s]))
                             for s in ('left', 'right')))
        prev = cmd
        t += gait.dt
    assert len(jumps) == 3
    assert max(jumps) < 1e-3, jumps


def test_d_is_pushed_out_on_the_floor_and_returned_in_the_air(params):
    mid_push = d_offset(params, 0.5, 0.0, False)
    mid_air = d_offset(params, 1.0, 0.5, True)
    end_push = d_offset(params, 1.0, 0.0, False)
    assert mid_push.up == 0.0 and mid_push.out_rate > 0.0
    assert end_push.out == pytest.approx(params.push_width_m)
    assert mid_air.up == pytest.approx(params.lift_height_m)
    assert mid_air.out_rate < 0.0
    # The air return brings the skate back the whole width, faster than the push took it
    # out: its rates [m/s], integrated over the air time, give the offsets they report.
    t_ground = params.ground_fraction * params.stroke_period_s
    t_air = params.stroke_period_s - t_ground
    ground = [d_offset(params, u, 0.0, False) for u in np.linspace(0.0, 1.0, 201)]
    air = [d_offset(params, 1.0, u, True) for u in np.linspace(0.0, 1.0, 201)]
    assert air[-1].out == pytest.approx(0.0, abs=1e-9) and air[-1].out_rate == 0.0
    rates = np.array([o.out_rate for o in air])
    back = float(np.sum(rates[1:] + rates[:-1]) / 2 * t_air / 200)   # trapezoids
    assert back == pytest.approx(-params.push_width_m, rel=1e-3)
    assert max(-o.out_rate for o in air) > max(o.out_rate for o in ground)


def _mirror(q):
    """Mirror a leg's six angles to the other side (yaw and roll change sign)."""
    return np.array([-q[0], -q[1], q[2], q[3], q[4], -q[5]])


def test_steps_4_to_6_mirror_steps_1_to_3(robot, standing_inputs):
    imu, joints, forces = standing_inputs
    # A symmetric standing input: both skates loaded alike, torso level and still.
    forces = {'left': 21.7, 'right': 21.7}
    imu = replace(imu, angular_velocity=np.zeros(3),
                  linear_acceleration=np.array([0.0, 0.0, 9.81]))
    q = joints.positions.copy()
    q[6:12] = _mirror(q[0:6])
    joints = replace(joints, positions=q)
    base = DShapeGait(robot)
    # No start-up transient (strokes growing, the crouch) to tell the strokes apart.
    params = with_changes(base.params, start_ramp_s=0.0, crouch_time_s=0.0)
    period = params.stroke_period_s
    for frac in (0.1, 0.3, 0.5, 0.7, 0.9):
        first = DShapeGait(robot, params)
        second = DShapeGait(robot, params)
        for gait in (first, second):
            gait.use_stored_calibration()      # the strokes from time 0, no standing still
        a = first.command(frac * period, imu, joints, forces, 0.0)
        b = second.command((1 + frac) * period, imu, joints, forces, 0.0)
        assert b.phase.step == a.phase.step + 3
        np.testing.assert_allclose(b.positions[0:6], _mirror(a.positions[6:12]), atol=1e-9)
        np.testing.assert_allclose(b.positions[6:12], _mirror(a.positions[0:6]), atol=1e-9)


def test_ik_round_trip_across_the_path(robot, standing_inputs):
    """
    The joint targets reach the planned feet: forward kinematics of them, within 1 mm.

    The IMU reads the torso level, so the tilt loop maps the level-frame plan into the
    torso frame unchanged and the plan is the torso-frame target itself.
    """
    imu, joints, forces = standing_inputs
    imu = replace(imu, orientation=np.array([0.0, 0.0, 0.0, 1.0]))
    kin = LegKinematics(robot)
    gait = DShapeGait(robot)
    params = gait.params
    worst, samples = 0.0, 0
    # Through the start ramp and four full cycles after it.
    for t in np.arange(0.0, params.start_ramp_s + 4 * params.cycle_period_s, 0.01):
        cmd = gait.command(t, imu, joints, forces, 0.3)
        for k, side in enumerate(('left', 'right')):
            reached = kin.forward(side, cmd.positions[6 * k:6 * k + 6])[0]
            worst = max(worst, float(np.linalg.norm(reached - cmd.feet_level[side])))
            samples += 1
    assert samples > 1000
    assert worst < 1e-3


def _stroke_times(robot, standing_inputs, hold_share, stationary_share):
    """
    Return each full stroke's length [s] of a gait fed standing readouts.

    In mid-push (0.3-0.85 of the ground phase, by the last command) the stationary skate
    carries ``stationary_share`` of the 43 N; elsewhere the two share it evenly. The
    odometry reads 0.05 m/s less than the design speed less the margin, so that a stroke
    aims (that plus at most the margin) below the design speed and lasts the longest
    period, stroke_period_s (laws.stroke_for).
    """
    imu, joints, _ = standing_inputs
    base = DShapeGait(robot)
    gait = DShapeGait(robot, with_changes(base.params, start_ramp_s=0.0, crouch_time_s=0.0,
                                          target_speed_mps=0.6),
                      replace(base.balance, push_hold_share=hold_share))
    gait.use_stored_calibration()       # the strokes from time 0, no standing still
    odometry = max(design_speed_mps(gait.params) - gait.params.speed_margin_mps - 0.05, 0.0)
    starts, cmd, t = [], None, 0.0
    while t < 4 * (gait.params.stroke_period_s + gait.balance.push_hold_max_s) + 0.1:
        forces = {'left': 21.5, 'right': 21.5}
        if cmd is not None and not cmd.phase.in_air and 0.3 < cmd.phase.ground_phase < 0.85:
            forces = {cmd.phase.stationary: 43.0 * stationary_share,
                      cmd.phase.pushing: 43.0 * (1.0 - stationary_share)}
        new = gait.command(t, imu, joints, forces, odometry)
        if cmd is not None and new.phase.stroke != cmd.phase.stroke:
            starts.append(t)
        cmd = new
        t += gait.dt
    return np.diff(starts)


def test_a_push_waits_while_the_stationary_skate_is_unloaded(robot, params, standing_inputs):
    """
    Unloaded in mid-push, the stationary skate makes the push wait push_hold_max_s.

    With the body wholly on the pushing skate, pushing on shoved it over the stationary
    skate (the falls at 0.8 m/s, docs/balance.md): the gait's clock stops until the
    stationary skate carries push_hold_share of the load, for at most push_hold_max_s a
    stroke. Loaded, or with the rule off (share 0), every stroke lasts its period.
    """
    balance = balance_params(robot.config.raw)
    period = params.stroke_period_s
    wait = balance.push_hold_max_s
    assert balance.push_hold_share > 0.0 and wait > 0.0      # on by default
    unloaded = _stroke_times(robot, standing_inputs, balance.push_hold_share, 0.0)
    assert len(unloaded) >= 3
    np.testing.assert_allclose(unloaded, period + wait, atol=0.011)
    for hold_share, stationary_share in ((balance.push_hold_share, 0.7), (0.0, 0.0)):
        times = _stroke_times(robot, standing_inputs, hold_share, stationary_share)
        np.testing.assert_allclose(times, period, atol=0.006)


@pytest.mark.parametrize('field, value', [
    ('stroke_period_s', -0.7), ('ground_fraction', 0.0), ('ground_fraction', 1.0),
    ('ground_fraction', 1.5), ('push_width_m', float('nan')), ('push_splay_rad', 0.0),
    ('push_splay_rad', 1.5), ('no_such_knob', 1.0)])
def test_bad_gait_parameters_are_refused_by_name(robot, field, value):
    raw = dict(robot.config.raw)
    raw['gait'] = dict(raw['gait'], **{field: value})
    with pytest.raises(ConfigError, match=f'gait.{field}'):
        gait_params(raw)


def test_unreachable_foot_path_is_refused(robot, params):
    with pytest.raises(ConfigError, match='push_width_m'):
        DShapeGait(robot, replace(params, push_width_m=0.15, hip_height_m=0.27))


def test_ten_second_run_skates_forward_with_a_lifted_return():
    """A floor of behaviour, on a seed no tuning used (1000)."""
    summary, record = run_skating(RunOptions(duration_s=10.0, seed=1000))
    assert not summary['fell']
    assert summary['distance_m'] > 1.0
    assert summary['air_fraction'] >= 0.1
    assert summary['max_tilt_deg'] < 20.0
    # From rest the skater speeds up: its last 5 s are faster than the run's mean.
    assert summary['sustained_speed_mps'] > summary['mean_speed_mps']
    # The pushes use the grip and stay inside the friction cone (mean force per window).
    mu_f = load_robot().mu_f
    assert 0.05 < summary['push_friction_use'] <= 1.02 * mu_f
    steps = set(np.asarray(record.columns['step']).astype(int).tolist())
    assert steps == {1, 2, 3, 4, 5, 6}


@pytest.mark.parametrize('seed', [1000, 1001, 1002])
def test_from_rest_the_pushing_skate_turns_out_smoothly_and_the_skater_starts_straight(seed):
    """
    From rest the splay moves at most 0.03 rad a tick on the floor; the heading stays 15°.

    The splay is set from the skater's speed. Fed the raw wheel odometry, which swings
    within a stroke (at 0.2 m/s from -0.1 to 0.5 m/s tick to tick), it jumped by up to
    0.37 rad in one 5 ms tick, and the hip yaw's reaction turned the skater up to 20° off
    its heading in the first 6 s (seeds 0-2; 0.009 rad and 8.6-11.3° since). Checked on
    seeds no tuning used (1000-1002).
    """
    run = SkateRun(RunOptions(duration_s=6.0, seed=seed))
    try:
        run.start()
        prev, steps, yaws = None, [], []
        while run.tick():
            cmd = run.last_command
            if (prev is not None and cmd.phase.pushing == prev.phase.pushing
                    and not (cmd.phase.in_air or prev.phase.in_air)):
                steps.append(abs(cmd.splay_rad - prev.splay_rad))
            yaws.append(run.world.torso_state().yaw_rad)
            prev = cmd
        summary = run.finish()
    finally:
        run.close()
    assert not summary['fell']
    assert max(steps) < 0.03, f'the splay moved {max(steps):.3f} rad in one tick'
    assert np.degrees(np.max(np.abs(yaws))) < 15.0


@pytest.mark.parametrize('seed', range(1001, 1007))
def test_ten_second_run_reaches_the_goal(seed):
    """
    10 s from rest, a seeded twist of the torso: no fall, 0.2 m/s mean, air fraction 0.1.

    Every seed of 1001-1006 must (issue 3's goal, on seeds no tuning used). The benchmark
    ``python3 bench/bench_gait.py --seeds 20`` measures falls over 20 s (bench/RESULTS.md).
    """
    summary, _ = run_skating(RunOptions(duration_s=10.0, seed=seed))
    assert not summary['fell'], f'seed {seed} fell at {summary["fell_at_s"]} s'
    assert summary['mean_speed_mps'] >= 0.2
    assert summary['air_fraction'] >= 0.1


def test_paper_scenario_skates_forward_without_falling():
    """
    The paper's run (5 s, the six steps twice): no fall, 0.15 m forward, skates lifted.

    Today it makes about 0.32 m; a gait whose pushes do not drive it (the pushing skate
    not turned out, or pushed out 1 mm) makes about 0.02 m. In the air returns one skate
    is off the floor for at least half the time the scenario plans for them.
    """
    summary, _ = run_skating(RunOptions(duration_s=5.0, scenario='paper'))
    assert not summary['fell'], f'fell at {summary["fell_at_s"]} s'
    # The 5 s of strokes follow the IMU's calibration, standing still.
    assert summary['sim_time_s'] == pytest.approx(5.0 + START_S)
    assert summary['distance_m'] > 0.15
    p = gait_params(load_robot().config.raw)
    planned_air = 4 * (1.0 - p.ground_fraction) * p.stroke_period_s / summary['sim_time_s']
    assert summary['air_fraction'] > 0.5 * planned_air
