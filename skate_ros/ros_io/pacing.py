"""
When sim_node steps and what it publishes, paced to the wall clock.

The controller's sample (/skate/sensor_sample, answered on /joint_trajectory) goes out every
``sample_steps`` physics steps, the standard topics (/joint_states, /imu/data, /odom, the
wrenches, /tf, the ground truth) every ``state_steps``. :class:`PublishPlan` steps the
world in chunks of their greatest common divisor, so every instant either falls due at is
the end of a chunk, and says after each chunk which of the two is due. :class:`Pacer`
gives each chunk its wall-clock deadline, one chunk period after the last; a chunk that
comes late (the controller's answer was slow, another job had the core) is made up at
once, so the simulation keeps ``real_time_factor`` on average, not only while every chunk
is on time; a lag beyond ``max_lag_s`` is given up rather than made up in a burst.

A chunk may be stepped up to ``lead_s`` before its deadline and what it publishes held in
an :class:`Outbox` until the deadline comes: the world works ahead (up to the next sample,
whose answer it needs) while the controller computes, and the standard topics and /clock
still go out on the wall clock's grid, whatever the answer took (with lockstep at 500 Hz
in one process, publishing each chunk as it was stepped, the period of /joint_states
jittered by 1.2-1.8 ms: a chunk after a sample waited for its answer).

Plain Python (no rclpy): sim_node drives both. Times: ``wall`` is a monotonic wall clock
[s].
"""

from collections import deque
import math
from typing import Any, Deque, Iterator, Optional, Tuple


def steps_per(physics_rate_hz: float, rate_hz: float) -> int:
    """Return the whole number of physics steps nearest one period of ``rate_hz`` (>= 1)."""
    if not (rate_hz > 0 and physics_rate_hz > 0):
        raise ValueError(f'rates must be > 0 Hz, got {rate_hz!r} of {physics_rate_hz!r}')
    return max(1, int(round(physics_rate_hz / rate_hz)))


class PublishPlan:
    """
    Which ends of the physics chunks are samples, which publish the standard topics.

    ``steps`` counts the physics steps since the plan's origin, an instant that published
    a sample (the start, a reset, a pause's last sample); a chunk is ``chunk_steps``
    physics steps, the greatest common divisor of the two periods.
    """

    def __init__(self, sample_steps: int, state_steps: int) -> None:
        """Sample every ``sample_steps`` physics steps, state every ``state_steps`` (>= 1)."""
        for name, value in (('sample_steps', sample_steps), ('state_steps', state_steps)):
            if int(value) != value or value < 1:
                raise ValueError(f'{name} must be a whole number >= 1, got {value!r}')
        self.sample_steps = int(sample_steps)
        self.state_steps = int(state_steps)
        self.chunk_steps = math.gcd(self.sample_steps, self.state_steps)
        self.cycle = self.sample_steps * self.state_steps // self.chunk_steps
        self.steps = 0

    @property
    def at_sample(self) -> bool:
        """Whether the last chunk ended on a sample (the next one needs its answer)."""
        return self.steps % self.sample_steps == 0

    def restart(self) -> None:
        """Make now the plan's origin: a sample has just been published."""
        self.steps = 0

    def advance(self) -> Tuple[bool, bool]:
        """Count one chunk stepped; return (sample due, standard topics due) at its end."""
        self.steps = (self.steps + self.chunk_steps) % self.cycle
        return self.steps % self.sample_steps == 0, self.steps % self.state_steps == 0


class Pacer:
    """
    Wall-clock deadlines one ``period_s`` apart, a late one made up at once.

    :meth:`start` anchors the first deadline; :meth:`due` says whether the next chunk may
    be stepped: its deadline (:attr:`next`) is at most ``lead_s`` away (within
    ``tolerance_s``); :meth:`done` moves it one period on. While
    the deadlines lag the wall clock by more than ``max_lag_s`` the lag is given up
    (counted in :attr:`given_up_s`): the simulation then runs slower than asked, which is
    what it can.
    """

    def __init__(self, period_s: float, max_lag_s: float = 0.1,
                 tolerance_s: float = 2e-5, lead_s: float = 0.0) -> None:
        """
        Deadlines every ``period_s`` [s] (> 0); make up lags up to ``max_lag_s`` [s].

        :param lead_s: how long before its deadline a chunk may be stepped [s] (>= 0).
        """
        if not period_s > 0:
            raise ValueError(f'the pacing period must be > 0 s, got {period_s!r}')
        if not max_lag_s >= period_s:
            raise ValueError(f'max_lag_s must be at least the period, got {max_lag_s!r}')
        if not lead_s >= 0:
            raise ValueError(f'the lead must be >= 0 s, got {lead_s!r}')
        self.period_s = period_s
        self.max_lag_s = max_lag_s
        self.tolerance_s = tolerance_s
        self.lead_s = lead_s
        self.next: Optional[float] = None
        self.given_up_s = 0.0

    def start(self, wall: float) -> None:
        """Make ``wall`` [s] the next deadline."""
        self.next = wall

    def stop(self) -> None:
        """Forget the deadlines (a pause, a reset): the next :meth:`start` anchors anew."""
        self.next = None

    def due(self, wall: float) -> bool:
        """Return True if the next chunk may be stepped at ``wall`` [s] (after start)."""
        if self.next is None:
            raise RuntimeError('Pacer.due before start')
        lag = wall - self.next
        if lag > self.max_lag_s:
            self.given_up_s += lag
            self.next = wall
        return wall + self.lead_s >= self.next - self.tolerance_s

    def done(self) -> None:
        """Count the chunk of the current deadline stepped: the next is a period later."""
        self.next += self.period_s


class Outbox:
    """
    What was computed ahead of its wall-clock deadline, held until the deadline comes.

    Items go in in the order of their deadlines (the chunks' order) and come out in it.
    """

    def __init__(self, tolerance_s: float = 2e-5) -> None:
        """Hold items; one is due from ``tolerance_s`` [s] before its deadline."""
        self.tolerance_s = tolerance_s
        self._held: Deque[Tuple[float, Any]] = deque()

    def __len__(self) -> int:
        """Return how many items are held."""
        return len(self._held)

    def hold(self, deadline: float, item: Any) -> None:
        """Hold ``item`` until ``deadline`` [s wall]."""
        self._held.append((deadline, item))

    def due(self, wall: float) -> Iterator[Any]:
        """Hand out, oldest first, every item whose deadline has come at ``wall`` [s]."""
        held = self._held
        while held and held[0][0] <= wall + self.tolerance_s:
            yield held.popleft()[1]
