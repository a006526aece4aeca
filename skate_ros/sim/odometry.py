"""
Wheel odometry of an inline skater: distance from the wheels, heading from the gyro.

Two inline skates give no heading from their wheels (both roll along their own long
axes), so, like most wheeled robots with an IMU, the integrator takes its heading from
the gyro's yaw rate and its speed from the wheels of the skate that carries more of the
weight (the stationary skate; a pushing skate rolls at an angle to the travel). Frame:
``odom`` (REP 105), starting at the origin with heading 0.
"""

from collections import deque
import math
from typing import Sequence, Tuple

from skate_ros.robot.readouts import WheelOdometry


class OdometryIntegrator:
    """Integrates wheel rates [rad/s] and yaw rate [rad/s] into a planar pose."""

    def __init__(self, wheel_radius_m: float, speed_window_steps: int = 1) -> None:
        """
        Start at the origin, heading 0, with wheels of radius ``wheel_radius_m`` [m].

        :param speed_window_steps: from encoder counts (:meth:`update_counts`), the speed
            is the distance over this many updates, divided by their time: one count over
            one step is a coarse speed.
        """
        if not wheel_radius_m > 0:
            raise ValueError(f'wheel_radius_m must be > 0, got {wheel_radius_m!r}')
        if int(speed_window_steps) < 1:
            raise ValueError(f'speed_window_steps must be >= 1, got {speed_window_steps!r}')
        self.radius = wheel_radius_m
        self.x = self.y = self.yaw = self.speed = self.yaw_rate = self.distance = 0.0
        self._angles = None
        self._window = deque(maxlen=int(speed_window_steps))

    def start(self, wheel_angles: Sequence[float]) -> None:
        """Take the four wheel encoders' angles [rad] at the start, for the counts' updates."""
        self._angles = list(wheel_angles)
        self._window.clear()

    def update_counts(self, dt: float, wheel_angles: Sequence[float],
                      loads: Tuple[float, float], yaw_rate: float) -> None:
        """
        Advance by ``dt`` [s] from the wheel encoders' angles [rad] (whole counts).

        Each wheel's rate is its angle's change over ``dt``; the pose integrates those
        as :meth:`update` does. The speed reported is the mean over the last
        ``speed_window_steps`` updates (at one count per update, a single step's speed
        is a count's worth).
        """
        last = self._angles if self._angles is not None else list(wheel_angles)
        rates = [(a - b) / dt for a, b in zip(wheel_angles, last)]
        self._angles = list(wheel_angles)
        self.update(dt, rates, loads, yaw_rate)
        w = self._window
        w.append(self.speed)
        self.speed = sum(w) / len(w)

    def update(self, dt: float, wheel_rates: Sequence[float], loads: Tuple[float, float],
               yaw_rate: float) -> None:
        """
        Advance by ``dt`` [s].

        :param wheel_rates: the four wheels' rates [rad/s], left front, left rear, right
            front, right rear; positive rolling forward.
        :param loads: the left and right skates' normal forces [N].
        :param yaw_rate: the gyro's yaw rate about the vertical [rad/s].
        """
        left, right = loads
        if left <= 0.0 and right <= 0.0:
            rates = wheel_rates  # both in the air: keep rolling on all four wheels' speed
        elif left >= right:
            rates = wheel_rates[0:2]
        else:
            rates = wheel_rates[2:4]
        self.speed = self.radius * sum(rates) / len(rates)
        self.yaw_rate = yaw_rate
        mid_yaw = self.yaw + 0.5 * yaw_rate * dt
        self.x += self.speed * math.cos(mid_yaw) * dt
        self.y += self.speed * math.sin(mid_yaw) * dt
        self.yaw = math.atan2(math.sin(self.yaw + yaw_rate * dt),
                              math.cos(self.yaw + yaw_rate * dt))
        self.distance += abs(self.speed) * dt

    def state(self) -> WheelOdometry:
        """Return the current pose and twist."""
        return WheelOdometry(x=self.x, y=self.y, yaw=self.yaw, speed=self.speed,
                             yaw_rate=self.yaw_rate, distance=self.distance)
