"""
Where the six-step cycle is: step 1-6 and the phase within the stroke.

A cycle is two strokes. In the first (steps 1-3) the right skate pushes and the left is
stationary; in the second (steps 4-6) the left pushes. Within a stroke of period T, the
pushing skate is on the floor for ``ground_fraction``·T (steps 1 and 2, half each: pushed
out, then pushing in the triangle pose) and in the air for the rest (step 3: lifted and
brought back fast beside the stationary skate).
"""

import math
from typing import NamedTuple

from skate_ros.gait.params import GaitParams


class GaitPhase(NamedTuple):
    """The gait's state at one instant."""

    time_s: float
    stroke: int            # strokes since the start, 0-based
    step: int              # 1..6
    phase: float           # 0..1 within the stroke
    pushing: str           # 'right' or 'left'
    stationary: str        # the other side
    in_air: bool           # the pushing skate's planned state
    ground_phase: float    # 0..1 through the push (1 during the air return)
    air_phase: float       # 0..1 through the air return (0 during the push)


def phase_at(params: GaitParams, time_s: float) -> GaitPhase:
    """Return the gait phase at ``time_s`` [s] since the gait started."""
    if not math.isfinite(time_s) or time_s < 0:
        raise ValueError(f'time_s must be finite and >= 0, got {time_s!r}')
    period = params.stroke_period_s
    stroke = int(time_s // period)
    phase = time_s / period - stroke
    pushing = 'right' if stroke % 2 == 0 else 'left'
    fg = params.ground_fraction
    if phase < fg:
        local = 1 if phase < fg / 2 else 2
        ground, air, in_air = phase / fg, 0.0, False
    else:
        local = 3
        ground, air, in_air = 1.0, (phase - fg) / (1.0 - fg), True
    step = local if pushing == 'right' else local + 3
    return GaitPhase(time_s=time_s, stroke=stroke, step=step, phase=phase, pushing=pushing,
                     stationary='left' if pushing == 'right' else 'right', in_air=in_air,
                     ground_phase=ground, air_phase=air)
