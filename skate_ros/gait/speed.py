"""
The speed loop: the strokes' effort (0..1) from the speed error, proportional + integral.

The effort says how hard the next stroke pushes (its splay's speed margin and its D's
size; see :meth:`~skate_ros.gait.skating.DShapeGait._phase`). The skater's forward speed
answers the effort slowly (a stroke latches it for 0.7 s; the speed then grows or decays
over several strokes), so the speed acts like an integral of the effort: an integrator
alone on the error (the loop of before) made a slow limit cycle, the effort swinging
from 0 to 1 and back over about eight strokes and the speed at a 0.2 m/s target
between 0.1 and 0.5 m/s. The proportional part damps it. The speed fed back is the
wheel odometry's, low-passed (the strokes make it swing within each stroke). The
integral does not wind up: it stops while the error holds the effort at 1, and spans [-1, 1].

The loop also brakes (:attr:`SpeedLoop.brake`). An effort of 0 is a glide, the loop's
floor; once the integral is at its own floor (-1) too and the skater is still too fast, a
glide cannot slow it (a slope down steeper than the rolling resistance: it ran away to
1.7-3.9 m/s in 5 of 50 wide worlds), and the demand below -1 is the brake (0..1), in
proportion to the speed above the target. Asked to stop, the integral goes to -1 at once,
so that the brake is full down to 1 / gain above standstill, then in proportion.

The gains follow the effort's lever (:func:`skate_ros.gait.laws.effort_lever`, set by
the gait at each stroke's start): where the effort sizes the D as well as its push, a
strong lever, the gains are the configured ones; where the least D is the full D the
effort sets only the push's margin, a lever about half as strong (near 1 m/s an effort of
1 gains some 0.02 m/s per s, one of 0.2 loses 0.03). There the proportional gain is divided
by the lever's share and the integral's rate multiplied by it: with the configured gains
the loop was underdamped at the top (at a 1.0 m/s target the speed swung 0.94-1.04 m/s
over about 9 s). Plain Python; speeds in m/s, times in s.
"""

import math

from skate_ros.gait.balance import LowPass
from skate_ros.gait.params import GaitParams


class SpeedLoop:
    """Proportional + integral effort (0..1) on a low-passed forward-speed error."""

    def __init__(self, gain: float, integral_gain: float, filter_hz: float,
                 dt: float) -> None:
        """
        Set the loop up.

        :param gain: effort per m/s of speed error (the proportional part) [1/(m/s)], at a
            lever of 1.
        :param integral_gain: the integral part's change per m/s of error per s [1/m], at a
            lever of 1.
        :param filter_hz: cut-off of the low-pass on the measured speed [Hz].
        :param dt: the period of :meth:`update` [s].
        """
        self.gain = gain
        self.integral_gain = integral_gain
        self.dt = dt
        self.filter = LowPass(filter_hz, dt)
        self.integral = 0.0
        self.effort = 1.0
        #: What the loop asks for before the effort is clipped to 0..1 (integral +
        #: proportional): above 1 it asks for more than the skater's hardest stroke, below -1
        #: for a brake (:attr:`brake`).
        self.demand = 1.0
        self.speed_mps = 0.0
        #: The effort's lever on the speed, share of the strongest (0.5..1]: the gain is
        #: divided by it, the integral's gain multiplied.
        self.lever = 1.0

    @classmethod
    def from_params(cls, params: GaitParams, dt: float) -> 'SpeedLoop':
        """
        Build the loop of the gait section's values, updated every ``dt`` [s].

        The speed is low-passed with a time constant of half the longest stroke (a cut-off
        of 1 / (pi stroke_period_s)): the odometry swings within each stroke, as the load
        passes between the skates.
        """
        return cls(params.speed_effort_gain, params.speed_effort_integral,
                   1.0 / (math.pi * params.stroke_period_s), dt)

    @property
    def brake(self) -> float:
        """Return how hard (0..1) the loop asks to brake: its demand below -1, clipped."""
        return min(max(-1.0 - self.demand, 0.0), 1.0)

    def update(self, target_mps: float, speed_mps: float) -> float:
        """
        Take one tick's measured forward speed [m/s]; return the effort (0..1).

        At a target of 0 or less (a stop) the effort is 0 and the integral at its floor, -1:
        the brake is the proportional part alone.
        """
        v = self.speed_mps = self.filter(float(speed_mps))
        error = target_mps - v
        lever = self.lever
        gain = self.gain / lever
        p = gain * error
        if target_mps <= 0.0:
            self.integral = -1.0
            self.effort = 0.0
            self.demand = self.integral + min(p, 0.0)
            return 0.0
        # Conditional integration: the integral stops while the error holds the effort at
        # 1 (too slow). It spans the effort's range either way, [-1, 1]: below the speed
        # a least-D stroke adds, the skater alternates glides and strokes, and a sawtooth
        # whose low end is the target averages above it (0.10 and 0.15 m/s asked gave
        # 0.138 and 0.177). A negative integral waits longer before a stroke, until the
        # mean error is 0 (0.097 and 0.153).
        if not (self.integral + p >= 1.0 and error > 0.0):
            rate = self.integral_gain * lever * error
            self.integral = min(max(self.integral + rate * self.dt, -1.0), 1.0)
        self.demand = self.integral + p
        self.effort = min(max(self.demand, 0.0), 1.0)
        return self.effort
