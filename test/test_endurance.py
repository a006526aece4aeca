"""
Endurance: seeded 60 s runs from rest at the default settings do not fall.

The seeds are from 1000 up: no tuning used them. Real runs (pybullet, free torso), about
15 s of CPU each; they run in CI (its time allows).
``python3 bench/bench_gait.py --seeds 20 --duration 60 --jobs 2 --impulses`` measures
the same over 20 seeds (bench/RESULTS.md, section gait-60s).
"""

import pytest

from skate_ros.run.runner import run_skating, RunOptions


@pytest.mark.parametrize('seed', [1003, 1011, 1017])
def test_a_seeded_minute_of_skating_does_not_fall(seed):
    """A minute from rest at the default target: no fall, the speed held, the return lifted."""
    summary, _ = run_skating(RunOptions(duration_s=60.0, seed=seed))
    assert not summary['fell'], f'fell at {summary["fell_at_s"]} s'
    assert summary['sim_time_s'] == pytest.approx(60.0)
    # It skated the minute at about the target (1.0 m/s), not standing or creeping.
    assert summary['distance_m'] > 25.0
    assert summary['speed_error_mps'] < 0.1
    assert summary['air_fraction'] >= 0.1
