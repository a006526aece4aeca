"""
DShapeGait: the paper's six-step skating motion with balance, as 12 joint setpoints.

Each control tick takes what a real robot senses (IMU sample, joint encoders, the two
skates' contact forces, the wheel odometry's speed) and returns the 12 leg joints' target
angles and rates. The feet are planned in a level frame whose origin is the torso origin,
laterally and fore-aft relative to the centre of mass (from the encoders through the URDF's
masses), then mapped into the torso frame by the tilt loop, then through the closed-form
leg inverse kinematics. Nothing here touches the simulator.
"""

import math
from typing import Dict, Mapping, NamedTuple, Optional, Tuple

import numpy as np

from skate_ros.gait.attitude import AttitudeEstimator, floor_normal
from skate_ros.gait.balance import capture_offset, LowPass, TiltCompensation
from skate_ros.gait.clock import StrokeClock
from skate_ros.gait.kinematics import LegKinematics, SIDE_INDEX, UnreachableError
from skate_ros.gait.laws import effort_lever, highest_lift_m, plough_share, stroke_for
from skate_ros.gait.params import (balance_params, BalanceParams, gait_params,
                                   GaitParams)
from skate_ros.gait.paths import d_offset, push_splay, smoothstep
from skate_ros.gait.phase import GaitPhase, phase_at
from skate_ros.gait.speed import SpeedLoop
from skate_ros.gait.steering import SIGN, Steering
from skate_ros.robot.config import ConfigError
from skate_ros.robot.description import Robot, SIDES
from skate_ros.robot.readouts import ImuSample, JointReadout

LANDING_BLEND = 0.3     # share of the push over which a landing offset fades
#: The effort (0..1) a stroke keeps at the least while turning: above 0, so that it
#: strokes (an effort of 0 glides); the least D and a push that only keeps pace.
TURN_EFFORT = 1e-3
#: Both skates count as down and loaded, for the attitude's floor normal, while each
#: carries at least this share of the two skates' load.
DOUBLE_SUPPORT_SHARE = 0.1
#: The roll trim's rate [1/s per rad of heading error]: the roll at which the skater runs
#: straight is learned by integrating the heading error (see :meth:`DShapeGait._sense`).
ROLL_TRIM_RATE = 0.02
#: ... within this of the estimated level [rad] (mounting tolerances are 0.5-1.5 deg).
ROLL_TRIM_LIMIT = math.radians(2.5)
#: ... from a heading error clipped to this [rad].
TRIM_ERROR_MAX = 0.1
#: The plough's toe-in (laws.plough_share) turns in and out at most this fast [rad/s]: the
#: full toe-in in about 0.2 s, no jolt of the hip yaws when the brake starts.
PLOUGH_RATE = 1.0


class GaitCommand(NamedTuple):
    """One tick's output: leg joint targets [rad] and rates [rad/s], and what led to them."""

    positions: np.ndarray
    velocities: np.ndarray
    phase: GaitPhase
    splay_rad: float
    feet_level: Dict[str, np.ndarray]
    capture_inside_m: float = float('nan')   # capture point inside the stance line [m]
    holding: bool = False                    # the lift-off is held for balance
    push_held: bool = False                  # the push waits for the stationary skate's load
    roll_rad: float = 0.0                    # the IMU's torso roll [rad]
    heading_rad: float = 0.0                 # the commanded heading (odom, unwrapped) [rad]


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
        #: sqrt(g L) [m/s], the speed of Froude number 1 for this leg.
        self._froude_speed = math.sqrt(robot.gravity_mps2 * robot.leg_length_m)
        pose = robot.config.initial_pose
        ankle = self.kin.forward('left', [pose.get(n, 0.0) for n in robot.leg_joints('left')])
        self._stand_height = self._hip_z() - float(ankle[0][2]) + self._ankle_z()
        self._stand_pose = np.array([pose.get(n, 0.0) for n in self.names])
        # A skate's wheels press into the floor by its load over this [N/m] (its two
        # urethane wheels' stiffness, the robot's configuration).
        self._wheel_stiffness = 2.0 * robot.config.world.wheel_stiffness_npm
        #: How fast [m/s] a foot can rise or fall in the crouch (_foot_rise_mps).
        self._rise_mps = self._foot_rise_mps()
        self.reset()

    def reset(self) -> None:
        """Start again from standing at time 0 (calibrating the IMU again first)."""
        self.attitude = AttitudeEstimator(self.dt, self.robot.gravity_mps2)
        self._start_s = None        # when the strokes' clock started [s]; None: calibrating
        if getattr(self, '_stored_calibration', False):
            self.attitude.use_stored()
            self._start_s = 0.0
        self._roll_trim = 0.0
        self.tilt = TiltCompensation(self.balance, self.dt)
        self.com_filter_x = LowPass(10.0, self.dt)
        self.com_filter_y = LowPass(10.0, self.dt)
        self.com_vel_filter = LowPass(8.0, self.dt)
        self._com_prev = (None, 0.0)
        self._est_prev = (None, 0.0)
        self.est_vel_filter = LowPass(8.0, self.dt)
        self._capture_inside = None
        self.clock = StrokeClock(self.params, self.balance, self.dt)
        self._plough = 0.0          # both skates' toe-in while gliding to brake [rad]
        self._stat_share = 1.0      # the stationary skate's share of the load, last tick
        self._stroke = 0
        self._sized_stroke = -1
        self._splay = 0.0
        self._landing = 0.0
        self._landed = 0.0
        self._scale = None          # the D's scale at the last tick; None: no tick yet
        self._scale_from = None     # the last stroke's D scale; None: the first stroke's own
        p = self.params
        self.speed_loop = SpeedLoop.from_params(p, self.dt)
        self._stroke_effort = 1.0
        self._stroke_least = p.effort_min_scale
        # A driver's speed target [m/s] (/cmd_vel) in place of gait.target_speed_mps; None:
        # the parameter's. Kept across reset(): it is the driver's, not the gait's state.
        self.target_speed_mps = getattr(self, 'target_speed_mps', None)
        # A driver's yaw-rate target [rad/s] (REP 103: + turns left); None: straight on.
        self.target_yaw_rate_radps = getattr(self, 'target_yaw_rate_radps', None)
        self.steering = Steering(self.params, self.balance, self.dt)
        self._speed = 0.0           # the odometry's forward speed of this tick [m/s]
        self._q_prev = None
        self._names_seen = None
        self.last_legs = None       # the leg frames of the last tick's encoders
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
        if self.balance.capture_min_m > p.stance_width_m:
            raise ConfigError(
                f'{self.robot.config.path.name}: balance.capture_min_m '
                f'({self.balance.capture_min_m:g}) must not exceed gait.stance_width_m '
                f'({p.stance_width_m:g}): a lift-off would never be ready')
        if lift_reach < abs(self.kin.thigh - self.kin.shank) + 0.02:
            raise ConfigError(
                f'{self.robot.config.path.name}: gait.lift_height_m: lifting '
                f'{p.lift_height_m:g} m folds the leg beyond its range')

    def command(self, time_s: float, imu: ImuSample, joints: JointReadout,
                foot_forces: Mapping[str, float], speed_mps: float) -> GaitCommand:
        """
        Return the leg targets for this tick: sense, phase, plan the CoM, place feet, IK.

        For its first :attr:`AttitudeEstimator.start_s` the skater stands still in its
        standing pose while the IMU is calibrated (:meth:`_calibrate`); the strokes'
        clock starts after it.

        :param time_s: time since the gait started [s].
        :param imu: the raw IMU sample (gyro and specific force in the part's axes).
        :param joints: the joint encoders (the 12 leg joints are read by name).
        :param foot_forces: each skate's vertical contact force [N], by side.
        :param speed_mps: forward speed from the wheel odometry [m/s].
        """
        if self._start_s is None:
            return self._calibrate(time_s, imu, joints, foot_forces)
        time_s = max(time_s - self._start_s, 0.0)
        dt = self.clock.tick_period(time_s)
        self._speed = speed_mps
        ph, scale = self._phase(time_s, speed_mps)
        if scale == 0.0:
            # A glide (above the target speed, or disabled): both skates stay down and the
            # balance loops run as in double support, though the clock runs on.
            ph = ph._replace(in_air=False, ground_phase=1.0, air_phase=0.0)
        sense = self._sense(time_s, imu, joints, ph, dt, foot_forces)
        self.steering.steer(time_s, sense.yaw, self.target_yaw_rate_radps or 0.0,
                            self.speed_loop.speed_mps, self._target_mps())
        c_target = self._plan_com(ph, scale)
        feet, yaws, splay = self._place_feet(time_s, ph, scale, sense, c_target,
                                             foot_forces, speed_mps)
        positions = self._solve_ik(feet, yaws, sense.plan_rows)
        velocities = np.zeros(12) if self._q_prev is None else (positions - self._q_prev) / dt
        self._q_prev = positions
        return GaitCommand(positions=positions, velocities=velocities, phase=ph,
                           splay_rad=splay, feet_level=feet,
                           capture_inside_m=self._capture_inside, holding=self.clock.holding,
                           push_held=self.clock.push_holding,
                           roll_rad=sense.roll, heading_rad=self.steering.heading)

    def use_stored_calibration(self) -> None:
        """
        Start without standing still to calibrate: the ideal part's calibration, kept.

        The strokes' clock then starts at time 0 (this reset and every later one). For
        the plan's unit tests and for ideal sensors; a real part needs its calibration.
        """
        self._stored_calibration = True
        self.reset()

    def _calibrate(self, time_s: float, imu: ImuSample, joints: JointReadout,
                   foot_forces: Mapping[str, float]) -> GaitCommand:
        """
        Stand still and calibrate the IMU; return the standing command.

        The tick that ends the calibration stands too; the strokes' clock starts at the next.

        The floor's normal in the torso comes from the four wheels (:meth:`_floor_normal`).
        """
        legs = self.last_legs = self.kin.frames(*self.leg_angles(joints))
        if self.attitude.calibrate(time_s, imu, self._floor_normal(legs, foot_forces)):
            self._start_s = time_s + self.dt    # the strokes' clock starts at the next tick
        return self._stand_command(time_s)

    def _stand_command(self, time_s: float) -> GaitCommand:
        """Return the command that holds the standing pose (both skates down, no stroke)."""
        ph = phase_at(self.params, 0.0)._replace(in_air=False, ground_phase=0.0)
        feet = {side: np.array(self.last_legs.ankles[SIDE_INDEX[side]]) for side in SIDES}
        return GaitCommand(positions=self._stand_pose.copy(), velocities=np.zeros(12),
                           phase=ph, splay_rad=0.0, feet_level=feet,
                           roll_rad=self.attitude.roll, heading_rad=0.0)

    # -- the steps of one tick ------------------------------------------------------------
    def _phase(self, time_s: float, speed_mps: float) -> Tuple[GaitPhase, float]:
        """
        Advance the gait's clock; return the phase and the D's scale (0..1) for this tick.

        From rest the strokes grow over ``start_ramp_s``. At each stroke's start its period
        and least D follow from the target (:func:`~skate_ros.gait.laws.stroke_for`: the
        push's outward speed in proportion to the target), and it latches the speed loop's
        effort (0..1, :class:`~skate_ros.gait.speed.SpeedLoop`), which sizes the D between
        that least and full size and sets how hard the stroke pushes
        (:func:`~skate_ros.gait.paths.push_splay`); at 0 the skater glides. A disabled
        gait keeps the D at 0.
        """
        p = self.params
        ph = self.clock.advance(time_s, self._stat_share, self._capture_inside)
        scale = smoothstep(time_s / p.start_ramp_s) if p.start_ramp_s > 0 else 1.0
        target = self._target_mps()
        if ph.stroke != self._sized_stroke:
            self._sized_stroke = ph.stroke
            effort = self.speed_loop.effort
            if self.steering.turning and target > 0.0:
                # A turn is made by the landings, and a glide makes none: while turning
                # the skater strokes on, at the least D and a push that keeps pace.
                effort = max(effort, TURN_EFFORT)
            self._stroke_effort = effort
            # The stroke is timed for the speed its push aims at (the measured speed plus
            # the effort's share of the margin, as the splay aims: _place_feet), its least
            # D for the target. Timed for the target plus that share instead, a skater held
            # back uphill took strokes as short as at 1.45 m/s while rolling at 0.1-0.5 m/s:
            # 15 of 20 nominal worlds held 0.95 m/s and 1 of 20 wide ones fell (seeds
            # 1000-1019), against 16 of 20 and none. Never for more than Froude 1
            # (sqrt(g L)): asked 2.0 m/s, strokes timed for 2.45 m/s fell within 5.3 s.
            # A turn is made by the landings, and a landing turns the skater only as far as
            # it rolls along the landed skate before the next: while turning, the stroke is
            # timed for the speed itself, as the push keeps pace. Timed for the push's aim,
            # the strokes were as short as at full effort (the turn slows the skater), and
            # at 0.6 m/s 1 of 20 turns made 90 deg within 15 % of the asked rate's time; 18
            # of 20 so (bench/bench_turn.py --speed 0.6).
            ahead = 0.0 if self.steering.turning else effort * p.speed_margin_mps
            aim = min(self.speed_loop.speed_mps + ahead, self._froude_speed)
            plan = stroke_for(p, aim, self._hip_rate())
            self._stroke_least = stroke_for(p, target).least
            self.clock.set_stroke(plan)
            self.speed_loop.lever = effort_lever(p, self._stroke_least)
        # The speed loop (speed.py): the strokes' effort (0..1); at 0 (and at once when
        # asked to stop) the skater glides on both skates from the next stroke on.
        self.speed_loop.update(target, speed_mps)
        # The effort sets how hard the strokes push (their splay, _place_feet) and, down
        # to the least D, how big they are: strokes shrunk to a fifth of full size near a
        # target below the default fell in 1 of 10 straight runs at 0.4 m/s and in 3 of
        # 20 turning; full-size ones fell at 0.2 m/s (docs/notes.md, speed loop). At an
        # effort of 0 the skater glides.
        e, least = self._stroke_effort, self._stroke_least
        scale *= (least + (1.0 - least) * e) if e > 0.0 else 0.0
        if not self.enabled:
            scale = 0.0
        if ph.stroke != self._stroke:
            self._stroke = ph.stroke
            # The skate that just landed, now stationary, starts where it touched down:
            # its landing offset is carried into this stroke and blended out.
            self._landed = self._landing
            self._landing = 0.0
            # The D's scale changes from one stroke to the next (the speed loop's effort,
            # the target); the CoM's sideways plan starts from the last stroke's
            # (_plan_com) and blends to this one's.
            self._scale_from = self._scale
        self._scale = scale
        return ph, scale

    def _foot_rise_mps(self) -> float:
        """
        Return the fastest [m/s] a foot can rise or fall in the crouch, the URDF's limits.

        The leg's joints turn at dq/dz per metre of foot height (the IK's, by differences,
        foot under the hip at ``hip_height_m``); the first to reach its velocity limit
        bounds the rise (the knee: 13 rad/m against 7 rad/s, 0.53 m/s). The slower leg's.
        """
        drop = self.params.hip_height_m - self._ankle_z()
        level, dz = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)), 1e-4
        rise = math.inf
        for side in SIDES:
            hx, hy, hz = self.kin.hip[side].tolist()
            q0 = self.kin.inverse_list(side, (hx, hy, hz - drop), level, strict=False)
            q1 = self.kin.inverse_list(side, (hx, hy, hz - drop + dz), level, strict=False)
            for name, a, b in zip(self.robot.leg_joints(side), q0, q1):
                rate = abs(b - a) / dz
                if rate > 1e-6:
                    rise = min(rise, self.robot.joints[name].velocity / rate)
        return 0.0 if math.isinf(rise) else rise

    def _hip_rate(self) -> float:
        """Return the hip roll's velocity limit [rad/s], the URDF's (the slower leg's)."""
        return min(self.robot.joints[f'{s}_hip_roll'].velocity for s in SIDES)

    def _target_mps(self) -> float:
        """Return the speed target [m/s]: the driver's, else ``gait.target_speed_mps``."""
        t = self.target_speed_mps
        return self.params.target_speed_mps if t is None else t

    def _sense(self, time_s: float, imu: ImuSample, joints: JointReadout, ph: GaitPhase,
               dt: float, foot_forces: Mapping[str, float]) -> '_Sensed':
        """
        Estimate from the IMU and the encoders: attitude, the CoM and how it moves.

        The feet are planned from the CoM mapped through the tilt loop's rotation (the
        plan frame); the capture point inside the stationary skate's line, from the
        measured attitude, gates the lift-off (skate_ros.gait.clock). Scalar maths: of
        the CoM's motion over the stationary skate only its sideways part is used.
        """
        legs = self.last_legs = self.kin.frames(*self.leg_angles(joints))
        level = None if ph.in_air else self._floor_normal(legs, foot_forces)
        roll, pitch, yaw = self.attitude.update(imu, level)
        # The roll at which the skater runs straight. A skater leaning carves: a roll
        # error of 0.3 deg (a mounting error, the estimate's bias) held the heading 7 deg
        # off and the speed loop saturated at 0.7 m/s. The heading error integrated
        # into a roll trim takes out any such constant lean (not while turning, where the
        # heading leads on purpose).
        steering = self.steering
        if steering.yaw is not None and not steering.turning:
            # Learned once the skater is under way (over a second start_ramp_s, as turns are
            # let in), on the error clipped: the start's heading swing (10-15 deg) is the
            # heading loop's to take out, not a lean's.
            p = self.params
            fade = smoothstep(time_s / p.start_ramp_s - 1.0) if p.start_ramp_s > 0.0 else 1.0
            err = min(max(steering.heading - steering.yaw, -TRIM_ERROR_MAX), TRIM_ERROR_MAX)
            self._roll_trim += ROLL_TRIM_RATE * fade * err * dt
            self._roll_trim = min(max(self._roll_trim, -ROLL_TRIM_LIMIT), ROLL_TRIM_LIMIT)
        roll -= self._roll_trim
        (p00, p01, p02), (p10, p11, p12), _ = self.tilt.update_rows(roll, pitch, ph.in_air)
        cx, cy, cz = legs.com
        stat = ph.stationary
        ax, ay, az = legs.ankles[SIDE_INDEX[stat]]
        com_x = self.com_filter_x(p00 * cx + p01 * cy + p02 * cz)
        com_y = self.com_filter_y(p10 * cx + p11 * cy + p12 * cz)
        # CoM velocity over the stationary skate (plan frame), for landing and steering.
        # Not the capture estimate's below (measured attitude, unfiltered CoM): with that
        # one for landing and steering too, 20 of 20 seeded 20 s runs fell.
        rel_plan_y = com_y - (p10 * ax + p11 * ay + p12 * az)
        prev_side, prev = self._com_prev
        if prev_side != stat:
            prev = rel_plan_y
        com_vel_y = self.com_vel_filter((rel_plan_y - prev) / dt)
        self._com_prev = (stat, rel_plan_y)
        # Capture point inside the stationary skate's line (toward the pushing skate) [m],
        # from the measured attitude Ry(pitch)·Rx(roll) of the CoM over the skate.
        cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
        dx, dy, dz = cx - ax, cy - ay, cz - az
        rel_y = cr * dy - sr * dz
        rel_z = -sp * dx + cp * sr * dy + cp * cr * dz
        prev_side, prev = self._est_prev
        if prev_side != stat:
            prev = rel_y
        vel_est_y = self.est_vel_filter((rel_y - prev) / dt)
        self._est_prev = (stat, rel_y)
        tau = math.sqrt(max(-rel_z, 0.05) / self.robot.gravity_mps2)
        self._capture_inside = -SIGN[stat] * (rel_y + tau * vel_est_y)
        return _Sensed(roll=roll, yaw=yaw, plan_rows=self.tilt.rows, com=(com_x, com_y),
                       com_vel_y=com_vel_y)

    def _floor_normal(self, legs, foot_forces: Mapping[str, float]) -> Optional[tuple]:
        """
        Return the floor's normal in the torso from the wheels, or None in single support.

        Both skates count as down while each carries :data:`DOUBLE_SUPPORT_SHARE` of
        their load; each skate's wheels are pressed in by its load over their stiffness.
        """
        f_left = float(foot_forces.get('left', 0.0))
        f_right = float(foot_forces.get('right', 0.0))
        least = DOUBLE_SUPPORT_SHARE * (f_left + f_right)
        if not (f_left > least and f_right > least):
            return None
        k = self._wheel_stiffness
        return floor_normal(legs, self.robot.ankle_to_axle_m, (f_left / k, f_right / k))

    def leg_angles(self, joints: JointReadout) -> Tuple[np.ndarray, np.ndarray]:
        """Return the left and right legs' six encoder angles [rad], read by name."""
        if joints.names is not self._names_seen:
            index = {n: k for k, n in enumerate(joints.names)}
            self._leg_index = (np.array([index[n] for n in self.robot.leg_joints('left')]),
                               np.array([index[n] for n in self.robot.leg_joints('right')]))
            self._names_seen = joints.names
        q = np.asarray(joints.positions, dtype=float)
        return q[self._leg_index[0]], q[self._leg_index[1]]

    def _plan_com(self, ph: GaitPhase, scale: float) -> float:
        """
        Return where the CoM is planned sideways [m], toward the stationary skate's side.

        The CoM starts the push where the last stroke left it, com_inside_m inside the
        skate that now pushes (continuous across the stroke boundary), and crosses to
        com_inside_m inside the stationary skate's line over the push: the pushing skate
        carries weight while it pushes. In the air it stays there.
        Both places are sized by the D's scale; the push starts from the last stroke's
        place, sized by that stroke's scale, so the plan does not step when the scale
        (the speed loop's effort) changes at the stroke change.
        """
        p = self.params
        inside = p.stance_width_m / 2.0 - p.com_inside_m
        c_lift = inside * scale
        if ph.in_air:
            return c_lift
        start = c_lift if self._scale_from is None else inside * self._scale_from
        shift = smoothstep(ph.ground_phase)
        return c_lift * shift - start * (1.0 - shift)

    def _place_feet(self, time_s: float, ph: GaitPhase, scale: float, sense: '_Sensed',
                    c_target: float, foot_forces: Mapping[str, float],
                    speed_mps: float) -> tuple:
        """
        Return the feet's targets (level frame), their yaws and the splay.

        The pushing skate follows the D beside the stationary one; in the air it lands
        where the capture point says. The pushing skate is turned out by the splay; the
        stationary skate steers into a lateral fall (bicycle rule, harder at speed).
        """
        p, b = self.params, self.balance
        stat, push = ph.stationary, ph.pushing
        s_sign = SIGN[stat]
        sp = self.clock.stroke_params
        offset = d_offset(sp, ph.ground_phase, ph.air_phase, ph.in_air, scale,
                          highest_lift_m(sp, self._rise_mps))
        # Lateral places [m] of the skates relative to the CoM, level frame. The stationary
        # skate's landing offset fades over the first LANDING_BLEND of the push.
        carried = self._landed * (1.0 - smoothstep(ph.ground_phase / LANDING_BLEND)) \
            if not ph.in_air else 0.0
        y_home = s_sign * (p.stance_width_m / 2.0 - c_target)
        y_stat = y_home + s_sign * carried
        y_push_home = y_home - s_sign * p.stance_width_m
        if ph.in_air:
            lat_speed = -s_sign * sense.com_vel_y  # toward the pushing side, > 0
            cap = capture_offset(lat_speed, p.hip_height_m, self.robot.gravity_mps2)
            self._landing = b.capture_gain * cap * smoothstep(ph.air_phase / 0.5) * scale
        y_push = y_push_home - s_sign * (offset.out + self._landing)
        if not ph.in_air:
            # The splay follows the skater's speed, the speed loop's low-passed odometry:
            # the raw odometry swings within a stroke, at 0.2 m/s from -0.1 to 0.5 m/s
            # tick to tick, and turned the pushing skate by 0.4 rad in 5 ms; the hip yaw's
            # reaction turned the skater 10-20° off its heading (docs/notes.md, gait).
            # It aims the effort's share of the margin ahead, but never beyond Froude 1, as
            # the strokes are timed (_phase): asked 2.0 m/s, a push aiming 0.45 m/s ahead
            # at 1.2 m/s fell at 39.8 s (seed 1001).
            v = self.speed_loop.speed_mps
            margin = min(self._stroke_effort * p.speed_margin_mps,
                         max(self._froude_speed - v, 0.0))
            self._splay = push_splay(self.clock.stroke_params, offset, v, 1.0, margin) * scale
            yaw_push = self._splay
        else:
            yaw_push = self._splay * (1.0 - smoothstep(ph.air_phase / 0.7))
        # The bicycle rule's gain grows with the forward speed, Froude-scaled.
        k_steer = b.lean_steer_gain * (1.0 + max(speed_mps, 0.0) / self._froude_speed)
        steer = min(max(k_steer * sense.com_vel_y, -b.steer_limit_rad), b.steer_limit_rad)
        # A skate just set down was placed for the CoM's sideways speed (the landing offset,
        # capture_gain); the bicycle rule takes over as that offset blends out, over
        # LANDING_BLEND of the push. Steered at once as well, the loaded skate swung to the
        # steering limit and back within 50 ms of its landing. An inline skate turns only by
        # scrubbing its wheels sideways, at a cost in proportion to the grip: mu_f 0.7 gave
        # 0.755 m/s where 0.5 gave 1.0 (now 0.991 and 1.000; seeds 1000-1001, 40 s). Not while
        # turning: there the steering carries the turn from the landing on (faded in, a
        # 0.3 rad/s turn at 1.0 m/s made 22-91 deg in 14 s where it had made 51-91).
        if not ph.in_air and not self.steering.turning:
            steer *= smoothstep(ph.ground_phase / LANDING_BLEND)
        world_yaw = {stat: steer * scale, push: SIGN[push] * yaw_push}
        # Gliding, the skates plough as the speed loop brakes: toed in by the push's
        # design toe-out times the brake, as far as their loads allow (laws.plough_share).
        want = self.speed_loop.brake * p.push_splay_rad \
            if scale == 0.0 and self.enabled else 0.0
        step = PLOUGH_RATE * self.dt
        self._plough = min(max(want, self._plough - step), self._plough + step)
        if self._plough > 0.0:
            toe_in = self._plough * plough_share(float(foot_forces.get('left', 0.0)),
                                                 float(foot_forces.get('right', 0.0)))
            for side in SIDES:
                world_yaw[side] -= SIGN[side] * toe_in
        # The stationary skate's share of the load, for the push's hold (skate_ros.gait.clock).
        f_stat = max(float(foot_forces.get(stat, 0.0)), 0.0)
        f_push = max(float(foot_forces.get(push, 0.0)), 0.0)
        total = f_stat + f_push
        self._stat_share = f_stat / total if total > 1.0 else 1.0
        # The skater crouches from its standing pose to hip_height_m over crouch_time_s
        # (at once it jolted the start); it stays crouched while the gait is disabled.
        crouch = smoothstep(time_s / p.crouch_time_s) if p.crouch_time_s > 0 else 1.0
        hip_height = self._stand_height + (p.hip_height_m - self._stand_height) * crouch
        z_foot = self._hip_z() - (hip_height - self._ankle_z())
        com = sense.com
        feet = {
            stat: np.array([com[0], com[1] + y_stat, z_foot]),
            push: np.array([com[0] - offset.back, com[1] + y_push, z_foot + offset.up]),
        }
        yaws = self.steering.skate_yaws(ph, world_yaw, self._speed, self._target_mps())
        splay = yaw_push if not ph.in_air else self._splay
        return feet, yaws, splay

    def _solve_ik(self, feet: Mapping[str, np.ndarray], yaws: Mapping[str, float],
                  plan_rows: tuple) -> np.ndarray:
        """
        Return the 12 joint targets [rad] that put the feet at their level-frame targets.

        ``plan_rows`` is the plan frame's rotation (torso → plan, rows); its transpose
        maps the targets into the torso frame.
        """
        (l00, l10, l20), (l01, l11, l21), (l02, l12, l22) = plan_rows
        out = []
        for s in ('left', 'right'):
            fx, fy, fz = feet[s].tolist()
            p_t = (l00 * fx + l01 * fy + l02 * fz, l10 * fx + l11 * fy + l12 * fz,
                   l20 * fx + l21 * fy + l22 * fz)
            cz, sz = math.cos(yaws[s]), math.sin(yaws[s])
            rot_t = ((l00 * cz + l01 * sz, l01 * cz - l00 * sz, l02),
                     (l10 * cz + l11 * sz, l11 * cz - l10 * sz, l12),
                     (l20 * cz + l21 * sz, l21 * cz - l20 * sz, l22))
            try:
                out += self.kin.inverse_list(s, p_t, rot_t, strict=True)
            except UnreachableError:
                out += self.kin.inverse_list(s, p_t, rot_t, strict=False)
        return np.array(out)


class _Sensed(NamedTuple):
    """What one tick estimated from the IMU and the encoders."""

    roll: float                  # the IMU's torso roll [rad]
    yaw: float                   # the IMU's heading [rad]
    plan_rows: tuple             # torso → plan frame (tilt loop), 3×3 as rows
    com: Tuple[float, float]     # CoM in the plan frame, x and y, low-passed [m]
    com_vel_y: float             # lateral CoM velocity over the stationary skate [m/s]
