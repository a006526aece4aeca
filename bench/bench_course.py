"""
Benchmark the scripted drive (``skate run --scenario course``) over seeded runs.

From rest to 0.5 m/s, 90° left at 0.3 rad/s, straight on, 90° right, straight on, stop
(``skate_ros/drive/course.py``). Goals (issue 11): no fall in 10 seeds, and the end point within
1 m of where the course's targets put it (``end_error_m``). Also printed: the heading
change at the end (the targets' is 0°) and when it stopped. Run from the repository::

    python3 bench/bench_course.py [--seeds 10] [--jobs 2]
"""

import argparse
from multiprocessing import Pool
from pathlib import Path
import sys

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # run from a checkout
sys.path.insert(0, str(Path(__file__).resolve().parent))
from results import record  # noqa: E402, I100
from skate_ros.run.runner import DEFAULT_DURATION_S, run_skating, RunOptions  # noqa: E402


def _one(seed: int) -> dict:
    return run_skating(RunOptions(duration_s=DEFAULT_DURATION_S['course'], seed=seed,
                                  scenario='course'))[0]


def main() -> None:
    """Run the course over the seeds; print and record the figures."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--seeds', type=int, default=10)
    ap.add_argument('--jobs', type=int, default=2, help='runs at once (processes)')
    a = ap.parse_args()
    with Pool(a.jobs) as pool:
        out = pool.map(_one, range(a.seeds))
    for seed, s in enumerate(out):
        print(f'seed {seed}: fell at {s["fell_at_s"]}, end error {s["end_error_m"]:.2f} m, '
              f'heading change {s["heading_change_deg"]:.0f} deg, '
              f'stopped at {s["stopped_at_s"]}')
    falls = [s['fell_at_s'] for s in out if s['fell']]
    ends = np.array([s['end_error_m'] for s in out if not s['fell']])
    heads = np.array([s['heading_change_deg'] for s in out if not s['fell']])
    stops = [s['stopped_at_s'] for s in out if not s['fell'] and s['stopped_at_s']]
    rows = [
        {'what': f'falls in {a.seeds} seeded courses', 'measured': str(len(falls))
         + (f' (at {", ".join(f"{t:.1f}" for t in falls)} s)' if falls else ''), 'goal': '0'},
        {'what': "end point's distance from where the targets put it [m]",
         'measured': (f'median {np.median(ends):.2f} ({ends.min():.2f}-{ends.max():.2f})'
                      if len(ends) else '-'), 'goal': '≤ 1'},
        {'what': 'heading change at the end [deg] (the targets: 0)',
         'measured': (f'median {np.median(heads):.0f} ({heads.min():.0f} to {heads.max():.0f})'
                      if len(heads) else '-'), 'goal': '0'},
        {'what': 'stopped (below 0.05 m/s to the end) in', 'measured':
         f'{len(stops)} of {len(ends)} (the stop asked at 44.5 s)', 'goal': 'all'},
    ]
    command = ('python3 bench/bench_course.py ' + ' '.join(sys.argv[1:])).strip()
    print(f'wrote {record("course", rows, command)}')


if __name__ == '__main__':
    main()
