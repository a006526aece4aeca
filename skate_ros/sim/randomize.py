"""
Randomised worlds: a seed draws the floor, the payload, the slope and the sensors' errors.

The bands are data, in ``config/skater.yaml``'s ``randomize:`` section (one mapping per
band, each figure a ``[low, high]`` range drawn uniformly), as legged_gym's
``domain_rand`` and ``noise`` blocks are: applied to the simulation, never told to the
controller. Scaled to this 4.4 kg skater: the payload is a share of its mass.

The figures:

* ``mu_f``, ``c_rr``: the wheels' lateral friction and rolling resistance [-];
* ``wheel_stiffness_scale``: a factor on the wheels' contact stiffness (and damping) [-];
* ``payload_share``: a mass on the torso, as a share of the robot's mass [-];
* ``slope_deg``: the floor's slope along the start heading, positive uphill [deg];
* ``imu_mount_deg``: the IMU's mounting error, drawn for each of roll, pitch and yaw [deg];
* ``sensor_noise_scale``: the sensors' ``noise_scale`` (noise, biases, random walks) [-].

Plain Python; :func:`draw` is deterministic in the seed.
"""

from dataclasses import asdict, dataclass, replace
import random
from typing import Any, Dict, Mapping, Tuple

from skate_ros.robot.config import ConfigError, number
from skate_ros.robot.description import Robot
from skate_ros.robot.sensors import SensorSpec

#: Each figure's allowed range (a band's ranges must lie inside) and unit.
FIGURES: Dict[str, Tuple[float, float, str]] = {
    'mu_f': (0.05, 2.0, '-'),
    'c_rr': (0.0, 0.1, '-'),
    'wheel_stiffness_scale': (0.1, 10.0, '-'),
    'payload_share': (0.0, 0.5, '-'),
    'slope_deg': (-10.0, 10.0, 'deg'),
    'imu_mount_deg': (-10.0, 10.0, 'deg'),
    'sensor_noise_scale': (0.0, 10.0, '-'),
}


@dataclass(frozen=True)
class WorldDraw:
    """One drawn world (see the module docstring for each figure)."""

    band: str
    seed: int
    mu_f: float
    c_rr: float
    wheel_stiffness_scale: float
    payload_kg: float
    slope_deg: float
    imu_mount_deg: Tuple[float, float, float]
    sensor_noise_scale: float

    def as_dict(self) -> Dict[str, Any]:
        """Return the draw as plain numbers (for a run's summary)."""
        out = asdict(self)
        out['imu_mount_deg'] = list(self.imu_mount_deg)
        return out


def bands(raw: Mapping[str, Any], source: str = 'skater.yaml') -> Dict[str, Dict[str, tuple]]:
    """
    Return the ``randomize:`` section's bands: ``{band: {figure: (low, high)}}``, validated.

    :raises ConfigError: naming ``randomize.<band>.<figure>`` and why.
    """
    section = raw.get('randomize')
    if not isinstance(section, dict) or not section:
        raise ConfigError(f'{source}: section "randomize" is missing or not a mapping of bands')
    out: Dict[str, Dict[str, tuple]] = {}
    for name, band in section.items():
        where = f'{source}: randomize.{name}'
        if not isinstance(band, dict):
            raise ConfigError(f'{where} must be a mapping of figures to [low, high]')
        unknown = sorted(set(band) - set(FIGURES))
        missing = sorted(set(FIGURES) - set(band))
        if unknown or missing:
            raise ConfigError(f'{where}: unknown figure(s) {unknown}, missing {missing}')
        ranges = {}
        for fig, value in band.items():
            lo_ok, hi_ok, _ = FIGURES[fig]
            if not isinstance(value, (list, tuple)) or len(value) != 2:
                raise ConfigError(f'{where}.{fig} must be [low, high], got {value!r}')
            low, high = (number({f'{fig}[{k}]': value[k]}, f'{fig}[{k}]', where, lo_ok, hi_ok)
                         for k in (0, 1))
            if low > high:
                raise ConfigError(f'{where}.{fig}: low {low:g} exceeds high {high:g}')
            ranges[fig] = (low, high)
        out[str(name)] = ranges
    return out


def draw(robot: Robot, band: str, seed: int) -> WorldDraw:
    """
    Draw the world of ``seed`` from the robot configuration's band ``band``.

    :raises ConfigError: for a band the configuration does not declare.
    """
    all_bands = bands(robot.config.raw, robot.config.path.name)
    if band not in all_bands:
        raise ConfigError(f'{robot.config.path.name}: randomize has no band {band!r} '
                          f'(it has {sorted(all_bands)})')
    ranges = all_bands[band]
    rng = random.Random(f'skate_ros world {band} {int(seed)}')

    def u(fig: str) -> float:
        low, high = ranges[fig]
        return rng.uniform(low, high)

    return WorldDraw(
        band=band, seed=int(seed), mu_f=u('mu_f'), c_rr=u('c_rr'),
        wheel_stiffness_scale=u('wheel_stiffness_scale'),
        payload_kg=u('payload_share') * robot.total_mass_kg, slope_deg=u('slope_deg'),
        imu_mount_deg=(u('imu_mount_deg'), u('imu_mount_deg'), u('imu_mount_deg')),
        sensor_noise_scale=u('sensor_noise_scale'))


def world_robot(robot: Robot, d: WorldDraw) -> Robot:
    """Return ``robot`` in the drawn world: its floor's friction, resistance, wheel stiffness."""
    w = robot.config.world
    world = replace(w, mu_f=d.mu_f, c_rr=d.c_rr,
                    wheel_stiffness_npm=w.wheel_stiffness_npm * d.wheel_stiffness_scale,
                    wheel_damping_nspm=w.wheel_damping_nspm * d.wheel_stiffness_scale)
    return replace(robot, config=replace(robot.config, world=world))


def world_sensors(sensors: SensorSpec, d: WorldDraw) -> SensorSpec:
    """Return ``sensors`` with the drawn mounting error and noise scale."""
    return replace(sensors, mount_rpy_deg=d.imu_mount_deg,
                   noise_scale=sensors.noise_scale * d.sensor_noise_scale)


def with_sensor_changes(robot: Robot, **changes: Any) -> Robot:
    """
    Return ``robot`` whose configuration's ``sensors:`` figures have ``changes``.

    Every run built from it (``skate run``, SkateRun, sim_node) reads the changed
    sensors, e.g. ``with_sensor_changes(robot, mount_rpy_deg=[0.5, 0.0, 0.0])``.

    :raises ConfigError: for an unknown figure or one out of its range.
    """
    raw = dict(robot.config.raw)
    section = dict(raw.get('sensors', {}) or {})
    section.update(changes)
    raw['sensors'] = section
    from skate_ros.robot.sensors import sensor_spec
    sensor_spec(raw, f'{robot.config.path.name} (changed)')   # refuse a bad change now
    return replace(robot, config=replace(robot.config, raw=raw))
