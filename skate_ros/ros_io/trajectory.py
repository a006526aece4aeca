"""
Joint trajectories with joint_trajectory_controller semantics, in plain Python.

A trajectory names joints (any order) and holds points, each with positions, optional
velocities, and a ``time_from_start`` [s] that must increase strictly. It starts at a
given time (the message's stamp, or on arrival when the stamp is zero); between points
positions are interpolated (cubic Hermite where velocities are given, linear otherwise);
before the first point the follower moves from where the joints were; after the last it
holds the last point. A new trajectory replaces what is left of the old one.
"""

from dataclasses import dataclass
import math
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np


class TrajectoryError(ValueError):
    """A trajectory that cannot be followed; the message says what is wrong."""


@dataclass(frozen=True)
class Trajectory:
    """A validated trajectory in a fixed joint order (``order``), starting at ``start_s``."""

    times: np.ndarray          # time_from_start of each point [s], strictly increasing
    positions: np.ndarray      # (points, joints) [rad]
    velocities: Optional[np.ndarray]  # (points, joints) [rad/s] or None
    start_s: float


Point = Tuple[Sequence[float], Sequence[float], float]
#: A ROS time's resolution [s]: a trajectory stamped with the time of a sample starts then,
#: though its stamp, in whole nanoseconds, may read up to this much later.
STAMP_RESOLUTION_S = 1e-9


def command_points(positions: Sequence[float], velocities: Sequence[float], period_s: float,
                   periods: int = 1) -> List[Point]:
    """
    Return trajectory points that carry one controller command, consistent with each other.

    The first point is the command itself at ``time_from_start`` 0: positions [rad] and
    rates [rad/s], as an in-process run applies them. The next ``periods`` points, one
    control period ``period_s`` [s] apart, continue it along its rates (position
    ``p + v·t``, rate ``v``), so the follower's cubic Hermite between them is that straight
    line: it neither wiggles nor reverses the rate, and a command that arrives late is
    continued for at most ``periods`` periods, then held.
    """
    if not (math.isfinite(period_s) and period_s > 0):
        raise ValueError(f'period must be > 0 s, got {period_s!r}')
    p = np.asarray(positions, dtype=float)
    v = np.asarray(velocities, dtype=float)
    if p.shape != v.shape:
        raise ValueError(f'{p.size} positions but {v.size} velocities')
    vel = v.tolist()
    return [((p + v * (k * period_s)).tolist(), vel, k * period_s)
            for k in range(periods + 1)]


def validate(names: Sequence[str], points: Sequence[Point],
             order: Sequence[str], start_s: float) -> Trajectory:
    """
    Check a trajectory and return it reordered into ``order``.

    :param names: the joint names the trajectory gives, in its own order.
    :param points: ``(positions, velocities, time_from_start_s)`` per point; an empty
        velocities sequence means none.
    :param order: the joints the follower drives; every one must be named exactly once.
    :param start_s: when the trajectory starts [s].
    :raises TrajectoryError: naming unknown, missing or repeated joints, wrong array
        lengths, NaN or infinite values, or times that do not increase.
    """
    fast = _validate_fast(names, points, order, start_s)
    if fast is not None:
        return fast
    return _validate(names, points, order, start_s)


#: Joint orders already checked: (names, order) → the index that reorders names into order.
_INDEX_CACHE: Dict[Tuple[Tuple[str, ...], Tuple[str, ...]], List[int]] = {}


def _validate_fast(names: Sequence[str], points: Sequence[Point], order: Sequence[str],
                   start_s: float) -> Optional[Trajectory]:
    """
    Return the trajectory if it is good, checked in bulk; None to check it point by point.

    A controller sends the same joint order again and again: its check is kept. The
    points are checked as one array; anything wrong is left to :func:`_validate`, which
    says what.
    """
    key = (tuple(names), tuple(order))
    index = _INDEX_CACHE.get(key)
    if index is None or not points or not math.isfinite(start_s):
        return None
    n = len(index)
    with_vel = len(points[0][1]) > 0
    if any(len(p) != n or len(v) != (n if with_vel else 0) for p, v, _ in points):
        return None
    times = [t for _, _, t in points]
    if not all(math.isfinite(t) for t in times) or times[0] < 0 or \
            any(b <= a for a, b in zip(times, times[1:])):
        return None
    pos = np.array([p for p, _, _ in points], dtype=float)
    vel = np.array([v for _, v, _ in points], dtype=float) if with_vel else None
    if not np.isfinite(pos).all() or (vel is not None and not np.isfinite(vel).all()):
        return None
    return Trajectory(times=np.array(times, dtype=float), positions=pos[:, index],
                      velocities=vel[:, index] if vel is not None else None,
                      start_s=float(start_s))


def _validate(names: Sequence[str], points: Sequence[Point],
              order: Sequence[str], start_s: float) -> Trajectory:
    names = list(names)
    unknown = sorted(set(names) - set(order))
    missing = [n for n in order if n not in names]
    repeated = sorted({n for n in names if names.count(n) > 1})
    if unknown:
        raise TrajectoryError(f'unknown joint(s) {unknown}')
    if repeated:
        raise TrajectoryError(f'joint(s) named more than once: {repeated}')
    if missing:
        raise TrajectoryError(f'missing joint(s) {missing}: all {len(order)} must be named')
    if not points:
        raise TrajectoryError('no points')
    if not math.isfinite(start_s):
        raise TrajectoryError(f'start time must be finite, got {start_s!r}')
    index = [names.index(n) for n in order]
    if len(_INDEX_CACHE) < 16:
        _INDEX_CACHE[(tuple(names), tuple(order))] = index
    times, pos, vel = [], [], []
    with_vel = len(points[0][1]) > 0
    for k, (p, v, t) in enumerate(points):
        if len(p) != len(names):
            raise TrajectoryError(f'point {k}: {len(p)} positions for {len(names)} joints')
        if (len(v) > 0) != with_vel or (with_vel and len(v) != len(names)):
            raise TrajectoryError(f'point {k}: {len(v)} velocities for {len(names)} joints '
                                  '(give all points velocities, or none)')
        p = np.asarray(p, dtype=float)
        if not np.all(np.isfinite(p)):
            raise TrajectoryError(f'point {k}: non-finite position')
        if with_vel:
            v = np.asarray(v, dtype=float)
            if not np.all(np.isfinite(v)):
                raise TrajectoryError(f'point {k}: non-finite velocity')
            vel.append(v[index])
        if not math.isfinite(t) or t < 0:
            raise TrajectoryError(f'point {k}: time_from_start must be finite and >= 0, '
                                  f'got {t!r}')
        if times and t <= times[-1]:
            raise TrajectoryError(f'point {k}: time_from_start {t:g} s does not increase '
                                  f'(previous {times[-1]:g} s)')
        times.append(float(t))
        pos.append(p[index])
    return Trajectory(times=np.array(times), positions=np.array(pos),
                      velocities=np.array(vel) if with_vel else None, start_s=float(start_s))


class TrajectoryFollower:
    """Samples the current trajectory at a time; holds the last command without one."""

    def __init__(self, hold: Sequence[float]) -> None:
        """Hold the positions ``hold`` [rad] until a trajectory arrives."""
        self.hold = np.asarray(hold, dtype=float).copy()
        self.trajectory: Optional[Trajectory] = None
        self._from = self.hold.copy()

    def replace(self, trajectory: Trajectory, now_s: float) -> None:
        """Follow ``trajectory`` from now on, starting from where the command is at ``now_s``."""
        self._from, _ = self.sample(now_s)
        self._from_time = min(now_s, trajectory.start_s + trajectory.times[0])
        self.trajectory = trajectory

    def sample(self, now_s: float) -> Tuple[np.ndarray, np.ndarray]:
        """Return the commanded positions [rad] and velocities [rad/s] at ``now_s``."""
        tr = self.trajectory
        if tr is None:
            return self.hold.copy(), np.zeros_like(self.hold)
        t = now_s - tr.start_s
        times = tr.times
        if times[0] - STAMP_RESOLUTION_S <= t < times[0]:
            t = times[0]    # the start, as a stamp (whole nanoseconds) can say it
        if t >= times[-1]:
            self.hold = tr.positions[-1].copy()
            return tr.positions[-1].copy(), np.zeros_like(self.hold)
        if t < times[0]:
            t0 = self._from_time - tr.start_s
            span = times[0] - t0
            if span <= 1e-12:
                return tr.positions[0].copy(), np.zeros_like(self.hold)
            s = min(max((t - t0) / span, 0.0), 1.0)
            return (self._from + s * (tr.positions[0] - self._from),
                    (tr.positions[0] - self._from) / span)
        k = int(np.searchsorted(times, t, side='right')) - 1
        t0, t1 = times[k], times[k + 1]
        h = t1 - t0
        s = (t - t0) / h
        p0, p1 = tr.positions[k], tr.positions[k + 1]
        if tr.velocities is None:
            return p0 + s * (p1 - p0), (p1 - p0) / h
        m0, m1 = tr.velocities[k] * h, tr.velocities[k + 1] * h
        s2, s3 = s * s, s * s * s
        pos = ((2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0
               + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1)
        vel = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0
               + (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * m1) / h
        return pos, vel
