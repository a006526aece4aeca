"""``skate run`` and ``skate figures`` from the command line, for real (short runs)."""

import json

import numpy as np
import pytest

from skate_ros.app.cli import build_parser, main
from skate_ros.app.commands import check_run_arguments
from skate_ros.app.csvio import read_run_csv
from skate_ros.drive.course import COURSE_DURATION_S
from skate_ros.gait.params import gait_params
from skate_ros.robot.description import load_robot
from skate_ros.run.runner import RunOptions, SkateRun


def test_skate_run_json_summary_and_files(tmp_path, capsys, drawn_png):
    """
    A 2 s run prints one JSON summary whose values hold together, and writes CSV and plots.

    The Froude number is checked against ``skate info``'s gravity and leg length, the
    distance against the CSV's last torso x, the air fraction against what the gait
    plans: at most one skate in the air, for the air return's share of each stroke.
    """
    assert main(['info', '--json']) == 0
    info = json.loads(capsys.readouterr().out)
    assert main(['run', '--duration', '2', '--json', '--out', str(tmp_path)]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary['sim_time_s'] == 2.0
    assert summary['fell'] is False
    speed = summary['mean_speed_mps']
    assert speed == pytest.approx(summary['distance_m'] / summary['sim_time_s'], rel=1e-12)
    gravity = load_robot().gravity_mps2
    assert summary['froude'] == pytest.approx(speed ** 2 / (gravity * info['leg_length_m']),
                                              rel=1e-12)
    # From rest the gait lifts its first skate within 2 s, never for more than it plans.
    planned_air = 1.0 - gait_params(load_robot().config.raw).ground_fraction
    assert 0.0 < summary['air_fraction'] <= planned_air
    assert summary['max_tilt_deg'] < 20.0
    assert summary['physics_steps_per_s'] > 0 and summary['real_time_factor'] > 0
    assert 0.0 <= summary['push_friction_use'] <= 1.02 * info['mu_f']
    assert summary['eq17']['samples'] == 200    # 2 s at the gait's 200 Hz: its second half
    for model in ('paper', 'consistent', 'contact', 'sensed', 'torso'):
        for key in ('rmse_mps2', 'correlation'):
            assert np.isfinite(summary['eq17'][model]['tick'][key]), (model, key)
    columns = read_run_csv(tmp_path / 'run.csv')
    assert {'time_s', 'x_m', 'vx_mps', 'step', 'left_front_wheel_vel',
            'eq17_y_ddot_model'} <= set(columns)
    assert len(columns['time_s']) == 400
    # The summary's distance is the torso's x after the last physics step; the CSV's
    # last row is sampled one control tick (5 ms) before it.
    tick = columns['time_s'][-1] - columns['time_s'][-2]
    gap = abs(summary['distance_m'] - columns['x_m'][-1])
    assert gap <= 2.0 * tick * max(abs(columns['vx_mps'][-1]), 0.01), gap
    for name in ('d_path.png', 'speed.png', 'gait_step.png', 'eq17.png', 'balance.png',
                 'path.png'):
        drawn_png(tmp_path / name)
    # The targets in force at each sample are in the CSV: the default run's, constant.
    assert set(columns['target_speed_mps']) == {summary['target_speed_mps']}
    assert set(columns['target_yaw_rate_radps']) == {0.0}


def test_skate_run_refuses_a_bad_duration(capsys):
    """A duration that is not > 0 is refused with exit code 2 and names the flag."""
    assert main(['run', '--duration', '-1']) == 2
    assert '--duration' in capsys.readouterr().err


@pytest.mark.parametrize('value', ['0.7', '-0.51', 'nan', 'inf'])
def test_skate_run_refuses_a_bad_yaw_rate(value, capsys):
    """A yaw rate beyond gait_node's max_yaw_rate_radps (0.5 rad/s) or not finite: exit 2."""
    assert main(['run', '--duration', '1', '--yaw-rate', value]) == 2
    err = capsys.readouterr().err
    assert '--yaw-rate' in err and '0.5' in err


def test_skate_run_refuses_an_unknown_scenario_naming_the_choices(capsys):
    assert main(['run', '--scenario', 'loop']) == 2
    err = capsys.readouterr().err
    assert '--scenario' in err and "'loop'" in err and 'course' in err


@pytest.mark.parametrize('flag', ['--speed', '--yaw-rate'])
def test_the_course_drives_its_own_targets(flag, capsys):
    """--scenario course with a speed or yaw rate of one's own is refused, naming both."""
    assert main(['run', '--scenario', 'course', flag, '0.2']) == 2
    assert '--speed and --yaw-rate' in capsys.readouterr().err


@pytest.mark.parametrize('scenario, given, duration', [
    ('default', None, 20.0), ('paper', None, 5.0), ('paper', 20.0, 20.0),
    ('course', None, COURSE_DURATION_S), ('course', 10.0, 10.0)])
def test_each_scenario_has_its_default_duration(scenario, given, duration):
    """A duration given is taken; else 20 s, the paper's 5 s, the course and 6 s to stop."""
    args = build_parser().parse_args(['run', '--scenario', scenario]
                                     + ([] if given is None else ['--duration', str(given)]))
    assert check_run_arguments(args) == pytest.approx(duration)


def test_a_yaw_rate_run_reports_its_targets_and_gives_them_to_the_gait(capsys, tmp_path):
    """
    The summary carries the targets and the torso's turn; the gait holds the yaw rate.

    heading_change_deg is the torso's yaw at the last sample less at the first, as run.csv's
    quaternions give it; a 2 s run turns too little (< 20°) for a turn radius.
    """
    assert main(['run', '--duration', '2', '--speed', '0.3', '--yaw-rate', '-0.2',
                 '--json', '--out', str(tmp_path), '--no-plots', '--no-mcap']) == 0
    s = json.loads(capsys.readouterr().out)
    assert s['target_speed_mps'] == 0.3 and s['target_yaw_rate_radps'] == -0.2
    c = read_run_csv(tmp_path / 'run.csv')
    yaw = np.unwrap(np.arctan2(2.0 * (c['qw'] * c['qz'] + c['qx'] * c['qy']),
                               1.0 - 2.0 * (c['qy'] ** 2 + c['qz'] ** 2)))
    assert s['heading_change_deg'] == pytest.approx(np.degrees(yaw[-1] - yaw[0]), abs=0.01)
    assert abs(s['heading_change_deg']) < 20.0 and s['turn_radius_m'] is None
    assert s['end_error_m'] is None and s['stopped_at_s'] is None
    run = SkateRun(RunOptions(duration_s=1.0, target_yaw_rate_radps=0.25))
    try:
        assert run.gait.target_yaw_rate_radps == 0.25
        run.start()                       # kept across the gait's reset
        assert run.tick() and run.gait.target_yaw_rate_radps == 0.25
    finally:
        run.close()


def test_skate_figures_writes_the_papers_figures(tmp_path, capsys, drawn_png):
    """Fig. 4, 5 (the model) and 7/8 plus the overlay (a real 5 s paper run) as PNG."""
    assert main(['figures', '--out', str(tmp_path)]) == 0
    names = {'fig4_a_over_alpha.png', 'fig5_y_ddot_over_theta_ddot.png',
             'fig7_fig8_run.png', 'eq17_overlay.png'}
    assert {p.name for p in tmp_path.iterdir()} == names
    for name in names:
        drawn_png(tmp_path / name)
