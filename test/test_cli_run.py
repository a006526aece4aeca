"""``skate run`` and ``skate figures`` from the command line, for real (short runs)."""

import json

from skate_ros.cli import main

PNG_MAGIC = b'\x89PNG\r\n\x1a\n'


def test_skate_run_json_summary_and_files(tmp_path, capsys):
    """A 2 s run prints one JSON object with the issue's keys and writes CSV and plots."""
    assert main(['run', '--duration', '2', '--json', '--out', str(tmp_path)]) == 0
    summary = json.loads(capsys.readouterr().out)
    for key in ('sim_time_s', 'distance_m', 'mean_speed_mps', 'froude', 'cycles', 'fell',
                'max_tilt_deg', 'physics_steps_per_s', 'real_time_factor', 'air_fraction',
                'sustained_speed_mps', 'push_friction_use'):
        assert key in summary, key
    assert summary['sim_time_s'] == 2.0
    assert {'rmse_mps2', 'correlation', 'samples'} <= set(summary['eq17'])
    assert summary['eq17']['samples'] == 400
    header = (tmp_path / 'run.csv').read_text().splitlines()[0].split(',')
    assert {'time_s', 'x_m', 'vx_mps', 'step', 'left_front_wheel_vel',
            'eq17_y_ddot_model'} <= set(header)
    for name in ('d_path.png', 'speed.png', 'gait_step.png', 'eq17.png', 'balance.png'):
        assert (tmp_path / name).read_bytes()[:8] == PNG_MAGIC, name


def test_skate_run_refuses_a_bad_duration(capsys):
    """A duration that is not > 0 is refused with exit code 2 and names the flag."""
    assert main(['run', '--duration', '-1']) == 2
    assert '--duration' in capsys.readouterr().err


def test_skate_figures_writes_the_papers_figures(tmp_path, capsys):
    """Fig. 4, 5 (the model) and 7/8 plus the overlay (a real 5 s paper run) as PNG."""
    assert main(['figures', '--out', str(tmp_path)]) == 0
    names = {'fig4_a_over_alpha.png', 'fig5_y_ddot_over_theta_ddot.png',
             'fig7_fig8_run.png', 'eq17_overlay.png'}
    assert {p.name for p in tmp_path.iterdir()} == names
    for name in names:
        assert (tmp_path / name).read_bytes()[:8] == PNG_MAGIC, name
