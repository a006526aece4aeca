"""
Lockstep between the simulator and a controller that answers each sensor sample.

Over ROS the gait closes its loop through messages: sim_node publishes a sensor sample
stamped T, gait_node computes its command from it and publishes a trajectory stamped T.
On a wall-clock timer alone the simulation would step on whether or not that answer has
come, so the command would act 0, 1 or 2 sample periods late depending on the machine's
load (in-process runs showed that a steady 2-period delay makes the gait fall). In
lockstep the simulator waits for the answer to its last sample before it steps on, so the
loop over ROS has the in-process run's timing whatever the load.

Plain Python (no rclpy): sim_node drives a :class:`Lockstep`, gait_node a
:class:`SampleSync`. Times: ``stamp`` is sim time [s], ``wall`` a monotonic wall clock [s].
"""

from typing import Dict, Iterable, Optional

ENGAGE_AFTER = 3    # answers in a row, each before the next sample, that engage lockstep


class Lockstep:
    """
    The simulator's side: may it step on, or does it wait for the controller's answer.

    Lockstep engages once a controller has answered ``ENGAGE_AFTER`` samples in a row, each
    before the next sample went out: a controller that does not answer every sample (one
    publishing at its own slower rate) never engages it and never slows the simulation.
    Engaged, the simulator steps only once its last sample is answered; an answer that
    comes after the step was due makes the step due at once. No answer within
    ``timeout_s`` of wall time disengages it (counted in :attr:`timeouts`) until a
    controller answers in a row again: a controller that stops never stalls the simulation
    for more than one timeout.
    """

    def __init__(self, enabled: bool = True, timeout_s: float = 0.25,
                 tolerance_s: float = 1e-6) -> None:
        """Set it up: ``timeout_s`` [s wall] > 0; ``tolerance_s`` [s] for comparing stamps."""
        if not timeout_s > 0:
            raise ValueError(f'lockstep timeout must be > 0 s, got {timeout_s!r}')
        self.enabled = enabled
        self.timeout_s = timeout_s
        self.tolerance_s = tolerance_s
        self.timeouts = 0
        self.streak = 0
        self.engaged = False
        self.sample_stamp: Optional[float] = None
        self.sample_wall = 0.0
        self.answered = False
        self.due = False

    def published(self, stamp: float, wall: float) -> None:
        """Record that the sample stamped ``stamp`` went out at ``wall``."""
        if self.sample_stamp is not None and not self.answered:
            self.streak = 0
        self.sample_stamp, self.sample_wall = stamp, wall
        self.answered = False
        self.due = False

    def answer(self, stamp: float) -> bool:
        """
        Record a command stamped ``stamp`` [s]; return True if a step is due now.

        A command stamped at or after the last sample answers it; an older one (a late
        answer to an earlier sample) does not.
        """
        if self.sample_stamp is None or stamp < self.sample_stamp - self.tolerance_s:
            return False
        if not self.answered:
            self.answered = True
            self.streak += 1
            if self.enabled and self.streak >= ENGAGE_AFTER:
                self.engaged = True
        due, self.due = self.due, False
        return due

    def may_step(self, wall: float) -> bool:
        """Return True if the simulator may step now; False marks the step due."""
        if not (self.enabled and self.engaged) or self.answered or self.sample_stamp is None:
            return True
        if wall - self.sample_wall > self.timeout_s:
            self.timeouts += 1
            self.engaged = False
            self.streak = 0
            return True
        self.due = True
        return False

    def disengage(self) -> None:
        """Stop waiting until a controller answers in a row again (a reset, a new setting)."""
        self.engaged = False
        self.streak = 0
        self.due = False


class SampleSync:
    """
    The controller's side: a complete sensor sample is one stamp on every source.

    The simulator stamps all of one sample's messages alike; they arrive on separate topics
    in any order. :meth:`update` tells, once every source has reported a new stamp, whether
    to compute a new command (at most once per ``min_period_s`` of sim time, the
    controller's own rate) or to answer with the last one held.
    """

    def __init__(self, sources: Iterable[str], min_period_s: float,
                 tolerance_s: float = 1e-6) -> None:
        """Wait for ``sources``; compute at most every ``min_period_s`` [s] of sim time."""
        self.stamps: Dict[str, Optional[float]] = dict.fromkeys(sources)
        if not self.stamps:
            raise ValueError('SampleSync needs at least one source')
        self.min_period_s = min_period_s
        self.tolerance_s = tolerance_s
        self.handled: Optional[float] = None
        self.computed: Optional[float] = None

    def update(self, source: str, stamp: float) -> Optional[bool]:
        """
        Record ``source`` at ``stamp`` [s]; say what the sample it completes asks for.

        Returns None while the sample is incomplete (or was handled already: a paused
        simulator sends its last sample again), True to compute a new command, False to
        answer with the last command (less than ``min_period_s`` since it was computed).
        """
        if source not in self.stamps:
            raise KeyError(f'unknown sensor source {source!r}; expected one of '
                           f'{sorted(self.stamps)}')
        self.stamps[source] = stamp
        tol = self.tolerance_s
        if any(s is None or abs(s - stamp) > tol for s in self.stamps.values()):
            return None
        if self.handled is not None and abs(stamp - self.handled) <= tol:
            return None
        self.handled = stamp
        if (self.computed is not None and self.computed - tol <= stamp
                and stamp - self.computed < self.min_period_s - tol):
            return False
        self.computed = stamp
        return True
