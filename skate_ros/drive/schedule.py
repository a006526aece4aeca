"""
Driving targets over time: a forward speed and a yaw rate per segment, and where they lead.

A :class:`DriveSchedule` is segments one after another from time 0, each a duration [s],
a forward speed [m/s] and a yaw rate [rad/s] (REP 103: positive turns left, counter-
clockwise seen from above); the last segment holds to the end of any run. ``skate run``
applies the segment in force at each control tick (``--speed``/``--yaw-rate``: one
segment; ``--scenario course``: skate_ros.drive.course).

Where the targets lead is the unicycle they command, integrated exactly (an arc per
segment) from a start pose in ``odom`` (x forward at the start, y left). That path changes
speed and yaw rate at once at each segment change, which the skater cannot: it is where
the targets put it, not where it can be.
"""

from bisect import bisect_right
import math
from typing import NamedTuple, Sequence, Tuple

import numpy as np

#: Times [s] closer than this to a segment change count as after it (sim time is a sum of
#: physics steps, so 12 s may come out as 11.999999999999998).
TIME_TOLERANCE_S = 1e-9


class Segment(NamedTuple):
    """A stretch of constant targets: duration [s], forward speed [m/s], yaw rate [rad/s]."""

    duration_s: float
    speed_mps: float
    yaw_rate_radps: float


class Pose(NamedTuple):
    """A planar pose in odom: x, y [m] and heading [rad] (REP 103, 0 along +x)."""

    x_m: float
    y_m: float
    yaw_rad: float


def advance(pose: Pose, speed_mps: float, yaw_rate_radps: float, seconds: float) -> Pose:
    """
    Return ``pose`` moved for ``seconds`` at a constant speed and yaw rate (a unicycle).

    Exact: a straight line at yaw rate 0, else an arc of radius speed / yaw rate about a
    centre to the left (yaw rate > 0) or to the right.
    """
    x, y, yaw = pose
    turn = yaw_rate_radps * seconds
    if abs(turn) < 1e-12:
        return Pose(x + speed_mps * seconds * math.cos(yaw),
                    y + speed_mps * seconds * math.sin(yaw), yaw)
    r = speed_mps / yaw_rate_radps
    return Pose(x + r * (math.sin(yaw + turn) - math.sin(yaw)),
                y - r * (math.cos(yaw + turn) - math.cos(yaw)), yaw + turn)


class DriveSchedule:
    """Segments of targets from time 0; the last one holds for as long as a run goes on."""

    def __init__(self, segments: Sequence[Segment]) -> None:
        """
        Check and keep ``segments`` (``Segment`` or (duration, speed, yaw rate) triples).

        :raises ValueError: naming the segment and the value: no segments, a duration
            that is not > 0 (the last may be infinite), a speed or yaw rate that is not
            finite, or a speed below 0 (the skater does not skate backwards).
        """
        segs = tuple(Segment(*map(float, s)) for s in segments)
        if not segs:
            raise ValueError('a drive schedule needs at least one segment')
        for k, s in enumerate(segs):
            last = k == len(segs) - 1
            if not (s.duration_s > 0 and (math.isfinite(s.duration_s) or last)):
                raise ValueError(f'segment {k}: duration must be > 0 s (finite but for the '
                                 f'last), got {s.duration_s!r}')
            if not (math.isfinite(s.speed_mps) and s.speed_mps >= 0.0):
                raise ValueError(f'segment {k}: speed must be finite and >= 0 m/s, got '
                                 f'{s.speed_mps!r}')
            if not math.isfinite(s.yaw_rate_radps):
                raise ValueError(f'segment {k}: yaw rate must be finite, got '
                                 f'{s.yaw_rate_radps!r}')
        self.segments: Tuple[Segment, ...] = segs
        starts = [0.0]
        for s in segs[:-1]:
            starts.append(starts[-1] + s.duration_s)
        #: The start time [s] of each segment.
        self.starts: Tuple[float, ...] = tuple(starts)

    @classmethod
    def constant(cls, speed_mps: float, yaw_rate_radps: float = 0.0) -> 'DriveSchedule':
        """Return one segment that holds ``speed_mps`` and ``yaw_rate_radps`` for ever."""
        return cls([Segment(math.inf, speed_mps, yaw_rate_radps)])

    @property
    def is_constant(self) -> bool:
        """Return True when the targets never change."""
        first = self.segments[0][1:]
        return all(s[1:] == first for s in self.segments)

    @property
    def last_change_s(self) -> float:
        """Return the start [s] of the last segment, from which its targets hold."""
        return self.starts[-1]

    def index_at(self, time_s: float) -> int:
        """Return the index of the segment in force at ``time_s`` [s] (0 before time 0)."""
        return max(0, bisect_right(self.starts, time_s + TIME_TOLERANCE_S) - 1)

    def bounds(self, index: int) -> Tuple[float, float]:
        """Return the start and end [s] of segment ``index`` (the last ends at infinity)."""
        end = self.starts[index + 1] if index + 1 < len(self.starts) else math.inf
        return self.starts[index], end

    def target_at(self, time_s: float) -> Segment:
        """Return the segment in force at ``time_s`` [s]."""
        return self.segments[self.index_at(time_s)]

    def targets(self, times_s: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
        """Return the speed [m/s] and yaw rate [rad/s] targets in force at each time [s]."""
        k = np.searchsorted(np.asarray(self.starts), np.asarray(times_s, dtype=float)
                            + TIME_TOLERANCE_S, side='right') - 1
        k = np.clip(k, 0, len(self.segments) - 1)
        speed = np.array([s.speed_mps for s in self.segments])
        yaw = np.array([s.yaw_rate_radps for s in self.segments])
        return speed[k], yaw[k]

    def change_times(self) -> Tuple[float, ...]:
        """Return the times [s] at which a target changes (segment starts after the first)."""
        segs = self.segments
        return tuple(t for k, t in enumerate(self.starts)
                     if k > 0 and segs[k][1:] != segs[k - 1][1:])

    def pose_at(self, time_s: float, start: Pose = Pose(0.0, 0.0, 0.0)) -> Pose:
        """Return where the targets put a unicycle at ``time_s`` [s] that left ``start``."""
        pose = start
        for k, s in enumerate(self.segments):
            t0, t1 = self.bounds(k)
            if time_s <= t0:
                break
            pose = advance(pose, s.speed_mps, s.yaw_rate_radps, min(time_s, t1) - t0)
        return pose


def expected_path(times_s: np.ndarray, speed_mps: np.ndarray, yaw_rate_radps: np.ndarray,
                  start: Pose = Pose(0.0, 0.0, 0.0)) -> np.ndarray:
    """
    Return where sampled targets put a unicycle: an n×3 array of x, y [m], heading [rad].

    The targets of each sample (the ones in force at its time, as a run's record holds
    them) are held exactly until the next sample's time; row 0 is ``start``. For a
    schedule sampled at the control rate this is :meth:`DriveSchedule.pose_at` exactly
    where its changes fall on samples; else each change is held to the next sample, as
    the gait, given the targets at its control ticks, is held to them too.
    """
    t = np.asarray(times_s, dtype=float)
    v = np.asarray(speed_mps, dtype=float)
    w = np.asarray(yaw_rate_radps, dtype=float)
    out = np.empty((t.size, 3))
    if t.size == 0:
        return out
    dt = np.diff(t)
    yaw = start.yaw_rad + np.r_[0.0, np.cumsum(w[:-1] * dt)]
    turn = w[:-1] * dt
    straight = np.abs(turn) < 1e-12
    safe = np.where(straight, 1.0, w[:-1])
    # Each step: a chord along the mean heading of the arc, of length 2r·sin(turn/2).
    chord = np.where(straight, v[:-1] * dt, 2.0 * v[:-1] / safe * np.sin(turn / 2.0))
    mid = yaw[:-1] + turn / 2.0
    out[:, 0] = start.x_m + np.r_[0.0, np.cumsum(chord * np.cos(mid))]
    out[:, 1] = start.y_m + np.r_[0.0, np.cumsum(chord * np.sin(mid))]
    out[:, 2] = yaw
    return out
