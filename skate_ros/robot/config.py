"""
The robot's configuration file (``config/skater.yaml``): loading and validation.

Every value is checked when the file is read; a bad file is refused with a
:class:`ConfigError` that names the file, the field and the reason.
"""

from dataclasses import dataclass, field
import math
from pathlib import Path
from typing import Any, Dict, Mapping, Optional, Union

import yaml

PathLike = Union[str, Path]


class ConfigError(ValueError):
    """A configuration file or value that cannot be used; the message says which and why."""


def load_yaml(path: PathLike) -> Dict[str, Any]:
    """Read a YAML mapping from ``path``, or raise :class:`ConfigError` naming the file."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as err:
        raise ConfigError(f'{path}: cannot read the file ({err.strerror})') from err
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as err:
        raise ConfigError(f'{path}: not valid YAML ({err})') from err
    if not isinstance(data, dict):
        raise ConfigError(f'{path}: expected a mapping at the top level, got '
                          f'{type(data).__name__}')
    return data


def section(data: Mapping[str, Any], name: str, source: str) -> Mapping[str, Any]:
    """Return the mapping ``data[name]``, or raise :class:`ConfigError` naming it."""
    value = data.get(name)
    if not isinstance(value, dict):
        raise ConfigError(f'{source}: section "{name}" is missing or not a mapping')
    return value


def number(values: Mapping[str, Any], key: str, where: str,
           low: float = -math.inf, high: float = math.inf,
           low_open: bool = False, high_open: bool = False,
           default: Optional[float] = None) -> float:
    """
    Return ``values[key]`` as a finite float inside the given range.

    :param where: how to name the field in an error, e.g. ``'skater.yaml: world'``.
    :raises ConfigError: naming ``where.key`` when it is missing, not a number, not
        finite, or out of range.
    """
    name = f'{where}.{key}'
    if key not in values:
        if default is not None:
            return float(default)
        raise ConfigError(f'{name} is missing')
    raw = values[key]
    if isinstance(raw, bool) or not isinstance(raw, (int, float)):
        raise ConfigError(f'{name} must be a number, got {raw!r}')
    value = float(raw)
    if not math.isfinite(value):
        raise ConfigError(f'{name} must be finite, got {raw!r}')
    too_low = value <= low if low_open else value < low
    too_high = value >= high if high_open else value > high
    if too_low or too_high:
        lb = '(' if low_open else '['
        hb = ')' if high_open else ']'
        raise ConfigError(f'{name} must be in {lb}{low:g}, {high:g}{hb}, got {value:g}')
    return value


#: The range [Hz] of ``world.physics_rate_hz``, closed (sim_node's override is held to it).
PHYSICS_RATE_RANGE_HZ = (50.0, 20000.0)


@dataclass(frozen=True)
class WorldConfig:
    """Physics settings of the world (SI units)."""

    physics_rate_hz: float
    gravity_mps2: float
    mu_f: float
    c_rr: float
    solver_iterations: int
    wheel_stiffness_npm: float
    wheel_damping_nspm: float
    contact_breaking_threshold_m: float


@dataclass(frozen=True)
class ServoConfig:
    """Gains of the leg joints' position servos (Bullet's motor-constraint gains)."""

    position_gain: float
    velocity_gain: float


@dataclass(frozen=True)
class SkateConfig:
    """The whole configuration file, validated; ``raw`` keeps every section as read."""

    path: Path
    urdf: str
    world: WorldConfig
    servo: ServoConfig
    initial_pose: Dict[str, float]
    raw: Dict[str, Any] = field(repr=False)


def load_config(path: PathLike) -> SkateConfig:
    """
    Load and validate the robot configuration at ``path``.

    :raises ConfigError: naming the file and the field that is missing or wrong.
    """
    path = Path(path)
    data = load_yaml(path)
    src = path.name
    robot = section(data, 'robot', src)
    urdf = robot.get('urdf')
    if not isinstance(urdf, str) or not urdf:
        raise ConfigError(f'{src}: robot.urdf must be a file name, got {urdf!r}')
    w = section(data, 'world', src)
    where = f'{src}: world'
    world = WorldConfig(
        physics_rate_hz=number(w, 'physics_rate_hz', where, *PHYSICS_RATE_RANGE_HZ),
        gravity_mps2=number(w, 'gravity_mps2', where, 0.0, 100.0, low_open=True),
        mu_f=number(w, 'mu_f', where, 0.0, 5.0, low_open=True),
        c_rr=number(w, 'c_rr', where, 0.0, 1.0),
        solver_iterations=int(number(w, 'solver_iterations', where, 1, 1000, default=50)),
        wheel_stiffness_npm=number(w, 'wheel_stiffness_npm', where, 0.0, 1e8, low_open=True),
        wheel_damping_nspm=number(w, 'wheel_damping_nspm', where, 0.0, 1e6),
        contact_breaking_threshold_m=number(w, 'contact_breaking_threshold_m', where, 0.0,
                                            1.0, low_open=True, default=0.1),
    )
    s = section(data, 'servo', src)
    where = f'{src}: servo'
    servo = ServoConfig(
        position_gain=number(s, 'position_gain', where, 0.0, 1.0, low_open=True),
        velocity_gain=number(s, 'velocity_gain', where, 0.0, 2.0, low_open=True),
    )
    pose_raw = data.get('initial_pose', {}) or {}
    if not isinstance(pose_raw, dict):
        raise ConfigError(f'{src}: section "initial_pose" must be a mapping')
    pose = {str(k): number(pose_raw, k, f'{src}: initial_pose', -math.pi, math.pi)
            for k in pose_raw}
    return SkateConfig(path=path, urdf=urdf, world=world, servo=servo,
                       initial_pose=pose, raw=data)
