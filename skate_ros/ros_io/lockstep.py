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

from collections import deque
from typing import Deque, Dict, Iterable, List, Optional

ENGAGE_AFTER = 3    # consecutive samples answered that engage lockstep
RECENT_SAMPLES = 64     # samples kept to match late answers to


class Lockstep:
    """
    The simulator's side: may it step on, or does it wait for the controller's answer.

    A command answers the sample whose stamp it carries. Lockstep engages once a controller
    has answered ``ENGAGE_AFTER`` consecutive samples, late or not (a controller slower than
    the sample period answers each one late while the simulation runs on without it, and
    that is the controller lockstep is for); a controller that does not answer every sample
    (one publishing at its own slower rate) never engages it and never slows the
    simulation. Engaged, the simulator steps only once its last sample is answered; an
    answer that comes after the step was due makes the step due at once. No answer within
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
        # The recent samples, oldest first: [stamp, answered]; the last one is the latest.
        self.samples: Deque[List] = deque(maxlen=RECENT_SAMPLES)
        self.sample_wall = 0.0
        self.due = False

    @property
    def answered(self) -> bool:
        """Whether the latest sample has been answered."""
        return bool(self.samples) and self.samples[-1][1]

    def published(self, stamp: float, wall: float) -> None:
        """Record that the sample stamped ``stamp`` went out at ``wall``."""
        self.samples.append([stamp, False])
        self.sample_wall = wall
        self.due = False

    def answer(self, stamp: float) -> bool:
        """
        Record a command stamped ``stamp`` [s]; return True if a step is due now.

        A command answers the recent sample with its stamp; one stamped after the latest
        sample answers that. A step is due only when the latest sample is answered after
        :meth:`may_step` had to wait for it.
        """
        tol = self.tolerance_s
        index = None
        if self.samples and stamp > self.samples[-1][0] + tol:
            index = len(self.samples) - 1
        else:
            for k in range(len(self.samples) - 1, -1, -1):    # newest first
                if abs(self.samples[k][0] - stamp) <= tol:
                    index = k
                    break
        if index is None:
            return False
        sample = self.samples[index]
        if not sample[1]:
            sample[1] = True
            in_a_row = index > 0 and self.samples[index - 1][1]
            self.streak = self.streak + 1 if in_a_row and self.streak else 1
            if self.enabled and self.streak >= ENGAGE_AFTER:
                self.engaged = True
        if index != len(self.samples) - 1:
            return False
        due, self.due = self.due, False
        return due

    def may_step(self, wall: float) -> bool:
        """Return True if the simulator may step now; False marks the step due."""
        if not (self.enabled and self.engaged) or self.answered or not self.samples:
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


class PeriodGate:
    """
    At most once per ``period_s`` of sim time, on the stamps of the samples as they come.

    monitor_node samples its estimators so, on the ground-truth stamps, in place of a
    sim-time timer: the same rate, without the executor's extra wake-up a timer on /clock
    costs each sample. A stamp before the last one let through (a restarted simulator)
    starts it again. :attr:`skipped` counts the periods that brought no sample (a gap of
    two periods or more between two samples let through: a reader that fell behind).
    """

    def __init__(self, period_s: float, tolerance_s: float = 1e-6) -> None:
        """Let a stamp through at most every ``period_s`` [s] (> 0) of stamp time."""
        if not period_s > 0:
            raise ValueError(f'period must be > 0 s, got {period_s!r}')
        self.period_s = period_s
        self.tolerance_s = tolerance_s
        self.last: Optional[float] = None
        self.skipped = 0

    def due(self, stamp: float) -> bool:
        """Return True if the sample stamped ``stamp`` [s] is to be taken (and note it)."""
        last, tol = self.last, self.tolerance_s
        if last is not None and last - tol <= stamp < last + self.period_s - tol:
            return False
        if last is not None and stamp > last:
            self.skipped += max(0, int((stamp - last + tol) / self.period_s) - 1)
        self.last = stamp
        return True
