"""
The pushing skate's 'D' and the splay that lets it push.

Seen from above, the pushing skate traces a 'D' relative to its hip: from the top-left
corner (beside the stationary skate) it is pushed out and back on the floor, slowly, along
the D's bow; then it is lifted and brought back fast along the D's straight side to where it
started, parallel to the stationary skate. Position and velocity are continuous everywhere
(the paper's wish for "a more smooth D shape"): the push eases in from rest and ends at its
fastest; a cubic Hermite segment carries that velocity into the air return, which ends at
rest beside the stationary skate, where the next stroke begins.

Offsets are in the level frame (x forward, z up), with ``out`` measured away from the body
(−y for the right skate, +y for the left).
"""

import math
from typing import NamedTuple, Optional

from skate_ros.gait.params import GaitParams


class FootOffset(NamedTuple):
    """
    Offset of the pushing skate from its place beside the stationary skate.

    ``back``, ``out``, ``up`` [m] and their rates [m/s]; ``back`` is positive backward.
    """

    back: float
    out: float
    up: float
    back_rate: float
    out_rate: float
    up_rate: float


def smoothstep(x: float) -> float:
    """Return 3x² − 2x³ on [0, 1], clamped outside: 0 → 1 with zero slope at both ends."""
    x = min(max(x, 0.0), 1.0)
    return x * x * (3.0 - 2.0 * x)


def _push_profile(tau: float) -> tuple:
    """Return e(τ) = (3τ² − τ³)/2 and de/dτ: from rest at 0 to 1 with slope 1.5 at τ = 1."""
    return 0.5 * (3.0 * tau * tau - tau ** 3), 0.5 * (6.0 * tau - 3.0 * tau * tau)


def _return_profile(sigma: float, m0: float) -> tuple:
    """Return the Hermite segment from 1 (slope m0) to 0 (slope 0) and its slope."""
    s2, s3 = sigma * sigma, sigma ** 3
    h = (2 * s3 - 3 * s2 + 1) + (s3 - 2 * s2 + sigma) * m0
    dh = (6 * s2 - 6 * sigma) + (3 * s2 - 4 * sigma + 1) * m0
    return h, dh


def d_offset(params: GaitParams, ground_phase: float, air_phase: float, in_air: bool,
             scale: float = 1.0, lift_m: Optional[float] = None) -> FootOffset:
    """
    Return the pushing skate's offset on the D at the given point of the stroke.

    :param ground_phase: 0..1 through the push on the floor.
    :param air_phase: 0..1 through the air return.
    :param scale: 0..1 shrinks the D (used to start from standing).
    :param lift_m: the lift at full scale [m] (None: ``lift_height_m``).
    """
    t_ground = params.ground_fraction * params.stroke_period_s
    t_air = (1.0 - params.ground_fraction) * params.stroke_period_s
    width = params.push_width_m * scale
    length = params.push_length_m * scale
    if not in_air:
        e, de = _push_profile(ground_phase)
        rate = de / t_ground
        return FootOffset(back=length * e, out=width * e, up=0.0,
                          back_rate=length * rate, out_rate=width * rate, up_rate=0.0)
    m0 = 1.5 * t_air / t_ground
    h, dh = _return_profile(air_phase, m0)
    rate = dh / t_air
    s = air_phase
    lift = (params.lift_height_m if lift_m is None else lift_m) * scale
    up = lift * 16.0 * s * s * (1.0 - s) ** 2
    up_rate = lift * 16.0 * (2 * s * (1 - s) ** 2 - 2 * s * s * (1 - s)) / t_air
    return FootOffset(back=length * h, out=width * h, up=up,
                      back_rate=length * rate, out_rate=width * rate, up_rate=up_rate)


def push_splay(params: GaitParams, offset: FootOffset, speed_mps: float,
               effort: float = 1.0, margin_mps: Optional[float] = None) -> float:
    """
    Return the toe-out [rad] that lets the pushing skate push at measured ``speed_mps``.

    A skate rolls only along its long axis. Pushed out at ``out_rate`` and back at
    ``back_rate`` relative to the hip, a skate turned out by β drives the body forward at
    v = back_rate + out_rate / tan β. Choosing tan β = out_rate / (v_meas + effort ·
    margin − back_rate) makes the push ask for a little more than the present speed, so
    it accelerates the skater; ``effort`` (0..1, the speed loop's) scales that margin:
    at 0 the push only keeps pace. ``margin_mps`` is the full-effort margin [m/s]
    (None: ``speed_margin_mps``). β is at most
    ``splay_max_rad``.
    """
    if offset.out_rate <= 1e-6:
        return 0.0
    margin = params.speed_margin_mps if margin_mps is None else margin_mps
    aim = max(speed_mps + margin * effort - offset.back_rate, 1e-3)
    return min(math.atan2(offset.out_rate, aim), params.splay_max_rad)
