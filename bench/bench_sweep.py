"""
Benchmark the speed loop without breakpoints: every target from 0.1 to 1.05 m/s.

For each target (``--low`` to ``--high`` in steps of ``--step``, default 0.1-1.05 by 0.05
m/s) and each held-out seed (``--seeds``, from 1000: seeds nothing was tuned on), a run
from rest of ``--duration`` s (40); its steady state is the last ``--window`` s (10), the
torso's mean speed over it (displacement over time) against the target. Goal (issue 26):
within ±10 % at every target, no fall; a schedule's breakpoint shows as a cliff. Run from
the repository::

    python3 bench/bench_sweep.py [--seeds 1000] [--jobs 1]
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
from skate_ros.runner import run_skating, RunOptions  # noqa: E402

TOLERANCE = 0.10    # the share of the target the steady speed may miss it by


def _one(job: Tuple[float, int, float, float]) -> dict:
    target, seed, duration, window = job
    summary, rec = run_skating(RunOptions(duration_s=duration, seed=seed,
                                          target_speed_mps=target))
    t, x, y = rec.array('time_s'), rec.array('x_m'), rec.array('y_m')
    k = int(np.searchsorted(t, t[-1] - window))
    dist = float(np.hypot(x[-1] - x[k], y[-1] - y[k]))
    return {'target': target, 'seed': seed, 'fell': summary['fell'],
            'speed': dist / float(t[-1] - t[k])}


def main() -> None:
    """Run each target over the seeds; print and record the figures."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--seeds', type=int, nargs='+', default=[1000])
    ap.add_argument('--low', type=float, default=0.1)
    ap.add_argument('--high', type=float, default=1.05)
    ap.add_argument('--step', type=float, default=0.05)
    ap.add_argument('--duration', type=float, default=40.0)
    ap.add_argument('--window', type=float, default=10.0)
    ap.add_argument('--jobs', type=int, default=1, help='runs at once (processes)')
    a = ap.parse_args()
    n = int(round((a.high - a.low) / a.step)) + 1
    targets = [round(a.low + k * a.step, 3) for k in range(n)]
    jobs = [(v, s, a.duration, a.window) for v in targets for s in a.seeds]
    with Pool(a.jobs) as pool:
        out = pool.map(_one, jobs)
    misses = []
    for r in out:
        off = r['speed'] / r['target'] - 1.0
        ok = not r['fell'] and abs(off) <= TOLERANCE
        if not ok:
            misses.append(f'{r["target"]:g} m/s seed {r["seed"]}: '
                          + ('fell' if r['fell'] else f'{off * 100:+.1f} %'))
        print(f'target {r["target"]:.2f} m/s, seed {r["seed"]}: fell {r["fell"]}, last '
              f'{a.window:g} s {r["speed"]:.3f} m/s ({off * 100:+.1f} %)'
              f'{"" if ok else "  MISS"}')
    held = [r for r in out if not r['fell'] and r['target'] >= 0.2]
    worst = max(abs(r['speed'] / r['target'] - 1.0) for r in held) if held else float('nan')
    seeds = ', '.join(str(s) for s in a.seeds)
    rows = [
        {'what': f'targets {a.low:g}-{a.high:g} m/s in steps of {a.step:g}, seeds {seeds}: '
                 f'last {a.window:g} s of {a.duration:g} s runs from rest within ±10 %',
         'measured': f'{len(out) - len(misses)} of {len(out)}'
                     + (f' (missed: {"; ".join(misses)})' if misses else ''),
         'goal': f'{len(out)} of {len(out)}, no fall'},
        {'what': 'the largest miss from 0.2 m/s up',
         'measured': f'{worst * 100:.1f} %', 'goal': '≤ 10 %'},
        {'what': 'falls', 'measured': f'{sum(r["fell"] for r in out)}', 'goal': '0'},
    ]
    command = ('python3 bench/bench_sweep.py ' + ' '.join(sys.argv[1:])).strip()
    print(f'wrote {record("sweep", rows, command)}')


if __name__ == '__main__':
    main()
