"""
Benchmark the speed loop: does the gait hold the forward speed it is asked for.

For each target (``--targets``, default 0.2 0.4 0.6 m/s) and seed, a run from rest of
``--duration`` s (30); its steady state is the last ``--window`` s (10), where the torso's
mean forward speed (its displacement over the window's time) is compared with the target.
Goal (issues 10 and 11): within ±10 % of the target on every seed, with no fall. Run from
the repository::

    python3 bench/bench_speed.py [--seeds 3] [--jobs 2]
"""

import argparse
from multiprocessing import Pool
from pathlib import Path
import sys
from typing import Tuple

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # run from a checkout
sys.path.insert(0, str(Path(__file__).resolve().parent))
from results import record  # noqa: E402, I100
from skate_ros.run.runner import run_skating, RunOptions  # noqa: E402

TOLERANCE = 0.10    # the share of the target the steady speed may miss it by


def _one(job: Tuple[float, int, float, float]) -> dict:
    target, seed, duration, window = job
    summary, rec = run_skating(RunOptions(duration_s=duration, seed=seed,
                                          target_speed_mps=target))
    t, x, y = rec.array('time_s'), rec.array('x_m'), rec.array('y_m')
    k = int(np.searchsorted(t, t[-1] - window))
    dist = float(np.hypot(x[-1] - x[k], y[-1] - y[k]))
    return {'target': target, 'seed': seed, 'fell': summary['fell'],
            'fell_at_s': summary['fell_at_s'], 'speed': dist / float(t[-1] - t[k]),
            'error': summary['speed_error_mps'], 'air': summary['air_fraction']}


def main() -> None:
    """Run each target over the seeds; print and record the figures."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--targets', type=float, nargs='+', default=[0.2, 0.4, 0.6])
    ap.add_argument('--seeds', type=int, default=3)
    ap.add_argument('--duration', type=float, default=30.0)
    ap.add_argument('--window', type=float, default=10.0)
    ap.add_argument('--jobs', type=int, default=2, help='runs at once (processes)')
    a = ap.parse_args()
    jobs = [(v, s, a.duration, a.window) for v in a.targets for s in range(a.seeds)]
    with Pool(a.jobs) as pool:
        out = pool.map(_one, jobs)
    rows = []
    for v in a.targets:
        runs = [r for r in out if r['target'] == v]
        for r in runs:
            print(f'target {v:.2f} m/s, seed {r["seed"]}: fell at {r["fell_at_s"]}, '
                  f'last {a.window:g} s {r["speed"]:.3f} m/s, |error| {r["error"]:.3f} m/s, '
                  f'air {r["air"]:.2f}')
        speeds = np.array([r['speed'] for r in runs if not r['fell']])
        falls = sum(r['fell'] for r in runs)
        held = sum(abs(s - v) <= TOLERANCE * v for s in speeds)
        measured = (f'{speeds.min():.3f}-{speeds.max():.3f} m/s; {held} of {len(runs)} '
                    f'within; {falls} fell' if len(speeds) else f'all {falls} fell')
        rows.append({'what': f'{v:g} m/s asked: speed over the last {a.window:g} s of '
                             f'{a.duration:g} s runs from rest, seeds 0-{a.seeds - 1}',
                     'measured': measured,
                     'goal': f'{(1 - TOLERANCE) * v:.2f}-{(1 + TOLERANCE) * v:.2f} m/s, '
                             'no fall'})
    command = ('python3 bench/bench_speed.py ' + ' '.join(sys.argv[1:])).strip()
    print(f'wrote {record("speed", rows, command)}')


if __name__ == '__main__':
    main()
