"""
How the gait's settings follow the speed: laws with a physical meaning, no breakpoints.

Lengths are the robot's own (the D, the hip's height); the speed limits come from the
URDF (the hip roll's velocity limit, and for the lift the leg joints').

* **The stroke** (:func:`stroke_for`): a skate pushed out at u while the body rolls at v
  is toed out by about atan(u / v). Each stroke's period T and least D size s are chosen
  at its start so that, at the speed the stroke aims at, the mean outward push speed u =
  s · push_width / (ground_fraction · T) is tan(``push_splay_rad``) times that speed:
  the longest stroke (``stroke_period_s``) with the D grown in proportion to the target
  below the design speed v* = push_width / (ground_fraction · stroke_period_s ·
  tan(push_splay_rad)); the full D pushed out faster above it. The air return shortens
  with the push, but never below the shortest return the hip can make
  (:func:`shortest_air_s`: the returning foot's peak speed at most the hip roll's
  velocity limit times the hip's height); from there on the push alone shortens, and the
  ground fraction falls. The lift follows the air time (:func:`highest_lift_m`): the
  skate rises ``lift_height_m`` at most, and no higher than its leg can raise and lower
  it in the air time at the joints' velocity limits. The least D is never below
  ``effort_min_scale``. The speed a stroke aims at is the measured speed plus the speed
  loop's effort times the push's margin, as the push aims: an effort of 1 quickens the
  strokes as well as turning the skate out further.
* **The push's margin**: at full effort the push aims ``speed_margin_mps`` above the
  measured speed, at every speed (:func:`skate_ros.gait.paths.push_splay`), and the
  stroke is timed for the same speed (above). A margin that fell with the Froude number
  left the strokes unable to quicken (docs/notes.md). Neither the strokes nor the push aim
  beyond Froude 1, sqrt(g L) (1.57 m/s for the 0.25 m leg; DShapeGait): asked for more,
  the skater holds its top speed (bench/RESULTS.md, section sweep), where uncapped it fell.
* **The speed loop's lever** (:func:`effort_lever`): the effort sizes the D between the
  least D and the full one and sets the push's margin; where the least D is the full D
  only the margin is left, a lever about half as strong (measured near 1 m/s: about
  0.06 m/s² per unit of effort, twice that where the effort sizes the whole D). The
  proportional gain is divided by that share and the integral's rate multiplied by it.
* **The turn's lead** (:func:`turn_factor`): a skate set down turned carries the heading
  round as the skater rolls along it; a slower skater takes longer to roll the same way,
  so the landing's lead (and the torso's turn back over its skate) is the time to roll
  ``turn_lead_m`` at the target speed where that is longer than ``turn_lead_s``.
* **The brake** (:func:`plough_share`): gliding, both skates are toed in (a plough), as a
  skater stops. A skate turned in by b from the way the body rolls is pushed sideways by
  the floor, and a share sin b of that force acts backward: the brake. The toe-in is the
  push's design toe-out ``push_splay_rad`` mirrored, times the speed loop's brake, and it
  needs both skates loaded. A toed-in skate carrying the skater alone rolls inward from
  under the centre of mass and steers away from a lean (the bicycle rule backwards): toed
  in by each skate's partner's load, a stop fell over the loaded skate in 4 of 4 runs from
  0.5 m/s, and unequal toe-ins turned a glide 36 deg off its heading. The toe-in is
  therefore the same on both skates, scaled by the lighter skate's share of the load
  (full at an even share) tick by tick; the toe-in asked turns in at a limited rate.
  Rate-limited after that scaling, it stayed near 0 in a glide whose load rocked from
  skate to skate, and the skater ran away down the slope as without a brake.
"""

from dataclasses import replace
import math
from typing import NamedTuple

from skate_ros.gait.params import BalanceParams, GaitParams


def design_speed_mps(params: GaitParams) -> float:
    """Return the speed [m/s] from which the full D at the longest stroke is needed, v*."""
    return params.push_width_m / (params.ground_fraction * params.stroke_period_s
                                  * math.tan(params.push_splay_rad))


def return_peak_rate(params: GaitParams) -> float:
    """
    Return the air return's peak speed along the D, times the air time over its size [-].

    The return is the Hermite segment of :func:`skate_ros.gait.paths.d_offset`; its shape
    depends only on ``ground_fraction`` (about 1.57).
    """
    m0 = 1.5 * (1.0 - params.ground_fraction) / params.ground_fraction
    return max(abs((6 * s * s - 6 * s) + (3 * s * s - 4 * s + 1) * m0)
               for s in (k / 200.0 for k in range(201)))


def shortest_air_s(params: GaitParams, hip_rate_radps: float,
                   ground_fraction: float) -> float:
    """
    Return the shortest air return [s] the hip can follow, at a ground fraction.

    The returning foot travels the D's size, hypot(push_width, push_length), back at a peak
    speed of :func:`return_peak_rate` (at that ground fraction) times the mean; the hip
    roll swings it at most at ``hip_rate_radps`` (the URDF's velocity limit) times the
    hip's height above the floor.
    """
    if hip_rate_radps <= 0.0:
        return 0.0
    size = math.hypot(params.push_width_m, params.push_length_m)
    peak = return_peak_rate(replace(params, ground_fraction=ground_fraction))
    return peak * size / (hip_rate_radps * params.hip_height_m)


#: The lift's bump 16 s² (1 − s)² (paths.d_offset) at its steepest, d/ds at
#: s = (3 − √3) / 6: the foot's peak vertical speed is this times the lift over the air time.
LIFT_PEAK_RATE = 16.0 / (3.0 * math.sqrt(3.0))


def highest_lift_m(params: GaitParams, rise_mps: float) -> float:
    """
    Return the lift [m] of the air return of a stroke of ``params``.

    The air return lasts (1 − ``ground_fraction``) · ``stroke_period_s``. The lift is
    ``lift_height_m``, but no more than a foot that rises and falls at most ``rise_mps``
    [m/s] (the leg's joints at their velocity limits) can follow: the bump's peak vertical
    speed, :data:`LIFT_PEAK_RATE` times the lift over the air time, at most ``rise_mps``
    (0: no limit). Asked more, the foot lagged its target and came down at the limit:
    at 1 m/s a 20 mm lift asked 0.66 m/s of a foot that can move 0.53 m/s, and it struck
    the floor at 0.58 m/s (docs/gait.md).
    """
    if rise_mps <= 0.0:
        return params.lift_height_m
    air_s = (1.0 - params.ground_fraction) * params.stroke_period_s
    return min(params.lift_height_m, rise_mps * air_s / LIFT_PEAK_RATE)


class StrokePlan(NamedTuple):
    """One stroke's timing and least D (:func:`stroke_for`)."""

    period_s: float          # the stroke [s]
    ground_fraction: float   # share of it the pushing skate is on the floor [-]
    least: float             # the least D, share of full size [-]


def stroke_for(params: GaitParams, target_mps: float,
               hip_rate_radps: float = 0.0) -> StrokePlan:
    """
    Return a stroke's period, ground fraction and least D for a target [m/s].

    Below the design speed v* (:func:`design_speed_mps`): the longest stroke, the least D
    target / v* (at least ``effort_min_scale``). Above: the full D pushed out in
    ``ground_fraction`` · ``stroke_period_s`` · v* / target, so that its outward speed
    keeps in proportion to the target, and brought back in the air in the configured
    share of the stroke, but never faster than the hip can swing it
    (:func:`shortest_air_s`). Where the hip is the limit the ground fraction falls: the
    push goes on shortening, the return does not (0: no limit).
    """
    v_star = design_speed_mps(params)
    v = max(target_mps, 0.0)
    gf, t0 = params.ground_fraction, params.stroke_period_s
    if v <= v_star:
        return StrokePlan(t0, gf, min(max(v / v_star, params.effort_min_scale), 1.0))
    push = gf * t0 * v_star / v
    air = (1.0 - gf) * t0 * v_star / v
    if hip_rate_radps > 0.0:
        # The least air time depends a little on the ground fraction it gives (the
        # return's shape); three passes settle it to within 0.05 ms (0.05 %) up to 2 m/s.
        share = gf
        for _ in range(3):
            share = push / (push + max(air, shortest_air_s(params, hip_rate_radps, share)))
        air = push * (1.0 - share) / share
    return StrokePlan(push + air, push / (push + air), 1.0)


def effort_lever(params: GaitParams, least: float) -> float:
    """
    Return the effort's lever on the speed, share of its lever at the smallest least D.

    Half of it is the push's margin, half the D's size, that half in proportion to the
    range (1 − least) the effort sizes the D over, against (1 − ``effort_min_scale``).
    """
    span = 1.0 - params.effort_min_scale
    sized = (1.0 - least) / span if span > 0.0 else 0.0
    return 0.5 * (1.0 + min(max(sized, 0.0), 1.0))


def turn_factor(balance: BalanceParams, target_mps: float) -> float:
    """
    Return the factor (>= 1) on ``turn_lead_s`` and ``turn_heading_gain`` at a target.

    The time to roll ``turn_lead_m`` at the target speed, over ``turn_lead_s``, where it is
    longer.
    """
    if balance.turn_lead_s <= 0.0 or balance.turn_lead_m <= 0.0:
        return 1.0
    v = max(target_mps, 1e-3)
    return max(1.0, balance.turn_lead_m / (v * balance.turn_lead_s))


def plough_share(left_n: float, right_n: float) -> float:
    """
    Return the share (0..1) of the brake's toe-in that the skates' loads [N] allow.

    Twice the lighter skate's share: 1 at an even share of the load, 0.5 at 1 : 3, 0 as
    one skate unloads.
    """
    left, right = max(left_n, 0.0), max(right_n, 0.0)
    total = left + right
    return min(1.0, 2.0 * min(left, right) / total) if total > 0.0 else 0.0
