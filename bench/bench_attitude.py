"""
Benchmark the attitude filter: imufusion (the controller's) against the ahrs package's.

One skating run (the default target, realistic sensors, ``--seconds`` of it) records what
the controller's estimator is fed each tick: the calibrated gyro and the gravity
reference (the wheels' floor normal in double support, else none), with the torso's
true roll and pitch. The same stream is then replayed into each filter:

* imufusion's AHRS as skate_ros.gait.attitude sets it up (gain ``AHRS_GAIN``);
* ``ahrs.filters.Madgwick`` and ``ahrs.filters.Mahony`` (numpy), at their default gains
  and at gains matched to imufusion's correction rate.

Where the stream has no reference (single support) each filter is fed its own gravity
estimate, so that it corrects nothing, as the controller does. Prints each filter's RMS
and worst roll and pitch error against the truth and its cost per update (the ratio to
imufusion's, measured in the same run). Needs ``pip install -c constraints.txt -e
'.[bench]'`` for ahrs. Run from the repository::

    python3 bench/bench_attitude.py [--seconds 20]
"""

import argparse
import math
from pathlib import Path
import sys
import time

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # run from a checkout
sys.path.insert(0, str(Path(__file__).resolve().parent))
from results import record  # noqa: E402, I100
import skate_ros.gait.attitude as attitude  # noqa: E402
from skate_ros.gait.balance import roll_pitch_yaw  # noqa: E402
from skate_ros.run.runner import RunOptions, SkateRun  # noqa: E402


def recorded_stream(seconds: float, seed: int) -> dict:
    """Skate; return the estimator's inputs per tick and the torso's true roll and pitch."""
    run = SkateRun(RunOptions(duration_s=seconds, seed=seed))
    gyros, refs, truth = [], [], []
    original = attitude.AttitudeEstimator.update

    def update(self, imu, level=None):
        out = original(self, imu, level)
        if self.calibrated:
            gyros.append(self.correction @ (imu.angular_velocity - self.gyro_bias))
            refs.append(None if level is None else np.asarray(level, dtype=float))
            truth.append(roll_pitch_yaw(run.world.torso_state().orientation)[:2])
        return out

    attitude.AttitudeEstimator.update = update
    try:
        run.run()
    finally:
        attitude.AttitudeEstimator.update = original
        run.close()
    return {'gyro': gyros, 'ref': refs, 'truth': np.array(truth),
            'start': run.gait.attitude, 'dt': run.gait.dt}


def _gravity(q: np.ndarray) -> np.ndarray:
    """Return the world's up direction in the body frame of q = (w, x, y, z) (body -> world)."""
    w, x, y, z = q
    return np.array([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)])


def replay_imufusion(stream: dict, gain: float = attitude.AHRS_GAIN) -> tuple:
    """Return (roll, pitch) per tick and the seconds per update of imufusion's AHRS."""
    est = attitude.AttitudeEstimator(stream['dt'], 9.81)
    saved, attitude.AHRS_GAIN = attitude.AHRS_GAIN, gain
    try:
        est.use_stored(level=(0.0, 0.0, 1.0))
    finally:
        attitude.AHRS_GAIN = saved
    first = stream['truth'][0]
    est._ahrs.set_quaternion(_quat(first[0], first[1]))
    out = []
    t0 = time.perf_counter()
    for gyro, ref in zip(stream['gyro'], stream['ref']):
        r = ref if ref is not None else est._ahrs.get_gravity()
        est._ahrs.update_no_magnetometer(np.degrees(gyro), r)
        w, x, y, z = est._ahrs.get_quaternion().tolist()
        out.append(roll_pitch_yaw((x, y, z, w))[:2])
    return np.array(out), (time.perf_counter() - t0) / len(out)


def replay_ahrs(stream: dict, make) -> tuple:
    """Return (roll, pitch) per tick and the seconds per update of an ahrs filter."""
    f = make()
    first = stream['truth'][0]
    q = _quat(first[0], first[1])
    out = []
    t0 = time.perf_counter()
    for gyro, ref in zip(stream['gyro'], stream['ref']):
        r = ref if ref is not None else _gravity(q)
        q = f.updateIMU(q, gyr=np.asarray(gyro), acc=np.asarray(r) * 9.81)
        w, x, y, z = q.tolist()
        out.append(roll_pitch_yaw((x, y, z, w))[:2])
    return np.array(out), (time.perf_counter() - t0) / len(out)


def _quat(roll: float, pitch: float) -> np.ndarray:
    cr, sr, cp, sp = (math.cos(roll / 2), math.sin(roll / 2), math.cos(pitch / 2),
                      math.sin(pitch / 2))
    return np.array([cr * cp, sr * cp, cr * sp, -sr * sp])


def main() -> None:
    """Record a run, replay it into each filter, print and record the figures."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--seconds', type=float, default=20.0)
    ap.add_argument('--seed', type=int, default=1000)
    ap.add_argument('--no-record', action='store_true', help='print only')
    a = ap.parse_args()
    stream = recorded_stream(a.seconds, a.seed)
    truth = stream['truth']
    results = [(f"imufusion, gain {attitude.AHRS_GAIN:g} (the controller's)",
                *replay_imufusion(stream))]
    results += [(f'imufusion, gain {g:g}', *replay_imufusion(stream, g))
                for g in (0.5, 1.0) if g != attitude.AHRS_GAIN]
    try:
        from ahrs.filters import Madgwick, Mahony
    except ImportError:
        print("ahrs is not installed (pip install -c constraints.txt -e '.[bench]'): "
              'imufusion alone')
    else:
        rate = 1.0 / stream['dt']
        results += [
            ('ahrs Madgwick, gain 0.033 (default)',
             *replay_ahrs(stream, lambda: Madgwick(frequency=rate))),
            ('ahrs Madgwick, gain 0.1',
             *replay_ahrs(stream, lambda: Madgwick(frequency=rate, gain=0.1))),
            ('ahrs Mahony, k_P 1 (default)',
             *replay_ahrs(stream, lambda: Mahony(frequency=rate))),
            ('ahrs Mahony, k_P 0.2',
             *replay_ahrs(stream, lambda: Mahony(frequency=rate, k_P=0.2))),
        ]
    base_cost = results[0][2]
    rows = []
    for name, est, cost in results:
        err = np.degrees(est - truth)
        rms = np.sqrt(np.mean(err ** 2, axis=0))
        worst = np.abs(err).max(axis=0)
        print(f'{name:36s} roll RMS {rms[0]:.3f} worst {worst[0]:.3f} deg, pitch RMS '
              f'{rms[1]:.3f} worst {worst[1]:.3f} deg; {cost * 1e6:.1f} us/update '
              f'({cost / base_cost:.1f} x imufusion)')
        rows.append({'filter': name,
                     'roll RMS / worst [deg]': f'{rms[0]:.3f} / {worst[0]:.3f}',
                     'pitch RMS / worst [deg]': f'{rms[1]:.3f} / {worst[1]:.3f}',
                     'cost per update': f'{cost * 1e6:.1f} us ({cost / base_cost:.1f} x)'})
    if not a.no_record:
        command = ('python3 bench/bench_attitude.py ' + ' '.join(sys.argv[1:])).strip()
        print(f'wrote {record("attitude", rows, command)}')


if __name__ == '__main__':
    main()
