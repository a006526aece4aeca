"""
What a run's track shows against its targets: speed error, heading change, turn, stop.

Plain functions on a run's record (ground truth, odom frame of REP 105: x along the start
heading, y to its left, z up; heading by REP 103, positive counter-clockwise seen from
above). Each takes the columns ``skate_ros.run.runner`` records (``time_s``, ``vx_mps``,
``vy_mps``, the torso quaternion ``qx``..``qw``, ``x_m``, ``y_m``) and the targets in force
at each sample (``target_speed_mps``, ``target_yaw_rate_radps``), so a run written to CSV
gives the same numbers as the run itself.

The definitions (docs/usage.md, ``skate run --json``):

- *heading*: the torso's x axis in the ground plane, unwrapped over the run.
- *forward speed*: the torso's horizontal velocity along its heading [m/s].
- ``speed_error_mps``: the mean of |forward speed − target speed| over the steady state.
  With targets that never change, the steady state is the run's last STEADY_WINDOW_S
  (its second half if shorter; none under 2 s). With targets that change, it is every
  sample at least SETTLE_S after the last change of either target (the start counts as
  one), except where the target speed is 0 (the stop is ``stopped_at_s``'s).
- ``heading_change_deg``: the heading at the last sample less the heading at the first.
- ``turn_radius_m``: for a constant, non-zero yaw-rate target, the steady window's mean
  forward speed over its mean yaw rate (its heading change over its duration); None when
  the heading changes less than MIN_TURN_DEG within the window.
- ``stopped_at_s``: once the target speed has become 0 (and stays 0 to the end), the
  first sample time from which the torso's horizontal speed stays below STOPPED_MPS to the
  end; None when the run does not end on a 0 target or is still moving at its end.
"""

import math
from typing import Dict, Mapping, Optional, Sequence, Union

import numpy as np

from skate_ros.drive.schedule import DriveSchedule, Pose

STEADY_WINDOW_S = 10.0     # constant targets: the steady state is the run's last 10 s
SETTLE_S = 3.0             # changing targets: samples this long after a change are steady
MIN_TURN_DEG = 20.0        # turn_radius_m needs at least this heading change
STOPPED_MPS = 0.05         # below this horizontal speed [m/s] the skater has stopped

#: The columns the functions below read.
TRACK_COLUMNS = ('time_s', 'x_m', 'y_m', 'qx', 'qy', 'qz', 'qw', 'vx_mps', 'vy_mps',
                 'target_speed_mps', 'target_yaw_rate_radps')

Record = Union[Mapping[str, Sequence[float]], object]


def torso_heading(qx: np.ndarray, qy: np.ndarray, qz: np.ndarray,
                  qw: np.ndarray) -> np.ndarray:
    """Return the torso's heading [rad], unwrapped, from its quaternions (x, y, z, w)."""
    qx, qy, qz, qw = (np.asarray(q, dtype=float) for q in (qx, qy, qz, qw))
    yaw = np.arctan2(2.0 * (qx * qy + qz * qw), 1.0 - 2.0 * (qy * qy + qz * qz))
    return np.unwrap(yaw)


def forward_speed(vx: np.ndarray, vy: np.ndarray, heading: np.ndarray) -> np.ndarray:
    """Return the horizontal velocity (vx, vy) [m/s, odom] along the heading [rad]."""
    return np.asarray(vx) * np.cos(heading) + np.asarray(vy) * np.sin(heading)


def steady_window(time_s: np.ndarray) -> Optional[np.ndarray]:
    """
    Return the mask of a constant-target run's steady state, or None under 2 s.

    The samples of the run's last STEADY_WINDOW_S, or of its second half if it is shorter.
    """
    t = np.asarray(time_s, dtype=float)
    if t.size < 2 or t[-1] < 2.0:
        return None
    return t >= t[-1] - min(STEADY_WINDOW_S, t[-1] / 2.0)


def _constant(target_speed: np.ndarray, target_yaw: np.ndarray) -> bool:
    return bool(np.all(target_speed == target_speed[0]) and np.all(target_yaw == target_yaw[0]))


def settled(time_s: np.ndarray, target_speed: np.ndarray,
            target_yaw: np.ndarray) -> np.ndarray:
    """
    Return the mask of samples at least SETTLE_S after the last target change, target > 0.

    A change is a sample whose speed or yaw-rate target differs from the one before; the
    first sample counts as one (the skater starts from rest).
    """
    t = np.asarray(time_s, dtype=float)
    v, w = np.asarray(target_speed), np.asarray(target_yaw)
    change = np.r_[True, (np.diff(v) != 0) | (np.diff(w) != 0)]
    since = t - np.maximum.accumulate(np.where(change, t, -np.inf))
    return (since >= SETTLE_S - 1e-9) & (v > 0)


def speed_error_mps(time_s: np.ndarray, speed: np.ndarray, target_speed: np.ndarray,
                    target_yaw: np.ndarray) -> Optional[float]:
    """
    Return the steady-state mean |speed − target speed| [m/s] (the module's definition).

    :param speed: the forward speed at each sample [m/s]; :param target_speed: the
        speed target in force at each sample [m/s]; :param target_yaw: the yaw-rate
        target [rad/s]. None when there is no steady state.
    """
    t, v = np.asarray(time_s, dtype=float), np.asarray(speed, dtype=float)
    vt, wt = np.asarray(target_speed, dtype=float), np.asarray(target_yaw, dtype=float)
    if t.size == 0:
        return None
    keep = steady_window(t) if _constant(vt, wt) else settled(t, vt, wt)
    if keep is None or not keep.any():
        return None
    return float(np.mean(np.abs(v[keep] - vt[keep])))


def heading_change_deg(heading: np.ndarray) -> Optional[float]:
    """Return the unwrapped heading's change from the first sample to the last [deg]."""
    h = np.asarray(heading, dtype=float)
    return float(math.degrees(h[-1] - h[0])) if h.size else None


def turn_radius_m(time_s: np.ndarray, speed: np.ndarray, heading: np.ndarray,
                  target_speed: np.ndarray, target_yaw: np.ndarray) -> Optional[float]:
    """
    Return a constant turn's radius [m]: mean forward speed / mean yaw rate, steady state.

    Over :func:`steady_window`: the mean of ``speed`` [m/s] over the heading change
    [rad] per second. None unless the targets are constant with a non-zero yaw rate, the
    run is 2 s or longer and the heading turns at least MIN_TURN_DEG within the window.
    """
    t = np.asarray(time_s, dtype=float)
    vt, wt = np.asarray(target_speed, dtype=float), np.asarray(target_yaw, dtype=float)
    if t.size == 0 or not _constant(vt, wt) or wt[0] == 0.0:
        return None
    keep = steady_window(t)
    if keep is None:
        return None
    k = int(np.argmax(keep))
    h = np.asarray(heading, dtype=float)
    turned = h[-1] - h[k]
    if abs(math.degrees(turned)) < MIN_TURN_DEG or t[-1] <= t[k]:
        return None
    rate = turned / (t[-1] - t[k])
    return float(abs(np.mean(np.asarray(speed, dtype=float)[keep]) / rate))


def stopped_at_s(time_s: np.ndarray, horizontal_speed: np.ndarray,
                 target_speed: np.ndarray) -> Optional[float]:
    """
    Return when the skater had stopped [s]: from then on below STOPPED_MPS to the end.

    Counted from the sample at which the speed target became 0 for the rest of the run
    (time 0 if it was 0 throughout). None when the last target is not 0, or when the
    torso's horizontal speed [m/s] is STOPPED_MPS or more at the last sample.
    """
    t = np.asarray(time_s, dtype=float)
    vt = np.asarray(target_speed, dtype=float)
    speed = np.asarray(horizontal_speed, dtype=float)
    if t.size == 0 or vt[-1] != 0.0:
        return None
    asked = np.flatnonzero(vt != 0.0)
    k0 = int(asked[-1]) + 1 if asked.size else 0
    moving = np.flatnonzero(speed[k0:] >= STOPPED_MPS)
    if moving.size == 0:
        return float(t[k0])
    k = k0 + int(moving[-1]) + 1
    return float(t[k]) if k < t.size else None


def end_error_m(x_m: float, y_m: float, end: Pose) -> float:
    """Return the distance [m] in the ground plane from (x_m, y_m) to ``end``."""
    return float(math.hypot(x_m - end.x_m, y_m - end.y_m))


def _column(record: Record, name: str) -> np.ndarray:
    """Return one column of a RunRecord (its ``array``) or of a mapping, as floats."""
    if hasattr(record, 'array'):
        return record.array(name)
    return np.asarray(record[name], dtype=float)


def drive_summary(record: Record, schedule: Optional[DriveSchedule] = None
                  ) -> Dict[str, Optional[float]]:
    """
    Return ``speed_error_mps``, ``heading_change_deg``, ``turn_radius_m``, ``stopped_at_s``.

    And ``end_error_m``: with a ``schedule``, the distance [m] from the torso's last
    sampled position to where the schedule's targets put it at that time, starting from
    the first sample's position and heading (the run's time 0); else None.

    :param record: a RunRecord, or a mapping with :data:`TRACK_COLUMNS` (a run's CSV
        read back).
    """
    c = {name: _column(record, name) for name in TRACK_COLUMNS}
    t = c['time_s']
    empty = dict.fromkeys(('speed_error_mps', 'heading_change_deg', 'turn_radius_m',
                           'stopped_at_s', 'end_error_m'))
    if t.size == 0:
        return empty
    heading = torso_heading(c['qx'], c['qy'], c['qz'], c['qw'])
    speed = forward_speed(c['vx_mps'], c['vy_mps'], heading)
    vt, wt = c['target_speed_mps'], c['target_yaw_rate_radps']
    end = None
    if schedule is not None:
        start = Pose(float(c['x_m'][0]), float(c['y_m'][0]), float(heading[0]))
        end = end_error_m(float(c['x_m'][-1]), float(c['y_m'][-1]),
                          schedule.pose_at(float(t[-1]), start))
    return {
        'speed_error_mps': speed_error_mps(t, speed, vt, wt),
        'heading_change_deg': heading_change_deg(heading),
        'turn_radius_m': turn_radius_m(t, speed, heading, vt, wt),
        'stopped_at_s': stopped_at_s(t, np.hypot(c['vx_mps'], c['vy_mps']), vt),
        'end_error_m': end,
    }
