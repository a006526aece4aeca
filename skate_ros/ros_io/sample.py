"""
One sensor sample in one message: the layout of ``/skate/sensor_sample``.

sim_node publishes each sample's sensors on the standard topics (/joint_states,
/imu/data, both foot wrenches, /odom, /ground_truth/odom, /ground_truth/com) for users,
RViz and other tools, and the same numbers packed into one ``std_msgs/Float64MultiArray`` for the
package's own controller and monitor. Over ROS a message costs its reader an executor wait,
a take and a callback in Python whatever its size: one message a sample instead of five
or six is what keeps the lockstep loop short (docs/lockstep.md).

The message is one-dimensional: its one ``MultiArrayDimension`` has the sample's size and
a label that names every field with its size, in order (:attr:`SampleLayout.label`, such
as ``stamp_s 1, joint_position 16, ...``), so that ``ros2 topic echo`` shows what each
number is and a reader refuses a sample laid out otherwise. (A dimension per field would
say the same at four times the cost of each publish and take.) The joints are in the
robot's order (its leg joints, then its wheels: the URDF plus ``config/`` YAML both ends
load), so the size of the joint fields depends on the robot.
Plain Python: no rclpy, no message classes. Frames as on the standard topics: the IMU in
``imu_link`` (REP 145), each foot's wrench in ``<side>_foot_link`` about the ankle, the
odometry and the ground truth in ``odom`` (REP 105), the torso's twist in ``base_link``,
the centre of mass's position and velocity in ``odom``.
"""

from dataclasses import dataclass
import math
from typing import Dict, Iterable, Sequence, Tuple

import numpy as np

from skate_ros.robot.description import SIDES
from skate_ros.robot.readouts import ImuSample, JointReadout

#: Fields after the joints, with their sizes, in the order they are packed.
TAIL_FIELDS: Tuple[Tuple[str, int], ...] = (
    ('imu_orientation_xyzw', 4),            # imu_link -> odom
    ('imu_angular_velocity', 3),            # [rad/s] in imu_link
    ('imu_linear_acceleration', 3),         # specific force [m/s^2] in imu_link
    ('left_foot_force', 3),                 # [N] in left_foot_link
    ('left_foot_torque', 3),                # [N m] about the ankle, in left_foot_link
    ('right_foot_force', 3),
    ('right_foot_torque', 3),
    ('odom_x_y_yaw', 3),                    # wheel odometry [m, m, rad] in odom
    ('odom_speed_yaw_rate', 2),             # [m/s] along the heading, [rad/s]
    ('truth_position', 3),                  # torso (base_link) [m] in odom
    ('truth_orientation_xyzw', 4),          # base_link -> odom
    ('truth_linear_velocity_body', 3),      # [m/s] in base_link
    ('truth_angular_velocity_body', 3),     # [rad/s] in base_link
    ('truth_com_position', 3),              # the whole robot's centre of mass [m] in odom
    ('truth_com_velocity', 3),              # its velocity [m/s] in odom
)


class SampleError(ValueError):
    """A sensor-sample message whose layout is not the one expected (says how)."""


@dataclass(frozen=True)
class SensorSample:
    """
    One sample unpacked: what the standard topics of the same stamp carry.

    ``foot_forces`` and ``foot_torques`` map 'left' and 'right' to the skate's contact
    force [N] and moment about the ankle [N·m] in its ``<side>_foot_link``; ``odom`` is
    (x [m], y [m], yaw [rad], speed [m/s], yaw rate [rad/s]); ``truth_orientation`` is the
    torso's quaternion (x, y, z, w) in odom and ``truth_velocity_body`` its linear
    velocity [m/s] in base_link; ``truth_com_position`` [m] and ``truth_com_velocity``
    [m/s] are the whole robot's true centre of mass and its velocity, in odom.
    """

    stamp_s: float
    joints: JointReadout
    imu: ImuSample
    foot_forces: Dict[str, np.ndarray]
    foot_torques: Dict[str, np.ndarray]
    odom: Tuple[float, float, float, float, float]
    truth_position: np.ndarray
    truth_orientation: np.ndarray
    truth_velocity_body: np.ndarray
    truth_angular_velocity_body: np.ndarray
    truth_com_position: np.ndarray
    truth_com_velocity: np.ndarray


class SampleLayout:
    """The fields of one sensor-sample message for a robot's joints, and their slices."""

    def __init__(self, joint_names: Iterable[str]) -> None:
        """Lay out a sample of the joints ``joint_names`` (in that order) and the rest."""
        self.joint_names: Tuple[str, ...] = tuple(joint_names)
        n = len(self.joint_names)
        if n == 0:
            raise ValueError('a sensor sample needs at least one joint')
        self.fields: Tuple[Tuple[str, int], ...] = (
            ('stamp_s', 1), ('joint_position', n), ('joint_velocity', n),
            ('joint_effort', n)) + TAIL_FIELDS
        self.slices: Dict[str, slice] = {}
        start = 0
        for label, size in self.fields:
            self.slices[label] = slice(start, start + size)
            start += size
        self.size = start
        self._label = self.label

    @property
    def label(self) -> str:
        """Return the label of the message's one dimension: each field and its size."""
        return ', '.join(f'{name} {size}' for name, size in self.fields)

    def check(self, dims: Sequence[Tuple[str, int]], length: int) -> None:
        """
        Refuse a message whose dimensions (label, size) or data length are not this layout.

        :raises SampleError: saying what differs (a sample of another robot, or of another
            version of this package).
        """
        dims = tuple(dims)
        if len(dims) != 1:
            raise SampleError(f'sensor sample has {len(dims)} dimensions, expected one')
        label, size = dims[0]
        if label != self._label:
            for k, (want, got) in enumerate(zip(self._label.split(', '),
                                                label.split(', ') + [None] * len(self.fields))):
                if want != got:
                    raise SampleError(f'sensor sample field {k} is {got!r}, expected {want!r} '
                                      f'(the layout for the {len(self.joint_names)} joints of '
                                      "this node's robot)")
            raise SampleError(f'sensor sample has more fields than the {len(self.fields)} '
                              f'expected: {label!r}')
        if size != self.size or length != self.size:
            raise SampleError(f'sensor sample carries {length} numbers (dimension size '
                              f'{size}), its layout {self.size}')

    def pack(self, out: np.ndarray, stamp_s: float, joints: JointReadout, imu: ImuSample,
             foot_forces: Dict[str, Sequence[float]], foot_torques: Dict[str, Sequence[float]],
             odom: Sequence[float], truth: Sequence[float]) -> None:
        """
        Fill ``out`` (float64, :attr:`size` long) with one sample, in place.

        :param joints: the encoders, in :attr:`joint_names`' order.
        :param odom: (x, y, yaw, speed, yaw rate) of the wheel odometry.
        :param truth: the torso's position (3), orientation (4), linear and angular
            velocity in base_link (3 and 3), then the centre of mass's position and
            velocity in odom (3 and 3): 19 numbers.
        """
        s = self.slices
        out[0] = stamp_s
        out[s['joint_position']] = joints.positions
        out[s['joint_velocity']] = joints.velocities
        out[s['joint_effort']] = joints.efforts
        out[s['imu_orientation_xyzw']] = imu.orientation
        out[s['imu_angular_velocity']] = imu.angular_velocity
        out[s['imu_linear_acceleration']] = imu.linear_acceleration
        for side in SIDES:
            out[s[f'{side}_foot_force']] = foot_forces[side]
            out[s[f'{side}_foot_torque']] = foot_torques[side]
        out[s['odom_x_y_yaw']] = odom[:3]
        out[s['odom_speed_yaw_rate']] = odom[3:5]
        out[s['truth_position'].start:s['truth_com_velocity'].stop] = truth

    def unpack(self, data: np.ndarray) -> SensorSample:
        """Return the sample in ``data`` (float64, as :meth:`pack` filled it); copies it."""
        d = np.array(data, dtype=np.float64)
        if d.shape != (self.size,):
            raise SampleError(f'sensor sample carries {d.size} numbers, its layout '
                              f'{self.size}')
        s = self.slices
        stamp = float(d[0])
        if not (math.isfinite(stamp) and stamp >= 0.0):
            raise SampleError(f'sensor sample stamp must be finite and >= 0 s, got {stamp!r}')
        joints = JointReadout(names=self.joint_names, positions=d[s['joint_position']],
                              velocities=d[s['joint_velocity']], efforts=d[s['joint_effort']])
        imu = ImuSample(stamp_s=stamp, orientation=d[s['imu_orientation_xyzw']],
                        angular_velocity=d[s['imu_angular_velocity']],
                        linear_acceleration=d[s['imu_linear_acceleration']],
                        accel_window_s=0.0)
        odom = tuple(d[s['odom_x_y_yaw'].start:s['odom_speed_yaw_rate'].stop].tolist())
        return SensorSample(
            stamp_s=stamp, joints=joints, imu=imu,
            foot_forces={side: d[s[f'{side}_foot_force']] for side in SIDES},
            foot_torques={side: d[s[f'{side}_foot_torque']] for side in SIDES},
            odom=odom, truth_position=d[s['truth_position']],
            truth_orientation=d[s['truth_orientation_xyzw']],
            truth_velocity_body=d[s['truth_linear_velocity_body']],
            truth_angular_velocity_body=d[s['truth_angular_velocity_body']],
            truth_com_position=d[s['truth_com_position']],
            truth_com_velocity=d[s['truth_com_velocity']])
