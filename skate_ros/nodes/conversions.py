"""
Readouts ↔ message fields, as plain numbers: no rclpy, no message classes.

The nodes fill their messages from these functions, so what goes into each field is
tested here with plain pytest. Frames: REP 103 axes, REP 105 ``odom`` → ``base_link``,
REP 145 IMU conventions (``imu_link``, specific force, covariances in the sensor frame).
"""

import math
from typing import Sequence, Tuple

import numpy as np

# The covariances are skate_ros.ros_io.covariances' (run.mcap carries them too), named here.
from skate_ros.robot.description import SIDES
from skate_ros.robot.readouts import FootState, quat_to_matrix
from skate_ros.ros_io.covariances import (COM_VARIANCE, diagonal, imu_variances,  # noqa: F401
                                          NO_ESTIMATE, ODOM_POSE_VARIANCE, ODOM_TWIST_VARIANCE,
                                          TRUTH_VARIANCE)


def stamp(time_s: float) -> Tuple[int, int]:
    """Return (sec, nanosec) of a non-negative time [s], as builtin_interfaces/Time holds it."""
    if not math.isfinite(time_s) or time_s < 0:
        raise ValueError(f'time must be finite and >= 0, got {time_s!r}')
    ns = int(round(time_s * 1e9))
    return ns // 1_000_000_000, ns % 1_000_000_000


def seconds(sec: int, nanosec: int) -> float:
    """Return a builtin_interfaces/Time as seconds."""
    return sec + nanosec * 1e-9


def yaw_quaternion(yaw: float) -> Tuple[float, float, float, float]:
    """Return the quaternion (x, y, z, w) of a rotation by ``yaw`` [rad] about z."""
    return 0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0)


def wrench_in_foot(foot: FootState) -> Tuple[np.ndarray, np.ndarray]:
    """
    Return a skate's contact force [N] and torque about its ankle [N·m] in its foot frame.

    That is what a six-axis force/torque sensor at the ankle would read
    (``<side>_foot_link``, origin at the ankle).
    """
    rot = quat_to_matrix(np.asarray(foot.orientation, dtype=float))
    return rot.T @ foot.force, rot.T @ foot.torque


def wrench_in_world(force_foot: Sequence[float], foot_rotation: np.ndarray) -> np.ndarray:
    """Return a foot-frame force [N] in odom, given the foot's rotation (foot → odom)."""
    return np.asarray(foot_rotation, dtype=float) @ np.asarray(force_foot, dtype=float)


def foot_forces_world(kin, leg_positions, orientation: Sequence[float],
                      forces_foot) -> dict:
    """
    Return each skate's contact force in odom [N] from foot-frame wrenches.

    :param kin: a :class:`skate_ros.gait.kinematics.LegKinematics`.
    :param leg_positions: ``{joint name: angle}`` from /joint_states.
    :param orientation: the torso's (imu_link's) quaternion (x, y, z, w) in odom.
    :param forces_foot: ``{side: force in <side>_foot_link}``.
    """
    torso = quat_to_matrix(np.asarray(orientation, dtype=float))
    # Both legs in one walk (kin.frames), as the gait's and the monitor's own walk of the
    # same angles then finds it cached: one forward kinematics a sample, as in skate run.
    legs = kin.frames(*([leg_positions[n] for n in kin.robot.leg_joints(side)]
                        for side in SIDES))
    return {side: wrench_in_world(force, torso @ legs.foot(side))
            for side, force in forces_foot.items()}
