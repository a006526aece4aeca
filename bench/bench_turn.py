"""
Benchmark turning: how fast a yaw-rate target turns the skater, and whether it falls.

Each seeded run skates from rest at ``--speed`` and, from ``--turn-at`` (by then at
speed) plus (seed mod 10) × 0.14 s (so that the ten seeds ask at ten points of the 1.4 s
stroke pair), is asked for the yaw rate ``--rate`` (REP 103: positive turns left), both
ways.
Measured from ground truth: the time the torso's heading takes to turn by 90° from where
it was when asked (goal, issue 11: within ±15 % of the time the rate implies,
π/2 / rate), the mean yaw rate over the turn, and falls (the run's own fall rule). Run
from the repository::

    python3 bench/bench_turn.py [--seeds 10] [--speed 0.4] [--rate 0.3] [--turn-at 10]
"""

import argparse
from dataclasses import asdict
import math
from multiprocessing import Pool
from pathlib import Path
import sys

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # run from a checkout
sys.path.insert(0, str(Path(__file__).resolve().parent))
from results import record  # noqa: E402, I100
from skate_ros.run.turn_trial import turn_trial  # noqa: E402


PHASE_STEP_S = 0.14   # seed k asks for the turn (k mod 10) x this later: a stroke pair


def turn_run(seed: int, speed: float, rate: float, turn_at: float, duration: float) -> dict:
    """
    Skate seed ``seed`` at ``speed`` [m/s]; from ``turn_at`` [s] ask for ``rate`` [rad/s].

    Returns the fall time (None), the time to turn 90° after ``turn_at`` (None if not
    reached) and the heading change [rad] from ``turn_at`` to the end
    (skate_ros.run.turn_trial).
    """
    return asdict(turn_trial(seed, speed, rate, turn_at, duration))


def _one(args: tuple) -> dict:
    return turn_run(*args)


def main() -> None:
    """Parse arguments, run both ways over the seeds, print and record the figures."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--seeds', type=int, default=10)
    ap.add_argument('--speed', type=float, default=0.4)
    ap.add_argument('--rate', type=float, default=0.3)
    ap.add_argument('--turn-at', type=float, default=10.0,
                    help='when the turn is asked [s] (by then at speed, strokes full-size)')
    ap.add_argument('--duration', type=float, default=24.0)
    ap.add_argument('--jobs', type=int, default=2, help='runs at once (processes)')
    a = ap.parse_args()
    implied = math.pi / 2 / a.rate
    rows = []
    for sign, way in ((1.0, 'left'), (-1.0, 'right')):
        # The turn is asked at a different point of the stroke pair in each seed.
        jobs = [(s, a.speed, sign * a.rate, a.turn_at + (s % 10) * PHASE_STEP_S, a.duration)
                for s in range(a.seeds)]
        with Pool(a.jobs) as pool:
            out = pool.map(_one, jobs)
        falls = [r for r in out if r['fell_at'] is not None]
        t90 = [r['t90'] for r in out if r['t90'] is not None and r['fell_at'] is None]
        rates = [sign * r['turned'] / r['turn_s'] for r in out if r['fell_at'] is None]
        within = sum(abs(t - implied) <= 0.15 * implied for t in t90)
        print(f'{way}: falls {len(falls)}/{a.seeds}; 90 deg in {np.round(t90, 2).tolist()} s '
              f'(implied {implied:.2f} s); mean rate {np.round(rates, 3).tolist()} rad/s')
        rows += [
            {'what': f'{way} turns: falls in {a.seeds} seeded {a.duration:g} s runs',
             'measured': f'{len(falls)}', 'goal': '0'},
            {'what': f'{way} turns: runs turning 90° within ±15 % of {implied:.2f} s',
             'measured': f'{within} of {a.seeds} (90° reached in {len(t90)}; median '
                         f'{np.median(t90):.1f} s)' if t90 else f'0 of {a.seeds}',
             'goal': f'{a.seeds} of {a.seeds}'},
            {'what': f'{way} turns: mean yaw rate after the request [rad/s]',
             'measured': (f'{np.mean(rates):.3f} ({min(rates):.3f}-{max(rates):.3f})'
                          if rates else '-'),
             'goal': f'{a.rate:g}'},
        ]
    command = ('python3 bench/bench_turn.py ' + ' '.join(sys.argv[1:])).strip()
    section = 'turn' if a.speed == 0.4 else f'turn-{a.speed:g}mps'.replace('.', '_')
    print(f'wrote {record(section, rows, command)}')


if __name__ == '__main__':
    main()
