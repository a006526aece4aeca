"""
The monitor's estimators: equation (17)'s inputs and terms, live, from the robot's readouts.

Per sample, as ``../shared/MODEL.md`` defines them (REP 103: travel is odom x):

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
from typing import Dict, Mapping, Optional, Sequence

import numpy as np

from skate_ros.gait.balance import LowPass
from skate_ros.gait.kinematics import LegKinematics
from skate_ros.model import agreement, consistent_y_ddot, ModelConstants, paper_terms
from skate_ros.readouts import quat_to_matrix
from skate_ros.robot import Robot, SIDES

THETA_DDOT_CUTOFF_HZ = 10.0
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
    a = np.asarray(u[:2], dtype=float)
    b = np.asarray(v[:2], dtype=float)
    na, nb = np.linalg.norm(a), np.linalg.norm(b)
    if na < 1e-9 or nb < 1e-9:
        return math.nan
    return float(math.acos(min(1.0, abs(float(a @ b)) / (na * nb))))


class Eq17Monitor:
    """Estimates equation (17)'s inputs and terms per sample, and their agreement over a run."""

    def __init__(self, robot: Robot, dt: float) -> None:
        """Monitor ``robot`` sampled every ``dt`` seconds."""
        if not (math.isfinite(dt) and dt > 0):
            raise ValueError(f'dt must be > 0 s, got {dt!r}')
        self.robot = robot
        self.consts = model_constants(robot)
        self.kin = LegKinematics(robot)
        self.dt = dt
        self.reset()

    def reset(self) -> None:
        """Forget the past samples."""
        self._rate_prev: Dict[str, float] = {}
        self._vel_prev: Optional[float] = None
        self._theta_filter = LowPass(THETA_DDOT_CUTOFF_HZ, self.dt)
        self._acc_filter = LowPass(THETA_DDOT_CUTOFF_HZ, self.dt)
        self._force_filter = LowPass(THETA_DDOT_CUTOFF_HZ, self.dt)
        self.history: Dict[str, list] = {k: [] for k in LABELS + (
            'y_ddot_consistent', 'y_ddot_contact')}

    def skate_axes(self, leg_positions: Mapping[str, float],
                   orientation: Sequence[float]) -> Dict[str, np.ndarray]:
        """Return each skate's long axis in odom from the encoders and the IMU attitude."""
        rot = quat_to_matrix(np.asarray(orientation, dtype=float))
        axes = {}
        for side in SIDES:
            q = [leg_positions[n] for n in self.robot.leg_joints(side)]
            axes[side] = rot @ self.kin.forward(side, q)[1][:, 0]
        return axes

    def estimate(self, step: int, foot_forces: Mapping[str, Sequence[float]],
                 skate_axes: Mapping[str, Sequence[float]],
                 wheel_rates: Mapping[str, Sequence[float]],
                 torso_velocity: Sequence[float], torso_yaw: float) -> Dict[str, float]:
        """
        Return one sample's terms (the keys of ``LABELS`` and two more).

        :param step: the gait step, 1-6.
        :param foot_forces: each skate's contact force in odom [N].
        :param skate_axes: each skate's long axis in odom.
        :param wheel_rates: each skate's two wheel rates [rad/s], forward positive.
        :param torso_velocity: the torso's velocity in odom [m/s].
        :param torso_yaw: the torso's heading [rad], for travel below 0.05 m/s.
        """
        push = pushing_side(step)
        v = np.asarray(torso_velocity, dtype=float)
        travel = v[:2] if np.hypot(v[0], v[1]) > 0.05 else np.array(
            [math.cos(torso_yaw), math.sin(torso_yaw)])
        travel = travel / np.linalg.norm(travel)
        if push:
            f = np.asarray(foot_forces[push], dtype=float)
            f_p = float(np.hypot(f[0], f[1]))
            alpha = ground_angle(f, skate_axes[push]) if f_p > 1e-3 else math.nan
            beta = ground_angle(skate_axes[push], travel)
        else:
            f_p, alpha, beta = 0.0, math.nan, math.nan
        # θ̈ of the stationary skate (between strokes: the one the gait calls stationary,
        # the left in steps 1-3 and the right in 4-6; no memory of earlier samples).
        ref = 'left' if int(step) in (1, 2, 3) else 'right'
        # Each skate's rate is differenced against its own last rate, never the other's.
        rates = {s: float(np.mean(wheel_rates[s])) for s in SIDES}
        prev = self._rate_prev.get(ref)
        raw = 0.0 if prev is None else (rates[ref] - prev) / self.dt
        self._rate_prev = rates
        theta_ddot = float(self._theta_filter(raw))
        v_travel = float(v[:2] @ travel)
        acc = 0.0 if self._vel_prev is None else (v_travel - self._vel_prev) / self.dt
        self._vel_prev = v_travel
        measured = float(self._acc_filter(acc))
        net = sum(np.asarray(foot_forces[s], dtype=float)[:2] for s in SIDES)
        contact = float(self._force_filter(float(net @ travel) / self.consts.mass_kg))
        a_ = 0.0 if math.isnan(alpha) else alpha
        b_ = math.pi / 2 if math.isnan(beta) else beta
        terms = paper_terms(self.consts, f_p, a_, b_, theta_ddot)
        sample = {
            'F_p': f_p, 'alpha': alpha, 'beta': beta, 'theta_ddot': theta_ddot,
            'A': float(terms.A), 'B_theta_ddot': float(terms.B_theta_ddot),
            'C': float(terms.C), 'y_ddot_model': float(terms.y_ddot),
            'y_ddot_measured': measured,
            'y_ddot_consistent': float(consistent_y_ddot(self.consts, f_p, a_, b_)),
            'y_ddot_contact': contact,
        }
        for k, val in sample.items():
            self.history[k].append(val)
        return sample

    def update(self, phase, torso, joints, feet, imu) -> Dict[str, float]:
        """Estimate from the world's readouts (in-process runs): see :meth:`estimate`."""
        legs = dict(zip(joints.names, joints.positions.tolist()))
        axes = self.skate_axes(legs, imu.orientation)
        return self.estimate(phase.step, {s: feet[s].force for s in SIDES}, axes,
                             {s: feet[s].wheel_rates for s in SIDES},
                             torso.linear_velocity, torso.yaw_rad)

    def summary(self) -> dict:
        """Return the run's agreement: the paper's and the consistent model's ÿ vs measured."""
        measured = np.asarray(self.history['y_ddot_measured'])
        paper = agreement(np.asarray(self.history['y_ddot_model']), measured)
        consistent = agreement(np.asarray(self.history['y_ddot_consistent']), measured)
        return {'rmse_mps2': paper['rmse_mps2'], 'correlation': paper['correlation'],
                'bias_mps2': paper['bias_mps2'], 'samples': paper['samples'],
                'consistent': consistent}
