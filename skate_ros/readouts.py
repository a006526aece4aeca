"""
What the world reports: plain, typed samples of joints, torso, IMU, feet and odometry.

World-frame quantities are in the ``odom`` frame of REP 105 (the world's origin, x along
the start heading, z up); body quantities are in ``base_link`` or ``imu_link``.
Quaternions are (x, y, z, w), as in ROS messages and pybullet. The samples are slotted
dataclasses (cheap to make at the control rate); treat them as read-only.
"""

from dataclasses import dataclass
import math
from typing import Tuple

import numpy as np


@dataclass(slots=True)
class JointReadout:
    """Joint encoders: names, positions [rad], velocities [rad/s], efforts [N·m]."""

    names: Tuple[str, ...]
    positions: np.ndarray
    velocities: np.ndarray
    efforts: np.ndarray

    def as_dict(self) -> dict:
        """Return ``{name: position}``."""
        return dict(zip(self.names, self.positions.tolist()))


@dataclass(slots=True)
class TorsoState:
    """
    Ground truth of the torso (``base_link``) in the ``odom`` frame.

    ``linear_velocity`` [m/s] and ``angular_velocity`` [rad/s] are world-frame;
    ``linear_velocity_body`` and ``angular_velocity_body`` are the same in ``base_link``.
    """

    position: np.ndarray
    orientation: np.ndarray
    linear_velocity: np.ndarray
    angular_velocity: np.ndarray
    linear_velocity_body: np.ndarray
    angular_velocity_body: np.ndarray

    @property
    def rotation(self) -> np.ndarray:
        """Return the 3×3 rotation matrix base_link → odom."""
        return quat_to_matrix(self.orientation)

    @property
    def tilt_rad(self) -> float:
        """Angle between the torso's z axis and the world's up [rad]."""
        x, y, _, _ = self.orientation
        return math.acos(min(max(1.0 - 2.0 * (x * x + y * y), -1.0), 1.0))

    @property
    def yaw_rad(self) -> float:
        """Heading of the torso's x axis in the ground plane [rad]."""
        x, y, z, w = self.orientation
        return math.atan2(2.0 * (x * y + z * w), 1.0 - 2.0 * (y * y + z * z))


@dataclass(slots=True)
class ImuSample:
    """
    An IMU sample in ``imu_link`` as a real IMU gives it (REP 145).

    ``orientation`` is imu_link → odom; ``angular_velocity`` [rad/s] is in imu_link;
    ``linear_acceleration`` [m/s²] is the specific force in imu_link (+g up at rest),
    averaged over ``accel_window_s``.
    """

    stamp_s: float
    orientation: np.ndarray
    angular_velocity: np.ndarray
    linear_acceleration: np.ndarray
    accel_window_s: float


@dataclass(slots=True)
class FootState:
    """
    One skate: its contact with the floor and its pose (odom frame).

    ``force`` [N] is the sum of the floor's forces on the skate's links; ``torque`` [N·m]
    is their moment about the ankle point ``ankle_position``; ``cop`` is the centre of
    pressure on the floor (NaN without contact); ``orientation`` the foot frame's
    quaternion (x, y, z, w) in odom; ``clearance_m`` is the lowest wheel's
    height above the floor; ``yaw_rad`` the skate's heading; ``wheel_rates`` the wheels'
    angular velocities [rad/s], positive rolling forward.
    """

    side: str
    force: np.ndarray
    torque: np.ndarray
    cop: np.ndarray
    contacts: int
    ankle_position: np.ndarray
    orientation: np.ndarray
    yaw_rad: float
    axis: np.ndarray
    clearance_m: float
    wheel_rates: Tuple[float, float]

    @property
    def normal_force(self) -> float:
        """Vertical contact force [N]."""
        return float(self.force[2])

    def in_air(self, clearance_m: float = 1e-3) -> bool:
        """Return True when the skate has no contact and every wheel is above the floor."""
        return self.contacts == 0 and self.clearance_m > clearance_m


@dataclass(slots=True)
class WheelOdometry:
    """
    Pose and twist integrated from the wheels' rotation and the gyro (odom frame).

    ``x``, ``y`` [m], ``yaw`` [rad]; ``speed`` [m/s] along the heading; ``yaw_rate``
    [rad/s]; ``distance`` is the path length rolled [m].
    """

    x: float
    y: float
    yaw: float
    speed: float
    yaw_rate: float
    distance: float


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    """Return the rotation matrix of the unit quaternion ``q`` = (x, y, z, w)."""
    x, y, z, w = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])
