"""
How the gait's settings follow the speed: laws with a physical meaning, no breakpoints.

Speeds enter Froude-scaled where the law is about the body (``v^2 / (g L)``, L the leg
length), so that a resized skater keeps its tuning; lengths are the robot's own.

* **The stroke** (:func:`stroke_for`): a skate pushed out at u while the body rolls at v
  is toed out by about atan(u / v). Each stroke's period T and least D size s are chosen
  at its start so that, at the target speed, the mean outward push speed
  u = s · push_width / (ground_fraction · T) is tan(``push_splay_rad``) times the target:
  the longest stroke (``stroke_period_s``) with the D grown in proportion to the target
  below the design speed v* = push_width / (ground_fraction · stroke_period_s ·
  tan(push_splay_rad)); the full D in shorter strokes above it, down to the shortest
  stroke whose air return the hip can make (:func:`shortest_stroke_s`: the returning
  foot's peak speed at most the hip roll's velocity limit times the hip's height). The
  least D is never below ``effort_min_scale``.
* **The push's margin** (:func:`push_margin`): the push aims ``speed_margin_mps`` above the
  measured speed at rest, falling in proportion to (1 − Fr): near the top speed a smaller
  margin turns the skate out further, so more of its sideways force drives the skater.
* **The speed loop's lever** (:func:`effort_lever`): the effort sizes the D between the
  least D and the full one and sets the push's margin; where the least D is the full D
  only the margin is left, a lever about half as strong (measured near 1 m/s: about
  0.06 m/s² per unit of effort, twice that where the effort sizes the whole D). The
  proportional gain is divided by that share and the integral's rate multiplied by it.
* **The turn's lead** (:func:`turn_factor`): a skate set down turned carries the heading
  round as the skater rolls along it; a slower skater takes longer to roll the same way,
  so the landing's lead (and the torso's turn back over its skate) is the time to roll
  ``turn_lead_m`` at the target speed where that is longer than ``turn_lead_s``.
"""

import math
from typing import Tuple

from skate_ros.gait.params import BalanceParams, GaitParams


def froude(speed_mps: float, gravity_mps2: float, leg_m: float) -> float:
    """Return the Froude number v^2 / (g L) of a speed [m/s] (0 for a negative speed)."""
    v = max(speed_mps, 0.0)
    return v * v / (gravity_mps2 * leg_m)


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


def shortest_stroke_s(params: GaitParams, hip_rate_radps: float) -> float:
    """
    Return the shortest stroke [s] whose air return the hip can follow.

    The returning foot travels the D's size, hypot(push_width, push_length), back in
    (1 − ground_fraction) · T, at a peak speed of :func:`return_peak_rate` times the mean;
    the hip roll swings it at most at ``hip_rate_radps`` (the URDF's velocity limit) times
    the hip's height above the floor.
    """
    if hip_rate_radps <= 0.0:
        return 0.0
    size = math.hypot(params.push_width_m, params.push_length_m)
    return (return_peak_rate(params) * size
            / ((1.0 - params.ground_fraction) * hip_rate_radps * params.hip_height_m))


def stroke_for(params: GaitParams, target_mps: float,
               shortest_s: float = 0.0) -> Tuple[float, float]:
    """
    Return a stroke's period [s] and least D (share of full size) for a target [m/s].

    Below the design speed v* (:func:`design_speed_mps`): the longest stroke, the least D
    target / v* (at least ``effort_min_scale``); above: the full D, the period
    ``stroke_period_s`` · v* / target, but not below ``shortest_s``
    (:func:`shortest_stroke_s`).
    """
    v_star = design_speed_mps(params)
    v = max(target_mps, 0.0)
    if v <= v_star:
        return params.stroke_period_s, min(max(v / v_star, params.effort_min_scale), 1.0)
    period = params.stroke_period_s * v_star / v
    return min(max(period, shortest_s), params.stroke_period_s), 1.0


def push_margin(params: GaitParams, speed_mps: float, gravity_mps2: float,
                leg_m: float) -> float:
    """Return the speed [m/s] a full-effort push aims above ``speed_mps``: m0 · (1 − Fr)."""
    return params.speed_margin_mps * max(1.0 - froude(speed_mps, gravity_mps2, leg_m), 0.0)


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
