"""
Every link's transform from the joints' angles, as robot_state_publisher publishes it.

robot_state_publisher reads the URDF and, for each joint, gives the transform from the
joint's parent link to its child link: the joint's origin (``xyz``, then ``rpy``: roll
about x, pitch about y, yaw about z, fixed axes) followed by the joint's own motion (a
rotation by the angle about the joint's axis, or a slide along it). Moving joints go on
/tf at each /joint_states; fixed joints once on /tf_static. Here the same from the
robot's URDF (skate_ros.robot.description), for many samples at once: translations [m] and
quaternions (x, y, z, w) as arrays with one row per sample.
"""

from dataclasses import dataclass
from typing import List, Mapping, Sequence

import numpy as np

from skate_ros.robot.description import Robot

MOVING = ('revolute', 'continuous', 'prismatic')


@dataclass(frozen=True)
class LinkTransform:
    """The pose of ``child`` in ``parent``: translation [m] and quaternion (x, y, z, w)."""

    parent: str
    child: str
    translation: np.ndarray     # (n, 3), or (3,) for a fixed joint
    rotation: np.ndarray        # (n, 4), or (4,)


def rpy_quaternion(rpy: Sequence[float]) -> np.ndarray:
    """Return the quaternion (x, y, z, w) of URDF's ``rpy`` [rad]: Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = (0.5 * float(a) for a in rpy)
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array([sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
                     cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy])


def quaternion_product(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Return a ⊗ b of quaternions (x, y, z, w), row by row (either may be one quaternion)."""
    ax, ay, az, aw = np.moveaxis(np.asarray(a, dtype=float), -1, 0)
    bx, by, bz, bw = np.moveaxis(np.asarray(b, dtype=float), -1, 0)
    return np.stack([aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw,
                     aw * bw - ax * bx - ay * by - az * bz], axis=-1)


def rotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Return the vectors ``v`` turned by the unit quaternions ``q`` (x, y, z, w), row by row."""
    q = np.asarray(q, dtype=float)
    u, w = q[..., :3], q[..., 3:4]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def axis_angle_quaternion(axis: Sequence[float], angles: np.ndarray) -> np.ndarray:
    """Return the quaternions (n, 4) of rotations by ``angles`` [rad] about ``axis``."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    half = 0.5 * np.asarray(angles, dtype=float)[:, None]
    return np.hstack([np.sin(half) * a, np.cos(half)])


def moving_transforms(robot: Robot, positions: Mapping[str, np.ndarray]) -> List[LinkTransform]:
    """
    Return the transform of each moving joint's child link, one row per sample.

    :param positions: each moving joint's angle [rad] (or slide [m]) per sample.
    :raises KeyError: naming a moving joint of the URDF that ``positions`` lacks.
    """
    out = []
    for j in robot.joints.values():
        if j.type not in MOVING:
            continue
        if j.name not in positions:
            raise KeyError(f'no positions of joint {j.name!r}')
        q = np.asarray(positions[j.name], dtype=float)
        origin_q = rpy_quaternion(j.origin_rpy)
        xyz = np.asarray(j.origin_xyz, dtype=float)
        if j.type == 'prismatic':
            axis = np.asarray(j.axis, dtype=float) / np.linalg.norm(j.axis)
            translation = xyz + rotate(origin_q, axis) * q[:, None]
            rotation = np.tile(origin_q, (len(q), 1))
        else:
            translation = np.tile(xyz, (len(q), 1))
            rotation = quaternion_product(origin_q, axis_angle_quaternion(j.axis, q))
        out.append(LinkTransform(j.parent, j.child, translation, rotation))
    return out


def static_transforms(robot: Robot) -> List[LinkTransform]:
    """Return each fixed joint's child link's transform (robot_state_publisher's /tf_static)."""
    return [LinkTransform(j.parent, j.child, np.asarray(j.origin_xyz, dtype=float),
                          rpy_quaternion(j.origin_rpy))
            for j in robot.joints.values() if j.type == 'fixed']
