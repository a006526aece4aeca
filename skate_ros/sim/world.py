"""
SkateWorld: the skater on a flat floor, in a pybullet client of its own.

The torso is a free-floating base: nothing holds it, and no code pushes it except the
explicit disturbance API (:meth:`SkateWorld.push_torso`), used by tests and benchmarks.
The robot moves only by its leg servos and its passive wheels' contact with the floor.

Wheel contact model (chosen by the free-roll test, ``test/test_world.py``): each wheel
collides as a sphere of the wheel's radius with ``rollingFriction = C_rr · r``. A sphere
gives Bullet one clean contact per wheel where a cylinder chatters, and Bullet's rolling
friction is a torque bounded by that coefficient times the normal force, so a freely
rolling skater decelerates at C_rr · g whatever its load (joint damping would instead
brake in proportion to speed). Wheel joints have no motor and no damping. The contact
breaking threshold (config ``world.contact_breaking_threshold_m``) keeps that contact one
point while the wheel rolls fast (docs/contact.md).
"""

from collections import deque
import math
import random
from typing import Deque, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import pybullet as pb

from skate_ros.robot.description import load_robot, Robot, SIDES, WHEELS
from skate_ros.robot.readouts import (ComState, FootState, ImuSample, JointReadout, quat_to_rows,
                                      TorsoState, WheelOdometry)
from skate_ros.robot.sensors import (ImuModel, joint_step_rad, quantise, sensor_spec, SensorSpec,
                                     transpose_apply, wheel_step_rad)
from skate_ros.sim.odometry import OdometryIntegrator

Targets = Union[Mapping[str, float], Sequence[float], np.ndarray]

#: A cached contact point counts as touching within this separation [m] (Bullet keeps a
#: point until it separates by the breaking threshold; a wheel reset onto the floor is 0).
TOUCH_M = 5e-4
#: A raw IMU reports no orientation (REP 145 sets its covariance to -1): these four NaNs.
NO_ORIENTATION = np.full(4, np.nan)


def _clip(values: List[float], lower: List[float], upper: List[float]) -> List[float]:
    """Return finite ``values`` clipped to [lower, upper], as np.clip gives them."""
    return [v if lo <= v <= hi else (lo if v < lo else hi)
            for v, lo, hi in zip(values, lower, upper)]


class SkateWorld:
    """The skater and the floor, stepped at a fixed rate in a pybullet client of its own."""

    def __init__(self, robot: Optional[Robot] = None, gui: bool = False,
                 sensors: Optional[SensorSpec] = None, payload_kg: float = 0.0,
                 slope_rad: float = 0.0) -> None:
        """
        Connect a pybullet client (DIRECT, or GUI on request) and load the skater.

        :param robot: the robot description; default: ``load_robot()``.
        :param sensors: the sensors' error figures; default: the configuration's
            ``sensors:`` section (the realistic model).
        :param payload_kg: a mass [kg] added to the torso at its centre of mass (a
            payload the controller is not told of).
        :param slope_rad: the floor's slope along the start heading [rad], positive
            uphill: gravity is turned by it about the y axis (the floor stays z = 0).
        """
        self.robot = robot or load_robot()
        wc = self.robot.config.world
        self.dt = 1.0 / wc.physics_rate_hz
        self.sensors = sensors or sensor_spec(self.robot.config.raw,
                                              self.robot.config.path.name)
        ratio = wc.physics_rate_hz / self.sensors.imu_rate_hz
        if ratio < 1.0 - 1e-9 or abs(ratio - round(ratio)) > 1e-9:
            raise ValueError('world.physics_rate_hz must be a whole multiple of '
                             f'sensors.imu_rate_hz, got {ratio:g}')
        self._imu_steps = int(round(ratio))
        for name, value in (('payload_kg', payload_kg), ('slope_rad', slope_rad)):
            if not math.isfinite(value):
                raise ValueError(f'{name} must be finite, got {value!r}')
        if payload_kg < 0.0 or abs(slope_rad) > 0.3:
            raise ValueError(f'payload_kg must be >= 0 and |slope_rad| <= 0.3, got '
                             f'{payload_kg!r} and {slope_rad!r}')
        self.payload_kg = float(payload_kg)
        self.slope_rad = float(slope_rad)
        self._cid = pb.connect(pb.GUI if gui else pb.DIRECT)
        if self._cid < 0:
            raise RuntimeError('pybullet could not connect ' + ('a GUI' if gui else 'DIRECT'))
        c = self._cid
        pb.setRealTimeSimulation(0, physicsClientId=c)
        g = wc.gravity_mps2
        self._gravity = (-g * math.sin(slope_rad), 0.0, -g * math.cos(slope_rad))
        pb.setGravity(*self._gravity, physicsClientId=c)
        pb.setPhysicsEngineParameter(fixedTimeStep=self.dt,
                                     numSolverIterations=wc.solver_iterations,
                                     contactBreakingThreshold=wc.contact_breaking_threshold_m,
                                     deterministicOverlappingPairs=1, physicsClientId=c)
        plane = pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=c)
        self.floor = pb.createMultiBody(0, plane, physicsClientId=c)
        pb.changeDynamics(self.floor, -1, lateralFriction=1.0, rollingFriction=0.0,
                          spinningFriction=0.0, restitution=0.0, physicsClientId=c)
        self.body = pb.loadURDF(str(self.robot.urdf_path), [0, 0, 1],
                                flags=pb.URDF_USE_INERTIA_FROM_FILE, physicsClientId=c)
        self._index = {pb.getJointInfo(self.body, j, physicsClientId=c)[1].decode(): j
                       for j in range(pb.getNumJoints(self.body, physicsClientId=c))}
        self._leg = [self._index[n] for n in self.robot.leg_joint_names]
        self._wheels = [self._index[n] for n in self.robot.wheel_joint_names]
        self._all = self._leg + self._wheels
        self.joint_names = tuple(self.robot.leg_joint_names + self.robot.wheel_joint_names)
        self._foot_links = {s: {self._index[f'{s}_ankle_roll']}
                            | {self._index[f'{s}_{w}'] for w in WHEELS} for s in SIDES}
        self._link_side = {lk: k for k, s in enumerate(SIDES) for lk in self._foot_links[s]}
        self._foot_state_links = [self._index[f'{s}_{j}'] for s in SIDES
                                  for j in ('ankle_roll',) + WHEELS]
        self._configure_dynamics()
        leg = [self.robot.joints[n] for n in self.robot.leg_joint_names]
        self._lower = [float(j.lower) for j in leg]
        self._upper = [float(j.upper) for j in leg]
        self._effort = [j.effort for j in leg]
        self._vmax = [float(j.velocity) for j in leg]
        self._vmin = [-v for v in self._vmax]
        self._shape = (len(self._leg),)
        self._zeros = [0.0] * len(self._leg)
        self._pose = np.array([self.robot.config.initial_pose.get(n, 0.0)
                               for n in self.robot.leg_joint_names])
        self._place_on_floor()
        self._saved = pb.saveState(physicsClientId=c)
        self.reset()

    # -- set-up -------------------------------------------------------------------------
    def _configure_dynamics(self) -> None:
        c, r = self._cid, self.robot
        # Bullet clamps every joint rate of a multibody at 100 rad/s unless told otherwise
        # (2 m/s on these wheels): allow the URDF's fastest joint instead.
        max_rate = max([100.0] + [j.velocity for j in r.joints.values()])
        pb.changeDynamics(self.body, -1, linearDamping=0.0, angularDamping=0.0,
                          maxJointVelocity=max_rate, physicsClientId=c)
        if self.payload_kg > 0.0:
            # A point mass at the torso's centre of mass: its mass adds, its inertia not.
            base = r.links['base_link']
            pb.changeDynamics(self.body, -1, mass=base.mass + self.payload_kg,
                              physicsClientId=c)
        for j in range(pb.getNumJoints(self.body, physicsClientId=c)):
            pb.changeDynamics(self.body, j, lateralFriction=r.mu_f, restitution=0.0,
                              jointDamping=0.0, physicsClientId=c)
        for j in self._wheels:
            pb.changeDynamics(self.body, j, rollingFriction=r.c_rr * r.wheel_radius_m,
                              spinningFriction=0.0,
                              contactStiffness=r.config.world.wheel_stiffness_npm,
                              contactDamping=r.config.world.wheel_damping_nspm,
                              physicsClientId=c)
        pb.setJointMotorControlArray(self.body, self._wheels, pb.VELOCITY_CONTROL,
                                     forces=[0.0] * len(self._wheels), physicsClientId=c)
        # Every link's mass as the physics has it (the payload on the torso included), for
        # the centre of mass: the torso (-1), then the links in their joints' order.
        self._links = list(range(pb.getNumJoints(self.body, physicsClientId=c)))
        self._mass_list = [pb.getDynamicsInfo(self.body, j, physicsClientId=c)[0]
                           for j in [-1] + self._links]
        self._mass_total = float(sum(self._mass_list))

    def _place_on_floor(self) -> None:
        c = self._cid
        pb.resetBasePositionAndOrientation(self.body, [0, 0, 1], [0, 0, 0, 1],
                                           physicsClientId=c)
        for j, q in zip(self._leg, self._pose):
            pb.resetJointState(self.body, j, float(q), 0.0, physicsClientId=c)
        states = pb.getLinkStates(self.body, self._wheels, physicsClientId=c)
        lowest = min(s[0][2] for s in states) - self.robot.wheel_radius_m
        pb.resetBasePositionAndOrientation(self.body, [0, 0, 1 - lowest], [0, 0, 0, 1],
                                           physicsClientId=c)

    # -- state --------------------------------------------------------------------------
    def reset(self, forward_speed: float = 0.0,
              perturbation: Optional[Sequence[float]] = None, seed: int = 0) -> None:
        """
        Return to the initial standing pose at the origin, wheels on the floor, at rest.

        :param forward_speed: initial speed along +x [m/s] given to the whole robot (its
            wheels spun to match); an initial condition for free-roll tests, not a force.
        :param perturbation: optional initial twist of the torso added to that,
            (vx, vy, wz) in m/s and rad/s: the "small random initial perturbation" of
            seeded runs. Also an initial condition only.
        :param seed: draws the sensors' turn-on biases and their noise (the same seed,
            the same readings).
        """
        extra = np.zeros(3) if perturbation is None else np.asarray(perturbation, float)
        if not math.isfinite(forward_speed) or extra.shape != (3,) or \
                not np.all(np.isfinite(extra)):
            raise ValueError(f'forward_speed and perturbation must be finite, got '
                             f'{forward_speed!r}, {perturbation!r}')
        c = self._cid
        # restoreState restores the bodies but not Bullet's contact caches, whose old
        # points (and warm-start impulses) would steer the next steps. Lift the robot clear
        # so collision detection drops them: a reset world then steps like a fresh one.
        pb.resetBasePositionAndOrientation(self.body, [0, 0, 10], [0, 0, 0, 1],
                                           physicsClientId=c)
        pb.performCollisionDetection(physicsClientId=c)
        pb.restoreState(self._saved, physicsClientId=c)
        if forward_speed or extra.any():
            # Initial condition only (the state at t = 0), not a force during the run.
            pb.resetBaseVelocity(self.body, [forward_speed + extra[0], extra[1], 0],
                                 [0, 0, extra[2]], physicsClientId=c)
            for j in self._wheels:
                pb.resetJointState(self.body, j, 0.0, forward_speed / self.robot.wheel_radius_m,
                                   physicsClientId=c)
        self.time_s = 0.0
        self.steps = 0
        self._push_steps = 0
        self._push_force = np.zeros(3)
        self._targets = self._pose.tolist()
        self._target_vel = list(self._zeros)
        self._apply_targets()
        self._v_last = (forward_speed + extra[0], extra[1], 0.0)
        self._reset_sensors(int(seed))
        self._contact_sums = ([0.0] * 8, [0.0] * 8)
        self._contact_window = 0.0
        self._last_points = None
        self._torso = None
        self._com = None
        self._feet = None           # (steps, the last foot readings)
        self._odom = OdometryIntegrator(self.robot.wheel_radius_m,
                                        speed_window_steps=self._imu_steps)
        self._odom.start(self._wheel_angles([s[0] for s in pb.getJointStates(
            self.body, self._wheels, physicsClientId=c)]))

    def _reset_sensors(self, seed: int) -> None:
        """Start the sensor models afresh: new turn-on biases, empty delay lines."""
        spec = self.sensors
        # One stream per sensor: how often one is read changes no other's readings.
        self._imu_model = ImuModel(spec, random.Random(f'skate_ros imu {seed}'))
        self._load_rng = random.Random(f'skate_ros loads {seed}')
        self._wrench_rng = random.Random(f'skate_ros wrenches {seed}')
        self._joint_step = joint_step_rad(spec)
        self._wheel_step = wheel_step_rad(spec)
        self._joint_delay = int(round(spec.joint_latency_s / self.dt))
        self._joint_line: Deque[tuple] = deque(maxlen=self._joint_delay + 1)
        if self._joint_delay:
            self._joint_line.append(self._read_joints())
        self._imu_delay_s = spec.imu_latency_s
        # The part samples on the controller's clock (a SYNC input): each sample ends its
        # latency (in whole physics steps) before a multiple of its period, so it is
        # delivered on that multiple. Sampled on a free clock, the samples arrived a
        # control tick late, and the turns of 0.3 rad/s made 42-80 deg instead of 110-127.
        self._imu_delay_steps = int(round(self._imu_delay_s / self.dt))
        self._imu_lead = self._imu_delay_steps % self._imu_steps
        self._imu_line: Deque[tuple] = deque()
        self._imu_sum_w = [0.0, 0.0, 0.0]
        self._imu_count = 0
        self._imu_v0 = self._v_last
        # The sample before the first: the part at rest as it is placed (t = 0).
        _, orn = pb.getBasePositionAndOrientation(self.body, physicsClientId=self._cid)
        self._imu_now = self._imu_reading(orn, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 0.0)
        f = spec.noise_scale
        self._force_sigma = f * spec.wrench_force_noise_n
        self._torque_sigma = f * spec.wrench_torque_noise_nm

    def _read_joints(self) -> tuple:
        """Return (positions, rates, efforts) of all joints now, as pybullet has them."""
        states = pb.getJointStates(self.body, self._all, physicsClientId=self._cid)
        pos, vel, _, eff = zip(*states)
        return pos, vel, eff

    def _wheel_angles(self, positions: Sequence[float]) -> List[float]:
        """Return the wheel encoders' angles [rad] of the wheels' ``positions``: whole counts."""
        step = self._wheel_step
        return [quantise(q, step) for q in positions]

    def _imu_reading(self, orn: Sequence[float], sum_w: Sequence[float],
                     dv: Sequence[float], window: float) -> ImuSample:
        """
        Return what the IMU part reads for one sample window (its truth: means over it).

        :param orn: the torso's orientation at the window's end (x, y, z, w).
        :param sum_w: the angular velocity (odom) summed over the window's steps.
        :param dv: the torso's velocity change over the window [m/s] (odom).
        :param window: the window [s] (0: the part at rest, before any step).
        """
        n = max(self._imu_count, 1)
        gx, gy, gz = self._gravity
        if window > 0.0:
            accel = (dv[0] / window - gx, dv[1] / window - gy, dv[2] / window - gz)
        else:
            accel = (-gx, -gy, -gz)
        rows = quat_to_rows(orn)
        rate = transpose_apply(rows, tuple(v / n for v in sum_w))
        gyro, acc = self._imu_model.sample(rate, transpose_apply(rows, accel))
        return ImuSample(stamp_s=self.time_s, orientation=NO_ORIENTATION,
                         angular_velocity=np.array(gyro), linear_acceleration=np.array(acc),
                         accel_window_s=window)

    def set_joint_targets(self, positions: Targets,
                          velocities: Optional[Targets] = None) -> None:
        """
        Command the 12 leg servos.

        :param positions: joint angles [rad], either a mapping from leg joint names
            (a subset is fine: the rest keep their targets) or a sequence of 12 in
            ``robot.leg_joint_names`` order. Angles are clipped to the URDF limits.
        :param velocities: optional feed-forward joint velocities [rad/s], same form.
        :raises ValueError: naming the problem (unknown joint, wrong length, NaN or
            infinite value); the previous targets are kept.
        """
        pos = self._floats(positions, self._targets, 'positions')
        vel = self._floats(velocities, self._zeros, 'velocities') \
            if velocities is not None else self._zeros
        self._targets = _clip(pos, self._lower, self._upper)
        self._target_vel = _clip(vel, self._vmin, self._vmax)
        self._apply_targets()

    def _floats(self, values: Targets, base: List[float], what: str) -> List[float]:
        """Return 12 finite values in leg joint order as floats; ``base`` fills a mapping."""
        if type(values) is np.ndarray and values.shape == self._shape \
                and values.dtype == np.float64:
            out = values.tolist()   # the gait's own arrays
            if math.isfinite(sum(out)):
                return out
        return self._vector(values, np.array(base), what).tolist()

    def _vector(self, values: Targets, base: np.ndarray, what: str) -> np.ndarray:
        names = self.robot.leg_joint_names
        if isinstance(values, Mapping):
            unknown = [k for k in values if k not in names]
            if unknown:
                raise ValueError(f'{what}: unknown joint(s) {unknown}; leg joints are '
                                 f'{list(names)}')
            out = base.copy()
            for k, v in values.items():
                out[names.index(k)] = self._finite(v, f'{what}[{k!r}]')
            return out
        try:
            arr = np.asarray(values, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f'{what}: expected 12 numbers, got {values!r}') from None
        if arr.shape != (len(names),):
            raise ValueError(f'{what}: expected {len(names)} values in leg joint order, '
                             f'got shape {arr.shape}')
        bad = [names[i] for i in np.flatnonzero(~np.isfinite(arr))]
        if bad:
            raise ValueError(f'{what}: non-finite value for {bad}')
        return arr

    @staticmethod
    def _finite(value: float, what: str) -> float:
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise ValueError(f'{what} must be a number, got {value!r}') from None
        if not math.isfinite(v):
            raise ValueError(f'{what} must be finite, got {value!r}')
        return v

    def _apply_targets(self) -> None:
        sc = self.robot.config.servo
        c, body, kp, kd = self._cid, self.body, sc.position_gain, sc.velocity_gain
        control, mode = pb.setJointMotorControl2, pb.POSITION_CONTROL
        for j, q, v, f, vmax in zip(self._leg, self._targets, self._target_vel, self._effort,
                                    self._vmax):
            control(body, j, mode, targetPosition=q, targetVelocity=v, positionGain=kp,
                    velocityGain=kd, force=f, maxVelocity=vmax, physicsClientId=c)

    @property
    def client_id(self) -> int:
        """Return the world's pybullet client id (for a viewer; -1 once closed)."""
        return self._cid

    @property
    def joint_targets(self) -> np.ndarray:
        """Return the leg servos' current position targets [rad], leg joint order."""
        return np.array(self._targets)

    @property
    def joint_target_rates(self) -> np.ndarray:
        """Return the leg servos' current feed-forward rates [rad/s], leg joint order."""
        return np.array(self._target_vel)

    def push_torso(self, force_world: Sequence[float], duration_s: float) -> None:
        """
        Apply an external force [N] (odom frame) to the torso's centre for ``duration_s``.

        This is the deliberate disturbance API (push-recovery tests and benchmarks); the
        world applies no other force to the torso.
        """
        f = np.asarray(force_world, dtype=float)
        if f.shape != (3,) or not np.all(np.isfinite(f)):
            raise ValueError(f'force_world must be 3 finite numbers, got {force_world!r}')
        if not (math.isfinite(duration_s) and duration_s > 0):
            raise ValueError(f'duration_s must be > 0, got {duration_s!r}')
        self._push_force = f
        self._push_steps = max(1, int(round(duration_s / self.dt)))

    def step(self, n: int = 1) -> None:
        """Advance the physics by ``n`` fixed steps of ``dt`` seconds."""
        c, body, wheels = self._cid, self.body, self._wheels
        dt = self.dt
        for _ in range(int(n)):
            if self._push_steps > 0:
                # Deliberate disturbance (push_torso), not control.
                pos = pb.getBasePositionAndOrientation(body, physicsClientId=c)[0]
                pb.applyExternalForce(body, -1, self._push_force.tolist(), pos,
                                      pb.WORLD_FRAME, physicsClientId=c)
                self._push_steps -= 1
            pb.stepSimulation(physicsClientId=c)
            self.steps += 1
            self.time_s = self.steps * dt
            lin, ang = pb.getBaseVelocity(body, physicsClientId=c)
            self._v_last = lin
            self._imu_step(ang)
            if self._joint_delay:
                # Every joint is read for the encoders' delay line: the wheels' angles too.
                read = self._read_joints()
                self._joint_line.append(read)
                wheel_pos = read[0][-len(wheels):]
            else:
                wheel_pos = [s[0] for s in pb.getJointStates(body, wheels, physicsClientId=c)]
            left, right = self._normal_loads()
            sigma = self._force_sigma
            if sigma:
                left += self._load_rng.gauss(0.0, sigma)
                right += self._load_rng.gauss(0.0, sigma)
            self._odom.update_counts(dt, self._wheel_angles(wheel_pos), (left, right),
                                     float(self._imu_now.angular_velocity[2]))

    def _imu_step(self, ang: Sequence[float]) -> None:
        """Add one physics step to the IMU's window; close a sample when it is full."""
        s = self._imu_sum_w
        s[0] += ang[0]
        s[1] += ang[1]
        s[2] += ang[2]
        self._imu_count += 1
        if (self.steps + self._imu_lead) % self._imu_steps == 0:
            v0, v1 = self._imu_v0, self._v_last
            orn = pb.getBasePositionAndOrientation(self.body, physicsClientId=self._cid)[1]
            sample = self._imu_reading(orn, s, (v1[0] - v0[0], v1[1] - v0[1], v1[2] - v0[2]),
                                       self._imu_count * self.dt)
            self._imu_line.append((self.time_s + self._imu_delay_steps * self.dt - 1e-9,
                                   sample))
            self._imu_sum_w = [0.0, 0.0, 0.0]
            self._imu_count = 0
            self._imu_v0 = v1
        line = self._imu_line
        while line and line[0][0] <= self.time_s:
            self._imu_now = line.popleft()[1]

    def _normal_loads(self) -> Tuple[float, float]:
        """
        Return each skate's normal load [N] this step, and add its wrench to the window.

        Per skate the window sums the contact force (x, y, z), its moment about the odom
        origin and the moments of the normal force that place the centre of pressure, so
        that foot_states reports the mean over the steps since it was last called (a
        force sensor's anti-alias averaging), not a sample of the last step.
        """
        points = pb.getContactPoints(self.body, self.floor, physicsClientId=self._cid)
        self._last_points = points
        link_side, sums = self._link_side, self._contact_sums
        n_left = n_right = others = 0
        z_left = z_right = 0.0
        for pt in points:
            k = link_side.get(pt[3])
            touching = pt[8] <= TOUCH_M     # a cached point may be up to the threshold apart
            if k is None:
                others += touching
                continue
            px, py, pz = pt[6]
            nx, ny, nz = pt[7]
            fn, f1, f2 = pt[9], pt[10], pt[12]
            d1x, d1y, d1z = pt[11]
            d2x, d2y, d2z = pt[13]
            fx = fn * nx + f1 * d1x + f2 * d2x
            fy = fn * ny + f1 * d1y + f2 * d2y
            fz = fn * nz + f1 * d1z + f2 * d2z
            if k == 0:
                n_left += touching
                z_left += fn
            else:
                n_right += touching
                z_right += fn
            a = sums[k]
            a[0] += fx
            a[1] += fy
            a[2] += fz
            a[3] += py * fz - pz * fy
            a[4] += pz * fx - px * fz
            a[5] += px * fy - py * fx
            a[6] += px * fz
            a[7] += py * fz
        self._contact_window += 1.0
        self._contact_counts = (n_left, n_right)
        self._other_points = others
        return z_left, z_right

    # -- readouts -----------------------------------------------------------------------
    def joint_state(self) -> JointReadout:
        """
        Return the 16 joints' encoders (12 leg joints, then 4 wheels), as read.

        The positions are whole counts of the encoders' resolution, and every reading is
        ``sensors.joint_latency_s`` old (to the physics step).
        """
        pos, vel, eff = self._joint_line[0] if self._joint_delay else self._read_joints()
        step = self._joint_step
        if step:
            pos = [quantise(q, step) for q in pos]
        return JointReadout(names=self.joint_names, positions=np.array(pos),
                            velocities=np.array(vel), efforts=np.array(eff))

    def torso_state(self) -> TorsoState:
        """Return the torso's true pose and twist (odom frame and base_link)."""
        if self._torso is None or self._torso[0] != self.steps:
            c = self._cid
            pos, orn = pb.getBasePositionAndOrientation(self.body, physicsClientId=c)
            lin, ang = pb.getBaseVelocity(self.body, physicsClientId=c)
            self._torso = (self.steps, TorsoState(pos + orn + lin + ang))
        return self._torso[1]

    def com_state(self) -> ComState:
        """
        Return the true centre of mass of the whole robot and its velocity (odom frame).

        Ground truth, from every link's mass and the position and velocity of its centre
        of mass as the physics has them (pybullet's link frames sit at the links' centres
        of mass): what a motion-capture room would measure, not a sensor.
        """
        if self._com is None or self._com[0] != self.steps:
            c, body = self._cid, self.body
            m = self._mass_list
            (px, py, pz), (vx, vy, vz) = (
                (m[0] * a for a in v) for v in
                (pb.getBasePositionAndOrientation(body, physicsClientId=c)[0],
                 pb.getBaseVelocity(body, physicsClientId=c)[0]))
            # Forward kinematics on: without it pybullet returns the links' cached poses and
            # velocities, which lag the step.
            for mk, s in zip(m[1:], pb.getLinkStates(
                    body, self._links, computeLinkVelocity=1, computeForwardKinematics=1,
                    physicsClientId=c)):
                (ax, ay, az), (bx, by, bz) = s[0], s[6]
                px, py, pz = px + mk * ax, py + mk * ay, pz + mk * az
                vx, vy, vz = vx + mk * bx, vy + mk * by, vz + mk * bz
            total = self._mass_total
            self._com = (self.steps, ComState(
                position=np.array((px / total, py / total, pz / total)),
                velocity=np.array((vx / total, vy / total, vz / total)), mass_kg=total))
        return self._com[1]

    def imu(self) -> ImuSample:
        """
        Return the IMU's latest delivered sample at imu_link (the torso origin).

        A raw IMU (the ``sensors:`` model): the gyro's mean rate and the accelerometer's
        mean specific force over the sample's period (the torso's velocity change over
        it, minus gravity; +g up at rest), in the part's own axes with its mounting error,
        biases and noise, delivered ``sensors.imu_latency_s`` after the period ends. Its
        ``orientation`` is NaN: the part reports none (the controller estimates it).
        """
        return self._imu_now

    def foot_states(self) -> Dict[str, FootState]:
        """
        Return both skates' contact wrenches, poses, clearances and wheel rates.

        ``force``, ``torque`` and ``cop`` are the means over the physics steps since the
        previous call (the contact of one step, read alone, is a biased sample: the first
        step after a new servo target carries most of its correction); ``contacts`` is the
        last step's count of contact points that touch (separation ≤ ``TOUCH_M``).
        Read again with no step between, the sensors give the same reading (the sim's time
        stands still: a paused sim_node republishes one sample).
        """
        if self._feet is not None and self._feet[0] == self.steps:
            return self._feet[1]
        c = self._cid
        rng, fs, ts = self._wrench_rng, self._force_sigma, self._torque_sigma
        if self._contact_window == 0:
            self._normal_loads()        # no step since the last read: this instant's contact
        inv = 1.0 / self._contact_window
        sums = self._contact_sums
        counts = self._contact_counts
        self._contact_sums = ([0.0] * 8, [0.0] * 8)
        self._contact_window = 0.0
        links = pb.getLinkStates(self.body, self._foot_state_links,
                                 computeForwardKinematics=True, physicsClientId=c)
        wheel_rates = pb.getJointStates(self.body, self._wheels, physicsClientId=c)
        radius = self.robot.wheel_radius_m
        out = {}
        for k, s in enumerate(SIDES):
            foot, front, rear = links[3 * k:3 * k + 3]
            ax, ay, az = foot[4]
            qx, qy, qz, qw = orn = foot[5]
            # The foot's x axis in odom: the first column of its rotation matrix.
            ux, uy = 1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy + qz * qw)
            uz = 2 * (qx * qz - qy * qw)
            a = sums[k]
            fx, fy, fz = a[0] * inv, a[1] * inv, a[2] * inv
            mx, my, mz = a[3] * inv, a[4] * inv, a[5] * inv
            # moment about the ankle = moment about the origin − ankle × force
            if fz > 1e-6:
                cop = (a[6] * inv / fz, a[7] * inv / fz, 0.0)
            else:
                cop = (math.nan, math.nan, math.nan)
            wrench = (fx, fy, fz, mx - (ay * fz - az * fy), my - (az * fx - ax * fz),
                      mz - (ax * fy - ay * fx))
            if fs or ts:
                # The F/T sensor's noise, on each axis of what it measures.
                wrench = tuple(v + rng.gauss(0.0, fs if k < 3 else ts)
                               for k, v in enumerate(wrench))
            out[s] = FootState(
                s, wrench + cop + foot[4] + orn + (ux, uy, uz),
                counts[k], math.atan2(uy, ux), min(front[0][2], rear[0][2]) - radius,
                (wheel_rates[2 * k][1], wheel_rates[2 * k + 1][1]))
        self._feet = (self.steps, out)
        return out

    def odometry(self) -> WheelOdometry:
        """Return the wheel odometry, as the integrator of skate_ros.sim.odometry has it."""
        return self._odom.state()

    def other_contacts(self) -> int:
        """Return how many points of links other than the skates touch the floor (``TOUCH_M``)."""
        if self._last_points is None:   # no step since the reset: look now
            return sum(1 for pt in pb.getContactPoints(self.body, self.floor,
                                                       physicsClientId=self._cid)
                       if pt[3] not in self._link_side and pt[8] <= TOUCH_M)
        return self._other_points

    def close(self) -> None:
        """Disconnect the pybullet client; the world cannot be used afterwards."""
        if self._cid is not None and self._cid >= 0:
            pb.disconnect(physicsClientId=self._cid)
            self._cid = -1

    def __enter__(self) -> 'SkateWorld':
        """Return the world (context manager)."""
        return self

    def __exit__(self, *exc) -> None:
        """Close the world (context manager)."""
        self.close()
