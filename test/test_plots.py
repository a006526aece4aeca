"""
Tests of a run's CSV and plots (skate_ros.app.csvio, skate_ros.app.plots, the run figures).

One real, short simulated run (2 s of the six-step gait in pybullet DIRECT) is shared by
the module; no mocks. Every plot must write a PNG that, decoded, shows data drawn in
colour on its axes (conftest.assert_drawn_png); a figure of empty axes fails that check.
"""

import math

import matplotlib
import numpy as np
import pytest

from skate_ros.app.csvio import read_run_csv, write_run_csv
from skate_ros.app.figures import fig7_fig8_run, overlay_model_vs_sim
from skate_ros.app.plots import (
    draw_path,
    plot_balance,
    plot_d_path,
    plot_eq17,
    plot_gait_step,
    plot_path,
    plot_run,
    plot_speed,
    render,
    run_figure_jobs,
    stroke_starts,
)
from skate_ros.drive.course import COURSE, COURSE_DURATION_S
from skate_ros.run.runner import run_skating, RunOptions


@pytest.fixture(scope='module')
def record():
    """Return the record of a real 2 s run (seed 0)."""
    _summary, rec = run_skating(RunOptions(duration_s=2.0, seed=0))
    return rec


@pytest.fixture(scope='module')
def csv_columns(record, tmp_path_factory):
    """Return the record written to CSV and read back."""
    path = write_run_csv(record, tmp_path_factory.mktemp('csv') / 'run.csv')
    assert path.is_file()
    return read_run_csv(path)


def test_csv_round_trip(record, csv_columns):
    """The CSV holds every column, in order, with the same values (NaN included)."""
    assert list(csv_columns) == list(record.columns)
    n = len(record.columns['time_s'])
    assert n > 100
    for name, values in csv_columns.items():
        assert values.shape == (n,), name
        assert np.allclose(values, record.array(name), rtol=0.0, atol=0.0,
                           equal_nan=True), name
    # α is NaN while nothing pushes (from rest, before the first push): it round-trips.
    assert np.isnan(csv_columns['eq17_alpha']).any()


def test_csv_header_and_cells(record, tmp_path):
    """The header is the column names; integers stay integers and NaN reads 'nan'."""
    path = write_run_csv(record, tmp_path / 'sub' / 'run.csv')
    lines = path.read_text().splitlines()
    assert lines[0].split(',') == list(record.columns)
    assert len(lines) == 1 + len(record.columns['time_s'])
    first = dict(zip(lines[0].split(','), lines[1].split(',')))
    assert first['step'] == '1'
    assert first['eq17_alpha'] == 'nan'
    assert float(first['z_m']) == float(record.columns['z_m'][0])


def test_csv_refuses_ragged_columns(tmp_path):
    """Columns of different lengths are refused, naming them."""
    with pytest.raises(ValueError, match='differ in length'):
        write_run_csv({'a': [1.0, 2.0], 'b': [1.0]}, tmp_path / 'bad.csv')


def test_csv_refuses_bad_files(tmp_path):
    """An empty file and a row of the wrong width are refused."""
    empty = tmp_path / 'empty.csv'
    empty.write_text('')
    with pytest.raises(ValueError, match='header'):
        read_run_csv(empty)
    ragged = tmp_path / 'ragged.csv'
    ragged.write_text('a,b\n1,2\n3\n')
    with pytest.raises(ValueError, match=':3:'):
        read_run_csv(ragged)


def test_stroke_starts():
    """A stroke starts at 0 and wherever the pushing side changes."""
    step = np.array([1, 1, 2, 3, 4, 5, 6, 1, 2])
    right = np.array([1, 1, 1, 1, 0, 0, 0, 1, 1])
    assert stroke_starts(step, right).tolist() == [0, 4, 7]


def test_the_png_check_fails_on_a_figure_without_data(tmp_path, drawn_png):
    """The check every plot test uses refuses empty axes with labels and legends."""
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(3, 1, figsize=(10.0, 7.0), sharex=True)
    for ax in axes:
        for k in range(3):
            ax.plot([0.0, 1.0], [math.nan, math.nan], label=f'series {k}')
        ax.legend()
        ax.grid(True)
        ax.set_xlabel('time [s]')
        ax.set_title('no data')
    path = tmp_path / 'empty.png'
    fig.savefig(path)
    plt.close(fig)
    with pytest.raises(AssertionError, match='data colours'):
        drawn_png(path)
    blank = tmp_path / 'blank.png'
    fig = plt.figure(figsize=(10.0, 6.0))
    fig.savefig(blank)
    plt.close(fig)
    with pytest.raises(AssertionError, match='blank'):
        drawn_png(blank)


def test_plot_run_writes_six_pngs(record, tmp_path, drawn_png):
    """plot_run writes d_path, speed, gait_step, eq17, balance and path PNGs, with data."""
    paths = plot_run(record, tmp_path / 'plots', band_m=(0.015, 0.08))
    assert [p.name for p in paths] == ['d_path.png', 'speed.png', 'gait_step.png',
                                       'eq17.png', 'balance.png', 'path.png']
    for p in paths:
        drawn_png(p)


def test_render_in_two_forked_workers_draws_what_one_process_draws(record, tmp_path):
    """Every figure of skate run --out, in their order, byte for byte the same PNGs."""
    one = render(run_figure_jobs(record, tmp_path / 'one', (0.015, 0.08)), workers=1)
    two = render(run_figure_jobs(record, tmp_path / 'two', (0.015, 0.08)), workers=2)
    assert [p.name for p in two] == [p.name for p in one]
    assert len({p.name for p in one}) == 8
    assert {'fig7_fig8_run.png', 'eq17_overlay.png'} <= {p.name for p in one}
    for a, b in zip(one, two):
        assert a.parent != b.parent and a.read_bytes() == b.read_bytes(), a.name


def test_a_figure_that_fails_in_a_worker_raises_here(tmp_path):
    """A bad record is not lost in a worker: its error reaches the caller."""
    jobs = [(plot_speed, ({}, tmp_path / 'a.png')), (plot_path, ({}, tmp_path / 'b.png'))]
    with pytest.raises(ValueError, match='lacks the column'):
        render(jobs, workers=2)


@pytest.mark.parametrize('plot', [plot_speed, plot_gait_step, plot_eq17, plot_balance,
                                  plot_path, fig7_fig8_run, overlay_model_vs_sim])
def test_plots_from_csv_columns(plot, csv_columns, tmp_path, drawn_png):
    """Every plot also draws from the CSV's columns."""
    drawn_png(plot(csv_columns, tmp_path / f'{plot.__name__}.png'))


@pytest.mark.parametrize('colour_by', ['step', 'air'])
def test_d_path_colourings(colour_by, csv_columns, tmp_path, drawn_png):
    """The D is drawn coloured by step or by air/ground."""
    drawn_png(plot_d_path(csv_columns, tmp_path / f'd_{colour_by}.png', colour_by))


def test_run_figures_from_record(record, tmp_path, drawn_png):
    """fig7_fig8_run and overlay_model_vs_sim draw from a RunRecord."""
    drawn_png(fig7_fig8_run(record, tmp_path / 'fig7_fig8.png'))
    drawn_png(overlay_model_vs_sim(record, str(tmp_path / 'overlay.png')))


def test_plots_refuse_missing_columns(tmp_path):
    """A record without the needed columns is refused, naming them."""
    with pytest.raises(ValueError, match='eq17_y_ddot_model'):
        plot_eq17({'time_s': [0.0, 0.1]}, tmp_path / 'x.png')
    with pytest.raises(ValueError, match='colour_by'):
        plot_d_path({'time_s': [0.0]}, tmp_path / 'x.png', colour_by='rainbow')


def test_eq17_plot_tolerates_all_nan_angles(csv_columns, tmp_path, drawn_png):
    """α and β NaN throughout (nothing ever pushes) still plot."""
    cols = dict(csv_columns)
    cols['eq17_alpha'] = np.full_like(cols['time_s'], math.nan)
    cols['eq17_beta'] = np.full_like(cols['time_s'], math.nan)
    cols['eq17_F_p'] = np.zeros_like(cols['time_s'])
    drawn_png(plot_eq17(cols, tmp_path / 'nan.png'))


def test_the_path_is_drawn_to_scale_with_where_the_targets_put_it(tmp_path, drawn_png):
    """
    Seen from above, equal axes in m: a track that runs 1 m right of the course's.

    The dashed path of the targets ends where the course's geometry puts it (15.33,
    8.33) m; the track is drawn as recorded; a record without the target columns (an
    older CSV) draws the track alone.
    """
    import matplotlib.pyplot as plt
    t = np.arange(0.0, COURSE_DURATION_S, 0.05)
    poses = np.array([COURSE.pose_at(tk) for tk in t])
    speed, yaw = COURSE.targets(t)
    cols = {'time_s': t, 'x_m': poses[:, 0], 'y_m': poses[:, 1] - np.minimum(t / 10, 1.0),
            'qx': 0 * t, 'qy': 0 * t, 'qz': np.sin(poses[:, 2] / 2),
            'qw': np.cos(poses[:, 2] / 2), 'target_speed_mps': speed,
            'target_yaw_rate_radps': yaw}
    fig, ax = plt.subplots()
    plan = draw_path(ax, cols)
    assert plan[-1, :2] == pytest.approx(COURSE.pose_at(t[-1])[:2], abs=0.05)
    assert ax.get_aspect() == 1.0
    assert '[m]' in ax.get_xlabel() and 'forward' in ax.get_xlabel()
    assert '[m]' in ax.get_ylabel() and 'left' in ax.get_ylabel()
    dashed = [ln for ln in ax.get_lines() if ln.get_linestyle() == '--']
    assert len(dashed) == 1 and dashed[0].get_xydata()[-1] == pytest.approx(plan[-1, :2])
    track = ax.get_lines()[0].get_xydata()
    assert track[-1] == pytest.approx((poses[-1, 0], poses[-1, 1] - 1.0))
    plt.close(fig)
    drawn_png(plot_path(cols, tmp_path / 'path.png'))
    old = {k: v for k, v in cols.items() if not k.startswith('target_')}
    fig, ax = plt.subplots()
    assert draw_path(ax, old) is None
    plt.close(fig)
