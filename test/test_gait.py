"""The six-step D-shape gait: phases, paths, IK, parameters, and real skating runs."""

from dataclasses import replace

import numpy as np
import pytest

from skate_ros.config import ConfigError
from skate_ros.gait.kinematics import LegKinematics
from skate_ros.gait.params import gait_params, with_changes
from skate_ros.gait.paths import d_offset
from skate_ros.gait.phase import phase_at
from skate_ros.gait.skating import DShapeGait
from skate_ros.robot import load_robot
from skate_ros.runner import run_skating, RunOptions
from skate_ros.world import SkateWorld

# A run has fallen when the torso tilts beyond balance.fallen_tilt_rad (0.6 rad = 34°) or
# its origin drops below balance.fallen_height_m (0.25 m; standing it is at 0.345 m), or a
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


def test_planned_feet_do_not_jump_when_the_skates_swap_roles(robot):
    """
    Where the skates are planned relative to the CoM is continuous across strokes.

    At a stroke's end the returning skate comes to rest beside the stationary one and the
    next push starts from rest, so, fed one standing readout (nothing but the plan
    changes), neither skate's level-frame target may move 1 mm in the tick the roles swap.
    """
    with SkateWorld(robot) as w:
        imu, joints = w.imu(), w.joint_state()
    gait = DShapeGait(robot)
    forces = {'left': 20.0, 'right': 20.0}
    p = gait.params
    t, prev, jumps = p.start_ramp_s + p.stroke_period_s, None, []
    while len(jumps) < 3:
        cmd = gait.command(t, imu, joints, forces, 0.5)
        if prev is not None and cmd.phase.stroke != prev.phase.stroke:
            jumps.append(max(float(np.linalg.norm(cmd.feet_level[s] - prev.feet_level[s]))
                             for s in ('left', 'right')))
        prev = cmd
        t += gait.dt
    assert max(jumps) < 1e-3, jumps


def test_d_is_pushed_out_on_the_floor_and_returned_in_the_air(params):
    mid_push = d_offset(params, 0.5, 0.0, False)
    mid_air = d_offset(params, 1.0, 0.5, True)
    end_push = d_offset(params, 1.0, 0.0, False)
    assert mid_push.up == 0.0 and mid_push.out_rate > 0.0
    assert end_push.out == pytest.approx(params.push_width_m)
    assert mid_air.up == pytest.approx(params.lift_height_m)
    assert mid_air.out_rate < 0.0
    # The air return is faster than the push: more distance per second.
    t_ground = params.ground_fraction * params.stroke_period_s
    t_air = params.stroke_period_s - t_ground
    assert params.push_width_m / t_air > params.push_width_m / t_ground


def _standing_inputs(robot):
    with SkateWorld(robot) as world:
        world.step(200)
        feet = world.foot_states()
        return (world.imu(), world.joint_state(),
                {s: f.normal_force for s, f in feet.items()})


def _mirror(q):
    """Mirror a leg's six angles to the other side (yaw and roll change sign)."""
    return np.array([-q[0], -q[1], q[2], q[3], q[4], -q[5]])


def test_steps_4_to_6_mirror_steps_1_to_3(robot):
    imu, joints, forces = _standing_inputs(robot)
    # A symmetric standing input: both skates loaded alike, torso level.
    forces = {'left': 21.7, 'right': 21.7}
    imu = replace(imu, orientation=np.array([0.0, 0.0, 0.0, 1.0]))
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
        a = first.command(frac * period, imu, joints, forces, 0.0)
        b = second.command((1 + frac) * period, imu, joints, forces, 0.0)
        assert b.phase.step == a.phase.step + 3
        np.testing.assert_allclose(b.positions[0:6], _mirror(a.positions[6:12]), atol=1e-9)
        np.testing.assert_allclose(b.positions[6:12], _mirror(a.positions[0:6]), atol=1e-9)


def test_ik_round_trip_across_the_path(robot):
    imu, joints, forces = _standing_inputs(robot)
    kin = LegKinematics(robot)
    gait = DShapeGait(robot)
    params = gait.params
    worst = 0.0
    for t in np.arange(0.0, params.cycle_period_s + params.start_ramp_s, 0.01):
        cmd = gait.command(t, imu, joints, forces, 0.3)
        for k, side in enumerate(('left', 'right')):
            q = cmd.positions[6 * k:6 * k + 6]
            reached = kin.forward(side, q)[0]
            target = gait.tilt.update(gait.tilt.roll, gait.tilt.pitch).T @ cmd.feet_level[side]
            worst = max(worst, float(np.linalg.norm(reached - target)))
    assert worst < 1e-3


@pytest.mark.parametrize('field, value', [
    ('stroke_period_s', -0.7), ('ground_fraction', 0.0), ('ground_fraction', 1.0),
    ('ground_fraction', 1.5), ('push_width_m', float('nan')), ('com_shift_fraction', 0.0),
    ('com_shift_fraction', 1.2)])
def test_bad_gait_parameters_are_refused_by_name(robot, field, value):
    raw = dict(robot.config.raw)
    raw['gait'] = dict(raw['gait'], **{field: value})
    with pytest.raises(ConfigError, match=f'gait.{field}'):
        gait_params(raw)


def test_unreachable_foot_path_is_refused(robot, params):
    with pytest.raises(ConfigError, match='push_width_m'):
        DShapeGait(robot, replace(params, push_width_m=0.15, hip_height_m=0.27))


def test_ten_second_run_skates_forward_with_a_lifted_return():
    """A floor of behaviour reached today (seed 0, no perturbation): see the README."""
    summary, record = run_skating(RunOptions(duration_s=10.0, seed=0))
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


def test_ten_second_runs_reach_the_goal_for_at_least_three_seeds():
    """
    Issue 3: 10 s, mean speed >= 0.2 m/s, air fraction >= 0.1, no fall, for >= 3 seeds.

    Seeds 1-6 (each a small random initial twist of the torso); some of them still fall
    (README, "Figures"), so this asserts the issue's criterion as worded: at least three.
    """
    good = []
    for seed in range(1, 7):
        summary, _ = run_skating(RunOptions(duration_s=10.0, seed=seed))
        if (not summary['fell'] and summary['mean_speed_mps'] >= 0.2
                and summary['air_fraction'] >= 0.1):
            good.append(seed)
    assert len(good) >= 3, f'only seeds {good} reached the goal'


def test_paper_scenario_two_cycles_forward_100_frames():
    summary, record = run_skating(RunOptions(duration_s=5.0, scenario='paper',
                                             stop_on_fall=False))
    assert len(record.columns['time_s']) == 100
    assert summary['cycles'] == 2
    assert summary['distance_m'] > 0.05
