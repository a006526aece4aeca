"""
The monitor's estimators: equation (17)'s inputs and terms, live, from the robot's readouts.

Per sample, as docs/equation17.md defines them (REP 103: travel is odom x):

* **the direction of travel**: the true centre of mass's horizontal velocity (below
  0.05 m/s: the torso's true heading). Ground truth.
* **which foot pushes**: the gait's step: 1-2 right, 4-5 left; 3 and 6 none (F_p = 0).
* **F_p** [N]: magnitude of the horizontal contact force on the pushing skate; **F_t**
  (``F_p_travel``) [N] its part along travel, signed; **N_s** [N] the stationary skate's
  normal force (left in steps 1-3, right in 4-6).
* **α** [rad]: angle in the ground plane between that force and the skate's long axis,
  folded into [0, π/2] (NaN while nothing pushes).
* **β** [rad]: angle in the ground plane between the pushing skate's long axis and the
  direction of travel, in [0, π/2]. The skate's axis comes from the joint encoders (leg
  FK) and the IMU attitude.
* **θ̈** [rad/s²]: mean angular acceleration of the stationary skate's two wheels, the
  backward difference of their mean rate, low-passed at ``THETA_DDOT_CUTOFF_HZ``.
* **measured ÿ** [m/s²]: the true centre of mass's acceleration along travel over the
  sample's period (the change of its velocity, from every link's mass and velocity);
  beside it the torso's (``y_ddot_torso``), the net horizontal contact force along travel
  over M_t (``y_ddot_contact``: Newton's check) and the sensors-only estimate
  (``y_ddot_sensed``: both skates' force/torque readings turned into odom by the IMU
  attitude and the encoders' leg kinematics, summed, along the attitude's heading, over
  M_t: what a robot without a motion-capture room can measure).

From these, the paper's A, B·θ̈, C and ÿ (skate_ros.eq17.model.paper_terms) and the
physically consistent model's ÿ (skate_ros.eq17.model.consistent_y_ddot);
skate_ros.eq17.compare compares them with the measured, per tick, over 0.1 s and per stroke.
"""

from array import array
import math
from typing import Dict, List, Mapping, Optional, Sequence

import numpy as np
from numpy.typing import ArrayLike

from skate_ros.eq17.compare import compare
from skate_ros.eq17.model import consistent_y_ddot, ModelConstants, paper_terms
from skate_ros.gait.balance import LowPass
from skate_ros.gait.kinematics import LegFrames, LegKinematics
from skate_ros.robot.description import Robot, SIDES
from skate_ros.robot.readouts import quat_to_rows
from skate_ros.robot.sensors import sensor_spec

THETA_DDOT_CUTOFF_HZ = 10.0
KEEP_SAMPLES = 1024     # observe_readouts' samples evaluated in one batch, at most
#: The travel direction is the CoM's velocity above this speed [m/s], else the heading.
MOVING_MPS = 0.05
#: /skate/eq17's entries, in order.
LABELS = ('F_p', 'alpha', 'beta', 'theta_ddot', 'A', 'B_theta_ddot', 'C', 'y_ddot_model',
          'y_ddot_measured', 'y_ddot_consistent', 'y_ddot_torso', 'y_ddot_contact',
          'y_ddot_sensed')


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
        self._com_prev: Optional[tuple] = None
        self._torso_prev: Optional[tuple] = None
        self._theta_filter = LowPass(THETA_DDOT_CUTOFF_HZ, self.dt)
        # Each sample's inputs and step, packed (8 bytes a value, not a Python float's 32).
        self._inputs: Dict[str, array] = {k: array('d') for k in INPUTS}
        self._steps = array('q')
        self._terms_cache: Optional[Dict[str, np.ndarray]] = None
        self._kept: List[tuple] = []     # the samples (RAW), not yet evaluated

    def skate_axes(self, leg_positions: Mapping[str, float],
                   orientation: Sequence[float]) -> Dict[str, np.ndarray]:
        """Return each skate's long axis in odom from the encoders and the IMU attitude."""
        left, right = ([leg_positions[n] for n in names] for names in self._leg_names)
        return self._axes(self.kin.frames(left, right), orientation)

    @staticmethod
    def _axes(legs: LegFrames, orientation: Sequence[float]) -> Dict[str, tuple]:
        """Return each skate's long axis in odom: the torso's rotation of its foot's x axis."""
        (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = quat_to_rows(
            [float(v) for v in orientation])
        out = {}
        for side, ((fx, _, _), (fy, _, _), (fz, _, _)) in zip(SIDES, legs.feet):
            out[side] = (r00 * fx + r01 * fy + r02 * fz, r10 * fx + r11 * fy + r12 * fz,
                         r20 * fx + r21 * fy + r22 * fz)
        return out

    def observe(self, step: int, foot_forces: Mapping[str, Sequence[float]],
                skate_axes: Mapping[str, Sequence[float]],
                wheel_rates: Mapping[str, Sequence[float]],
                com_velocity: Sequence[float], torso_velocity: Sequence[float],
                torso_yaw: float, sensed_forces: Optional[Mapping[str, Sequence[float]]] = None,
                sensed_heading: Optional[float] = None) -> None:
        """
        Record one sample's readouts; the estimators run on them when next needed.

        :param step: the gait step, 1-6.
        :param foot_forces: each skate's contact force in odom [N], the mean over the
            sample's period (what its force/torque sensor reads, turned into odom).
        :param skate_axes: each skate's long axis in odom.
        :param wheel_rates: each skate's two wheel rates [rad/s], forward positive.
        :param com_velocity: the true centre of mass's velocity in odom [m/s].
        :param torso_velocity: the torso's true velocity in odom [m/s].
        :param torso_yaw: the torso's true heading [rad], for travel below 0.05 m/s.
        :param sensed_forces: each skate's force [N] in odom as the robot's sensors alone
            give it (its F/T reading turned by the IMU attitude and the leg kinematics);
            default ``foot_forces``.
        :param sensed_heading: the torso's heading [rad] from the IMU attitude, the
            sensors' direction of travel; default ``torso_yaw``.
        """
        sensed = foot_forces if sensed_forces is None else sensed_forces
        (lfx, lfy, lfz), (rfx, rfy, rfz) = ((float(v) for v in foot_forces[s][:3])
                                            for s in SIDES)
        (lax, lay), (rax, ray) = ((float(v) for v in skate_axes[s][:2]) for s in SIDES)
        lw, rw = (0.5 * (float(wheel_rates[s][0]) + float(wheel_rates[s][1])) for s in SIDES)
        self._keep((int(step), lfx, lfy, lfz, rfx, rfy, rfz,
                    float(sensed['left'][0]), float(sensed['left'][1]),
                    float(sensed['right'][0]), float(sensed['right'][1]),
                    lax, lay, rax, ray, lw, rw,
                    float(com_velocity[0]), float(com_velocity[1]),
                    float(torso_velocity[0]), float(torso_velocity[1]), float(torso_yaw),
                    float(torso_yaw if sensed_heading is None else sensed_heading)))

    def _keep(self, row: tuple) -> None:
        self._kept.append(row)
        self._terms_cache = None
        if len(self._kept) == KEEP_SAMPLES:
            self._evaluate_kept()

    def estimate(self, step: int, foot_forces: Mapping[str, Sequence[float]],
                 skate_axes: Mapping[str, Sequence[float]],
                 wheel_rates: Mapping[str, Sequence[float]],
                 com_velocity: Sequence[float], torso_velocity: Sequence[float],
                 torso_yaw: float, sensed_forces: Optional[Mapping[str, Sequence[float]]] = None,
                 sensed_heading: Optional[float] = None) -> Dict[str, float]:
        """
        Return one sample's inputs and terms (the keys of ``LABELS`` and more).

        The arguments are :meth:`observe`'s; this records the sample and evaluates it.
        """
        self.observe(step, foot_forces, skate_axes, wheel_rates, com_velocity, torso_velocity,
                     torso_yaw, sensed_forces, sensed_heading)
        self._evaluate_kept()
        inputs = {k: v[-1] for k, v in self._inputs.items()}
        return {k: float(v) for k, v in _model_terms(self.consts, inputs).items()}

    def update(self, phase, torso, joints, feet, imu, com,
               legs: Optional[LegFrames] = None) -> Dict[str, float]:
        """
        Estimate from the world's readouts (in-process runs): see :meth:`estimate`.

        :param com: the world's true centre of mass (:class:`skate_ros.robot.readouts.ComState`).
        :param legs: the leg frames of this tick's encoders, if already computed.
        """
        self.observe_readouts(phase, torso, joints, feet, imu, com, legs)
        self._evaluate_kept()
        inputs = {k: v[-1] for k, v in self._inputs.items()}
        return {k: float(v) for k, v in _model_terms(self.consts, inputs).items()}

    def observe_readouts(self, phase, torso, joints, feet, imu, com,
                         legs: Optional[LegFrames] = None) -> None:
        """
        Keep a sample of the world's readouts; the estimators run on it later, in a batch.

        The arguments are SkateWorld's readouts: the gait ``phase``, ``torso`` (truth),
        the encoders ``joints``, ``feet``, ``imu`` (its ``orientation`` the attitude the
        monitor is to use: the controller's estimate) and ``com`` (truth). The skates'
        axes and their sensed forces come from the encoders' leg frames (``legs``, if
        already computed) and that attitude; each sensed force is the skate's F/T reading
        in its foot frame (``feet[side].force`` turned back by the foot's own pose, as
        sim_node publishes it) turned into odom by them.
        """
        if legs is None:
            legs = self.kin.frames(*([joints.positions[joints.names.index(n)] for n in names]
                                     for names in self._leg_names))
        att = quat_to_rows([float(v) for v in imu.orientation])
        axes, sensed = {}, {}
        for k, side in enumerate(SIDES):
            foot = feet[side]
            (f00, f01, f02), (f10, f11, f12), (f20, f21, f22) = legs.feet[k]
            # The foot frame's rotation in odom by the attitude and the encoders: att · foot.
            rot = [[a0 * f00 + a1 * f10 + a2 * f20, a0 * f01 + a1 * f11 + a2 * f21,
                    a0 * f02 + a1 * f12 + a2 * f22] for a0, a1, a2 in att]
            axes[side] = (rot[0][0], rot[1][0], rot[2][0])
            # The F/T reading in its foot frame: the odom force turned back by the true pose.
            fx, fy, fz = foot.values[0:3]
            (t00, t01, t02), (t10, t11, t12), (t20, t21, t22) = quat_to_rows(foot.values[12:16])
            local = (t00 * fx + t10 * fy + t20 * fz, t01 * fx + t11 * fy + t21 * fz,
                     t02 * fx + t12 * fy + t22 * fz)
            sensed[side] = tuple(r0 * local[0] + r1 * local[1] + r2 * local[2]
                                 for r0, r1, r2 in rot[:2])
        (r00, _, _), (r10, _, _), _ = att
        self.observe(phase.step, {s: feet[s].values[0:3] for s in SIDES}, axes,
                     {s: feet[s].wheel_rates for s in SIDES}, com.velocity,
                     torso.values[7:10], torso.yaw_rad, sensed, math.atan2(r10, r00))

    def _evaluate_kept(self) -> None:
        """Run the estimators over the samples kept, in one vectorised pass."""
        if not self._kept:
            return
        r = np.array(self._kept, dtype=float).T
        self._kept = []
        (step, lfx, lfy, lfz, rfx, rfy, rfz, lsx, lsy, rsx, rsy, lax, lay, rax, ray,
         rate_l, rate_r, cvx, cvy, tvx, tvy, yaw, heading) = r
        right, left = np.isin(step, (1, 2)), np.isin(step, (4, 5))
        push = right | left
        ref_left = np.isin(step, (1, 2, 3))     # the stationary skate: left in steps 1-3
        # The travel direction: the CoM's horizontal velocity, the torso's heading when slow.
        speed = np.hypot(cvx, cvy)
        moving = speed > MOVING_MPS
        safe = np.where(moving, speed, 1.0)
        tx = np.where(moving, cvx / safe, np.cos(yaw))
        ty = np.where(moving, cvy / safe, np.sin(yaw))
        # The pushing skate's long axis in odom and its contact force.
        ax, ay = np.where(right, rax, lax), np.where(right, ray, lay)
        px, py = np.where(right, rfx, lfx), np.where(right, rfy, lfy)
        f_p = np.where(push, np.hypot(px, py), 0.0)
        alpha = np.where(push & (f_p > self.push_force_min_n), _ground_angles(px, py, ax, ay),
                         np.nan)
        beta = np.where(push, _ground_angles(ax, ay, tx, ty), np.nan)
        f_travel = np.where(push, px * tx + py * ty, 0.0)
        n_s = np.where(ref_left, lfz, rfz)
        f_stationary = np.where(ref_left, lfx * tx + lfy * ty, rfx * tx + rfy * ty)
        # θ̈: each skate's mean wheel rate differenced against its own last one.
        last = self._rate_prev
        prev_l = np.concatenate(([last.get('left', np.nan)], rate_l[:-1]))
        prev_r = np.concatenate(([last.get('right', np.nan)], rate_r[:-1]))
        raw = (np.where(ref_left, rate_l, rate_r) - np.where(ref_left, prev_l, prev_r)) / self.dt
        if not last:
            raw[0] = 0.0
        self._rate_prev = {'left': float(rate_l[-1]), 'right': float(rate_r[-1])}
        # The CoM's and the torso's accelerations along travel: each velocity's change over
        # the sample's period (the period the skates' mean forces cover), along travel.
        com_acc, self._com_prev = _along(cvx, cvy, tx, ty, self._com_prev, self.dt)
        torso_acc, self._torso_prev = _along(tvx, tvy, tx, ty, self._torso_prev, self.dt)
        m = self.consts.mass_kg
        contact = ((lfx + rfx) * tx + (lfy + rfy) * ty) / m
        sensed = ((lsx + rsx) * np.cos(heading) + (lsy + rsy) * np.sin(heading)) / m
        inputs = (f_p, alpha, beta, self._theta_filter.series(raw), f_travel, n_s,
                  f_stationary, com_acc, torso_acc, contact, sensed)
        for k, v in zip(INPUTS, inputs):
            self._inputs[k].frombytes(np.ascontiguousarray(v, dtype=float).tobytes())
        self._steps.frombytes(step.astype(np.int64).tobytes())

    @property
    def history(self) -> Dict[str, np.ndarray]:
        """Return every sample's inputs and terms so far as arrays, by label."""
        self._evaluate_kept()
        if self._terms_cache is None:
            inputs = {k: np.array(v, dtype=float) for k, v in self._inputs.items()}
            self._terms_cache = _model_terms(self.consts, inputs)
        return self._terms_cache

    @property
    def steps(self) -> np.ndarray:
        """Return every sample's gait step (1-6), as observed."""
        self._evaluate_kept()
        return np.array(self._steps, dtype=int)

    def summary(self, last_s: Optional[float] = None) -> dict:
        """
        Return the run's comparison of the models with the CoM's acceleration.

        See :func:`skate_ros.eq17.compare.compare`: per tick, over 0.1 s means and per
        stroke, each model against the true CoM's ÿ and against the sensed estimate.

        :param last_s: compare only the last this many seconds of samples [s] (the first
            of them skipped as compare skips a run's start); None: the whole run. A live
            monitor's periodic report uses a window: over the whole run its cost grows with
            the run (at 500 Hz in one process, the period of /joint_states' jitter grew
            from 0.35 to 1.29 ms over 100 s as the report took longer).
        """
        if last_s is None:
            return compare(self.history, self.steps, self.dt, self.consts)
        self._evaluate_kept()
        n = max(1, int(round(last_s / self.dt)))
        # Copies of the tails: a view would hold the arrays' buffers and stop them growing.
        inputs = {k: np.array(v[-n:], dtype=float) for k, v in self._inputs.items()}
        steps = np.array(self._steps[-n:], dtype=int)
        return compare(_model_terms(self.consts, inputs), steps, self.dt, self.consts)


INPUTS = ('F_p', 'alpha', 'beta', 'theta_ddot', 'F_p_travel', 'N_s', 'F_stationary_travel',
          'y_ddot_measured', 'y_ddot_torso', 'y_ddot_contact', 'y_ddot_sensed')
#: The models' terms :attr:`Eq17Monitor.history` gives beside the INPUTS, per sample.
TERMS = ('A', 'B_theta_ddot', 'C', 'y_ddot_model', 'y_ddot_consistent')


def _along(vx: np.ndarray, vy: np.ndarray, tx: np.ndarray, ty: np.ndarray,
           prev: Optional[tuple], dt: float) -> tuple:
    """
    Return each sample's velocity change over ``dt`` along (tx, ty) [m/s²], and the last.

    ``prev`` is the velocity (x, y) [m/s] before the first sample (None: the first
    sample's change is 0).
    """
    px = np.concatenate(([vx[0] if prev is None else prev[0]], vx[:-1]))
    py = np.concatenate(([vy[0] if prev is None else prev[1]], vy[:-1]))
    return ((vx - px) * tx + (vy - py) * ty) / dt, (float(vx[-1]), float(vy[-1]))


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
    out = dict(inputs)
    out.update({
        'A': terms.A, 'B_theta_ddot': terms.B_theta_ddot, 'C': terms.C,
        'y_ddot_model': terms.y_ddot,
        'y_ddot_consistent': consistent_y_ddot(consts, inputs['F_p_travel'], inputs['N_s']),
    })
    return out
