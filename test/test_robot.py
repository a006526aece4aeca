"""
Tests of the robot description: ``urdf/skater.urdf`` plus ``config/skater.yaml``.

Real files, real pybullet (DIRECT, no display): the URDF must parse in both the package's
own parser and pybullet, describe a physically valid 12-DOF skater on four passive
wheels, and every bad configuration or URDF must be refused with a
:class:`skate_ros.robot.config.ConfigError` that names the file and the field.
"""

import itertools
import json
import math
from pathlib import Path
import re
import xml.etree.ElementTree as ET

import numpy as np
import pybullet as pb
import pytest

from skate_ros.robot.config import ConfigError
from skate_ros.robot.description import LEG_JOINTS, load_robot, parse_urdf, Robot, SIDES, WHEELS
from skate_ros.robot.resources import default_config_path

AXIS_OF = {'yaw': (0.0, 0.0, 1.0), 'roll': (1.0, 0.0, 0.0), 'pitch': (0.0, 1.0, 0.0)}
LEG_NAMES = {f'{s}_{j}' for s in SIDES for j in LEG_JOINTS}
WHEEL_NAMES = {f'{s}_{w}' for s in SIDES for w in WHEELS}


@pytest.fixture(scope='module')
def robot() -> Robot:
    """Return the robot loaded from the package's default configuration."""
    return load_robot()


@pytest.fixture(scope='module')
def urdf_root(robot: Robot) -> ET.Element:
    """Return the root element of the robot's URDF, parsed with ElementTree."""
    return ET.parse(robot.urdf_path).getroot()


@pytest.fixture(scope='module')
def bullet(robot: Robot):
    """Yield ``(client id, body id)`` of the URDF loaded in a DIRECT pybullet client."""
    cid = pb.connect(pb.DIRECT)
    try:
        body = pb.loadURDF(str(robot.urdf_path), [0, 0, 1],
                           flags=pb.URDF_USE_INERTIA_FROM_FILE, physicsClientId=cid)
        yield cid, body
    finally:
        pb.disconnect(physicsClientId=cid)


def _bullet_joints(cid: int, body: int) -> dict:
    """Return ``{joint name: getJointInfo tuple}`` of a loaded body."""
    return {pb.getJointInfo(body, j, physicsClientId=cid)[1].decode():
            pb.getJointInfo(body, j, physicsClientId=cid)
            for j in range(pb.getNumJoints(body, physicsClientId=cid))}


# -- the URDF parses ---------------------------------------------------------------------

def test_urdf_parses_in_package_parser_and_pybullet(robot, bullet):
    """Both parsers read the URDF and agree on its links, joints and masses."""
    links, joints = parse_urdf(robot.urdf_path)
    assert 'base_link' in links
    cid, body = bullet
    info = _bullet_joints(cid, body)
    assert set(info) == set(joints)
    bullet_links = {v[12].decode() for v in info.values()} | {'base_link'}
    assert bullet_links == set(links)
    masses = [pb.getDynamicsInfo(body, j, physicsClientId=cid)[0]
              for j in range(-1, pb.getNumJoints(body, physicsClientId=cid))]
    assert sum(masses) == pytest.approx(robot.total_mass_kg, rel=1e-12)


def test_twelve_leg_joints_and_four_wheel_joints(robot, bullet):
    """12 revolute leg joints and 4 continuous wheels, named side_axis; nothing else moves."""
    movable = {n for n, j in robot.joints.items() if j.type != 'fixed'}
    assert movable == LEG_NAMES | WHEEL_NAMES
    assert set(robot.leg_joint_names) == LEG_NAMES and len(robot.leg_joint_names) == 12
    assert set(robot.wheel_joint_names) == WHEEL_NAMES and len(robot.wheel_joint_names) == 4
    for name in LEG_NAMES:
        assert robot.joints[name].type == 'revolute', name
        axis_word = name.rsplit('_', 1)[1]
        assert robot.joints[name].axis == AXIS_OF[axis_word], name
    for name in WHEEL_NAMES:
        j = robot.joints[name]
        assert j.type == 'continuous', name
        assert j.axis == (0.0, 1.0, 0.0), f'{name}: axle must run across the foot'
        assert j.parent == f'{name.split("_")[0]}_foot_link', name
        assert j.origin_xyz[1] == 0.0, f'{name}: wheel off the skate centre line'
        assert (j.origin_xyz[0] > 0) == ('front' in name), f'{name}: front/rear swapped'
    cid, body = bullet
    info = _bullet_joints(cid, body)
    for name in movable:
        assert info[name][2] == pb.JOINT_REVOLUTE, name


def test_leg_chains_run_hip_to_ankle(robot):
    """Each leg is one chain base_link → hip yaw → … → ankle roll → foot."""
    for side in SIDES:
        names = robot.leg_joints(side)
        assert robot.joints[names[0]].parent == 'base_link'
        for a, b in zip(names, names[1:]):
            assert robot.joints[a].child == robot.joints[b].parent, (a, b)
        assert robot.joints[names[-1]].child == f'{side}_foot_link'


# -- physically valid links --------------------------------------------------------------

def test_every_link_has_positive_mass_and_valid_inertia(robot):
    """Masses > 0; inertias symmetric, positive definite, triangle inequality."""
    for name, link in robot.links.items():
        assert link.mass > 0, name
        inertia = link.inertia
        assert np.array_equal(inertia, inertia.T), name
        eig = np.linalg.eigvalsh(inertia)
        assert np.all(eig > 0), f'{name}: inertia not positive definite: {eig}'
        for a, b, c in itertools.permutations(eig):
            assert a + b >= c * (1 - 1e-9), f'{name}: triangle inequality fails: {eig}'


def _shape_elements(link: ET.Element, tag: str) -> list:
    """Return a comparable description of a link's visual or collision elements."""
    out = []
    for node in link.findall(tag):
        origin = node.find('origin')
        xyz = origin.get('xyz', '0 0 0') if origin is not None else '0 0 0'
        rpy = origin.get('rpy', '0 0 0') if origin is not None else '0 0 0'
        geom = node.find('geometry')[0]
        out.append((tuple(float(v) for v in xyz.split()),
                    tuple(float(v) for v in rpy.split()),
                    geom.tag, tuple(sorted(geom.attrib.items()))))
    return out


def test_collision_shapes_match_visuals_except_wheels(robot, urdf_root):
    """Every non-wheel link collides with exactly what it shows (origin and geometry)."""
    wheel_links = {robot.joints[n].child for n in WHEEL_NAMES}
    checked = set()
    for link in urdf_root.findall('link'):
        name = link.get('name')
        if name in wheel_links:
            continue
        visuals = _shape_elements(link, 'visual')
        assert _shape_elements(link, 'collision') == visuals, name
        assert robot.links[name].collisions == robot.links[name].visuals, name
        if visuals:
            checked.add(name)
    # Guard against a comparison of nothing with nothing: the shaped links were seen.
    assert {'base_link', 'left_thigh_link', 'right_foot_link'} <= checked


def test_wheels_are_discs_colliding_as_spheres_of_the_same_radius(robot, urdf_root):
    """Wheel: I_axle = m r²/2 (disc), I_transverse = m(3r² + h²)/12; sphere radius = r."""
    r = robot.wheel_radius_m
    assert 0.01 <= r <= 0.05
    for name in WHEEL_NAMES:
        joint = robot.joints[name]
        link = robot.links[joint.child]
        (kind, (radius,)), = link.collisions
        assert kind == 'sphere' and radius == r, name
        (vkind, (vradius, length)), = link.visuals
        assert vkind == 'cylinder' and vradius == r, name
        axle = np.asarray(joint.axis)
        i_axle = float(axle @ link.inertia @ axle)
        assert i_axle == pytest.approx(link.mass * r ** 2 / 2, rel=1e-9), name
        across = [np.array(v) for v in np.eye(3) if not np.allclose(v, axle)]
        for v in across:
            assert float(v @ link.inertia @ v) == pytest.approx(
                link.mass * (3 * r ** 2 + length ** 2) / 12, rel=1e-9), name
        assert link.mass == robot.wheel_mass_kg
    assert robot.wheel_inertia_kgm2 == pytest.approx(robot.wheel_mass_kg * r ** 2 / 2,
                                                     rel=1e-9)


def test_total_mass_and_standing_height_are_a_small_humanoid(robot, bullet):
    """3 kg ≤ M ≤ 6 kg; standing height (floor to torso top, in the pose) 0.4 to 0.6 m."""
    assert 3.0 <= robot.total_mass_kg <= 6.0
    cid, body = bullet
    info = _bullet_joints(cid, body)
    for name, q in robot.config.initial_pose.items():
        pb.resetJointState(body, info[name][0], q, 0.0, physicsClientId=cid)
    base_z = pb.getBasePositionAndOrientation(body, physicsClientId=cid)[0][2]
    (kind, (_, _, torso_h)), = robot.links['base_link'].collisions
    assert kind == 'box'
    wheel_z = [pb.getLinkState(body, info[n][0], physicsClientId=cid)[0][2]
               for n in WHEEL_NAMES]
    height = base_z + torso_h / 2 - (min(wheel_z) - robot.wheel_radius_m)
    assert 0.4 <= height <= 0.6, f'standing height {height:.3f} m'
    # The leg length the model uses is the straight leg from hip to floor.
    for name, q in robot.config.initial_pose.items():
        pb.resetJointState(body, info[name][0], 0.0, 0.0, physicsClientId=cid)
    hip_z = pb.getLinkState(body, info['left_hip_yaw'][0], physicsClientId=cid)[4][2]
    wheel_z = pb.getLinkState(body, info['left_front_wheel'][0], physicsClientId=cid)[0][2]
    leg = hip_z - (wheel_z - robot.wheel_radius_m)
    assert leg == pytest.approx(robot.leg_length_m, abs=1e-9)


def test_joint_limits_fit_a_small_servo(robot):
    """Leg joints: 0 < effort ≤ 10 N·m, 0 < velocity ≤ 10 rad/s, -π ≤ lower < upper ≤ π."""
    for name in LEG_NAMES:
        j = robot.joints[name]
        assert 0 < j.effort <= 10.0, name
        assert 0 < j.velocity <= 10.0, name
        assert -math.pi <= j.lower < j.upper <= math.pi, name
        q = robot.config.initial_pose.get(name, 0.0)
        assert j.lower <= q <= j.upper, f'{name}: standing pose outside the limits'
    for name in WHEEL_NAMES:
        j = robot.joints[name]
        assert j.damping == 0.0, f'{name}: a passive wheel has no joint damping'
        # Fast enough to roll at 3 m/s (a wheel rate of v / r).
        assert j.velocity >= 3.0 / robot.wheel_radius_m, name


def test_summary_has_what_skate_info_json_needs(robot):
    """summary(): the keys of ``skate info --json``, strict JSON (no NaN or Infinity)."""
    s = robot.summary()
    for key in ('total_mass_kg', 'leg_length_m', 'wheel_radius_m', 'wheel_inertia_kgm2'):
        assert isinstance(s[key], float) and s[key] > 0, key
    assert s['total_mass_kg'] == robot.total_mass_kg
    assert s['wheel_inertia_kgm2'] == robot.wheel_inertia_kgm2
    names = [j['name'] for j in s['joints']]
    assert set(names) == LEG_NAMES | WHEEL_NAMES and len(names) == 16
    for j in s['joints']:
        assert set(j) >= {'name', 'type', 'lower', 'upper', 'effort', 'velocity'}, j
        joint = robot.joints[j['name']]
        expected = (joint.type, joint.effort, joint.velocity)
        assert (j['type'], j['effort'], j['velocity']) == expected, j
        if joint.type == 'revolute':
            assert (j['lower'], j['upper']) == (joint.lower, joint.upper), j
        else:
            assert j['type'] == 'continuous' and j['lower'] is None and j['upper'] is None, j
    text = json.dumps(s, allow_nan=False)  # RFC 8259 JSON: jq and browsers must read it
    assert json.loads(text) == s


# -- bad files ---------------------------------------------------------------------------

def _write_config(tmp_path: Path, name: str = 'bad_config.yaml', edits=(),
                  urdf: Path = None) -> Path:
    """Copy ``config/skater.yaml`` into ``tmp_path``, apply regex edits, return its path."""
    text = default_config_path().read_text()
    urdf = urdf or load_robot().urdf_path
    text, n = re.subn(r'(?m)^(\s*urdf:\s*)\S+', rf'\g<1>{urdf}', text)
    assert n == 1
    for pattern, repl in edits:
        text, n = re.subn(pattern, repl, text)
        assert n == 1, f'edit {pattern!r} did not apply'
    path = tmp_path / name
    path.write_text(text)
    return path


def _write_urdf(tmp_path: Path, edit, name: str = 'bad_skater.urdf') -> Path:
    """Copy the URDF into ``tmp_path`` with ``edit(text) -> text`` applied."""
    text = load_robot().urdf_path.read_text()
    new = edit(text)
    assert new != text, 'the URDF edit did not apply'
    path = tmp_path / name
    path.write_text(new)
    return path


def test_the_unedited_copy_loads(tmp_path):
    """The test's copy of the files loads: a refusal below is due to its edit alone."""
    urdf = _write_urdf(tmp_path, lambda t: t.replace('<robot name="skater">',
                                                     '<robot name="skater"> '))
    robot = load_robot(_write_config(tmp_path, urdf=urdf))
    assert robot.urdf_path == urdf
    assert robot.total_mass_kg == load_robot().total_mass_kg


def test_missing_yaml_is_refused(tmp_path):
    """A configuration file that does not exist: the error names it."""
    path = tmp_path / 'no_such_config.yaml'
    with pytest.raises(ConfigError, match='no_such_config.yaml'):
        load_robot(path)


def test_malformed_yaml_is_refused(tmp_path):
    """A YAML syntax error: the error names the file and where in it."""
    path = _write_config(tmp_path, edits=[(r'mu_f: 0\.5', 'mu_f: [0.5, {')])
    with pytest.raises(ConfigError) as err:
        load_robot(path)
    assert path.name in str(err.value) and 'line' in str(err.value)


@pytest.mark.parametrize('pattern, repl, field', [
    (r'(?m)^  mu_f:.*\n', '', 'world.mu_f'),
    (r'mu_f: 0\.5', 'mu_f: -0.5', 'world.mu_f'),
    (r'mu_f: 0\.5', 'mu_f: 0.0', 'world.mu_f'),
    (r'mu_f: 0\.5', 'mu_f: .nan', 'world.mu_f'),
    (r'c_rr: 0\.01', 'c_rr: lots', 'world.c_rr'),
    (r'physics_rate_hz: 1000\.0', 'physics_rate_hz: "1000"', 'world.physics_rate_hz'),
    (r'position_gain: 0\.3', 'position_gain: true', 'servo.position_gain'),
    (r'left_knee_pitch: 0\.9', 'left_knee_pitch: bent', 'initial_pose.left_knee_pitch'),
    (r'left_knee_pitch: 0\.9', 'left_elbow: 0.9', 'initial_pose.left_elbow'),
])
def test_bad_yaml_value_is_refused_naming_file_and_field(tmp_path, pattern, repl, field):
    """A missing, out-of-range or non-number value: the error names file and field."""
    path = _write_config(tmp_path, edits=[(pattern, repl)])
    with pytest.raises(ConfigError) as err:
        load_robot(path)
    assert path.name in str(err.value)
    assert field in str(err.value)


def test_missing_urdf_is_refused(tmp_path):
    """robot.urdf points at a file that does not exist: the error names that file."""
    missing = tmp_path / 'no_such_skater.urdf'
    with pytest.raises(ConfigError, match='no_such_skater.urdf'):
        load_robot(_write_config(tmp_path, urdf=missing))


def test_malformed_urdf_xml_is_refused(tmp_path):
    """A URDF that is not XML: the error names the file and the line."""
    urdf = _write_urdf(tmp_path, lambda t: t.replace('</robot>', '</robt>'))
    with pytest.raises(ConfigError) as err:
        load_robot(_write_config(tmp_path, urdf=urdf))
    assert urdf.name in str(err.value) and 'line' in str(err.value)


def _drop_element(tag: str, name: str):
    """Return an edit that removes ``<tag name="name" ...>...</tag>`` from a URDF text."""
    def edit(text: str) -> str:
        return re.sub(rf'(?s)\s*<{tag} name="{name}".*?</{tag}>', '', text, count=1)
    return edit


def test_urdf_missing_a_wheel_joint_is_refused(tmp_path):
    """A URDF without ``left_front_wheel``: the error names the file and the joint."""
    urdf = _write_urdf(tmp_path, _drop_element('joint', 'left_front_wheel'))
    with pytest.raises(ConfigError) as err:
        load_robot(_write_config(tmp_path, urdf=urdf))
    assert urdf.name in str(err.value) and 'left_front_wheel' in str(err.value)


def test_urdf_link_without_inertial_is_refused(tmp_path):
    """A link without ``<inertial>``: the error names the file, the link and the field."""
    def edit(text: str) -> str:
        head, tail = text.split('<link name="left_thigh_link">', 1)
        inertial, rest = tail.split('</inertial>', 1)
        return head + '<link name="left_thigh_link">' + rest
    urdf = _write_urdf(tmp_path, edit)
    with pytest.raises(ConfigError) as err:
        load_robot(_write_config(tmp_path, urdf=urdf))
    message = str(err.value)
    assert urdf.name in message and 'left_thigh_link' in message and 'inertial' in message
