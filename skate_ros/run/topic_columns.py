"""
The record's columns of what sim_node's standard topics carry beyond the torso and joints.

``skate run`` records the torso's pose and velocity, the joints' angles and rates and the
gait (skate_ros.run.runner). These columns add, at the same samples, the rest of what
sim_node publishes, so that ``run.mcap`` (skate_ros.app.mcap_record) holds the same topics:

* ``wx_radps``, ``wy_radps``: the torso's true angular velocity about odom's x and y
  [rad/s] (``wz_radps`` is the runner's own);
* ``odom_y_m``, ``odom_yaw_rad``, ``odom_yaw_rate_radps``: the wheel odometry's y [m],
  heading [rad] and yaw rate [rad/s] (``odom_x_m``, ``odom_speed_mps`` the runner's);
* ``imu_wx_radps`` ... ``imu_az_mps2``: the IMU's latest raw sample, gyro [rad/s] and
  specific force [m/s²] in ``imu_link`` (/imu/data);
* ``<side>_foot_fx_n`` ... ``<side>_foot_tz_nm``: each skate's contact force [N] and
  moment about the ankle [N·m] in ``<side>_foot_link`` (/<side>_foot/wrench);
* ``com_x_m`` ... ``com_vz_mps``: the whole robot's true centre of mass [m] and its
  velocity [m/s] in odom (/ground_truth/com);
* ``<joint>_effort``: each joint's effort [N·m] (/joint_states).
"""

from typing import Dict, List, Sequence

import numpy as np

from skate_ros.robot.description import SIDES
from skate_ros.robot.readouts import (ComState, FootState, ImuSample, JointReadout, quat_to_rows,
                                      TorsoState, WheelOdometry)

#: The columns before the joints' efforts, in order.
TOPIC_COLUMNS = (
    ('wx_radps', 'wy_radps', 'odom_y_m', 'odom_yaw_rad', 'odom_yaw_rate_radps')
    + tuple(f'imu_{a}' for a in ('wx_radps', 'wy_radps', 'wz_radps',
                                 'ax_mps2', 'ay_mps2', 'az_mps2'))
    + tuple(f'{side}_foot_{q}' for side in SIDES
            for q in ('fx_n', 'fy_n', 'fz_n', 'tx_nm', 'ty_nm', 'tz_nm'))
    + ('com_x_m', 'com_y_m', 'com_z_m', 'com_vx_mps', 'com_vy_mps', 'com_vz_mps'))


def topic_columns(joint_names: Sequence[str]) -> List[str]:
    """Return the names of the columns :func:`fill_topic_columns` fills, in order."""
    return list(TOPIC_COLUMNS) + [f'{n}_effort' for n in joint_names]


def _in_foot(rows, v: Sequence[float]) -> List[float]:
    """Return the odom-frame vector ``v`` in the foot frame whose rotation is ``rows``."""
    (a, b, c), (d, e, f), (g, h, i) = rows
    x, y, z = v
    return [a * x + d * y + g * z, b * x + e * y + h * z, c * x + f * y + i * z]


def fill_topic_columns(row: np.ndarray, torso: TorsoState, joints: JointReadout,
                       feet: Dict[str, FootState], odom: WheelOdometry, imu: ImuSample,
                       com: ComState) -> None:
    """
    Fill ``row`` (a record row from the first of :func:`topic_columns` on) in place.

    The wrenches are what a six-axis force/torque sensor at each ankle reads, as sim_node
    publishes them: the contact force and its moment about the ankle turned from odom into
    ``<side>_foot_link``.
    """
    values = [torso.values[10], torso.values[11], odom.y, odom.yaw, odom.yaw_rate]
    values += imu.angular_velocity.tolist() + imu.linear_acceleration.tolist()
    for side in SIDES:
        v = feet[side].values
        rows = quat_to_rows(v[12:16])
        values += _in_foot(rows, v[0:3]) + _in_foot(rows, v[3:6])
    values += com.position.tolist() + com.velocity.tolist()
    n = len(TOPIC_COLUMNS)
    row[:n] = values
    row[n:n + len(joints.efforts)] = joints.efforts
