"""
Benchmark for cliffs: every speed target from 0.1 m/s up, and turns at three speeds.

Held-out seeds (from ``--seed-from``, 1000: nothing was tuned on them), realistic sensors,
the configured world:

* **Speeds**: each target of ``--targets`` (default 0.1 to 1.05 m/s in steps of 0.05),
  ``--duration`` s (40) from rest, one seed each; the speed over the last ``--window`` s
  (10: the displacement over that time) must be within ±10 % of the target, for every
  target up to the top speed. The top speed is measured too: the mean speed over the
  last window of a run asked for ``TOP_TARGET_MPS`` (beyond reach: the loop saturated).
* **Turns**: each yaw rate of ``--rates`` (0.1 to 0.5 rad/s) at each of ``--turn-speeds``
  (0.3, 0.6, 0.9 m/s), asked from the start, ``--turn-duration`` s (30): no fall, and the
  rate reached (the torso's mean yaw rate over the last window) reported.

Run from the repository::

    python3 bench/bench_sweep.py [--jobs 2]
"""

import argparse
from multiprocessing import Pool
from pathlib import Path
import sys
from typing import Tuple

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # run from a checkout
sys.path.insert(0, str(Path(__file__).resolve().parent))
from results import report  # noqa: E402, I100
from skate_ros.run.runner import run_skating, RunOptions  # noqa: E402

TOLERANCE = 0.10        # the share of the target the steady speed may miss it by
TOP_TARGET_MPS = 2.0    # asked for this, the skater goes as fast as it can


def _one(job: Tuple[str, int, float, float, float, float]) -> dict:
    kind, seed, speed, rate, duration, window = job
    s, rec = run_skating(RunOptions(duration_s=duration, seed=seed, target_speed_mps=speed,
                                    target_yaw_rate_radps=rate or None))
    t, x, y = rec.array('time_s'), rec.array('x_m'), rec.array('y_m')
    k = int(np.searchsorted(t, t[-1] - window))
    span = float(t[-1] - t[k])
    wz = rec.array('wz_radps')
    return {'kind': kind, 'seed': seed, 'target': speed, 'rate': rate, 'fell': s['fell'],
            'fell_at_s': s['fell_at_s'],
            'speed': float(np.hypot(x[-1] - x[k], y[-1] - y[k])) / span if span > 0 else 0.0,
            'yaw_rate': float(np.mean(wz[k:])) if len(wz) > k else 0.0,
            'saturated': s['speed_loop_saturated']}


def main() -> None:
    """Run the sweep; print and record the figures."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--targets', type=float, nargs='+',
                    default=[round(0.1 + 0.05 * k, 2) for k in range(20)])
    ap.add_argument('--duration', type=float, default=40.0)
    ap.add_argument('--window', type=float, default=10.0)
    ap.add_argument('--rates', type=float, nargs='*', default=[0.1, 0.2, 0.3, 0.4, 0.5])
    ap.add_argument('--turn-speeds', type=float, nargs='*', default=[0.3, 0.6, 0.9])
    ap.add_argument('--turn-duration', type=float, default=30.0)
    ap.add_argument('--seed-from', type=int, default=1000)
    ap.add_argument('--jobs', type=int, default=2, help='runs at once (processes)')
    ap.add_argument('--no-record', action='store_true', help='print only')
    a = ap.parse_args()
    s0, d, win = a.seed_from, a.duration, a.window
    jobs = [('top', s0, TOP_TARGET_MPS, 0.0, d, win)]
    jobs += [('speed', s0 + 1 + k, v, 0.0, d, win) for k, v in enumerate(a.targets)]
    jobs += [('turn', s0 + 100 + k, v, w, a.turn_duration, win)
             for k, (v, w) in enumerate((v, w) for v in a.turn_speeds for w in a.rates)]
    with Pool(a.jobs) as pool:
        out = []
        for r in pool.imap(_one, jobs):
            out.append(r)
            what = (f'{r["rate"]:.1f} rad/s at ' if r['kind'] == 'turn' else '')
            print(f'{r["kind"]:5s} seed {r["seed"]}: {what}{r["target"]:.2f} m/s asked: '
                  f'{"FELL at %.1f s" % r["fell_at_s"] if r["fell"] else "no fall"}, last '
                  f'{win:g} s {r["speed"]:.3f} m/s, yaw rate {r["yaw_rate"]:+.3f} rad/s, '
                  f'saturated {"yes" if r["saturated"] else "no"}', flush=True)
    top = next(r for r in out if r['kind'] == 'top')
    speeds = [r for r in out if r['kind'] == 'speed']
    below = [r for r in speeds if r['target'] <= top['speed']]
    held = [r for r in below if not r['fell'] and abs(r['speed'] - r['target'])
            <= TOLERANCE * r['target']]
    missed = [f'{r["target"]:g} ({r["speed"]:.3f})' for r in below if r not in held]
    missed_text = f'; missed {", ".join(missed)}' if missed else ''
    rows = [
        {'what': f'top speed: last {win:g} s asked for {TOP_TARGET_MPS:g} m/s (seed {s0})',
         'measured': f'{top["speed"]:.3f} m/s' + (', fell' if top['fell'] else ''),
         'goal': '-'},
        {'what': f'speed targets {a.targets[0]:g}-{a.targets[-1]:g} m/s up to the top speed '
                 f'held within ±{TOLERANCE:.0%} over the last {win:g} s of {d:g} s '
                 f'(seeds {s0 + 1}-{s0 + len(a.targets)})',
         'measured': f'{len(held)} of {len(below)}{missed_text}',
         'goal': f'{len(below)} of {len(below)}'},
        {'what': 'speed targets: falls', 'measured': str(sum(r['fell'] for r in speeds)),
         'goal': '0'}]
    for v in a.turn_speeds:
        turns = [r for r in out if r['kind'] == 'turn' and r['target'] == v]
        rows.append({'what': f'turns asked at {" / ".join(f"{w:g}" for w in a.rates)} rad/s '
                             f'at {v:g} m/s: rate reached over the last {win:g} s',
                     'measured': ' / '.join(f'{abs(r["yaw_rate"]):.2f}' for r in turns)
                     + f' rad/s; {sum(r["fell"] for r in turns)} fell',
                     'goal': 'no fall; reported'})
    report('sweep', rows, sys.argv, write=not a.no_record)


if __name__ == '__main__':
    main()
