"""
Benchmark the skater off its tuned world: randomised worlds, a mounting error, the grip.

Three parts, each 60 s runs from rest at the default target (1.0 m/s), seeds from
``--seed-from`` (1000: nothing was tuned on them), the realistic sensors:

* **Randomised worlds** (``--worlds`` per band, bands ``nominal`` and ``wide`` of
  config/skater.yaml's ``randomize:``): each seed draws the floor's grip and rolling
  resistance, the wheels' stiffness, a payload, a slope and the sensors' errors. Prints
  each world's draw, whether it fell, its speed over the last 5 s and whether the speed
  loop was saturated (it asked on average for more than its hardest stroke), and how many
  ran away over the target (a slope down steeper than the rolling resistance, which the
  plough could not hold).
* **A mounting error alone**: the IMU mounted ``--mount`` deg off (default 0.5 deg in
  roll), the world otherwise nominal, ``--mount-seeds`` seeds.
* **Grip**: the nominal world at each of ``--grips`` (mu_f), ``--grip-seeds`` seeds: more
  grip must never be slower than less (within ``GRIP_TOLERANCE``), and no run may fall
  (mu_f 0.7 is the wide band's top).

Goals (issue 26): 0 falls in 50 nominal and 50 wide worlds; >= 0.95 m/s over the last
5 s in at least 48 of 50 nominal worlds; with the 0.5 deg roll mounting error >= 0.95 m/s;
more grip never slower than less; where the speed is not held, the loop says it is
saturated. Run from the repository::

    python3 bench/bench_robust.py [--worlds 50] [--jobs 2]
"""

import argparse
from multiprocessing import Pool
from pathlib import Path
import sys
from typing import Optional, Tuple

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # run from a checkout
sys.path.insert(0, str(Path(__file__).resolve().parent))
from results import report  # noqa: E402, I100
from skate_ros.robot.description import load_robot  # noqa: E402
from skate_ros.run.runner import run_skating, RunOptions  # noqa: E402
from skate_ros.sim.randomize import with_sensor_changes  # noqa: E402

HELD_MPS = 0.95         # the speed over the last 5 s a world must keep
#: A world whose last 5 s are faster than this [m/s] (10 % over the 1.0 m/s target) ran
#: away down its slope: the plough (the gait's brake) could not hold the target there.
RUNAWAY_MPS = 1.1
GRIP_TOLERANCE = 0.01   # [m/s] more grip may be this much slower than less (noise)


def _one(job: Tuple[str, int, float, Optional[tuple], Optional[float]]) -> dict:
    band, seed, duration, mount, grip = job
    robot = load_robot()
    if mount is not None:
        robot = with_sensor_changes(robot, mount_rpy_deg=list(mount))
    if grip is not None:
        from dataclasses import replace
        robot = replace(robot, config=replace(robot.config, world=replace(
            robot.config.world, mu_f=grip)))
    s, _ = run_skating(RunOptions(duration_s=duration, seed=seed,
                                  randomize=band if band in ('nominal', 'wide') else None),
                       robot)
    return {'band': band, 'seed': seed, 'grip': grip, 'fell': s['fell'],
            'fell_at_s': s['fell_at_s'], 'speed': s['sustained_speed_mps'],
            'saturated': s['speed_loop_saturated'], 'world': s['world']}


def _describe(w: Optional[dict]) -> str:
    if not w:
        return ''
    m = w['imu_mount_deg']
    return (f'mu_f {w["mu_f"]:.2f} c_rr {w["c_rr"]:.4f} k x{w["wheel_stiffness_scale"]:.2f} '
            f'payload {w["payload_kg"]:.2f} kg slope {w["slope_deg"]:+.2f} deg mount '
            f'[{m[0]:+.2f} {m[1]:+.2f} {m[2]:+.2f}] deg noise x{w["sensor_noise_scale"]:.2f}')


def main() -> None:
    """Run the worlds; print and record the figures."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--worlds', type=int, default=50, help='worlds per band')
    ap.add_argument('--bands', nargs='+', default=['nominal', 'wide'])
    ap.add_argument('--duration', type=float, default=60.0)
    ap.add_argument('--seed-from', type=int, default=1000)
    ap.add_argument('--mount', type=float, nargs=3, default=[0.5, 0.0, 0.0],
                    metavar=('ROLL', 'PITCH', 'YAW'))
    ap.add_argument('--mount-seeds', type=int, default=5)
    ap.add_argument('--grips', type=float, nargs='*', default=[0.35, 0.45, 0.5, 0.6, 0.7])
    ap.add_argument('--grip-seeds', type=int, default=5)
    ap.add_argument('--jobs', type=int, default=2, help='runs at once (processes)')
    ap.add_argument('--no-record', action='store_true', help='print only')
    a = ap.parse_args()
    s0, d = a.seed_from, a.duration
    jobs = [(b, s0 + k, d, None, None) for b in a.bands for k in range(a.worlds)]
    jobs += [('mount', s0 + k, d, tuple(a.mount), None) for k in range(a.mount_seeds)]
    jobs += [('grip', s0 + k, d, None, g) for g in a.grips for k in range(a.grip_seeds)]
    with Pool(a.jobs) as pool:
        out = []
        for r in pool.imap(_one, jobs):
            out.append(r)
            grip = '' if r['grip'] is None else f' mu_f {r["grip"]:g}'
            print(f'{r["band"]:7s} seed {r["seed"]}{grip}: '
                  f'{"FELL at %.1f s" % r["fell_at_s"] if r["fell"] else "no fall"}, last 5 s '
                  f'{r["speed"]:.3f} m/s, saturated {"yes" if r["saturated"] else "no"} '
                  f'{_describe(r["world"])}', flush=True)
    rows = []
    for band in a.bands:
        runs = [r for r in out if r['band'] == band]
        speeds = np.array([r['speed'] for r in runs])
        falls = sum(r['fell'] for r in runs)
        held = int(sum(v >= HELD_MPS for v in speeds))
        short = [r for r in runs if r['speed'] < HELD_MPS and not r['fell']]
        told = sum(r['saturated'] for r in short)
        rows.append({'what': f'{band} worlds: falls in {len(runs)} randomised {d:g} s runs '
                             f'(seeds {s0}-{s0 + len(runs) - 1})',
                     'measured': str(falls), 'goal': '0'})
        rows.append({'what': f'{band} worlds: last 5 s >= {HELD_MPS:g} m/s',
                     'measured': f'{held} of {len(runs)} (least {speeds.min():.3f}, median '
                                 f'{np.median(speeds):.3f} m/s)',
                     'goal': '48 of 50' if band == 'nominal' else '-'})
        rows.append({'what': f'{band} worlds short of {HELD_MPS:g} m/s that the summary calls '
                             'saturated', 'measured': f'{told} of {len(short)}',
                     'goal': 'all'})
        away = [r for r in runs if r['speed'] > RUNAWAY_MPS]
        rows.append({'what': f'{band} worlds faster than {RUNAWAY_MPS:g} m/s over the last 5 s '
                             '(down a slope steeper than the rolling resistance, where the '
                             'plough could not hold the target)',
                     'measured': f'{len(away)} of {len(runs)}' + (
                         ' (' + ', '.join(f'seed {r["seed"]} {r["speed"]:.2f} m/s'
                                          for r in away) + ')' if away else ''),
                     'goal': '-'})
    mount = [r for r in out if r['band'] == 'mount']
    if mount:
        v = np.array([r['speed'] for r in mount])
        rows.append({'what': f'IMU mounted {a.mount} deg off, nominal world: last 5 s '
                             f'({len(mount)} seeds)',
                     'measured': f'{v.min():.3f}-{v.max():.3f} m/s, '
                                 f'{sum(r["fell"] for r in mount)} fell',
                     'goal': f'>= {HELD_MPS:g} m/s'})
    grips = sorted({r['grip'] for r in out if r['band'] == 'grip'})
    if grips:
        means = [np.mean([r['speed'] for r in out if r['grip'] == g]) for g in grips]
        worst = min(means[k + 1] - means[k] for k in range(len(means) - 1)) \
            if len(means) > 1 else 0.0
        rows.append({'what': f'grip: mean last 5 s at mu_f {" / ".join(f"{g:g}" for g in grips)}'
                             f' ({a.grip_seeds} seeds each)',
                     'measured': ' / '.join(f'{m:.3f}' for m in means) + f' m/s (worst step '
                                 f'{worst:+.3f})',
                     'goal': f'never slower with more grip (>= -{GRIP_TOLERANCE:g})'})
        falls = [sum(r['fell'] for r in out if r['grip'] == g) for g in grips]
        rows.append({'what': f'grip: falls at mu_f {" / ".join(f"{g:g}" for g in grips)}'
                             f' ({a.grip_seeds} seeds each)',
                     'measured': ' / '.join(str(n) for n in falls), 'goal': '0'})
    report('robust', rows, sys.argv, write=not a.no_record)


if __name__ == '__main__':
    main()
