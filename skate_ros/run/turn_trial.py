"""
A turn trial: skate from rest, ask for a yaw rate from a given time, time the turn by 90°.

The bench of turning (bench/bench_turn.py) and the tests of it run the same trial. The
heading is the torso's true yaw (ground truth, odom frame), unwrapped; REP 103: a positive
rate turns left.
"""

from dataclasses import dataclass
import math
from typing import Optional

from skate_ros.run.runner import RunOptions, SkateRun


@dataclass(frozen=True)
class TurnTrial:
    """
    What a turn trial gave.

    ``fell_at`` [s] (None: no fall); ``t90`` [s] from the request to the heading having
    turned by 90° (None: not reached); ``turned`` [rad] the heading change from the
    request to the end; ``turn_s`` [s] the time from the request to the end.
    """

    fell_at: Optional[float]
    t90: Optional[float]
    turned: float
    turn_s: float


def turn_trial(seed: int, speed_mps: float, rate_radps: float, turn_at_s: float,
               duration_s: float) -> TurnTrial:
    """Skate seed ``seed`` at ``speed_mps``; from ``turn_at_s`` ask for ``rate_radps``."""
    run = SkateRun(RunOptions(duration_s=duration_s, seed=seed, target_speed_mps=speed_mps))
    try:
        run.start()
        heading, prev = 0.0, 0.0
        at_turn: Optional[float] = None
        t90: Optional[float] = None
        while True:
            t = run.world.time_s
            run.gait.target_yaw_rate_radps = rate_radps if t >= turn_at_s else 0.0
            going = run.tick()
            yaw = run.world.torso_state().yaw_rad
            heading += math.remainder(yaw - prev, 2 * math.pi)
            prev = yaw
            if t >= turn_at_s and at_turn is None:
                at_turn = heading
            if at_turn is not None and t90 is None and abs(heading - at_turn) >= math.pi / 2:
                t90 = t - turn_at_s
            if not going:
                break
        return TurnTrial(fell_at=run.fell_at, t90=t90, turned=heading - (at_turn or 0.0),
                         turn_s=run.world.time_s - turn_at_s)
    finally:
        run.close()
