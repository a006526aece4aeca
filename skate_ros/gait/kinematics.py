"""
Kinematics of the skater's 6-DOF legs: analytic inverse kinematics, forward kinematics, CoM.

Each leg is hip yaw (z), hip roll (x), hip pitch (y), knee pitch (y), ankle pitch (y),
ankle roll (x), with the three hip axes meeting at the hip point and the two ankle axes at
the ankle point, as in ``urdf/skater.urdf``. That is the leg of Kajita et al.
("Introduction to Humanoid Robotics", ch. 2), whose closed-form inverse kinematics this
module uses. Positions are in the torso frame ``base_link`` [m]; the foot frame's origin is
the ankle point, x along the skate, z up when the foot is flat.
"""

from typing import Dict, Sequence, Tuple

import numpy as np

from skate_ros.robot import LEG_JOINTS, Robot, SIDES


def rot_x(a: float) -> np.ndarray:
    """Return the rotation matrix about x by ``a`` [rad]."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a: float) -> np.ndarray:
    """Return the rotation matrix about y by ``a`` [rad]."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(a: float) -> np.ndarray:
    """Return the rotation matrix about z by ``a`` [rad]."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rpy_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Return R = Rz(yaw)·Ry(pitch)·Rx(roll) (URDF/REP 103 fixed-axis roll, pitch, yaw)."""
    return rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)


class UnreachableError(ValueError):
    """A foot target the leg cannot reach; the message says by how much."""


class LegKinematics:
    """Closed-form IK and FK of both legs, with the dimensions read from the robot."""

    def __init__(self, robot: Robot) -> None:
        """Take the leg dimensions and link masses from ``robot`` (URDF)."""
        self.robot = robot
        self.thigh = robot.thigh_length_m
        self.shank = robot.shank_length_m
        self.hip = {s: np.array(robot.joints[f'{s}_hip_yaw'].origin_xyz) for s in SIDES}
        self.reach = self.thigh + self.shank
        self._links = self._mass_chain()

    def _mass_chain(self) -> Dict[str, list]:
        chain = {}
        for s in SIDES:
            items = []
            for j in LEG_JOINTS:
                joint = self.robot.joints[f'{s}_{j}']
                link = self.robot.links[joint.child]
                items.append((joint, link))
            wheels = [(self.robot.joints[f'{s}_{w}'],
                       self.robot.links[self.robot.joints[f'{s}_{w}'].child])
                      for w in ('front_wheel', 'rear_wheel')]
            chain[s] = (items, wheels)
        return chain

    def inverse(self, side: str, foot_pos: Sequence[float], foot_rot: np.ndarray,
                strict: bool = True) -> np.ndarray:
        """
        Return the six joint angles [rad] that put the ``side`` ankle at ``foot_pos``.

        :param foot_pos: ankle point in base_link [m].
        :param foot_rot: foot orientation in base_link (3×3).
        :param strict: raise :class:`UnreachableError` when the ankle is beyond reach;
            otherwise stretch the leg as far as it goes toward the target.
        """
        p_hip = self.hip[side]
        rf = np.asarray(foot_rot, dtype=float)
        r = rf.T @ (p_hip - np.asarray(foot_pos, dtype=float))
        c = float(np.linalg.norm(r))
        a, b = self.thigh, self.shank
        if c > a + b - 1e-9 or c < abs(a - b) + 1e-9:
            if strict:
                raise UnreachableError(
                    f'{side} foot target {np.round(foot_pos, 4).tolist()} is {c:.4f} m from the '
                    f'hip; the leg reaches {abs(a - b):.3f} to {a + b:.3f} m')
            c = min(max(c, abs(a - b) + 1e-9), a + b - 1e-9)
            r = r / np.linalg.norm(r) * c
        c_knee = (c * c - a * a - b * b) / (2.0 * a * b)
        knee = float(np.arccos(np.clip(c_knee, -1.0, 1.0)))
        alpha = float(np.arcsin(np.clip(a / c * np.sin(np.pi - knee), -1.0, 1.0)))
        ankle_roll = float(np.arctan2(r[1], r[2]))
        if ankle_roll > np.pi / 2:
            ankle_roll -= np.pi
        elif ankle_roll < -np.pi / 2:
            ankle_roll += np.pi
        ankle_pitch = float(-np.arctan2(r[0], np.sign(r[2]) * np.hypot(r[1], r[2])) - alpha)
        rh = rf @ rot_x(-ankle_roll) @ rot_y(-ankle_pitch - knee)
        hip_yaw = float(np.arctan2(-rh[0, 1], rh[1, 1]))
        cz, sz = np.cos(hip_yaw), np.sin(hip_yaw)
        hip_roll = float(np.arctan2(rh[2, 1], -rh[0, 1] * sz + rh[1, 1] * cz))
        hip_pitch = float(np.arctan2(-rh[2, 0], rh[2, 2]))
        return np.array([hip_yaw, hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll])

    def forward(self, side: str, q: Sequence[float]) -> Tuple[np.ndarray, np.ndarray]:
        """
        Return the ``side`` ankle position [m] and foot rotation in base_link for angles ``q``.

        Walks the URDF chain (joint origins and axes), so it checks :meth:`inverse`.
        """
        frames = self._frames(side, q)
        return frames[-1][0], frames[-1][1]

    def _frames(self, side: str, q: Sequence[float]) -> list:
        items, _ = self._links[side]
        p = np.zeros(3)
        rot = np.eye(3)
        out = []
        for (joint, _link), angle in zip(items, q):
            p = p + rot @ np.array(joint.origin_xyz)
            rot = rot @ rpy_matrix(*joint.origin_rpy)
            axis = np.array(joint.axis)
            rot = rot @ _axis_angle(axis, float(angle))
            out.append((p.copy(), rot.copy()))
        return out

    def center_of_mass(self, q_left: Sequence[float], q_right: Sequence[float]) -> np.ndarray:
        """Return the whole robot's centre of mass in base_link [m] for the given leg angles."""
        total = self.robot.links['base_link'].mass * np.array(
            self.robot.links['base_link'].com_xyz)
        mass = self.robot.links['base_link'].mass + self.robot.links['imu_link'].mass
        for side, q in (('left', q_left), ('right', q_right)):
            items, wheels = self._links[side]
            frames = self._frames(side, q)
            for (joint, link), (p, rot) in zip(items, frames):
                total = total + link.mass * (p + rot @ np.array(link.com_xyz))
                mass += link.mass
            p_foot, r_foot = frames[-1]
            for joint, link in wheels:
                total = total + link.mass * (p_foot + r_foot @ np.array(joint.origin_xyz))
                mass += link.mass
        return total / mass


def _axis_angle(axis: np.ndarray, angle: float) -> np.ndarray:
    axis = axis / np.linalg.norm(axis)
    x, y, z = axis
    c, s = np.cos(angle), np.sin(angle)
    t = 1.0 - c
    return np.array([[t * x * x + c, t * x * y - s * z, t * x * z + s * y],
                     [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
                     [t * x * z - s * y, t * y * z + s * x, t * z * z + c]])
