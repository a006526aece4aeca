"""
Equation (17)'s models against the centre of mass's acceleration, over real seeded runs.

What a user checks in ``skate run --json``'s ``eq17``: Newton's law closes (the contact
forces over M_t follow the CoM's acceleration), the consistent model follows the CoM's
acceleration, the sensors-only estimate follows it too, and the per-stroke means agree.
The floors are the issue's (23) goals; the measured figures are in docs/equation17.md.
The stroke and block arithmetic of skate_ros.eq17.compare is checked on series made by
hand.
"""

from pathlib import Path
import re

import numpy as np
import pytest

from skate_ros.app import eq17_report
from skate_ros.eq17.compare import block_means, compare, strokes
from skate_ros.eq17.model import ModelConstants
from skate_ros.run.runner import RunOptions, SkateRun


def run_summary(**options) -> tuple:
    """Run ``skate run`` in-process with ``options``; return (summary, monitor)."""
    run = SkateRun(RunOptions(**options))
    try:
        summary = run.run()
    finally:
        run.close()
    assert not summary['fell']
    return summary, run.monitor


@pytest.fixture(scope='module')
def run_20s():
    """Return the summary of a seeded 20 s run at the default target, realistic sensors."""
    return run_summary(duration_s=20.0, seed=1001)[0]['eq17']


def test_newton_closes_contact_forces_over_the_mass_follow_the_com(tmp_path):
    """
    A seeded 10 s run: Σ contact forces / M_t follows the CoM's ÿ with r ≥ 0.98 per tick.

    Ideal sensors: this checks the world's force readouts and the mass bookkeeping, not
    the F/T noise. Where no skate lands or lifts (steps 2 and 5) the two agree to
    0.005 m/s² RMS: a mass off by 5 % would show there (the CoM's ÿ has a spread of
    some 0.2 m/s²). Touch-downs and lift-offs (steps 1, 3, 4, 6) carry the rest.
    """
    summary, monitor = run_summary(duration_s=10.0, seed=1002, sensors='ideal')
    e = summary['eq17']
    assert e['contact']['tick']['correlation'] >= 0.98
    h, steps = monitor.history, monitor.steps
    rolling = np.isin(steps, (2, 5))
    rolling[:int(round(e['from_s'] / monitor.dt))] = False
    residual = (h['y_ddot_contact'] - h['y_ddot_measured'])[rolling]
    assert rolling.sum() > 200
    assert float(np.sqrt(np.mean(residual ** 2))) < 0.005


def test_consistent_model_follows_the_com(run_20s):
    """The consistent model against the CoM's ÿ: r ≥ 0.55 per tick, ≥ 0.85 over 0.1 s."""
    assert run_20s['consistent']['tick']['correlation'] >= 0.55
    assert run_20s['consistent']['mean_100ms']['correlation'] >= 0.85


def test_consistent_model_per_stroke_within_5_cm_per_s2(run_20s):
    """Per stroke (at least 20 after 5 s) the consistent model's means are within 0.05 m/s²."""
    assert run_20s['strokes'] >= 20
    assert len(run_20s['stroke_table']) == run_20s['strokes']
    assert run_20s['consistent']['stroke']['rmse_mps2'] <= 0.05


def test_sensors_alone_follow_the_com(run_20s):
    """
    The sensors-only estimate (F/T, IMU attitude, encoders) follows the CoM: r ≥ 0.9 at 0.1 s.

    Realistic sensors. The torso's acceleration, by contrast, is no stand-in for the
    body's: r below 0.6 per tick.
    """
    assert run_20s['sensed']['mean_100ms']['correlation'] >= 0.9
    assert run_20s['torso']['tick']['correlation'] < 0.6


def test_strokes_and_blocks_of_a_series_made_by_hand():
    """Strokes begin at steps 1 and 4, the last unfinished one dropped; blocks average."""
    steps = np.array([6, 6, 1, 1, 2, 3, 4, 5, 5, 6, 1, 2])
    assert strokes(steps) == [(2, 6, 'right'), (6, 10, 'left')]
    assert strokes(steps, 3) == [(6, 10, 'left')]
    np.testing.assert_allclose(block_means(np.arange(7.0), 3), [1.0, 4.0])


def test_compare_reports_each_stroke_s_means():
    """A history made by hand: the stroke table holds each stroke's means, the bias theirs."""
    consts = ModelConstants(mass_kg=3.0, gravity_mps2=9.81, mu_f=0.2, c_rr=0.01,
                            wheel_inertia_kgm2=2e-6, wheel_radius_m=0.02)
    steps = np.array([1, 2, 3, 4, 5, 6] * 4)
    n = len(steps)
    measured = np.arange(n, dtype=float)
    history = {k: np.zeros(n) for k in ('F_p', 'alpha', 'beta', 'F_p_travel', 'N_s',
                                        'F_stationary_travel', 'y_ddot_model', 'y_ddot_sensed',
                                        'y_ddot_contact', 'y_ddot_torso')}
    history['y_ddot_measured'] = measured
    history['y_ddot_consistent'] = measured + 0.5
    out = compare(history, steps, 0.5, consts)     # 12 s: the first 5 s are left out
    assert out['from_s'] == 5.0
    starts = [row['start_s'] for row in out['stroke_table']]
    assert starts == [6.0, 7.5, 9.0]     # strokes at samples 12, 15, 18; 21 unfinished
    assert [row['side'] for row in out['stroke_table']] == ['right', 'left', 'right']
    assert out['stroke_table'][0]['measured'] == pytest.approx(13.0)
    assert out['consistent']['stroke']['bias_mps2'] == pytest.approx(0.5)
    assert out['consistent']['stroke']['correlation'] == pytest.approx(1.0)


def test_the_doc_s_numbers_are_the_command_s():
    """
    docs/equation17.md's figures block is what its command writes now, within rounding.

    The block names its command (``skate eq17 --duration D --seed S``); the test runs it
    and compares the block with the page: the same text around the numbers, and each
    number within one unit of its last printed digit. A stale page fails.
    """
    page = (Path(__file__).resolve().parent.parent / 'docs' / 'equation17.md').read_text(
        encoding='utf-8')
    duration, seed = eq17_report.block_command(page)
    fresh = eq17_report.markdown(eq17_report.run_eq17(duration, seed), duration, seed)
    old = eq17_report.block(page)
    shape = re.compile(r'[-+−]?\d+(?:\.\d+)?')
    assert shape.sub('#', old) == shape.sub('#', fresh)
    pairs = list(zip(eq17_report.numbers(old), eq17_report.numbers(fresh)))
    assert len(pairs) > 100
    for written, now in pairs:
        decimals = len(written.split('.')[1]) if '.' in written else 0
        assert abs(float(written.replace('−', '-')) - float(now.replace('−', '-'))) <= \
            1.01 * 10.0 ** -decimals, (written, now)
