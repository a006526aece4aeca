"""
Driving commands: what a ``/cmd_vel`` message asks of the gait, checked and timed out.

Plain Python (no ROS): gait_node feeds it each Twist (or TwistStamped) it receives and
asks it, every control tick, for the forward speed and the yaw rate to hold. As
diff-drive controllers do, a publisher that falls silent for longer than the timeout
means stop. A command that is out of range is clamped to the limits; one that is NaN or
infinite is refused and the last good command stands. Either way the caller gets a
reason to warn with, and nothing stops.
"""

import math
from typing import NamedTuple, Optional


class DriveLimits(NamedTuple):
    """The largest forward speed [m/s] and yaw rate [rad/s] asked for, and the timeout [s]."""

    max_speed_mps: float
    max_yaw_rate_radps: float
    timeout_s: float


#: gait_node's default limits (its parameters max_speed_mps, max_yaw_rate_radps and
#: cmd_vel_timeout_s); ``skate run --yaw-rate`` is held to the same largest yaw rate.
DEFAULT_LIMITS = DriveLimits(max_speed_mps=1.0, max_yaw_rate_radps=0.5, timeout_s=0.5)


class DriveTarget(NamedTuple):
    """What the gait is asked to do now: forward speed [m/s] and yaw rate [rad/s]."""

    speed_mps: float
    yaw_rate_radps: float
    fresh: bool          # a command arrived within the timeout


class DriveCommand:
    """The last ``/cmd_vel`` command, held until it times out."""

    def __init__(self, limits: DriveLimits, idle_speed_mps: float) -> None:
        """
        Start with no command: the gait holds ``idle_speed_mps`` until one arrives.

        :param idle_speed_mps: the speed before any command (the configured target); once
            a command has come and timed out, the target is 0 (stop).
        """
        for name, value in zip(DriveLimits._fields, limits):
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f'{name} must be finite and >= 0, got {value!r}')
        self.limits = limits
        self.idle_speed = idle_speed_mps
        self._speed = 0.0
        self._yaw_rate = 0.0
        self._at: Optional[float] = None

    def receive(self, linear_x: float, angular_z: float, now_s: float) -> Optional[str]:
        """
        Take a command (REP 103: linear.x forward [m/s], angular.z yaw rate [rad/s]).

        :param now_s: the receiving clock's time [s] (sim time under ``use_sim_time``).
        :returns: None, or the reason to warn with: a NaN or infinite value (the command
            is refused; the last good one stands and its timeout runs on) or a value
            beyond the limits (clamped, and taken).
        """
        if not (math.isfinite(linear_x) and math.isfinite(angular_z)):
            return (f'cmd_vel refused: linear.x {linear_x!r}, angular.z {angular_z!r} '
                    'must be finite')
        lim = self.limits
        speed = min(max(linear_x, 0.0), lim.max_speed_mps)
        yaw = min(max(angular_z, -lim.max_yaw_rate_radps), lim.max_yaw_rate_radps)
        self._speed, self._yaw_rate, self._at = speed, yaw, now_s
        if speed != linear_x or yaw != angular_z:
            return (f'cmd_vel clamped: linear.x {linear_x:g} -> {speed:g} m/s (0 to '
                    f'max_speed_mps {lim.max_speed_mps:g}; the skater does not skate '
                    f'backwards), angular.z {angular_z:g} -> {yaw:g} rad/s '
                    f'(max_yaw_rate_radps {lim.max_yaw_rate_radps:g})')
        return None

    def target(self, now_s: float) -> DriveTarget:
        """Return what to do at ``now_s`` [s]: the command, 0 once it timed out, or idle."""
        if self._at is None:
            return DriveTarget(self.idle_speed, 0.0, False)
        age = now_s - self._at
        if age > self.limits.timeout_s or age < -self.limits.timeout_s:
            # Silent publisher (or a clock that jumped back past the command): stop.
            return DriveTarget(0.0, 0.0, False)
        return DriveTarget(self._speed, self._yaw_rate, True)

    def reset(self) -> None:
        """Forget the last command (the gait restarts with the idle speed)."""
        self._at = None
        self._speed = self._yaw_rate = 0.0
