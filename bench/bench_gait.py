"""
Benchmark the skating gait: sustained speed, falls over seeded runs, push recovery.

Prints its figures; run from the repository: ``python3 bench/bench_gait.py --seeds 20``.
Push recovery: a sideways impulse on the torso (over 0.1 s) at each of ``--push-times``
(spread over one stroke, so the push lands in every part of it: the glide, the push, the
air return) in both directions; an impulse counts as survived where every one of those
pushes is.
"""

import argparse
import json
from multiprocessing import Pool
from pathlib import Path
import sys

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # run from a checkout
sys.path.insert(0, str(Path(__file__).resolve().parent))
from results import record  # noqa: E402, I100
from skate_ros.robot.description import load_robot  # noqa: E402, I100
from skate_ros.run.runner import run_skating, RunOptions, SkateRun  # noqa: E402


def push_survived(impulse_ns: float, at_s: float = 6.0, duration_s: float = 20.0) -> bool:
    """
    Run seed 0, push the torso sideways at ``at_s`` [s] with ``impulse_ns`` over 0.1 s.

    Judged by the run's own fall rule (tilt, height, any link but the skates on the
    floor) until 3 s after the push.
    """
    run = SkateRun(RunOptions(duration_s=min(duration_s, at_s + 3.0), seed=0))
    try:
        run.start()
        pushed = False
        while run.tick():
            if not pushed and run.world.time_s >= at_s - 1e-9:
                # Deliberate disturbance through the world's API.
                run.world.push_torso([0.0, impulse_ns / 0.1, 0.0], 0.1)    # +y: to the left
                pushed = True
        return run.fell_at is None
    finally:
        run.close()


def _seeded(args: tuple) -> dict:
    seed, duration, speed = args
    return run_skating(RunOptions(duration_s=duration, seed=seed, target_speed_mps=speed))[0]


def main() -> None:
    """Parse arguments, run, print the figures."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--seeds', type=int, default=20)
    ap.add_argument('--duration', type=float, default=20.0)
    ap.add_argument('--impulses', type=float, nargs='*', default=[0.25, 0.5, 0.75, 1.0])
    ap.add_argument('--push-times', type=float, nargs='*',
                    default=[6.0, 6.1, 6.2, 6.3, 6.4, 6.5, 6.6],
                    help='when to push [s] (default: 0.1 s apart over one 0.7 s stroke)')
    ap.add_argument('--jobs', type=int, default=1, help='runs at once (processes)')
    ap.add_argument('--speed', type=float, default=None,
                    help="the speed loop's target [m/s] (default: the YAML's)")
    a = ap.parse_args()
    pool = Pool(a.jobs)
    runs = []
    jobs = [(k, a.duration, a.speed) for k in range(a.seeds)]
    for seed, s in enumerate(pool.imap(_seeded, jobs)):
        runs.append(s)
        print(f'seed {seed:2d}: {s["distance_m"]:6.2f} m, mean {s["mean_speed_mps"]:.3f} m/s, '
              f'Froude {s["froude"]:.4f}, last 5 s {s["sustained_speed_mps"]:.3f} m/s, '
              f'air {s["air_fraction"]:.2f}, F_p/N {s["push_friction_use"]:.2f}, '
              f'fell {s["fell_at_s"] if s["fell"] else "no"}, rtf {s["real_time_factor"]:.2f}',
              flush=True)
    falls = sum(r['fell'] for r in runs)
    ok = [r for r in runs if not r['fell']]
    print(f'falls: {falls} of {len(runs)} runs of {a.duration:g} s')
    if ok:
        robot = load_robot()
        g, leg = robot.gravity_mps2, robot.leg_length_m
        last = np.mean([r['sustained_speed_mps'] for r in ok])
        print(f'no-fall runs: mean speed {np.mean([r["mean_speed_mps"] for r in ok]):.3f} m/s, '
              f'Froude {np.mean([r["froude"] for r in ok]):.4f}; last 5 s {last:.3f} m/s, '
              f'Froude {last * last / (g * leg):.4f}; air fraction '
              f'{np.mean([r["air_fraction"] for r in ok]):.3f}; pushing skate F_p/N '
              f'{np.mean([r["push_friction_use"] for r in ok]):.2f} (median; mu_f '
              f'{robot.mu_f:g})')
    pushes = [(j, t, d) for j in a.impulses for t in a.push_times for d in (1.0, -1.0)]
    kept = pool.starmap(push_survived, [(d * j, t) for j, t, d in pushes])
    pool.close()
    rates = {}
    for (j, _, _), survived in zip(pushes, kept):
        rates.setdefault(j, []).append(survived)
    for j, oks in rates.items():
        print(f'sideways impulse {j:g} N s: survived {sum(oks)} of {len(oks)} pushes '
              f'({len(a.push_times)} times over a stroke, both directions)')
    every = 0.0     # the largest impulse that, with every smaller one, was always survived
    for j in sorted(rates):
        if not all(rates[j]):
            break
        every = j
    print(json.dumps({'largest_sideways_impulse_survived_everywhere_Ns': every,
                      'survived_share': {str(j): sum(o) / len(o) for j, o in rates.items()}}))
    rows = [{'what': f'falls in {len(runs)} seeded {a.duration:g} s runs (seeds 0-'
                     f'{len(runs) - 1})', 'measured': str(falls), 'goal': 'no fall'}]
    if ok:
        mean = np.mean([r['mean_speed_mps'] for r in ok])
        cot = [r['cost_of_transport'] for r in ok if r.get('cost_of_transport') is not None]
        rows += [
            {'what': f'mean speed from rest over {a.duration:g} s (no-fall runs)',
             'measured': f'{mean:.3f} m/s, Froude {mean * mean / (g * leg):.3f}',
             'goal': 'Froude >= 0.2 (20 s)'},
            {'what': 'speed over the last 5 s', 'measured':
             f'{last:.3f} m/s, Froude {last * last / (g * leg):.3f}', 'goal': 'Froude >= 0.4'},
            {'what': 'air fraction', 'measured':
             f'{np.mean([r["air_fraction"] for r in ok]):.3f}', 'goal': '>= 0.1'},
            {'what': 'cost of transport (positive joint work / (M g distance))',
             'measured': f'{np.mean(cot):.3f}' if cot else 'n/a', 'goal': '-'}]
    n_push = len(a.push_times) * 2
    if rates:
        rows += [{'what': f'sideways push, 0.1 s, at {len(a.push_times)} times over a stroke, '
                          f'both ways ({n_push} pushes): survived everywhere',
                  'measured': f'{every:g} N s', 'goal': '0.5 N s'},
                 {'what': f'survived of {n_push} pushes at ' + ' / '.join(
                     f'{j:g}' for j in sorted(rates)) + ' N s',
                  'measured': ' / '.join(str(sum(rates[j])) for j in sorted(rates)),
                  'goal': str(n_push)}]
    # One section per kind of run: the default 20 s runs are 'gait'.
    section = 'gait' if a.duration == 20.0 and a.speed is None else (
        f'gait-{a.duration:g}s' + ('' if a.speed is None else f'-{a.speed:g}mps')
    ).replace('.', '_')
    command = 'python3 bench/bench_gait.py ' + ' '.join(sys.argv[1:])
    print(f'wrote {record(section, rows, command)}')


if __name__ == '__main__':
    main()
