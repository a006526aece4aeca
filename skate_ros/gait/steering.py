"""
Steering: the heading the driver asked for, and which way each skate points.

The commanded heading integrates the driver's yaw rate; a skate in the air is set down
along it, ahead by the turn's lead; a skate on the floor holds its heading in the world
while the torso turns back over it. :class:`Steering` holds that state; DShapeGait adds
the bicycle rule, the push's splay and the plough to the yaws it returns (``world_yaw``).

Plain Python. Headings in odom (REP 103: counter-clockwise positive, seen from above),
unwrapped [rad]; a skate's yaw relative to the torso [rad]; times in seconds since the
strokes' clock started.
"""

import math
from typing import Dict, Mapping

from skate_ros.gait.laws import turn_factor
from skate_ros.gait.params import BalanceParams, GaitParams
from skate_ros.gait.paths import smoothstep
from skate_ros.gait.phase import GaitPhase
from skate_ros.robot.description import SIDES

SIGN = {'left': 1.0, 'right': -1.0}
#: A turn ends once a landing would be within this of the commanded heading [rad]. Not a
#: share of turn_landing_limit_rad: at half a limit of 0.55 rad a 52° turn stopped 17° short.
TURN_DONE_RAD = 0.1


class Steering:
    """The commanded heading, whether a turn is on, and each skate's yaw to the torso."""

    def __init__(self, params: GaitParams, balance: BalanceParams, dt: float) -> None:
        """Steer with ``params`` and ``balance``, ticking every ``dt`` [s]."""
        self.params = params
        self.balance = balance
        self.dt = dt
        self.reset()

    def reset(self) -> None:
        """Start again: heading 0 (odom), straight on, both skates along the torso."""
        self.heading = 0.0          # the commanded heading [rad], odom, unwrapped
        self.yaw = None             # the IMU's heading, unwrapped [rad]; None: no tick yet
        self.turning = False        # a turn asked and not yet caught up with
        self.land_rel = 0.0         # the landing skate's yaw to the torso, this tick [rad]
        self.rel_yaw = dict.fromkeys(SIDES, 0.0)    # each skate's steered yaw [rad]
        self.rel_lift = 0.0         # the pushing skate's yaw as it lifted [rad]

    def steer(self, time_s: float, imu_yaw: float, asked_radps: float, rolling_mps: float,
              target_mps: float) -> float:
        """
        Integrate the commanded heading; return the landing skate's yaw to the torso [rad].

        :param imu_yaw: the IMU attitude's heading [rad] (wrapped).
        :param asked_radps: the driver's yaw rate [rad/s] (0: straight on).
        :param rolling_mps: the speed loop's filtered forward speed [m/s].
        :param target_mps: the speed target [m/s].

        The commanded heading (odom, unwrapped) integrates the driver's yaw rate, gliding
        too (a stroke at an effort of 0: its heading had been lost, 10° of a 90° turn
        begun while the speed loop let the skater glide), held within
        ``turn_lead_limit_rad`` of the IMU's (unwrapped) heading so that it cannot wind up
        far ahead of a skater that turns slower than asked, yet a turn that ends is
        completed. A skate in the air is set down along it, plus the rate times the lead
        time (where the heading will be by the time the skate carries the skater:
        ``turn_lead_s``, or the time to roll ``turn_lead_m`` at the target speed, if
        longer; :func:`~skate_ros.gait.laws.turn_factor`), at most
        ``turn_landing_limit_rad`` round from the torso.
        The heading turns on a circle no tighter than ``turn_lead_m`` (the rate at most
        the speed loop's filtered speed over it: a tighter one would ask a landing lead of
        more than a radian); and from the start the rate is taken in only once the strokes are
        full-size, over a second ``start_ramp_s``: turned skates set down while the
        strokes grew threw the skater over (6 of 16 seeds).
        """
        if self.yaw is None:
            self.yaw = imu_yaw
        else:
            self.yaw += math.remainder(imu_yaw - self.yaw, 2 * math.pi)
        rate = asked_radps
        p, b = self.params, self.balance
        if rate and b.turn_lead_m > 0.0:
            most = max(rolling_mps, 0.0) / b.turn_lead_m
            rate = min(max(rate, -most), most)
        if rate and p.start_ramp_s > 0.0:
            rate *= smoothstep(time_s / p.start_ramp_s - 1.0)
        self.heading += rate * self.dt
        lim = b.turn_lead_limit_rad
        self.heading = min(max(self.heading, self.yaw - lim), self.yaw + lim)
        lead_s = b.turn_lead_s * turn_factor(b, target_mps)
        land = self.heading + rate * lead_s - self.yaw
        # Turning lasts from a yaw rate asked until the heading is caught up with; while it
        # does, the landings are limited and turned as below. Straight on, a skate is set
        # down along the heading whatever the error (after a sideways push, a limit of
        # 0.27 rad made one of the 0.5 N s pushes fall).
        cap = b.turn_landing_limit_rad
        if asked_radps:
            self.turning = True
        elif self.turning and abs(land) < TURN_DONE_RAD:
            self.turning = False
        self.land_rel = min(max(land, -cap), cap) if self.turning else land
        return self.land_rel

    def skate_yaws(self, ph: GaitPhase, world_yaw: Mapping[str, float], speed_mps: float,
                   target_mps: float) -> Dict[str, float]:
        """
        Return each skate's yaw relative to the torso [rad].

        :param world_yaw: what DShapeGait turns each skate by on top [rad].
        :param speed_mps: the wheel odometry's forward speed this tick [m/s].
        :param target_mps: the speed target [m/s].

        A skate in the air is set down pointing along the commanded heading (the start
        heading while no turn was asked; see :meth:`steer`); a skate on the floor
        holds its heading in the world while the torso is turned back over it, its
        relative yaw decaying at heading_gain [1/s] (turn_heading_gain while turning, by
        the turn's factor); while turning, the pushing skate is turned toward the
        stationary skate's yaw at turn_push_align_gain [1/s] instead.
        """
        b, push = self.balance, ph.pushing
        land = self.land_rel
        turning = self.turning
        limit = max(b.steer_limit_rad * 2, abs(land)) if turning else b.steer_limit_rad * 2
        if turning and SIGN[push] * land < 0.0:
            # The skate on the outside of the turn: set down along the full lead, the
            # skater fell over it to the outside.
            if b.turn_outer_shove_mps > 0.0:
                # A skate set down turned by d from the way the body moves at v must turn
                # it: a sideways shove of v·sin d at the floor, which rolls the body over
                # the outer skate with no skate beyond it to catch it. Limited to
                # turn_outer_shove_mps.
                v = max(speed_mps, b.turn_outer_shove_mps)
                most = math.asin(b.turn_outer_shove_mps / v)
                land = min(max(land, -most), most)
        # The torso turns back over its skate faster by the turn's factor (laws.turn_factor),
        # at most by half the angle a tick.
        gain = min(b.turn_heading_gain * turn_factor(b, target_mps),
                   0.5 / self.dt) if turning else b.heading_gain
        rel_yaw = self.rel_yaw
        for side in SIDES:
            if ph.in_air and side == push:
                w = smoothstep(ph.air_phase / 0.7)
                rel = (1 - w) * self.rel_lift + w * land
            elif turning and side == push and b.turn_push_align_gain > 0.0:
                # Turning, the pushing skate is turned toward the stationary one: held
                # along its old heading, it pointed 0.3-0.4 rad further out than its
                # splay after a turned landing, and ploughed (docs/turning.md).
                rel = rel_yaw[side] + b.turn_push_align_gain * self.dt * (
                    rel_yaw[ph.stationary] - rel_yaw[side])
            else:
                rel = rel_yaw[side] - gain * rel_yaw[side] * self.dt
            rel_yaw[side] = min(max(rel, -limit), limit)
        if not ph.in_air:
            self.rel_lift = rel_yaw[push]
        return {side: rel_yaw[side] + world_yaw[side] for side in SIDES}
