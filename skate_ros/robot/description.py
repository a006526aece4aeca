"""
The robot description: ``urdf/skater.urdf`` plus ``config/skater.yaml`` as one typed object.

The simulation, the gait and the equation-(17) model all take their numbers from
:class:`Robot`, so they speak of one robot. Frames follow REP 103 (x forward, y left,
z up); lengths in m, masses in kg, inertias in kg·m², angles in rad.
"""

from dataclasses import dataclass
import math
from pathlib import Path
from typing import Dict, List, Optional, Tuple
import xml.etree.ElementTree as ET

import numpy as np

from skate_ros.robot.config import ConfigError, load_config, PathLike, SkateConfig
from skate_ros.robot.resources import default_config_path, urdf_path

SIDES = ('left', 'right')
LEG_JOINTS = ('hip_yaw', 'hip_roll', 'hip_pitch', 'knee_pitch', 'ankle_pitch', 'ankle_roll')
WHEELS = ('front_wheel', 'rear_wheel')

Vec3 = Tuple[float, float, float]


@dataclass(frozen=True)
class Joint:
    """One URDF joint: kinematics (in the parent link frame) and limits."""

    name: str
    type: str  # noqa: A003
    parent: str
    child: str
    origin_xyz: Vec3
    origin_rpy: Vec3
    axis: Vec3
    lower: float
    upper: float
    effort: float
    velocity: float
    damping: float


@dataclass(frozen=True)
class Link:
    """One URDF link: mass [kg], inertia about its inertial origin [kg·m²], shapes."""

    name: str
    mass: float
    com_xyz: Vec3
    inertia: np.ndarray
    visuals: Tuple[Tuple[str, Tuple[float, ...]], ...]
    collisions: Tuple[Tuple[str, Tuple[float, ...]], ...]


@dataclass(frozen=True)
class Robot:
    """The skater: its URDF, its configuration, and the numbers derived from both."""

    urdf_path: Path
    config: SkateConfig
    links: Dict[str, Link]
    joints: Dict[str, Joint]
    leg_joint_names: Tuple[str, ...]
    wheel_joint_names: Tuple[str, ...]
    total_mass_kg: float
    leg_length_m: float
    hip_offset_y_m: float
    thigh_length_m: float
    shank_length_m: float
    ankle_to_axle_m: float
    wheel_x_m: float
    wheel_radius_m: float
    wheel_mass_kg: float
    wheel_inertia_kgm2: float

    @property
    def mu_f(self) -> float:
        """Wheel-floor friction coefficient μ_f [-]."""
        return self.config.world.mu_f

    @property
    def c_rr(self) -> float:
        """Wheels' rolling-resistance coefficient C_rr [-]."""
        return self.config.world.c_rr

    @property
    def gravity_mps2(self) -> float:
        """Gravity g [m/s²]."""
        return self.config.world.gravity_mps2

    def leg_joints(self, side: str) -> List[str]:
        """Return the six leg joint names of ``side`` ('left' or 'right'), hip to ankle."""
        return [f'{side}_{j}' for j in LEG_JOINTS]

    def summary(self) -> dict:
        """
        Return the robot's summary as a JSON-ready dict (see ``skate info --json``).

        Unbounded joint limits (a continuous wheel's ``lower``/``upper``) are ``None``
        (JSON ``null``): strict JSON has no Infinity.
        """
        def bound(value: float) -> Optional[float]:
            return value if math.isfinite(value) else None

        return {
            'name': 'skater',
            'urdf': str(self.urdf_path),
            'config': str(self.config.path),
            'total_mass_kg': self.total_mass_kg,
            'leg_length_m': self.leg_length_m,
            'wheel_radius_m': self.wheel_radius_m,
            'wheel_mass_kg': self.wheel_mass_kg,
            'wheel_inertia_kgm2': self.wheel_inertia_kgm2,
            'wheelbase_m': 2.0 * self.wheel_x_m,
            'mu_f': self.mu_f,
            'c_rr': self.c_rr,
            'physics_rate_hz': self.config.world.physics_rate_hz,
            'joints': [
                {'name': j.name, 'type': j.type, 'lower': bound(j.lower),
                 'upper': bound(j.upper),
                 'effort': j.effort, 'velocity': j.velocity}
                for j in self.joints.values() if j.type != 'fixed'],
        }


def _floats(text: Optional[str], n: int, what: str, default: str) -> Tuple[float, ...]:
    parts = (text if text is not None else default).split()
    try:
        values = tuple(float(p) for p in parts)
    except ValueError:
        raise ConfigError(f'{what}: expected {n} numbers, got {text!r}') from None
    if len(values) != n or not all(math.isfinite(v) for v in values):
        raise ConfigError(f'{what}: expected {n} finite numbers, got {text!r}')
    return values


def _shapes(elem: ET.Element, tag: str, where: str) -> Tuple[Tuple[str, Tuple[float, ...]], ...]:
    shapes = []
    for node in elem.findall(tag):
        geom = node.find('geometry')
        if geom is None or len(geom) == 0:
            raise ConfigError(f'{where}: <{tag}> without <geometry>')
        g = geom[0]
        if g.tag == 'box':
            shapes.append(('box', _floats(g.get('size'), 3, f'{where} box size', '')))
        elif g.tag == 'sphere':
            shapes.append(('sphere', _floats(g.get('radius'), 1, f'{where} sphere', '')))
        elif g.tag == 'cylinder':
            shapes.append(('cylinder', _floats(g.get('radius'), 1, f'{where} cylinder', '')
                           + _floats(g.get('length'), 1, f'{where} cylinder', '')))
        else:
            shapes.append((g.tag, ()))
    return tuple(shapes)


def _parse_link(elem: ET.Element, src: str) -> Link:
    name = elem.get('name', '')
    where = f'{src}: link "{name}"'
    inertial = elem.find('inertial')
    if inertial is None:
        raise ConfigError(f'{where}: no <inertial> (Bullet would give it 1 kg)')
    mass_el = inertial.find('mass')
    mass = _floats(mass_el.get('value') if mass_el is not None else None, 1,
                   f'{where} mass', '')[0]
    origin = inertial.find('origin')
    com = _floats(origin.get('xyz') if origin is not None else None, 3,
                  f'{where} inertial origin', '0 0 0')
    ie = inertial.find('inertia')
    if ie is None:
        raise ConfigError(f'{where}: no <inertia>')
    try:
        ixx, ixy, ixz, iyy, iyz, izz = (float(ie.get(k, 'nan')) for k in
                                        ('ixx', 'ixy', 'ixz', 'iyy', 'iyz', 'izz'))
    except ValueError:
        raise ConfigError(f'{where}: <inertia> values must be numbers') from None
    inertia = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    return Link(name=name, mass=mass, com_xyz=com, inertia=inertia,
                visuals=_shapes(elem, 'visual', where),
                collisions=_shapes(elem, 'collision', where))


def _parse_joint(elem: ET.Element, src: str) -> Joint:
    name = elem.get('name', '')
    where = f'{src}: joint "{name}"'
    jtype = elem.get('type', '')
    parent = elem.find('parent')
    child = elem.find('child')
    if parent is None or child is None:
        raise ConfigError(f'{where}: needs <parent> and <child>')
    origin = elem.find('origin')
    xyz = _floats(origin.get('xyz') if origin is not None else None, 3, f'{where} origin',
                  '0 0 0')
    rpy = _floats(origin.get('rpy') if origin is not None else None, 3, f'{where} origin',
                  '0 0 0')
    axis_el = elem.find('axis')
    axis = _floats(axis_el.get('xyz') if axis_el is not None else None, 3, f'{where} axis',
                   '1 0 0')
    limit = elem.find('limit')
    lower, upper, effort, velocity = -math.inf, math.inf, 0.0, 0.0
    if limit is not None:
        effort = _floats(limit.get('effort'), 1, f'{where} limit effort', '0')[0]
        velocity = _floats(limit.get('velocity'), 1, f'{where} limit velocity', '0')[0]
        if jtype == 'revolute':
            lower = _floats(limit.get('lower'), 1, f'{where} limit lower', '0')[0]
            upper = _floats(limit.get('upper'), 1, f'{where} limit upper', '0')[0]
    elif jtype == 'revolute':
        raise ConfigError(f'{where}: a revolute joint needs <limit>')
    dyn = elem.find('dynamics')
    damping = _floats(dyn.get('damping') if dyn is not None else None, 1,
                      f'{where} damping', '0')[0]
    return Joint(name=name, type=jtype, parent=parent.get('link', ''),
                 child=child.get('link', ''), origin_xyz=xyz, origin_rpy=rpy, axis=axis,
                 lower=lower, upper=upper, effort=effort, velocity=velocity, damping=damping)


def parse_urdf(path: PathLike) -> Tuple[Dict[str, Link], Dict[str, Joint]]:
    """Parse a URDF into its links and joints, or raise :class:`ConfigError` naming the file."""
    path = Path(path)
    try:
        root = ET.parse(path).getroot()
    except OSError as err:
        raise ConfigError(f'{path}: cannot read the URDF ({err.strerror})') from err
    except ET.ParseError as err:
        raise ConfigError(f'{path}: not valid XML ({err})') from err
    if root.tag != 'robot':
        raise ConfigError(f'{path}: the root element must be <robot>, got <{root.tag}>')
    src = path.name
    links = {lk.name: lk for lk in (_parse_link(e, src) for e in root.findall('link'))}
    joints = {j.name: j for j in (_parse_joint(e, src) for e in root.findall('joint'))}
    for j in joints.values():
        for end in (j.parent, j.child):
            if end not in links:
                raise ConfigError(f'{src}: joint "{j.name}" names unknown link "{end}"')
    return links, joints


def _require(joints: Dict[str, Joint], name: str, jtype: Tuple[str, ...], src: str) -> Joint:
    if name not in joints:
        raise ConfigError(f'{src}: joint "{name}" is missing')
    if joints[name].type not in jtype:
        raise ConfigError(f'{src}: joint "{name}" must be {"/".join(jtype)}, '
                          f'got {joints[name].type}')
    return joints[name]


def load_robot(config_path: Optional[PathLike] = None) -> Robot:
    """
    Load the robot from its configuration file (default ``config/skater.yaml``).

    :raises ConfigError: naming the file and the field when the YAML or the URDF is
        missing, malformed, or does not describe a 12-DOF skater with 4 wheels.
    """
    config = load_config(config_path or default_config_path())
    path = urdf_path(config.urdf)
    if not Path(config.urdf).is_absolute() and not path.exists():
        alt = config.path.parent / config.urdf
        path = alt if alt.exists() else path
    links, joints = parse_urdf(path)
    src = path.name
    if 'base_link' not in links:
        raise ConfigError(f'{src}: link "base_link" (the torso) is missing')
    leg = tuple(f'{s}_{j}' for s in SIDES for j in LEG_JOINTS)
    wheels = tuple(f'{s}_{w}' for s in SIDES for w in WHEELS)
    for name in leg:
        _require(joints, name, ('revolute',), src)
    for name in wheels:
        _require(joints, name, ('continuous',), src)
    for name in config.initial_pose:
        if name not in leg:
            raise ConfigError(f'{config.path.name}: initial_pose.{name} is not a leg joint')
    lh = joints['left_hip_yaw']
    thigh = -joints['left_knee_pitch'].origin_xyz[2]
    shank = -joints['left_ankle_pitch'].origin_xyz[2]
    front = joints['left_front_wheel']
    wheel_link = links[front.child]
    spheres = [s[1][0] for s in wheel_link.collisions if s[0] in ('sphere', 'cylinder')]
    if not spheres:
        raise ConfigError(f'{src}: link "{wheel_link.name}" needs a sphere or cylinder '
                          'collision (the wheel)')
    radius = spheres[0]
    axle = np.asarray(front.axis, dtype=float)
    axle /= np.linalg.norm(axle)
    inertia = float(axle @ wheel_link.inertia @ axle)
    ankle_to_axle = -front.origin_xyz[2]
    return Robot(
        urdf_path=path, config=config, links=links, joints=joints,
        leg_joint_names=leg, wheel_joint_names=wheels,
        total_mass_kg=float(sum(lk.mass for lk in links.values())),
        leg_length_m=thigh + shank + ankle_to_axle + radius,
        hip_offset_y_m=lh.origin_xyz[1], thigh_length_m=thigh, shank_length_m=shank,
        ankle_to_axle_m=ankle_to_axle, wheel_x_m=abs(front.origin_xyz[0]),
        wheel_radius_m=radius, wheel_mass_kg=wheel_link.mass, wheel_inertia_kgm2=inertia)
