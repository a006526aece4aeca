"""
The monitor's estimators: equation (17)'s inputs and terms, live, from the robot's readouts.

Per sample, as docs/equation17.md defines them (REP 103: travel is odom x):

* **which foot pushes**: the gait's step: 1-2 right, 4-5 left; 3 and 6 none (F_p = 0).
* **F_p** [N]: magnitude of the horizontal contact force on the pushing skate.
* **α** [rad]: angle in the ground plane between that force and the skate's long axis,
  folded into [0, π/2] (NaN while nothing pushes).
* **β** [rad]: angle in the ground plane between the pushing skate's long axis and the
  direction of travel (the torso's horizontal velocity; its heading below 0.05 m/s), in
  [0, π/2]. The skate's axis comes from the joint encoders (leg FK) and the IMU attitude.
* **θ̈** [rad/s²]: mean angular acceleration of the stationary skate's two wheels, the
  backward difference of their mean rate, low-passed at ``THETA_DDOT_CUTOFF_HZ``.
* **measured ÿ** [m/s²]: the torso's acceleration along the travel direction (backward
  difference of its velocity, same low-pass), and beside it the net horizontal contact
  force along travel divided by M_t.

From these, the paper's A, B·θ̈, C and ÿ (skate_ros.model.paper_terms) and the
physically consistent model's ÿ (skate_ros.model.consistent_y_ddot).
"""

import math
from typing import Dict, List, Mapping, Optional, Sequence

import numpy as np
from numpy.typing import ArrayLike

from skate_ros.gait.balance import LowPass
from skate_ros.gait.kinematics import LegFrames, LegKinematics
from skate_ros.model import agreement, consistent_y_ddot, ModelConstants, paper_terms
from skate_ros.robot import Robot, SIDES
from skate_ros.sensors import sensor_spec

THETA_DDOT_CUTOFF_HZ = 10.0
KEEP_SAMPLES = 1024     # observe_readouts' samples evaluated in one batch, at most
LABELS = ('F_p', 'alpha', 'beta', 'theta_ddot', 'A', 'B_theta_ddot', 'C', 'y_ddot_model',
          'y_ddot_measured')


def model_constants(robot: Robot) -> ModelConstants:
    """Return the model's constants from the robot (URDF masses, wheel; config μ_f, C_rr)."""
    return ModelConstants(mass_kg=robot.total_mass_kg, gravity_mps2=robot.gravity_mps2,
                          mu_f=robot.mu_f, c_rr=robot.c_rr,
                          wheel_inertia_kgm2=robot.wheel_inertia_kgm2,
                          wheel_radius_m=robot.wheel_radius_m)


def pushing_side(step: int) -> Optional[str]:
    """Return which skate pushes in gait step ``step`` (1-6), or None in steps 3 and 6."""
    return {1: 'right', 2: 'right', 4: 'left', 5: 'left'}.get(int(step))


def ground_angle(u: Sequence[float], v: Sequence[float]) -> float:
    """Return the angle [rad] in [0, π/2] between the horizontal parts of two lines u, v."""
    ax, ay, bx, by = float(u[0]), float(u[1]), float(v[0]), float(v[1])
    na, nb = math.hypot(ax, ay), math.hypot(bx, by)
    if not (na >= 1e-9 and nb >= 1e-9):     # a line too short, or NaN: no angle
        return math.nan
    return math.acos(min(1.0, abs(ax * bx + ay * by) / (na * nb)))


class Eq17Monitor:
    """
    Estimates equation (17)'s inputs and terms per sample, and their agreement over a run.

    Two ways in: :meth:`estimate` (or :meth:`update`) returns one sample's terms at once,
    as the ROS monitor node publishes them; :meth:`observe_readouts` only keeps the
    sample's readouts, and the estimators and the model run over all the kept samples in
    one vectorised pass when :attr:`history` (or any other method) next needs them (the
    in-process run, which needs the terms only for its record and summary). Both keep the
    same estimator state and give the same numbers, to rounding.
    """

    def __init__(self, robot: Robot, dt: float, kin: Optional[LegKinematics] = None) -> None:
        """
        Monitor ``robot`` sampled every ``dt`` seconds.

        :param kin: the leg kinematics to use (the gait's, to share one FK per tick);
            default: a new one for ``robot``.
        """
        if not (math.isfinite(dt) and dt > 0):
            raise ValueError(f'dt must be > 0 s, got {dt!r}')
        self.robot = robot
        self.consts = model_constants(robot)
        self.kin = kin or LegKinematics(robot)
        self.dt = dt
        # Below this horizontal force [N] nothing pushes (α is NaN): four times the noise of
        # a force read in the plane by the skate's F/T sensor (two axes), at least 1 mN.
        sensors = sensor_spec(robot.config.raw, robot.config.path.name)
        self.push_force_min_n = max(1e-3, 4.0 * math.sqrt(2.0) * sensors.noise_scale
                                    * sensors.wrench_force_noise_n)
        self._leg_names = (robot.leg_joints('left'), robot.leg_joints('right'))
        self.reset()

    def reset(self) -> None:
        """Forget the past samples."""
        self._rate_prev: Dict[str, float] = {}
        self._vel_prev: Optional[float] = None
        self._theta_filter = LowPass(THETA_DDOT_CUTOFF_HZ, self.dt)
        self._acc_filter = LowPass(THETA_DDOT_CUTOFF_HZ, self.dt)
        self._force_filter = LowPass(THETA_DDOT_CUTOFF_HZ, self.dt)
        self._inputs: Dict[str, list] = {k: [] for k in INPUTS}
        self._terms_cache: Optional[Dict[str, np.ndarray]] = None
        self._kept: List[tuple] = []     # observe_readouts' samples (RAW), not yet evaluated

    def skate_axes(self, leg_positions: Mapping[str, float],
                   orientation: Sequence[float]) -> Dict[str, np.ndarray]:
        """Return each skate's long axis in odom from the encoders and the IMU attitude."""
        left, right = ([leg_positions[n] for n in names] for names in self._leg_names)
        return self._axes(self.kin.frames(left, right), orientation)

    @staticmethod
    def _axes(legs: LegFrames, orientation: Sequence[float]) -> Dict[str, tuple]:
        """Return each skate's long axis in odom: the torso's rotation of its foot's x axis."""
        x, y, z, w = (float(v) for v in orientation)
        # The rotation matrix of the quaternion (x, y, z, w), written out.
        r00, r01, r02 = 1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)
        r10, r11, r12 = 2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)
        r20, r21, r22 = 2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)
        out = {}
        for side, ((fx, _, _), (fy, _, _), (fz, _, _)) in zip(SIDES, legs.feet):
            out[side] = (r00 * fx + r01 * fy + r02 * fz, r10 * fx + r11 * fy + r12 * fz,
                         r20 * fx + r21 * fy + r22 * fz)
        return out

    def observe(self, step: int, foot_forces: Mapping[str, Sequence[float]],
                skate_axes: Mapping[str, Sequence[float]],
                wheel_rates: Mapping[str, Sequence[float]],
                torso_velocity: Sequence[float], torso_yaw: float) -> None:
        """
        Record one sample's inputs (F_p, α, β, θ̈, measured ÿ); see :meth:`estimate`.

        :param step: the gait step, 1-6.
        :param foot_forces: each skate's contact force in odom [N].
        :param skate_axes: each skate's long axis in odom.
        :param wheel_rates: each skate's two wheel rates [rad/s], forward positive.
        :param torso_velocity: the torso's velocity in odom [m/s].
        :param torso_yaw: the torso's heading [rad], for travel below 0.05 m/s.
        """
        self._evaluate_kept()
        push = pushing_side(step)
        vx, vy = float(torso_velocity[0]), float(torso_velocity[1])
        speed = math.hypot(vx, vy)
        if speed > 0.05:
            tx, ty = vx / speed, vy / speed
        else:
            tx, ty = math.cos(torso_yaw), math.sin(torso_yaw)
        if push:
            f = foot_forces[push]
            f_p = math.hypot(float(f[0]), float(f[1]))
            alpha = ground_angle(f, skate_axes[push]) if f_p > self.push_force_min_n \
                else math.nan
            beta = ground_angle(skate_axes[push], (tx, ty))
        else:
            f_p, alpha, beta = 0.0, math.nan, math.nan
        # θ̈ of the stationary skate (between strokes: the one the gait calls stationary,
        # the left in steps 1-3 and the right in 4-6; no memory of earlier samples).
        ref = 'left' if int(step) in (1, 2, 3) else 'right'
        # Each skate's rate is differenced against its own last rate, never the other's.
        rates = {s: 0.5 * (float(wheel_rates[s][0]) + float(wheel_rates[s][1])) for s in SIDES}
        prev = self._rate_prev.get(ref)
        raw = 0.0 if prev is None else (rates[ref] - prev) / self.dt
        self._rate_prev = rates
        theta_ddot = float(self._theta_filter(raw))
        v_travel = vx * tx + vy * ty
        acc = 0.0 if self._vel_prev is None else (v_travel - self._vel_prev) / self.dt
        self._vel_prev = v_travel
        measured = float(self._acc_filter(acc))
        fl, fr = foot_forces['left'], foot_forces['right']
        net = (float(fl[0]) + float(fr[0])) * tx + (float(fl[1]) + float(fr[1])) * ty
        contact = float(self._force_filter(net / self.consts.mass_kg))
        for k, v in zip(INPUTS, (f_p, alpha, beta, theta_ddot, measured, contact)):
            self._inputs[k].append(v)
        self._terms_cache = None

    def estimate(self, step: int, foot_forces: Mapping[str, Sequence[float]],
                 skate_axes: Mapping[str, Sequence[float]],
                 wheel_rates: Mapping[str, Sequence[float]],
                 torso_velocity: Sequence[float], torso_yaw: float) -> Dict[str, float]:
        """
        Return one sample's terms (the keys of ``LABELS`` and two more).

        The arguments are :meth:`observe`'s; this records the sample and evaluates the
        model on it.
        """
        self.observe(step, foot_forces, skate_axes, wheel_rates, torso_velocity, torso_yaw)
        inputs = {k: v[-1] for k, v in self._inputs.items()}
        return {k: float(v) for k, v in _model_terms(self.consts, inputs).items()}

    def update(self, phase, torso, joints, feet, imu,
               legs: Optional[LegFrames] = None) -> Dict[str, float]:
        """
        Estimate from the world's readouts (in-process runs): see :meth:`estimate`.

        :param legs: the leg frames of this tick's encoders, if already computed.
        """
        return self.estimate(*self._readout_args(phase, torso, joints, feet, imu, legs))

    def observe_readouts(self, phase, torso, joints, feet, imu,
                         legs: Optional[LegFrames] = None) -> None:
        """
        Keep a sample of the world's readouts; the estimators run on it later, in a batch.

        The arguments are :meth:`update`'s (SkateWorld's readouts); the sample's inputs
        and terms appear in :attr:`history`, as :meth:`observe` would have made them.
        """
        if legs is None:
            legs = self.kin.frames(*([joints.positions[joints.names.index(n)] for n in names]
                                     for names in self._leg_names))
        (lx, _, _), (ly, _, _), (lz, _, _) = legs.feet[0]
        (rx, _, _), (ry, _, _), (rz, _, _) = legs.feet[1]
        fl, fr, tv = feet['left'].values, feet['right'].values, torso.values
        self._kept.append((phase.step, fl[0], fl[1], fr[0], fr[1]) + feet['left'].wheel_rates
                          + feet['right'].wheel_rates + tv[7:9] + tv[3:7]
                          + tuple(imu.orientation.tolist()) + (lx, ly, lz, rx, ry, rz))
        if len(self._kept) == KEEP_SAMPLES:
            self._evaluate_kept()

    def _evaluate_kept(self) -> None:
        """Run the estimators over the samples :meth:`observe_readouts` kept, in one pass."""
        if not self._kept:
            return
        r = np.array(self._kept, dtype=float).T
        self._kept = []
        (step, lfx, lfy, rfx, rfy, lw0, lw1, rw0, rw1, vx, vy, tqx, tqy, tqz, tqw,
         qx, qy, qz, qw, lx, ly, lz, rx, ry, rz) = r
        right, left = np.isin(step, (1, 2)), np.isin(step, (4, 5))
        push = right | left
        # The travel direction: the torso's horizontal velocity, its heading when slow.
        speed = np.hypot(vx, vy)
        moving = speed > 0.05
        safe = np.where(moving, speed, 1.0)
        yaw = np.arctan2(2.0 * (tqx * tqy + tqz * tqw), 1.0 - 2.0 * (tqy * tqy + tqz * tqz))
        tx = np.where(moving, vx / safe, np.cos(yaw))
        ty = np.where(moving, vy / safe, np.sin(yaw))
        # The pushing skate's long axis in odom (the IMU attitude's rotation of its foot's
        # x axis; the ground plane's part) and its contact force.
        fx, fy, fz = np.where(right, rx, lx), np.where(right, ry, ly), np.where(right, rz, lz)
        ax = ((1 - 2 * (qy * qy + qz * qz)) * fx + 2 * (qx * qy - qz * qw) * fy
              + 2 * (qx * qz + qy * qw) * fz)
        ay = (2 * (qx * qy + qz * qw) * fx + (1 - 2 * (qx * qx + qz * qz)) * fy
              + 2 * (qy * qz - qx * qw) * fz)
        px, py = np.where(right, rfx, lfx), np.where(right, rfy, lfy)
        f_p = np.where(push, np.hypot(px, py), 0.0)
        alpha = np.where(push & (f_p > self.push_force_min_n), _ground_angles(px, py, ax, ay),
                         np.nan)
        beta = np.where(push, _ground_angles(ax, ay, tx, ty), np.nan)
        # θ̈: each skate's mean wheel rate differenced against its own last one.
        rate_l, rate_r = 0.5 * (lw0 + lw1), 0.5 * (rw0 + rw1)
        ref_left = np.isin(step, (1, 2, 3))
        last = self._rate_prev
        prev_l = np.concatenate(([last.get('left', np.nan)], rate_l[:-1]))
        prev_r = np.concatenate(([last.get('right', np.nan)], rate_r[:-1]))
        raw = (np.where(ref_left, rate_l, rate_r) - np.where(ref_left, prev_l, prev_r)) / self.dt
        if not last:
            raw[0] = 0.0
        self._rate_prev = {'left': float(rate_l[-1]), 'right': float(rate_r[-1])}
        v_travel = vx * tx + vy * ty
        acc = np.diff(v_travel, prepend=np.nan if self._vel_prev is None
                      else self._vel_prev) / self.dt
        if self._vel_prev is None:
            acc[0] = 0.0
        self._vel_prev = float(v_travel[-1])
        net = (lfx + rfx) * tx + (lfy + rfy) * ty
        inputs = (f_p, alpha, beta, self._theta_filter.series(raw),
                  self._acc_filter.series(acc),
                  self._force_filter.series(net / self.consts.mass_kg))
        for k, v in zip(INPUTS, inputs):
            self._inputs[k].extend(v.tolist())
        self._terms_cache = None

    def _readout_args(self, phase, torso, joints, feet, imu, legs) -> tuple:
        if legs is None:
            axes = self.skate_axes(dict(zip(joints.names, joints.positions.tolist())),
                                   imu.orientation)
        else:
            axes = self._axes(legs, imu.orientation)
        return (phase.step, {s: feet[s].force for s in SIDES}, axes,
                {s: feet[s].wheel_rates for s in SIDES}, torso.linear_velocity,
                torso.yaw_rad)

    @property
    def history(self) -> Dict[str, np.ndarray]:
        """Return every sample's inputs and terms so far as arrays, by label (``LABELS``)."""
        self._evaluate_kept()
        if self._terms_cache is None:
            inputs = {k: np.asarray(v, dtype=float) for k, v in self._inputs.items()}
            self._terms_cache = _model_terms(self.consts, inputs)
        return self._terms_cache

    def summary(self) -> dict:
        """Return the run's agreement: the paper's and the consistent model's ÿ vs measured."""
        h = self.history
        measured = h['y_ddot_measured']
        paper = agreement(h['y_ddot_model'], measured)
        consistent = agreement(h['y_ddot_consistent'], measured)
        return {'rmse_mps2': paper['rmse_mps2'], 'correlation': paper['correlation'],
                'bias_mps2': paper['bias_mps2'], 'samples': paper['samples'],
                'consistent': consistent}


INPUTS = ('F_p', 'alpha', 'beta', 'theta_ddot', 'y_ddot_measured', 'y_ddot_contact')


def _ground_angles(ux: np.ndarray, uy: np.ndarray, vx: np.ndarray,
                   vy: np.ndarray) -> np.ndarray:
    """Return :func:`ground_angle` [rad] of the lines (ux, uy) and (vx, vy), elementwise."""
    na, nb = np.hypot(ux, uy), np.hypot(vx, vy)
    ok = (na >= 1e-9) & (nb >= 1e-9)
    with np.errstate(divide='ignore', invalid='ignore'):
        cos = np.minimum(1.0, np.abs(ux * vx + uy * vy) / (na * nb))
    return np.where(ok, np.arccos(np.where(ok, cos, 1.0)), np.nan)


def _model_terms(consts: ModelConstants, inputs: Mapping[str, ArrayLike]) -> dict:
    """Return the inputs and the models' terms (floats or arrays, as the inputs are)."""
    alpha = np.asarray(inputs['alpha'], dtype=float)
    beta = np.asarray(inputs['beta'], dtype=float)
    a_ = np.where(np.isnan(alpha), 0.0, alpha)
    b_ = np.where(np.isnan(beta), math.pi / 2, beta)
    f_p = inputs['F_p']
    terms = paper_terms(consts, f_p, a_, b_, inputs['theta_ddot'])
    return {
        'F_p': f_p, 'alpha': inputs['alpha'], 'beta': inputs['beta'],
        'theta_ddot': inputs['theta_ddot'],
        'A': terms.A, 'B_theta_ddot': terms.B_theta_ddot, 'C': terms.C,
        'y_ddot_model': terms.y_ddot, 'y_ddot_measured': inputs['y_ddot_measured'],
        'y_ddot_consistent': consistent_y_ddot(consts, f_p, a_, b_),
        'y_ddot_contact': inputs['y_ddot_contact'],
    }
