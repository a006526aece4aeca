"""
Balance from what a real robot senses: IMU attitude, joint encoders, foot contact forces.

The loops, each small (docs/balance.md explains them):

* **Tilt** (IMU): the feet's targets are planned in a level frame (z up, x along the
  torso's heading) and mapped into the torso frame through a share ``tilt_gain`` of the
  measured, low-passed roll and pitch; with the skates on the floor, the stiff legs then
  turn the torso back upright. In single support the roll is fed back the other way
  (``single_support_roll_gain``: the stance foot moves under the lean). Feedback is on
  the tilt angle, not its rate (rate feedback through Bullet's stiff position servos
  oscillates).
* **Load** (foot forces): no loop shares it; the compliant wheel contact does (where
  rigid contact put the whole weight on one skate and flipped it to the other). The
  stationary skate's measured share holds a mid-push (``push_hold_share``).
* **Lift-off gate** (encoders + IMU, in skate_ros.gait.skating): a lift-off waits until the
  centre of mass's capture point is inside the stationary skate's line.
* **Landing** (encoders + IMU): the returning skate lands where the centre of mass's
  lateral motion is heading, offset by ``capture_gain`` times its capture-point offset.
* **Steering** (IMU): the stationary skate is turned into a lateral fall (like a bicycle),
  by ``lean_steer_gain`` times (1 + v / sqrt(g L)) (v the forward speed, L the leg: the
  faster runs fell without the growth) times the lateral speed of the centre of mass over it; a
  skate in the air is set down along the commanded heading, and ``heading_gain`` [1/s] turns
  the torso back over its skate.
"""

import math
from typing import Sequence, Tuple

import numpy as np

from skate_ros.gait.params import BalanceParams


def roll_pitch_yaw(q: np.ndarray) -> Tuple[float, float, float]:
    """Return (roll, pitch, yaw) [rad] of the quaternion ``q`` = (x, y, z, w), ZYX order."""
    # Python floats: the same arithmetic as on numpy's scalars, at a fraction of the cost.
    x, y, z, w = q.tolist() if type(q) is np.ndarray else q
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


class LowPass:
    """First-order low-pass filter of a scalar or array, cut-off ``cutoff_hz``."""

    def __init__(self, cutoff_hz: float, dt: float) -> None:
        """Filter samples ``dt`` seconds apart with the cut-off ``cutoff_hz`` [Hz]."""
        self.alpha = 1.0 - math.exp(-2.0 * math.pi * cutoff_hz * dt)
        self.value = None

    def __call__(self, x):
        """Feed ``x`` (a float, or anything numpy takes) and return the filtered value."""
        if type(x) is float:
            v = self.value
            self.value = x if v is None else v + self.alpha * (x - v)
            return self.value
        x = np.asarray(x, dtype=float)
        self.value = x.copy() if self.value is None else self.value + self.alpha * (
            x - self.value)
        return self.value

    def series(self, samples: Sequence[float]) -> np.ndarray:
        """Feed the scalar ``samples`` in turn; return the filtered values, as calls would."""
        v, a = self.value, self.alpha
        out = []
        for x in np.asarray(samples, dtype=float).tolist():
            v = x if v is None else v + a * (x - v)
            out.append(v)
        self.value = v
        return np.array(out)


#: The tilt's low-pass cut-off, share of the control rate.
TILT_FILTER_SHARE = 0.1


class TiltCompensation:
    """The tilt loop: the rotation that maps level-frame targets into the torso frame."""

    def __init__(self, params: BalanceParams, dt: float) -> None:
        """
        Filter roll and pitch for a loop of period ``dt``, at a tenth of its rate.

        The cut-off takes out the tick-to-tick noise and lags the tilt by a few ticks only.
        """
        self.gain = params.tilt_gain
        self.single_gain = params.single_support_roll_gain
        self.filter = LowPass(TILT_FILTER_SHARE / dt, dt)
        self.roll = self.pitch = 0.0
        self.rows = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))

    def update(self, roll: float, pitch: float, single_support: bool = False) -> np.ndarray:
        """
        Feed the measured roll and pitch [rad]; return R (level → torso is R.T).

        Mapping the plan through the measured tilt itself (R = R_tilt) would keep any tilt;
        through none (R = I) the stiff legs bring the torso back at the servos' stiffness;
        through the opposite tilt scaled by ``tilt_gain`` they aim past upright, which adds
        restoring stiffness in double support and moves the stance foot under a lean in
        single support.

        In single support the skate is a line contact: no ankle torque moves the centre of
        pressure sideways, and the stance leg is an inverted pendulum about the skate's
        line. There the roll is fed back the other way, by ``single_support_roll_gain``:
        the stance foot is moved under the lean (the torso is bent into the fall, whose
        reaction swings the legs and the CoM back over the skate).
        """
        return np.array(self.update_rows(roll, pitch, single_support))

    def update_rows(self, roll: float, pitch: float,
                    single_support: bool = False) -> Tuple[tuple, tuple, tuple]:
        """Do :meth:`update`; return R as a tuple of rows (also kept in ``rows``)."""
        # The filter's step on the pair, in scalar maths (the same operations it does on an
        # array); its value stays the array (roll, pitch) that others read and restore.
        f = self.filter
        if f.value is None:
            r, p = float(roll), float(pitch)
        else:
            r0, p0 = f.value.tolist()
            r, p = r0 + f.alpha * (roll - r0), p0 + f.alpha * (pitch - p0)
        f.value = np.array((r, p))
        self.roll, self.pitch = r, p
        k_roll = -self.single_gain if single_support else self.gain
        # Ry(b)·Rx(a), written out.
        a, b = -k_roll * self.roll, -self.gain * self.pitch
        ca, sa, cb, sb = math.cos(a), math.sin(a), math.cos(b), math.sin(b)
        self.rows = ((cb, sb * sa, sb * ca), (0.0, ca, -sa), (-sb, cb * sa, cb * ca))
        return self.rows


def capture_offset(com_lat_speed: float, com_height: float, gravity: float) -> float:
    """Return the capture-point offset [m]: lateral CoM speed times sqrt(h / g)."""
    return com_lat_speed * math.sqrt(max(com_height, 1e-3) / gravity)
