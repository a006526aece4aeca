"""
The controller's attitude: a start-up calibration, then imufusion's AHRS on gyro + accelerometer.

The IMU is a raw part (skate_ros.robot.sensors): its readings carry a turn-on bias, noise and the
part's mounting error, and it reports no orientation. The controller estimates what it
needs, as a legged robot does:

1. **Calibration** (:data:`SETTLE_S` then :data:`CALIBRATION_S` standing still in the
   standing pose, before the first stroke). The gyro's mean is its bias. The
   accelerometer's mean is gravity in the part's axes; the leg kinematics give the
   floor's normal in the torso (both skates flat on the floor: the mean of the two foot
   frames' z axes). Taking the floor as level, the rotation that turns the one into the
   other is the part's tilt in the torso: mounting error and the accelerometer's bias
   together (at rest they cannot be told apart, and they need not be). Yaw mounting is
   not observable from gravity, and its effect (a small mixing of the gyro's axes) is
   left.
2. **Fusion**: every reading is corrected by the learned bias and tilt, then fed to
   imufusion's AHRS (x-io Technologies' Fusion: a complementary filter of the Madgwick
   family, in C, with acceleration rejection), started at the calibrated level and
   heading 0 (the start heading is odom's x axis). Its gravity reference is not the
   accelerometer while skating: the torso accelerates sideways by about 1 m/s² each
   stroke, and the accelerometer's mean direction came out some 0.5-1 deg off. In double
   support (both skates down and loaded, 84 % of a stroke) it is the floor's normal from
   the four wheels (:func:`floor_normal`); in single support the filter runs on the gyro
   alone (it is fed its own gravity estimate, so it corrects nothing).

Why imufusion and not ``ahrs`` (Madgwick, Mahony, EKF in numpy): replayed on the same
skating stream (bench/bench_attitude.py) they are about as accurate (roll RMS 0.04-0.08
deg at their default gains), and imufusion's update (in C) costs 16-23 times less: a
controller's loop budget is better spent elsewhere. It is kept by a sensor maker (x-io
Technologies). Angles in rad, the torso frame (base_link, REP 103).
"""

import math
from typing import Optional, Sequence, Tuple

import imufusion
import numpy as np

from skate_ros.gait.balance import roll_pitch_yaw
from skate_ros.gait.kinematics import LegFrames
from skate_ros.robot.readouts import ImuSample

#: Standing still before the calibration averages: the start's settling [s] (a seeded
#: sideways kick rocks the torso in roll for some 0.2 s).
SETTLE_S = 0.2
#: The calibration's averaging window [s]: the gyro's bias to about
#: noise density / sqrt(window) (4e-4 rad/s for the BMI088 class).
CALIBRATION_S = 0.5
#: How long [s] the skater stands still for the calibration before its first stroke.
START_S = SETTLE_S + CALIBRATION_S
#: The AHRS's gain (imufusion's default): how fast its gravity reference (the wheels'
#: floor normal in double support) pulls the attitude; in single support the gyro alone.
#: Replayed on a skating run's stream (bench/bench_attitude.py), 0.5 gives a roll RMS
#: error of 0.08 deg, 0.1 of 0.20 deg; 30 s runs held 1.0 m/s on either.
AHRS_GAIN = 0.5
#: imufusion ignores an accelerometer reading further than this from its gravity [deg].
ACCEL_REJECTION_DEG = 10.0


def _rotation_between(a: Sequence[float], b: Sequence[float]) -> np.ndarray:
    """Return the least rotation (3×3) that turns the unit direction of ``a`` into ``b``'s."""
    a = np.asarray(a, dtype=float) / np.linalg.norm(a)
    b = np.asarray(b, dtype=float) / np.linalg.norm(b)
    v = np.cross(a, b)
    c = float(np.dot(a, b))
    s = float(np.linalg.norm(v))
    if s < 1e-12:
        return np.eye(3)
    k = np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]]) / s
    return np.eye(3) + s * k + (1.0 - c) * k @ k


def floor_normal(legs: LegFrames, axle_drop_m: float,
                 sinks_m: Tuple[float, float] = (0.0, 0.0)) -> Tuple[float, float, float]:
    """
    Return the floor's unit normal in the torso frame from the four wheels (encoders).

    With both skates' wheels on the floor, each skate's axis lies along the floor and so
    does the line between the two skates' wheel midpoints: the normal is their cross
    product. A wheel's collision shape is a sphere, so its contact is under its centre
    whatever the skate's edge angle.

    :param legs: both foot frames in base_link (from the encoders).
    :param axle_drop_m: the wheels' axles below the ankle, along the foot's z [m].
    :param sinks_m: how far each skate's wheels are pressed into the floor [m] (their
        load over their stiffness), left and right.
    """
    mids, axis = [], [0.0, 0.0, 0.0]
    for k in (0, 1):
        (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = legs.feet[k]
        ax, ay, az = legs.ankles[k]
        axis[0] += r00
        axis[1] += r10
        axis[2] += r20
        # The contact is (radius - sink) below the wheel's centre: a skate pressed further
        # in touches the floor higher up, relative to its axle, by its sink.
        mids.append((ax - axle_drop_m * r02, ay - axle_drop_m * r12,
                     az - axle_drop_m * r22 + sinks_m[k]))
    vx, vy, vz = (mids[0][0] - mids[1][0], mids[0][1] - mids[1][1], mids[0][2] - mids[1][2])
    ux, uy, uz = axis
    nx, ny, nz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
    norm = math.sqrt(nx * nx + ny * ny + nz * nz)
    if nz < 0.0:
        norm = -norm
    return nx / norm, ny / norm, nz / norm


class AttitudeEstimator:
    """The torso's roll, pitch and heading from a raw IMU, after a start-up calibration."""

    def __init__(self, dt: float, gravity_mps2: float) -> None:
        """Estimate at ticks ``dt`` [s] apart, with gravity ``gravity_mps2`` [m/s²]."""
        self.dt = float(dt)
        self.gravity = float(gravity_mps2)
        self.reset()

    @property
    def start_s(self) -> float:
        """Return how long [s] the skater stands still for the calibration."""
        return START_S

    def reset(self) -> None:
        """Forget the calibration and the attitude: calibrate again from the next tick."""
        self._gyro_sum = np.zeros(3)
        self._accel_sum = np.zeros(3)
        self._level_sum = np.zeros(3)
        self._n = 0
        self.calibrated = False
        self.gyro_bias = np.zeros(3)            # [rad/s], in the part's axes
        self.correction = np.eye(3)             # part's axes -> torso (tilt learned)
        self.tilt_correction_rad = 0.0          # the angle of that rotation [rad]
        self._ahrs = None
        self.roll = self.pitch = self.yaw = 0.0
        self.quaternion = np.array([0.0, 0.0, 0.0, 1.0])   # torso -> odom (x, y, z, w)

    def calibrate(self, time_s: float, imu: ImuSample,
                  level: Optional[Sequence[float]]) -> bool:
        """
        Take one tick standing still; return True once the calibration is done.

        :param time_s: time since the gait started [s].
        :param level: the floor's normal in the torso frame from the leg kinematics
            (:func:`floor_normal`), or None to take the torso as level.
        """
        if self.calibrated:
            return True
        if time_s >= SETTLE_S:
            level = np.array((0.0, 0.0, 1.0) if level is None else level, dtype=float)
            self._gyro_sum += imu.angular_velocity
            self._accel_sum += imu.linear_acceleration
            self._level_sum += level
            if self._n == 0:
                self._level_first = level
            self._level_last = level
            self._n += 1
        if time_s + 0.5 * self.dt >= self.start_s and self._n > 0:
            self._finish()
        return self.calibrated

    def use_stored(self, gyro_bias: Sequence[float] = (0.0, 0.0, 0.0),
                   correction: Optional[np.ndarray] = None,
                   level: Sequence[float] = (0.0, 0.0, 1.0)) -> None:
        """
        Take a stored calibration instead of standing still for one: start at once.

        A robot may keep its calibration from an earlier start; the default is the ideal
        part's (no bias, no tilt). Unit tests of the gait's plan use it.

        :param level: the floor's normal in the torso now (the attitude starts there).
        """
        self.gyro_bias = np.array(gyro_bias, dtype=float)
        self.correction = np.eye(3) if correction is None else np.array(correction, float)
        self._start_ahrs(np.asarray(level, dtype=float) / np.linalg.norm(level))

    def _finish(self) -> None:
        n = self._n
        accel = self._accel_sum / n
        level = self._level_sum / n
        level /= np.linalg.norm(level)
        self.correction = _rotation_between(accel, level)
        # Standing still is not quite still: a start with a sideways kick rocks the torso
        # on the wheels for half a second. The gyro's mean is its bias plus the torso's
        # mean rate, which the floor's normal gives for roll and pitch (a world-fixed
        # direction n turns in the torso as dn/dt = -w x n: w_x = dn_y/dt, w_y = -dn_x/dt);
        # without it, the rocking's 0.1 deg went into the bias and the roll drifted
        # 2 deg in 16 s on ideal sensors.
        span = max(n - 1, 1) * self.dt
        dn = self._level_last - self._level_first
        rate = np.array((dn[1] / span, -dn[0] / span, 0.0))
        self.gyro_bias = self._gyro_sum / n - self.correction.T @ rate
        self._start_ahrs(level)

    def _start_ahrs(self, level: np.ndarray) -> None:
        """Start the AHRS at the attitude whose floor normal is ``level``, heading 0."""
        self.tilt_correction_rad = math.acos(min(1.0, (np.trace(self.correction) - 1.0) / 2.0))
        settings = imufusion.AhrsSettings()
        settings.convention = imufusion.CONVENTION_NWU
        settings.gain = AHRS_GAIN
        settings.gyroscope_range = 2000.0
        settings.acceleration_rejection = ACCEL_REJECTION_DEG
        settings.magnetic_rejection = 0.0
        settings.rejection_timeout = int(round(5.0 / self.dt))
        settings.sample_rate = 1.0 / self.dt
        ahrs = imufusion.Ahrs()
        ahrs.set_settings(settings)
        # Start at the calibrated level (the floor's normal is gravity), heading 0.
        roll = math.atan2(level[1], level[2])
        pitch = math.atan2(-level[0], math.hypot(level[1], level[2]))
        cr, sr = math.cos(roll / 2), math.sin(roll / 2)
        cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
        ahrs.set_quaternion(np.array([cr * cp, sr * cp, cr * sp, -sr * sp]))
        ahrs.skip_startup()
        self._ahrs = ahrs
        self.calibrated = True
        self._set_from_ahrs()

    def update(self, imu: ImuSample,
               level: Optional[Sequence[float]] = None) -> Tuple[float, float, float]:
        """
        Fuse one IMU sample; return the torso's (roll, pitch, yaw) [rad].

        :param level: the floor's normal in the torso frame from the leg kinematics
            (:func:`floor_normal`) while both skates are down, or None: the filter then
            takes its gravity from the accelerometer. Skating, the torso's own
            acceleration biases the accelerometer's mean direction by some 0.5 deg; the
            kinematics have no such bias on a level floor.

        Before the calibration ends the attitude is the level start, heading 0.
        """
        if self._ahrs is None:
            return self.roll, self.pitch, self.yaw
        c = self.correction
        gyro = c @ (imu.angular_velocity - self.gyro_bias)
        if level is not None:
            ref = np.asarray(level, dtype=float)
        else:
            # Single support: the gyro alone carries the attitude (the filter is fed its
            # own gravity, so it corrects nothing). Fed the accelerometer there, whose mean
            # the stroke's sideways acceleration biases, the roll drifted by about 1 deg.
            ref = self._ahrs.get_gravity()
        self._ahrs.update_no_magnetometer(np.degrees(gyro), ref)
        self._set_from_ahrs()
        return self.roll, self.pitch, self.yaw

    def _set_from_ahrs(self) -> None:
        w, x, y, z = self._ahrs.get_quaternion().tolist()
        self.quaternion = np.array([x, y, z, w])
        self.roll, self.pitch, self.yaw = roll_pitch_yaw((x, y, z, w))
