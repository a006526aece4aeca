"""
What the world reports: plain, typed samples of joints, torso, IMU, feet and odometry.

World-frame quantities are in the ``odom`` frame of REP 105 (the world's origin, x along
the start heading, z up); body quantities are in ``base_link`` or ``imu_link``.
Quaternions are (x, y, z, w), as in ROS messages and pybullet. The samples are slotted
classes, cheap to make at the control rate; the torso's and the feet's keep their numbers
as Python floats (``values``) and make the arrays only when they are read. Treat them as
read-only.
"""

from dataclasses import dataclass
import math
from typing import Sequence, Tuple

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


class _Values:
    """Numbers kept as Python floats (``values``, ``SIZE`` of them); an array made once."""

    __slots__ = ('values', '_array')
    SIZE = 0

    def __init__(self, values: Sequence[float]) -> None:
        """Take exactly ``SIZE`` numbers."""
        self.values = tuple(values)
        if len(self.values) != self.SIZE:
            raise ValueError(f'{type(self).__name__} takes {self.SIZE} values, '
                             f'got {len(self.values)}')
        self._array = None

    def _values_array(self) -> np.ndarray:
        if self._array is None:
            self._array = np.array(self.values)
        return self._array


class TorsoState(_Values):
    """
    Ground truth of the torso (``base_link``) in the ``odom`` frame.

    ``values`` holds its 13 numbers as Python floats: the position [m], the orientation
    quaternion (x, y, z, w), the linear velocity [m/s] and the angular velocity [rad/s],
    both in odom. The arrays are made from them on first use: ``position``,
    ``orientation``, ``linear_velocity`` and ``angular_velocity`` (odom), and
    ``linear_velocity_body`` and ``angular_velocity_body`` (the same twist in base_link).
    """

    __slots__ = ('_rows',)
    SIZE = 13

    def __init__(self, values: Sequence[float]) -> None:
        """Take the 13 values: position, orientation, linear and angular velocity."""
        super().__init__(values)
        self._rows = None

    @property
    def position(self) -> np.ndarray:
        """Return the torso origin's position in odom [m]."""
        return self._values_array()[0:3]

    @property
    def orientation(self) -> np.ndarray:
        """Return the quaternion (x, y, z, w) base_link → odom."""
        return self._values_array()[3:7]

    @property
    def linear_velocity(self) -> np.ndarray:
        """Return the torso origin's velocity in odom [m/s]."""
        return self._values_array()[7:10]

    @property
    def angular_velocity(self) -> np.ndarray:
        """Return the torso's angular velocity in odom [rad/s]."""
        return self._values_array()[10:13]

    @property
    def linear_velocity_body(self) -> np.ndarray:
        """Return the torso origin's velocity in base_link [m/s]."""
        return np.array(self.in_body(self.values[7:10]))

    @property
    def angular_velocity_body(self) -> np.ndarray:
        """Return the torso's angular velocity in base_link [rad/s]."""
        return np.array(self.in_body(self.values[10:13]))

    def in_body(self, v: Sequence[float]) -> Tuple[float, float, float]:
        """Return the odom-frame vector ``v`` in base_link (Rᵀ·v), as three floats."""
        if self._rows is None:
            self._rows = quat_to_rows(self.values[3:7])
        (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = self._rows
        x, y, z = v
        return (r00 * x + r10 * y + r20 * z, r01 * x + r11 * y + r21 * z,
                r02 * x + r12 * y + r22 * z)

    @property
    def rotation(self) -> np.ndarray:
        """Return the 3×3 rotation matrix base_link → odom."""
        return quat_to_matrix(self.values[3:7])

    @property
    def tilt_rad(self) -> float:
        """Angle between the torso's z axis and the world's up [rad]."""
        x, y = self.values[3:5]
        return math.acos(min(max(1.0 - 2.0 * (x * x + y * y), -1.0), 1.0))

    @property
    def yaw_rad(self) -> float:
        """Heading of the torso's x axis in the ground plane [rad]."""
        x, y, z, w = self.values[3:7]
        return math.atan2(2.0 * (x * y + z * w), 1.0 - 2.0 * (y * y + z * z))


@dataclass(slots=True)
class ComState:
    """
    Ground truth of the whole robot's centre of mass, in the ``odom`` frame.

    ``position`` [m] and ``velocity`` [m/s] are the mass-weighted means of every link's
    centre of mass and its velocity (the torso, the legs, the skates and their wheels, a
    payload included); ``mass_kg`` is the sum of the masses they are weighted by.
    """

    position: np.ndarray
    velocity: np.ndarray
    mass_kg: float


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


class FootState(_Values):
    """
    One skate: its contact with the floor and its pose (odom frame).

    ``force`` [N] is the sum of the floor's forces on the skate's links; ``torque`` [N·m]
    is their moment about the ankle point ``ankle_position`` [m]; ``cop`` is the centre of
    pressure on the floor [m] (NaN without contact); ``orientation`` the foot frame's
    quaternion (x, y, z, w) in odom and ``axis`` its x axis (along the skate);
    ``clearance_m`` is the lowest wheel's height above the floor; ``yaw_rad`` the skate's
    heading; ``wheel_rates`` the wheels' angular velocities [rad/s], positive rolling
    forward. ``values`` holds the vectors' 19 numbers as Python floats, in the order
    force, torque, cop, ankle_position, orientation, axis; the arrays are made from them
    on first use.
    """

    __slots__ = ('side', 'contacts', 'yaw_rad', 'clearance_m', 'wheel_rates')
    SIZE = 19

    def __init__(self, side: str, values: Sequence[float], contacts: int, yaw_rad: float,
                 clearance_m: float, wheel_rates: Tuple[float, float]) -> None:
        """Take the skate's side, its 19 vector values (see the class) and the scalars."""
        super().__init__(values)
        self.side = side
        self.contacts = contacts
        self.yaw_rad = yaw_rad
        self.clearance_m = clearance_m
        self.wheel_rates = wheel_rates

    @property
    def force(self) -> np.ndarray:
        """Return the contact force on the skate in odom [N]."""
        return self._values_array()[0:3]

    @property
    def torque(self) -> np.ndarray:
        """Return the contact forces' moment about the ankle point in odom [N·m]."""
        return self._values_array()[3:6]

    @property
    def cop(self) -> np.ndarray:
        """Return the centre of pressure on the floor in odom [m] (NaN without contact)."""
        return self._values_array()[6:9]

    @property
    def ankle_position(self) -> np.ndarray:
        """Return the ankle point in odom [m]."""
        return self._values_array()[9:12]

    @property
    def orientation(self) -> np.ndarray:
        """Return the foot frame's quaternion (x, y, z, w) in odom."""
        return self._values_array()[12:16]

    @property
    def axis(self) -> np.ndarray:
        """Return the unit vector along the skate (the foot frame's x) in odom."""
        return self._values_array()[16:19]

    @property
    def normal_force(self) -> float:
        """Vertical contact force [N]."""
        return self.values[2]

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
    return np.array(quat_to_rows(q))


def quat_to_rows(q: Sequence[float]) -> Tuple[tuple, tuple, tuple]:
    """Return :func:`quat_to_matrix`'s matrix as three rows of Python floats."""
    x, y, z, w = q.tolist() if type(q) is np.ndarray else q
    return ((1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)),
            (2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)),
            (2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)))
