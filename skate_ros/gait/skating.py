"""
DShapeGait: the paper's six-step skating motion with balance, as 12 joint setpoints.

Each control tick takes what a real robot senses (IMU sample, joint encoders, the two
skates' contact forces, the wheel odometry's speed) and returns the 12 leg joints' target
angles and rates. The feet are planned in a level frame whose origin is the torso origin,
laterally and fore-aft relative to the centre of mass (from the encoders through the URDF's
masses), then mapped into the torso frame by the tilt loop, then through the closed-form
leg inverse kinematics. Nothing here touches the simulator.
"""

from dataclasses import dataclass
import math
from typing import Dict, Mapping, Optional

import numpy as np

from skate_ros.config import ConfigError
from skate_ros.gait.balance import (capture_offset, lever_share, LoadSharing, LowPass,
                                    roll_pitch_yaw, TiltCompensation)
from skate_ros.gait.kinematics import LegKinematics, rot_x, rot_y, rot_z, UnreachableError
from skate_ros.gait.params import (balance_params, BalanceParams, gait_params,
                                   GaitParams)
from skate_ros.gait.paths import d_offset, push_splay, smoothstep
from skate_ros.gait.phase import GaitPhase, phase_at
from skate_ros.readouts import ImuSample, JointReadout
from skate_ros.robot import Robot, SIDES

SIGN = {'left': 1.0, 'right': -1.0}


@dataclass(frozen=True)
class GaitCommand:
    """One tick's output: leg joint targets [rad] and rates [rad/s], and what led to them."""

    positions: np.ndarray
    velocities: np.ndarray
    phase: GaitPhase
    splay_rad: float
    feet_level: Dict[str, np.ndarray]
    load_delta_m: float
    capture_inside_m: float = float('nan')   # capture point inside the stance line [m]
    holding: bool = False                    # the lift-off is held for balance
    roll_rad: float = 0.0                    # the IMU's torso roll [rad]


class DShapeGait:
    """The six-step D-shape skating gait with its balance loops."""

    def __init__(self, robot: Robot, params: Optional[GaitParams] = None,
                 balance: Optional[BalanceParams] = None) -> None:
        """
        Build the gait for ``robot``; parameters default to its configuration file.

        :raises ConfigError: when a parameter is out of range or the D is unreachable.
        """
        src = robot.config.path.name
        self.robot = robot
        self.params = params or gait_params(robot.config.raw, src)
        self.balance = balance or balance_params(robot.config.raw, src)
        self.kin = LegKinematics(robot)
        self.dt = 1.0 / self.params.control_rate_hz
        self.names = robot.leg_joint_names
        self._check_reachable()
        pose = robot.config.initial_pose
        ankle = self.kin.forward('left', [pose.get(n, 0.0) for n in robot.leg_joints('left')])
        self._stand_height = self._hip_z() - float(ankle[0][2]) + self._ankle_z()
        self.reset()

    def reset(self) -> None:
        """Start again from standing at time 0."""
        self.tilt = TiltCompensation(self.balance, self.dt)
        self.load = LoadSharing(self.balance, self.dt)
        self.com_filter = LowPass(10.0, self.dt)
        self.com_vel_filter = LowPass(8.0, self.dt)
        self._rel_yaw = dict.fromkeys(SIDES, 0.0)
        self._rel_lift = 0.0
        self._com_prev = {}
        self._est_prev = {}
        self.est_vel_filter = LowPass(8.0, self.dt)
        self._capture_inside = None
        self._clock = 0.0
        self._last_time = None
        self._waited = 0.0
        self._holding = False
        self._stroke = 0
        self._sized_stroke = -1
        self._speed_scale = 1.0
        self._splay = 0.0
        self._landing = 0.0
        self._q_prev = None
        self.enabled = True

    # -- the plan -------------------------------------------------------------------------
    def _ankle_z(self) -> float:
        """Ankle height of a flat skate above the floor [m]."""
        return self.robot.ankle_to_axle_m + self.robot.wheel_radius_m

    def _hip_z(self) -> float:
        return self.robot.joints['left_hip_yaw'].origin_xyz[2]

    def _check_reachable(self) -> None:
        """Refuse parameters whose D takes a foot out of the leg's reach."""
        p = self.params
        drop = p.hip_height_m - self._ankle_z()
        hip_y = abs(self.robot.hip_offset_y_m)
        worst_out = p.stance_width_m / 2 + p.push_width_m * 1.15 - hip_y + p.com_inside_m
        reach = math.sqrt(drop ** 2 + worst_out ** 2 + (p.push_length_m * 1.15) ** 2)
        lift_reach = drop - p.lift_height_m
        if reach > self.kin.reach * 0.995:
            raise ConfigError(
                f'{self.robot.config.path.name}: gait.push_width_m / gait.hip_height_m: the '
                f"D takes the ankle {reach:.3f} m from the hip, beyond the leg's "
                f'{self.kin.reach:.3f} m (lower hip_height_m or push_width_m)')
        if lift_reach < abs(self.kin.thigh - self.kin.shank) + 0.02:
            raise ConfigError(
                f'{self.robot.config.path.name}: gait.lift_height_m: lifting '
                f'{p.lift_height_m:g} m folds the leg beyond its range')

    def _advance_clock(self, time_s: float) -> GaitPhase:
        """
        Advance the gait's own clock to ``time_s``, holding it before a lift-off.

        The pushing skate leaves the floor only once the capture point of the centre of
        mass lies inside the stationary skate's line by ``capture_min_m`` to
        ``capture_max_m`` (it will then fall toward the returning skate, not over the
        stationary one); until then, for at most ``max_wait_s``, both skates stay down.
        """
        p, b = self.params, self.balance
        dt = max(time_s - (self._last_time or 0.0), 0.0)
        self._last_time = time_s
        now = phase_at(p, self._clock)
        ahead = phase_at(p, self._clock + dt)
        lifting = ahead.in_air and not now.in_air and ahead.stroke == now.stroke
        xi = self._capture_inside
        ready = xi is None or b.capture_min_m <= xi <= b.capture_max_m
        self._holding = lifting and not ready and self._waited < b.max_wait_s
        if self._holding:
            self._waited += dt
            return now
        if not ahead.in_air and ahead.ground_phase < 0.5:
            self._waited = 0.0
        self._clock += dt
        return ahead

    def command(self, time_s: float, imu: ImuSample, joints: JointReadout,
                foot_forces: Mapping[str, float], speed_mps: float) -> GaitCommand:
        """
        Return the leg targets for this tick.

        :param time_s: time since the gait started [s].
        :param imu: the IMU sample (orientation imu_link → odom; gyro in imu_link).
        :param joints: the joint encoders (the 12 leg joints are read by name).
        :param foot_forces: each skate's vertical contact force [N], by side.
        :param speed_mps: forward speed from the wheel odometry [m/s].
        """
        p, b = self.params, self.balance
        # Rates are differenced over the time since the last tick: the control period,
        # unless the ticks came irregularly (over ROS, on a loaded machine).
        gap = self.dt if self._last_time is None else time_s - self._last_time
        dt = self.dt if abs(gap - self.dt) <= 0.25 * self.dt else max(gap, 0.25 * self.dt)
        ph = self._advance_clock(time_s)
        scale = smoothstep(time_s / p.start_ramp_s) if p.start_ramp_s > 0 else 1.0
        if ph.stroke != self._sized_stroke:
            # Each stroke's D is sized at its start from the measured speed: full-size
            # pushes from rest bounced the skater off its skates.
            self._sized_stroke = ph.stroke
            grow = smoothstep(max(speed_mps, 0.0) / p.push_full_speed_mps) \
                if p.push_full_speed_mps > 0 else 1.0
            self._speed_scale = p.push_scale_at_rest + (1.0 - p.push_scale_at_rest) * grow
        scale *= self._speed_scale
        if not self.enabled:
            scale = 0.0
        if ph.stroke != self._stroke:
            self._stroke = ph.stroke
            self.load.hand_over()
        roll, pitch, yaw = roll_pitch_yaw(np.asarray(imu.orientation))
        r_level_to_torso = self.tilt.update(roll, pitch, ph.in_air).T
        # The torso's measured attitude (no yaw), for estimating where the CoM is.
        r_tilt = rot_y(pitch) @ rot_x(roll)
        r_plan = r_level_to_torso.T

        q = dict(zip(joints.names, np.asarray(joints.positions).tolist()))
        q_left = [q[n] for n in self.robot.leg_joints('left')]
        q_right = [q[n] for n in self.robot.leg_joints('right')]
        com_torso = self.kin.center_of_mass(q_left, q_right)
        ankles = {'left': self.kin.forward('left', q_left)[0],
                  'right': self.kin.forward('right', q_right)[0]}
        # The feet are planned from the CoM mapped through the tilt loop's rotation.
        com = self.com_filter(r_plan @ com_torso)
        stat, push = ph.stationary, ph.pushing
        s_sign = SIGN[stat]
        # CoM velocity over the stationary skate (plan frame), for landing and steering.
        rel_plan = com - r_plan @ ankles[stat]
        prev = self._com_prev.get(stat, rel_plan)
        com_vel = self.com_vel_filter((rel_plan - prev) / dt)
        self._com_prev = {stat: rel_plan}
        # Capture point inside the stationary skate's line (toward the pushing skate), from
        # the measured attitude [m]: it gates the lift-off (_advance_clock).
        rel = r_tilt @ (com_torso - ankles[stat])
        prev_est = self._est_prev.get(stat, rel)
        vel_est = self.est_vel_filter((rel - prev_est) / dt)
        self._est_prev = {stat: rel}
        tau = math.sqrt(max(float(-rel[2]), 0.05) / self.robot.gravity_mps2)
        self._capture_inside = -s_sign * float(rel[1] + tau * vel_est[1])

        offset = d_offset(p, ph.ground_phase, ph.air_phase, ph.in_air, scale)
        half = p.stance_width_m / 2.0
        c_lift = (half - p.com_inside_m) * scale
        if ph.in_air:
            c_target = c_lift
        else:
            # The CoM starts the push where the last stroke left it, com_inside_m inside the
            # skate that now pushes (continuous across the stroke boundary), and crosses to
            # com_inside_m inside the stationary skate's line over com_shift_fraction of the
            # push: the pushing skate carries weight while it pushes.
            c_target = c_lift * (2.0 * smoothstep(ph.ground_phase / p.com_shift_fraction)
                                 - 1.0)
        # Lateral places [m] of the skates relative to the CoM, level frame.
        y_stat = s_sign * (half - c_target)
        y_push_home = y_stat - s_sign * p.stance_width_m
        if ph.in_air:
            lat_speed = -s_sign * float(com_vel[1])  # toward the pushing side, > 0
            cap = capture_offset(lat_speed, p.hip_height_m, self.robot.gravity_mps2)
            self._landing = b.capture_gain * cap * smoothstep(ph.air_phase / 0.5) * scale
        else:
            self._landing = 0.0
        y_push = y_push_home - s_sign * (offset.out + self._landing)

        if not ph.in_air:
            self._splay = push_splay(p, offset, speed_mps) * scale
            yaw_push = self._splay
        else:
            yaw_push = self._splay * (1.0 - smoothstep(ph.air_phase / 0.7))
        lat = float(com_vel[1])
        # Steering: the stationary skate turns into a lateral fall (bicycle rule), harder
        # at speed (lean_steer_speed_gain per m/s of forward speed).
        k_steer = b.lean_steer_gain + b.lean_steer_speed_gain * max(speed_mps, 0.0)
        steer = min(max(k_steer * lat, -b.steer_limit_rad), b.steer_limit_rad)
        world_yaw = {stat: steer * scale, push: SIGN[push] * yaw_push}
        # Vertical: hips at hip_height; the load-sharing loop lengthens one leg.
        share_wanted = lever_share(0.0, y_stat, y_push)
        forces = [max(float(foot_forces.get(s, 0.0)), 0.0) for s in (stat, push)]
        total = sum(forces)
        share = forces[0] / total if total > 1e-3 else share_wanted
        delta = self.load.update(share_wanted, share, not ph.in_air and total > 1.0)
        # The skater crouches from its standing pose to hip_height_m over crouch_time_s
        # (at once it jolted the start); it stays crouched while the gait is disabled.
        crouch = smoothstep(time_s / p.crouch_time_s) if p.crouch_time_s > 0 else 1.0
        hip_height = self._stand_height + (p.hip_height_m - self._stand_height) * crouch
        z_foot = self._hip_z() - (hip_height - self._ankle_z())
        feet = {
            stat: np.array([com[0], com[1] + y_stat, z_foot - delta / 2.0]),
            push: np.array([com[0] - offset.back, com[1] + y_push,
                            z_foot + offset.up + delta / 2.0]),
        }
        # Skate yaws are set relative to the torso; a slow loop on the IMU's heading turns
        # both skates back toward the start heading.
        # Headings: a skate in the air is set down pointing along the start heading (IMU
        # yaw); a skate on the floor holds its heading in the world while the torso is
        # turned back over it, its relative yaw decaying at heading_gain [1/s].
        for side in SIDES:
            if ph.in_air and side == push:
                w = smoothstep(ph.air_phase / 0.7)
                self._rel_yaw[side] = (1 - w) * self._rel_lift + w * (-yaw)
            else:
                self._rel_yaw[side] -= b.heading_gain * self._rel_yaw[side] * self.dt
            self._rel_yaw[side] = min(max(self._rel_yaw[side], -b.steer_limit_rad * 2),
                                      b.steer_limit_rad * 2)
        if not ph.in_air:
            self._rel_lift = self._rel_yaw[push]
        yaws = {side: self._rel_yaw[side] + world_yaw[side] for side in SIDES}
        positions = np.zeros(12)
        for k, s in enumerate(('left', 'right')):
            p_t = r_level_to_torso @ feet[s]
            rot_t = r_level_to_torso @ rot_z(yaws[s])
            try:
                positions[6 * k:6 * k + 6] = self.kin.inverse(s, p_t, rot_t, strict=True)
            except UnreachableError:
                positions[6 * k:6 * k + 6] = self.kin.inverse(s, p_t, rot_t, strict=False)
        velocities = np.zeros(12) if self._q_prev is None else (positions - self._q_prev) / dt
        self._q_prev = positions
        return GaitCommand(positions=positions, velocities=velocities, phase=ph,
                           splay_rad=yaw_push if not ph.in_air else self._splay,
                           feet_level=feet, load_delta_m=delta,
                           capture_inside_m=self._capture_inside, holding=self._holding,
                           roll_rad=roll)
