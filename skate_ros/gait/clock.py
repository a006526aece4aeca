"""
The gait's own clock: where in the six steps the skater is, paced stroke by stroke.

The clock runs at the configured stroke period's pace times :attr:`StrokeClock.rate`, so
that when a stroke takes a period of its own (skate_ros.gait.laws.stroke_for) the phase
carries on where it is. It does not simply follow time: it holds

* before a lift-off, while the capture point of the centre of mass is not yet inside the
  stationary skate's line by ``balance.capture_min_m`` to ``gait.stance_width_m`` (for at
  most ``balance.max_wait_s``): lifted then, the skater would fall over the stationary
  skate or past the returning one;
* in mid-push (:data:`PUSH_HOLD_PHASES` of the ground phase), while the stationary skate
  carries less than ``balance.push_hold_share`` of the load (for at most
  ``balance.push_hold_max_s`` a stroke): the body has rolled onto the pushing skate, and
  the leg's extension would shove it sideways over the stationary one with nothing to take
  the load (falls at 0.8 m/s asked). Held, the body settles back first.

Plain Python; times in seconds since the strokes' clock started.
"""

from dataclasses import replace
from typing import Optional

from skate_ros.gait.laws import StrokePlan
from skate_ros.gait.params import BalanceParams, GaitParams
from skate_ros.gait.phase import GaitPhase, phase_at

#: The share of the ground phase in which a push waits for the stationary skate's load
#: (balance.push_hold_share): not its start, where the load passes from the landed skate,
#: nor its end, where the lift-off gate takes over.
PUSH_HOLD_PHASES = (0.2, 0.9)


class StrokeClock:
    """The gait's phase clock, with its lift-off and push holds (see the module)."""

    def __init__(self, params: GaitParams, balance: BalanceParams, dt: float) -> None:
        """Clock the strokes of ``params``, held by ``balance``'s gates; ticks ``dt`` [s]."""
        self.params = params
        self.balance = balance
        self.dt = dt
        self.reset()

    def reset(self) -> None:
        """Start again at phase 0, the configured stroke, nothing held."""
        p = self.params
        self.clock = 0.0            # the phase clock [s at the configured period's pace]
        self.last_time: Optional[float] = None      # the last tick's time [s]
        self.waited = 0.0           # how long this lift-off has waited [s]
        self.holding = False        # the lift-off waits this tick
        self.push_held = 0.0        # how long this stroke's push has waited [s]
        self.push_holding = False   # the push waits this tick
        # This stroke's parameters: the configured ones with its period and ground
        # fraction; the clock's, the configured period with the stroke's ground fraction.
        self.stroke_params = p
        self.clock_params = p
        self.rate = 1.0             # the clock's pace: the configured period over this one

    def tick_period(self, time_s: float) -> float:
        """
        Return the period [s] rates are differenced over at ``time_s`` [s].

        The control period, unless the ticks came irregularly (over ROS, on a loaded
        machine): then the time since the last tick.
        """
        dt = self.dt
        gap = dt if self.last_time is None else time_s - self.last_time
        return dt if abs(gap - dt) <= 0.25 * dt else max(gap, 0.25 * dt)

    def set_stroke(self, plan: StrokePlan) -> None:
        """
        Set the period [s] and ground fraction of the stroke that starts now.

        The phase carries on where it is: the clock's pace changes, not its place in the
        stroke.
        """
        p = self.params
        if plan.period_s == p.stroke_period_s and plan.ground_fraction == p.ground_fraction:
            self.stroke_params = self.clock_params = p
            self.rate = 1.0
        else:
            self.stroke_params = replace(p, stroke_period_s=plan.period_s,
                                         ground_fraction=plan.ground_fraction)
            self.clock_params = replace(p, ground_fraction=plan.ground_fraction)
            self.rate = p.stroke_period_s / plan.period_s

    def advance(self, time_s: float, stationary_share: float,
                capture_inside_m: Optional[float]) -> GaitPhase:
        """
        Advance the clock to ``time_s`` [s] unless a hold stops it; return the phase.

        :param stationary_share: the stationary skate's share of the two skates' load at
            the last tick (0..1).
        :param capture_inside_m: the capture point's distance inside the stationary
            skate's line, toward the pushing skate [m]; None: not known yet (no hold).
        """
        p, b = self.params, self.balance
        dt = max(time_s - (self.last_time or 0.0), 0.0)
        self.last_time = time_s
        now = phase_at(self.clock_params, self.clock)
        lo, hi = PUSH_HOLD_PHASES
        self.push_holding = (not now.in_air and lo < now.ground_phase < hi
                             and stationary_share < b.push_hold_share
                             and self.push_held < b.push_hold_max_s)
        if self.push_holding:
            self.push_held += dt
            self.holding = False
            return now
        ahead = phase_at(self.clock_params, self.clock + dt * self.rate)
        lifting = ahead.in_air and not now.in_air and ahead.stroke == now.stroke
        xi = capture_inside_m
        ready = xi is None or b.capture_min_m <= xi <= p.stance_width_m
        self.holding = lifting and not ready and self.waited < b.max_wait_s
        if self.holding:
            self.waited += dt
            return now
        if ahead.stroke != now.stroke:
            self.push_held = 0.0
        if not ahead.in_air and ahead.ground_phase < 0.5:
            self.waited = 0.0
        self.clock += dt * self.rate
        return ahead
