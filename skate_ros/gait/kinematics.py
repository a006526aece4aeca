"""
Kinematics of the skater's 6-DOF legs: analytic inverse kinematics, forward kinematics, CoM.

Each leg is hip yaw (z), hip roll (x), hip pitch (y), knee pitch (y), ankle pitch (y),
ankle roll (x), with the three hip axes meeting at the hip point and the two ankle axes at
the ankle point, as in ``urdf/skater.urdf``. That is the leg of Kajita et al.
("Introduction to Humanoid Robotics", ch. 2), whose closed-form inverse kinematics this
module uses. Positions are in the torso frame ``base_link`` [m]; the foot frame's origin is
the ankle point, x along the skate, z up when the foot is flat.
"""

import math
from typing import List, NamedTuple, Sequence, Tuple

import numpy as np

from skate_ros.robot.description import LEG_JOINTS, Robot, SIDES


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


class LegFrames(NamedTuple):
    """
    Both legs' foot frames and the robot's centre of mass for one set of angles.

    In base_link [m]; index 0 is the left leg, 1 the right. ``ankles[s]`` is the ankle
    point (the foot frame's origin), ``feet[s]`` the foot frame's rotation (rows),
    ``com`` the whole robot's centre of mass; plain tuples (cheap at the control rate),
    :meth:`ankle` and :meth:`foot` give arrays.
    """

    ankles: Tuple[Tuple[float, float, float], Tuple[float, float, float]]
    feet: Tuple[tuple, tuple]
    com: Tuple[float, float, float]

    def ankle(self, side: str) -> np.ndarray:
        """Return the ``side`` ankle point in base_link [m]."""
        return np.array(self.ankles[SIDE_INDEX[side]])

    def foot(self, side: str) -> np.ndarray:
        """Return the ``side`` foot frame's rotation in base_link (3×3)."""
        return np.array(self.feet[SIDE_INDEX[side]])


SIDE_INDEX = {'left': 0, 'right': 1}


class LegKinematics:
    """
    Closed-form IK and FK of both legs, with the dimensions read from the robot.

    The URDF's constant joint transforms (origins, origin rotations, axes) are read once;
    :meth:`frames` then computes both legs' frames and the centre of mass in one
    vectorised pass, and keeps the last answer for the same angles (the gait, the
    monitor and the recording of one control tick ask for the same encoders).
    """

    def __init__(self, robot: Robot) -> None:
        """Take the leg dimensions and link masses from ``robot`` (URDF)."""
        self.robot = robot
        self.thigh = robot.thigh_length_m
        self.shank = robot.shank_length_m
        self.hip = {s: np.array(robot.joints[f'{s}_hip_yaw'].origin_xyz) for s in SIDES}
        self._hip_lists = {s: self.hip[s].tolist() for s in SIDES}
        self.reach = self.thigh + self.shank
        self._prepare()
        self._last_q = None
        self._last = None

    def _prepare(self) -> None:
        """Read the constant parts of both chains from the URDF."""
        r = self.robot
        origins, fixed, axes, link_com, link_mass = [], [], [], [], []
        wheel_xyz, wheel_mass = [], []
        for s in SIDES:
            o, f, a, c, m = [], [], [], [], []
            for j in LEG_JOINTS:
                joint = r.joints[f'{s}_{j}']
                link = r.links[joint.child]
                o.append(joint.origin_xyz)
                f.append(rpy_matrix(*joint.origin_rpy))
                axis = np.asarray(joint.axis, dtype=float)
                a.append(axis / np.linalg.norm(axis))
                c.append(link.com_xyz)
                m.append(link.mass)
            origins.append(o)
            fixed.append(f)
            axes.append(a)
            link_com.append(c)
            link_mass.append(m)
            wheels = [r.joints[f'{s}_{w}'] for w in ('front_wheel', 'rear_wheel')]
            wheel_xyz.append([w.origin_xyz for w in wheels])
            wheel_mass.append([r.links[w.child].mass for w in wheels])
        self._origins = np.array(origins, dtype=float)           # (2, 6, 3)
        self._fixed = np.array(fixed, dtype=float)               # (2, 6, 3, 3)
        self._fixed_identity = bool((self._fixed == np.eye(3)).all())
        axes = np.array(axes, dtype=float)                       # (2, 6, 3)
        # R(axis, q) = c·I + s·[axis]× + (1 − c)·axis axisᵀ (Rodrigues), split by c, s.
        self._outer = np.einsum('ski,skj->skij', axes, axes)
        cross = np.zeros((2, 6, 3, 3))
        cross[..., 0, 1], cross[..., 0, 2] = -axes[..., 2], axes[..., 1]
        cross[..., 1, 0], cross[..., 1, 2] = axes[..., 2], -axes[..., 0]
        cross[..., 2, 0], cross[..., 2, 1] = -axes[..., 1], axes[..., 0]
        self._cross = cross
        self._eye_minus_outer = np.eye(3) - self._outer
        base = r.links['base_link']
        m_legs = np.array(link_mass, dtype=float)                # (2, 6)
        m_wheels = np.array(wheel_mass, dtype=float)             # (2, 2)
        self._link_com = np.array(link_com, dtype=float)         # (2, 6, 3)
        self._link_mass = m_legs
        self._wheel_xyz = np.array(wheel_xyz, dtype=float)       # (2, 2, 3)
        self._wheel_mass = m_wheels
        self._base_moment = base.mass * np.array(base.com_xyz, dtype=float)
        self._total_mass = (base.mass + r.links['imu_link'].mass + float(m_legs.sum())
                            + float(m_wheels.sum()))
        self._base_moment_list = self._base_moment.tolist()
        self._wheels_list = [list(zip(self._wheel_xyz[s].tolist(), self._wheel_mass[s].tolist()))
                             for s in (0, 1)]
        # The scalar walk needs every axis along a frame axis and no origin rotations.
        principal = np.isclose(np.abs(axes), 1.0).any(axis=-1).all()
        if principal and self._fixed_identity:
            self._principal = [
                [(tuple(self._origins[s, k].tolist()), _kind(self._origins[s, k]),
                  int(np.argmax(np.abs(axes[s, k]))),
                  float(np.sign(axes[s, k][np.argmax(np.abs(axes[s, k]))])),
                  tuple(self._link_com[s, k].tolist()), _kind(self._link_com[s, k]),
                  float(m_legs[s, k]))
                 for k in range(6)] for s in (0, 1)]
        else:
            self._principal = None

    def frames(self, q_left: Sequence[float], q_right: Sequence[float]) -> LegFrames:
        """
        Return both legs' foot frames and the centre of mass for the given angles [rad].

        :param q_left: the left leg's six angles, hip yaw to ankle roll.
        :param q_right: the right leg's, in the same order.
        """
        q = _floats(q_left) + _floats(q_right)
        if q == self._last_q:
            return self._last
        if self._principal is not None:
            out = self._frames_principal(q)
        else:
            out = self._frames_general(np.array(q).reshape(2, 6))
        self._last_q = q
        self._last = out
        return out

    def _frames_principal(self, q: List[float]) -> LegFrames:
        """
        Walk both chains in scalar maths (every axis a frame axis, no origin rotation).

        A joint origin or link CoM that is zero, or on the z axis only, skips the terms
        whose factors are exact zeros: adding them changed no bit (but a zero's sign).
        """
        mx, my, mz = self._base_moment_list
        ankles, feet = [], []
        for s in (0, 1):
            r00, r01, r02 = 1.0, 0.0, 0.0
            r10, r11, r12 = 0.0, 1.0, 0.0
            r20, r21, r22 = 0.0, 0.0, 1.0
            px = py = pz = 0.0
            for ((ox, oy, oz), o_kind, axis, sign, (cx, cy, cz), c_kind, mass), angle in zip(
                    self._principal[s], q[6 * s:6 * s + 6]):
                if o_kind == _ON_Z:
                    px += r02 * oz
                    py += r12 * oz
                    pz += r22 * oz
                elif o_kind == _ANY:
                    px += r00 * ox + r01 * oy + r02 * oz
                    py += r10 * ox + r11 * oy + r12 * oz
                    pz += r20 * ox + r21 * oy + r22 * oz
                angle *= sign
                c, n = math.cos(angle), math.sin(angle)
                # R ← R · R_axis(angle): only two columns change.
                if axis == 0:
                    r01, r02 = r01 * c + r02 * n, r02 * c - r01 * n
                    r11, r12 = r11 * c + r12 * n, r12 * c - r11 * n
                    r21, r22 = r21 * c + r22 * n, r22 * c - r21 * n
                elif axis == 1:
                    r00, r02 = r00 * c - r02 * n, r02 * c + r00 * n
                    r10, r12 = r10 * c - r12 * n, r12 * c + r10 * n
                    r20, r22 = r20 * c - r22 * n, r22 * c + r20 * n
                else:
                    r00, r01 = r00 * c + r01 * n, r01 * c - r00 * n
                    r10, r11 = r10 * c + r11 * n, r11 * c - r10 * n
                    r20, r21 = r20 * c + r21 * n, r21 * c - r20 * n
                if c_kind == _ZERO:
                    mx += mass * px
                    my += mass * py
                    mz += mass * pz
                elif c_kind == _ON_Z:
                    mx += mass * (px + r02 * cz)
                    my += mass * (py + r12 * cz)
                    mz += mass * (pz + r22 * cz)
                else:
                    mx += mass * (px + r00 * cx + r01 * cy + r02 * cz)
                    my += mass * (py + r10 * cx + r11 * cy + r12 * cz)
                    mz += mass * (pz + r20 * cx + r21 * cy + r22 * cz)
            for (wx, wy, wz), mass in self._wheels_list[s]:
                mx += mass * (px + r00 * wx + r01 * wy + r02 * wz)
                my += mass * (py + r10 * wx + r11 * wy + r12 * wz)
                mz += mass * (pz + r20 * wx + r21 * wy + r22 * wz)
            ankles.append((px, py, pz))
            feet.append(((r00, r01, r02), (r10, r11, r12), (r20, r21, r22)))
        m = self._total_mass
        return LegFrames(ankles=tuple(ankles), feet=tuple(feet), com=(mx / m, my / m, mz / m))

    def _frames_general(self, q: np.ndarray) -> LegFrames:
        """Walk both chains with matrices: any joint axes and origin rotations."""
        c, s = np.cos(q)[..., None, None], np.sin(q)[..., None, None]
        joint_rot = self._fixed @ (self._outer + c * self._eye_minus_outer + s * self._cross)
        rot = np.empty((2, 6, 3, 3))
        rot[:, 0] = joint_rot[:, 0]
        for k in range(1, 6):
            np.matmul(rot[:, k - 1], joint_rot[:, k], out=rot[:, k])
        # Joint k's origin: the sum of the earlier frames' rotations of the origins.
        step = np.empty((2, 6, 3))
        step[:, 0] = self._origins[:, 0]
        step[:, 1:] = np.einsum('skij,skj->ski', rot[:, :-1], self._origins[:, 1:])
        pos = np.cumsum(step, axis=1)
        link_com = pos + np.einsum('skij,skj->ski', rot, self._link_com)
        wheels = pos[:, -1, None, :] + np.einsum('sij,swj->swi', rot[:, -1], self._wheel_xyz)
        moment = (self._base_moment + np.einsum('sk,ski->i', self._link_mass, link_com)
                  + np.einsum('sw,swi->i', self._wheel_mass, wheels))
        return LegFrames(ankles=(tuple(pos[0, -1].tolist()), tuple(pos[1, -1].tolist())),
                         feet=(tuple(map(tuple, rot[0, -1].tolist())),
                               tuple(map(tuple, rot[1, -1].tolist()))),
                         com=tuple((moment / self._total_mass).tolist()))

    def inverse(self, side: str, foot_pos: Sequence[float], foot_rot: np.ndarray,
                strict: bool = True) -> np.ndarray:
        """
        Return the six joint angles [rad] that put the ``side`` ankle at ``foot_pos``.

        :param foot_pos: ankle point in base_link [m].
        :param foot_rot: foot orientation in base_link (3×3).
        :param strict: raise :class:`UnreachableError` when the ankle is beyond reach;
            otherwise stretch the leg as far as it goes toward the target.
        """
        return np.array(self.inverse_list(side, foot_pos, foot_rot, strict))

    def inverse_list(self, side: str, foot_pos: Sequence[float], foot_rot: Sequence,
                     strict: bool = True) -> List[float]:
        """Return :meth:`inverse`'s six angles [rad] as a list (scalar maths, no arrays)."""
        hx, hy, hz = self._hip_lists[side]
        # Tuples (the gait's: of floats) are taken as they are; anything else as floats.
        fx, fy, fz = foot_pos if type(foot_pos) is tuple else (float(v) for v in foot_pos)
        (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = (
            foot_rot if type(foot_rot) is tuple
            else ((float(a), float(b), float(c)) for a, b, c in foot_rot))
        # r = Rfᵀ (p_hip − p_foot): the hip seen from the ankle, in the foot frame.
        dx, dy, dz = hx - fx, hy - fy, hz - fz
        rx = r00 * dx + r10 * dy + r20 * dz
        ry = r01 * dx + r11 * dy + r21 * dz
        rz = r02 * dx + r12 * dy + r22 * dz
        c = math.sqrt(rx * rx + ry * ry + rz * rz)
        a, b = self.thigh, self.shank
        if c > a + b - 1e-9 or c < abs(a - b) + 1e-9:
            if strict:
                raise UnreachableError(
                    f'{side} foot target {[round(v, 4) for v in (fx, fy, fz)]} is {c:.4f} m '
                    f'from the hip; the leg reaches {abs(a - b):.3f} to {a + b:.3f} m')
            c_new = min(max(c, abs(a - b) + 1e-9), a + b - 1e-9)
            rx, ry, rz = rx / c * c_new, ry / c * c_new, rz / c * c_new
            c = c_new
        c_knee = (c * c - a * a - b * b) / (2.0 * a * b)
        knee = math.acos(min(max(c_knee, -1.0), 1.0))
        alpha = math.asin(min(max(a / c * math.sin(math.pi - knee), -1.0), 1.0))
        ankle_roll = math.atan2(ry, rz)
        if ankle_roll > math.pi / 2:
            ankle_roll -= math.pi
        elif ankle_roll < -math.pi / 2:
            ankle_roll += math.pi
        sign_z = 1.0 if rz > 0 else (-1.0 if rz < 0 else 0.0)
        ankle_pitch = -math.atan2(rx, sign_z * math.hypot(ry, rz)) - alpha
        # Rh = Rf · Rx(−ankle_roll) · Ry(−ankle_pitch − knee): the hip's frame.
        ca, sa = math.cos(-ankle_roll), math.sin(-ankle_roll)
        b_ang = -ankle_pitch - knee
        cb, sb = math.cos(b_ang), math.sin(b_ang)
        m00, m02 = cb, sb
        m10, m11, m12 = sa * sb, ca, -sa * cb
        m20, m21, m22 = -ca * sb, sa, ca * cb
        h01 = r01 * m11 + r02 * m21
        h11 = r11 * m11 + r12 * m21
        h21 = r21 * m11 + r22 * m21
        h20 = r20 * m00 + r21 * m10 + r22 * m20
        h22 = r20 * m02 + r21 * m12 + r22 * m22
        hip_yaw = math.atan2(-h01, h11)
        cz, sz = math.cos(hip_yaw), math.sin(hip_yaw)
        hip_roll = math.atan2(h21, -h01 * sz + h11 * cz)
        hip_pitch = math.atan2(-h20, h22)
        return [hip_yaw, hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll]

    def forward(self, side: str, q: Sequence[float]) -> Tuple[np.ndarray, np.ndarray]:
        """
        Return the ``side`` ankle position [m] and foot rotation in base_link for angles ``q``.

        Walks the URDF chain (joint origins and axes), so it checks :meth:`inverse`.
        """
        zeros = np.zeros(6)
        f = self.frames(q, zeros) if side == 'left' else self.frames(zeros, q)
        return f.ankle(side), f.foot(side)


_ZERO, _ON_Z, _ANY = 0, 1, 2    # a constant vector: zero, along z only, or any


def _kind(v: np.ndarray) -> int:
    """Return which of _ZERO, _ON_Z and _ANY the constant 3-vector ``v`` is."""
    if not np.any(v):
        return _ZERO
    return _ON_Z if not np.any(v[:2]) else _ANY


def _floats(values: Sequence[float]) -> List[float]:
    """Return ``values`` as a list of Python floats (fast for numpy arrays)."""
    if isinstance(values, np.ndarray):
        return values.astype(float, copy=False).tolist()
    return [float(v) for v in values]
