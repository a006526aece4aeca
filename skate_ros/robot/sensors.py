"""
The robot's sensors as a robot has them: noise, bias, mounting error, resolution, latency.

The simulation (:class:`~skate_ros.sim.world.SkateWorld`) measures the true motion and passes
it through these models before anything reads it; the controller never sees the truth.
Each figure is declared once, in :data:`SENSOR_FIELDS`, with its unit, range and the
datasheet class it comes from; ``config/skater.yaml``'s ``sensors:`` section sets it and
:func:`sensor_spec` reads it. :meth:`SensorSpec.ideal` is the same sensors without any
error (unit tests, and runs that compare against it).

The models:

* **IMU** (a MEMS part of the Bosch BMI088 class): gyro and accelerometer white noise
  (a noise density, per sample ``density * sqrt(rate)``), a turn-on bias drawn per run and
  drifting as a random walk, and the part's mounting error ``mount_rpy_deg`` (roll,
  pitch, yaw of the sensor's axes in ``imu_link``): both the gyro and the accelerometer
  read in the turned axes. It samples at ``rate_hz``, each sample the mean over its
  period (the part's anti-alias filter), delivered ``latency_s`` after its period ends.
  It reports no orientation: it is a raw IMU (REP 145: orientation covariance -1); the
  controller estimates its attitude itself (skate_ros.gait.attitude).
* **Joint encoders** (a 14-bit magnetic encoder of the AMS AS5047P class): positions
  quantised to ``2 pi / 2**joint_resolution_bits``, every joint read ``joint_latency_s``
  late. Rates and efforts are the drive's, delayed alike.
* **Foot force/torque sensors** (a 6-axis F/T sensor of the ATI Mini40 class): white
  noise on each force and moment axis.
* **Wheel encoders** (a 12-bit magnetic encoder of the AMS AS5600 class): the wheel
  odometry integrates whole counts only.

``noise_scale`` multiplies every noise, bias and random-walk figure at once (the
randomised worlds draw it); resolution, latency and mounting are kept as set.
Plain Python, no ROS; angles in rad unless a name says deg.
"""

from dataclasses import dataclass, field, fields, replace
import math
import random
from typing import Any, Dict, Mapping, Optional, Sequence, Tuple

from skate_ros.robot.config import ConfigError, number


def _meta(unit: str, low: float, high: float, text: str) -> Dict[str, Any]:
    return {'unit': unit, 'range': (low, high), 'text': text}


@dataclass(frozen=True)
class SensorSpec:
    """
    The sensors' error figures (see the module docstring); SI units.

    Noise densities are per square root of hertz; biases are 1-sigma turn-on values.
    """

    imu_rate_hz: float = field(default=200.0, metadata=_meta(
        'Hz', 1.0, 10000.0, "the IMU's output rate (BMI088: 100-2000 Hz); the physics "
        'rate must be a whole multiple of it'))
    imu_latency_s: float = field(default=0.001, metadata=_meta(
        's', 0.0, 0.1, 'time from the end of an IMU sample to its delivery (bus, driver)'))
    gyro_noise_density: float = field(default=2.4e-4, metadata=_meta(
        'rad/s/sqrt(Hz)', 0.0, 0.1, 'gyro white noise (BMI088: 0.014 deg/s/sqrt(Hz))'))
    gyro_bias_radps: float = field(default=0.0087, metadata=_meta(
        'rad/s', 0.0, 1.0, 'gyro turn-on bias, 1 sigma per axis (BMI088 zero-rate offset: '
        'up to 1 deg/s; 0.5 deg/s here)'))
    gyro_bias_walk: float = field(default=4e-5, metadata=_meta(
        'rad/s^2/sqrt(Hz)', 0.0, 0.1, 'gyro bias random walk (MEMS of this class: 1e-5 to '
        '1e-4)'))
    accel_noise_density: float = field(default=1.7e-3, metadata=_meta(
        'm/s^2/sqrt(Hz)', 0.0, 1.0, 'accelerometer white noise (BMI088: 175 ug/sqrt(Hz))'))
    accel_bias_mps2: float = field(default=0.049, metadata=_meta(
        'm/s^2', 0.0, 2.0, 'accelerometer turn-on bias, 1 sigma per axis (BMI088 zero-g '
        'offset: up to 20 mg; 5 mg here)'))
    accel_bias_walk: float = field(default=1e-3, metadata=_meta(
        'm/s^3/sqrt(Hz)', 0.0, 1.0, 'accelerometer bias random walk'))
    mount_rpy_deg: Tuple[float, float, float] = field(default=(0.0, 0.0, 0.0), metadata=_meta(
        'deg', -10.0, 10.0, "the IMU's mounting error: roll, pitch, yaw of its axes in "
        'imu_link (a tolerance of 0.5-1 deg is ordinary)'))
    joint_resolution_bits: float = field(default=14.0, metadata=_meta(
        'bit', 0.0, 24.0, 'joint encoder counts per turn, 2**bits (AS5047P: 14; 0: exact)'))
    joint_latency_s: float = field(default=0.001, metadata=_meta(
        's', 0.0, 0.1, 'age of the joint readings when read (bus and drive)'))
    wrench_force_noise_n: float = field(default=0.05, metadata=_meta(
        'N', 0.0, 10.0, 'foot F/T force noise, 1 sigma per axis (ATI Mini40 class: '
        'resolution about 0.01 N)'))
    wrench_torque_noise_nm: float = field(default=0.001, metadata=_meta(
        'N m', 0.0, 1.0, 'foot F/T moment noise, 1 sigma per axis'))
    wheel_counts_per_rev: float = field(default=4096.0, metadata=_meta(
        'count', 0.0, 1e7, 'wheel encoder counts per turn (AS5600: 4096; 0: exact)'))
    noise_scale: float = field(default=1.0, metadata=_meta(
        '-', 0.0, 100.0, 'factor on every noise, bias and random-walk figure (0: none)'))

    @classmethod
    def ideal(cls) -> 'SensorSpec':
        """Return sensors without error: no noise, bias, mounting error, quantisation, delay."""
        return cls(imu_latency_s=0.0, mount_rpy_deg=(0.0, 0.0, 0.0), joint_resolution_bits=0.0,
                   joint_latency_s=0.0, wheel_counts_per_rev=0.0, noise_scale=0.0)

    @property
    def is_ideal(self) -> bool:
        """Return True when the sensors add no error at all."""
        return (self.noise_scale == 0.0 and not any(self.mount_rpy_deg)
                and self.imu_latency_s == 0.0 and self.joint_latency_s == 0.0
                and self.joint_resolution_bits == 0.0 and self.wheel_counts_per_rev == 0.0)

    def with_changes(self, source: str = 'override', **changes: Any) -> 'SensorSpec':
        """Return a copy with ``changes``, each checked against its range."""
        merged = {f.name: getattr(self, f.name) for f in fields(self)}
        merged.update(changes)
        return _read(merged, f'{source}: sensors')


#: The noise, bias and random-walk figures that ``noise_scale`` multiplies.
_NOISES = ('gyro_noise_density', 'gyro_bias_radps', 'gyro_bias_walk', 'accel_noise_density',
           'accel_bias_mps2', 'accel_bias_walk', 'wrench_force_noise_n',
           'wrench_torque_noise_nm')

#: Every figure of the ``sensors:`` section: name -> (unit, (low, high), meaning).
SENSOR_FIELDS: Dict[str, Tuple[str, Tuple[float, float], str]] = {
    f.name: (f.metadata['unit'], f.metadata['range'], f.metadata['text'])
    for f in fields(SensorSpec)}

#: The names ``sensors.model`` takes.
MODELS = ('realistic', 'ideal')


def _read(values: Mapping[str, Any], where: str) -> SensorSpec:
    unknown = sorted(set(values) - set(SENSOR_FIELDS))
    if unknown:
        raise ConfigError(f'{where}: unknown sensor figure(s) {unknown}')
    kwargs: Dict[str, Any] = {}
    for name, (_, (low, high), _) in SENSOR_FIELDS.items():
        if name not in values:
            continue
        if name == 'mount_rpy_deg':
            raw = values[name]
            if not isinstance(raw, (list, tuple)) or len(raw) != 3:
                raise ConfigError(f'{where}.mount_rpy_deg must be [roll, pitch, yaw] in '
                                  f'degrees, got {raw!r}')
            kwargs[name] = tuple(number({f'{name}[{k}]': v}, f'{name}[{k}]', where, low, high)
                                 for k, v in enumerate(raw))
        else:
            kwargs[name] = number(values, name, where, low, high)
    spec = SensorSpec(**kwargs)
    if spec.imu_rate_hz <= 0.0:
        raise ConfigError(f'{where}.imu_rate_hz must be > 0, got {spec.imu_rate_hz:g}')
    return spec


def sensor_spec(raw: Mapping[str, Any], source: str = 'skater.yaml',
                model: Optional[str] = None) -> SensorSpec:
    """
    Return the ``sensors:`` section of a configuration mapping, validated.

    The section's ``model`` (or ``model`` given here, which wins) is 'realistic' (the
    figures as set, the default) or 'ideal' (:meth:`SensorSpec.ideal`, the rate kept).
    A missing section is the realistic defaults.

    :raises ConfigError: naming ``sensors.<figure>`` and why.
    """
    section = raw.get('sensors', {}) or {}
    if not isinstance(section, dict):
        raise ConfigError(f'{source}: section "sensors" must be a mapping')
    section = dict(section)
    chosen = section.pop('model', 'realistic')
    if model is not None:
        chosen = model
    if chosen not in MODELS:
        raise ConfigError(f'{source}: sensors.model must be one of {MODELS}, got {chosen!r}')
    spec = _read(section, f'{source}: sensors')
    if chosen == 'ideal':
        return replace(SensorSpec.ideal(), imu_rate_hz=spec.imu_rate_hz)
    return spec


def rpy_matrix(roll: float, pitch: float, yaw: float) -> Tuple[tuple, tuple, tuple]:
    """Return Rz(yaw)·Ry(pitch)·Rx(roll) as rows (angles in rad)."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return ((cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr),
            (sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr),
            (-sp, cp * sr, cp * cr))


def transpose_apply(rows: Sequence[Sequence[float]], v: Sequence[float]) -> Tuple[float, ...]:
    """Return Rᵀ·v for R given as rows (a vector of the outer frame in the inner frame)."""
    (a, b, c), (d, e, f), (g, h, i) = rows
    x, y, z = v
    return (a * x + d * y + g * z, b * x + e * y + h * z, c * x + f * y + i * z)


class ImuModel:
    """
    A raw MEMS IMU: the true mean rate and specific force in, noisy biased turned readings out.

    :meth:`sample` takes one period's true means (imu_link) and returns what the part
    reads; the caller delivers it after ``spec.imu_latency_s``.
    """

    def __init__(self, spec: SensorSpec, rng: random.Random) -> None:
        """Draw this part's turn-on biases from ``rng``; ``spec`` gives its figures."""
        self.spec = spec
        self.rng = rng
        k = spec.noise_scale
        self.period_s = 1.0 / spec.imu_rate_hz
        self.mount = rpy_matrix(*(math.radians(a) for a in spec.mount_rpy_deg))
        root = math.sqrt(spec.imu_rate_hz)
        self.gyro_sigma = k * spec.gyro_noise_density * root
        self.accel_sigma = k * spec.accel_noise_density * root
        step = math.sqrt(self.period_s)
        self.gyro_walk = k * spec.gyro_bias_walk * step
        self.accel_walk = k * spec.accel_bias_walk * step
        g = rng.gauss
        self.gyro_bias = [g(0.0, k * spec.gyro_bias_radps) for _ in range(3)]
        self.accel_bias = [g(0.0, k * spec.accel_bias_mps2) for _ in range(3)]

    def sample(self, rate: Sequence[float], specific_force: Sequence[float]) -> Tuple[tuple,
                                                                                      tuple]:
        """
        Return (gyro [rad/s], accelerometer [m/s²]) in the sensor's axes for one sample.

        :param rate: the true mean angular velocity over the sample, in imu_link [rad/s].
        :param specific_force: the true mean specific force, in imu_link [m/s²].
        """
        g = self.rng.gauss
        gb, ab = self.gyro_bias, self.accel_bias
        for k in range(3):
            gb[k] += g(0.0, self.gyro_walk) if self.gyro_walk else 0.0
            ab[k] += g(0.0, self.accel_walk) if self.accel_walk else 0.0
        w = transpose_apply(self.mount, rate)
        f = transpose_apply(self.mount, specific_force)
        gs, as_ = self.gyro_sigma, self.accel_sigma
        gyro = tuple(w[k] + gb[k] + (g(0.0, gs) if gs else 0.0) for k in range(3))
        accel = tuple(f[k] + ab[k] + (g(0.0, as_) if as_ else 0.0) for k in range(3))
        return gyro, accel


def quantise(value: float, step: float) -> float:
    """Return ``value`` rounded to a whole number of ``step`` (0: unchanged)."""
    return round(value / step) * step if step > 0.0 else value


def joint_step_rad(spec: SensorSpec) -> float:
    """Return the joint encoders' resolution [rad] (0: exact)."""
    bits = spec.joint_resolution_bits
    return 2.0 * math.pi / 2.0 ** bits if bits > 0.0 else 0.0


def wheel_step_rad(spec: SensorSpec) -> float:
    """Return the wheel encoders' resolution [rad] (0: exact)."""
    n = spec.wheel_counts_per_rev
    return 2.0 * math.pi / n if n > 0.0 else 0.0
