"""
The ROS 2 interface of the three nodes, as plain data: parameters, topics and services.

No rclpy here. The nodes declare their parameters and make their publishers,
subscriptions and services from these descriptions, and ``skate ros-interface
--update README.md`` writes the README's topic and service tables and docs/parameters.md's
table of the nodes' parameters from them, so the documentation cannot drift from the code.
Topic names are as the nodes give them (relative names resolve in the node's namespace,
``/`` by default); QoS is one of :data:`QOS`; rates are of sim time unless they say wall.
"""

import argparse
from dataclasses import dataclass
import math
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Tuple

from skate_ros.drive.command import DEFAULT_LIMITS
from skate_ros.gait.params import BALANCE_RANGES, GAIT_RANGES
from skate_ros.robot.config import ConfigError, PHYSICS_RATE_RANGE_HZ

#: QoS profiles the nodes use, by key: what each means on the wire.
QOS: Dict[str, str] = {
    'reliable': 'reliable, volatile, keep last 10',
    'sensor_data': 'best effort, volatile, keep last 5 (qos_profile_sensor_data)',
    'tf': 'reliable, volatile, keep last 100',
    'latched': 'reliable, transient local, keep last 1',
}


@dataclass(frozen=True)
class Parameter:
    """A node parameter: default, closed or open range, meaning (with units)."""

    name: str
    default: Any
    description: str
    low: Optional[float] = None
    high: Optional[float] = None
    low_open: bool = False
    high_open: bool = False
    read_only: bool = False

    def range_text(self) -> str:
        """Return the range as interval notation, or '' without one."""
        if self.low is None or self.high is None:
            return ''
        lb = '(' if self.low_open else '['
        hb = ')' if self.high_open else ']'
        return f'{lb}{self.low:g}, {self.high:g}{hb}'


@dataclass(frozen=True)
class Topic:
    """A topic a node publishes or subscribes to."""

    name: str
    msg_type: str       # e.g. 'sensor_msgs/msg/JointState'
    qos: str            # a key of QOS
    frame: str
    rate: str
    description: str

    @property
    def resolved(self) -> str:
        """Return the name in the root namespace (``/joint_states``)."""
        return self.name if self.name.startswith('/') else '/' + self.name


@dataclass(frozen=True)
class Service:
    """A service a node offers (``~/`` names are inside the node's name) or calls."""

    name: str
    srv_type: str
    description: str


@dataclass(frozen=True)
class NodeInterface:
    """Everything one node offers and uses over ROS."""

    name: str
    summary: str
    parameters: Tuple[Parameter, ...]
    publishes: Tuple[Topic, ...]
    subscribes: Tuple[Topic, ...]
    services: Tuple[Service, ...] = ()
    clients: Tuple[Service, ...] = ()

    def parameter(self, name: str) -> Parameter:
        """Return the parameter ``name``; KeyError if the node has none by that name."""
        for p in self.parameters:
            if p.name == name:
                return p
        raise KeyError(f'{self.name} has no parameter {name!r}')

    def topic(self, name: str) -> Topic:
        """Return the topic ``name`` (published or subscribed), as the node names it."""
        for t in self.publishes + self.subscribes:
            if t.name == name:
                return t
        raise KeyError(f'{self.name} has no topic {name!r}')

    def service(self, name: str) -> Service:
        """Return the service ``name`` that the node offers."""
        for s in self.services:
            if s.name == name:
                return s
        raise KeyError(f'{self.name} offers no service {name!r}')


CONFIG_FILE = Parameter('config_file', '', 'robot configuration YAML ("": the package\'s '
                        'config/skater.yaml)', read_only=True)
SAMPLE_RATE = 'publish_rate_hz'
STATE_RATE = 'state_publish_rate_hz'

# -- the sensor topics sim_node publishes and the controllers read ---------------------------
JOINT_STATES = Topic('joint_states', 'sensor_msgs/msg/JointState', 'reliable', '',
                     STATE_RATE, '16 joints: position [rad], velocity [rad/s], effort [N·m]')
ODOM = Topic('odom', 'nav_msgs/msg/Odometry', 'reliable', 'odom → base_link', STATE_RATE,
             'wheel odometry (heading from the gyro)')
TRUTH = Topic('ground_truth/odom', 'nav_msgs/msg/Odometry', 'reliable', 'odom → base_link',
              STATE_RATE, "the simulator's true torso pose and body-frame twist")
TRUTH_COM = Topic('ground_truth/com', 'nav_msgs/msg/Odometry', 'reliable', 'odom → com',
                  STATE_RATE, "the simulator's true centre of mass of the whole robot (every "
                  "link's mass): pose.position [m] and twist.linear [m/s], both in odom (the "
                  "frame com has odom's axes: orientation identity, no angular twist)")
IMU = Topic('imu/data', 'sensor_msgs/msg/Imu', 'sensor_data', 'imu_link', STATE_RATE,
            'a raw IMU (BMI088 class, config sensors:): gyro and specific force, each the mean '
            'over its 5 ms sample, the latest one at each publish; no orientation (REP 145: '
            'orientation_covariance[0] -1)')
WRENCHES = tuple(
    Topic(f'{side}_foot/wrench', 'geometry_msgs/msg/WrenchStamped', 'reliable',
          f'{side}_foot_link', STATE_RATE,
          "the skate's contact wrench about the ankle: the force sensor's reading at the last "
          'control sample, the mean over its period')
    for side in ('left', 'right'))
SENSOR_SAMPLE = Topic('skate/sensor_sample', 'std_msgs/msg/Float64MultiArray', 'reliable', '',
                      SAMPLE_RATE, 'the same sample in one message (joints, IMU, foot wrenches, '
                      'odometry, ground truth of the torso and the centre of mass; its one '
                      'dimension is labelled with each field '
                      'and its size, skate_ros/ros_io/sample.py): '
                      "what the package's controller and monitor read")
TF = Topic('/tf', 'tf2_msgs/msg/TFMessage', 'tf', 'odom → base_link', STATE_RATE,
           'the odometry as a transform')
CLOCK = Topic('/clock', 'rosgraph_msgs/msg/Clock', 'reliable', '', 'clock_rate_hz',
              'sim time (monotonic across ~/reset), while publish_clock')
DIAGNOSTICS = Topic('/diagnostics', 'diagnostic_msgs/msg/DiagnosticArray', 'reliable', '',
                    '1 Hz', 'status: refused trajectories, lockstep; eq. (17) agreement')
TRAJECTORY = Topic('joint_trajectory', 'trajectory_msgs/msg/JointTrajectory', 'reliable', '',
                   'one per sample', '12 leg joints, joint_trajectory_controller semantics')
CMD_VEL = Topic('cmd_vel', 'geometry_msgs/msg/Twist', 'reliable', 'base_link', 'as sent',
                'forward speed (linear.x [m/s]) and yaw rate (angular.z [rad/s], + left) '
                'the gait holds; a silence of cmd_vel_timeout_s means stop '
                '(geometry_msgs/TwistStamped with cmd_vel_stamped)')
GAIT_STEP = Topic('skate/gait_step', 'std_msgs/msg/UInt8', 'latched', '', 'on change',
                  'the gait step now, 1..6 (sent when it changes; a late subscriber asking '
                  'transient local gets the current one)')
EQ17 = Topic('skate/eq17', 'std_msgs/msg/Float64MultiArray', 'reliable', '', 'rate_hz',
             "equation (17)'s terms, one labelled dimension per entry")

#: The standard topics gait_node and monitor_node read in place of /skate/sensor_sample
#: when their ``sensor_sample`` parameter is false.
GAIT_SENSORS = (IMU, JOINT_STATES, ODOM) + WRENCHES
MONITOR_SENSORS = (JOINT_STATES, IMU, TRUTH, TRUTH_COM) + WRENCHES


def sensor_sample_parameter(standard: Tuple[Topic, ...]) -> Parameter:
    """Return the ``sensor_sample`` parameter of a node that reads ``standard`` without it."""
    names = ', '.join(t.resolved for t in standard)
    return Parameter('sensor_sample', True, 'read each sample from /skate/sensor_sample, one '
                     f"message (true: sim_node's), or from {names} (false: another "
                     'simulator or a robot)', read_only=True)


SIM_NODE = NodeInterface(
    name='sim_node',
    summary='the pybullet world: sensors out, /joint_trajectory in, on the wall clock',
    parameters=(
        CONFIG_FILE,
        Parameter('physics_rate_hz', 0.0,
                  "physics rate [Hz]; 0: the robot configuration's world.physics_rate_hz, "
                  f'else within its range [{PHYSICS_RATE_RANGE_HZ[0]:g}, '
                  f'{PHYSICS_RATE_RANGE_HZ[1]:g}]', 0.0, PHYSICS_RATE_RANGE_HZ[1],
                  read_only=True),
        Parameter('publish_rate_hz', 200.0, 'control sample rate [Hz of sim time]: '
                  '/skate/sensor_sample, which the controller answers on /joint_trajectory; at '
                  'most the physics rate', 1.0, 2000.0),
        Parameter('state_publish_rate_hz', 100.0, 'rate of the standard topics [Hz of sim '
                  'time]: /joint_states, /imu/data, /odom, the foot wrenches, /tf and the '
                  'ground truth; at most the physics rate', 1.0, 2000.0),
        Parameter('real_time_factor', 1.0, 'sim seconds per wall second; 0: as fast as '
                  'possible', 0.0, 100.0),
        Parameter('gui', False, 'open the pybullet GUI, its camera following the skater '
                  '(docs/viewer.md)', read_only=True),
        Parameter('publish_clock', True, 'publish sim time on /clock'),
        Parameter('clock_rate_hz', 100.0, 'most /clock messages a second of sim time, with '
                  'the samples (also on every paused tick and ~/step); every node on sim '
                  'time wakes for each', 1.0, 2000.0),
        Parameter('step_count', 10, 'physics steps that ~/step advances', 1, 100000),
        Parameter('lockstep', True, 'wait for the answer to each sample of a controller that '
                  'answers every one (gait_node)'),
        Parameter('lockstep_timeout_s', 0.25, 'wall time [s] lockstep waits for an answer '
                  'before it steps on without one', 0.001, 10.0),
        Parameter('gait_reset_service', '/gait_node/reset', 'std_srvs/Trigger service that '
                  '~/reset calls to restart the controller first ("": none)'),
    ),
    publishes=((SENSOR_SAMPLE, JOINT_STATES, ODOM, TRUTH, TRUTH_COM, IMU) + WRENCHES
               + (TF, CLOCK, DIAGNOSTICS)),
    subscribes=(TRAJECTORY,),
    services=(
        Service('~/reset', 'std_srvs/srv/Trigger', 'restart the controller '
                '(gait_reset_service), then the world from standing; sim time runs on'),
        Service('~/pause', 'std_srvs/srv/SetBool', 'pause (true) or run (false) the physics'),
        Service('~/step', 'std_srvs/srv/Trigger', 'while paused, advance step_count steps'),
    ),
    clients=(Service('gait_reset_service', 'std_srvs/srv/Trigger',
                     "the controller's reset, called by ~/reset"),),
)


def _section(prefix: str, ranges: Mapping[str, tuple], values: Any,
             read_only: Tuple[str, ...] = ()) -> Tuple[Parameter, ...]:
    out = []
    for name, (low, high, low_open, high_open, text) in ranges.items():
        out.append(Parameter(f'{prefix}.{name}', float(getattr(values, name)), text,
                             low, high, low_open, high_open, name in read_only))
    return tuple(out)


#: gait_node's /cmd_vel parameters (skate_ros.drive.command).
DRIVE_PARAMETERS = (
    Parameter('cmd_vel_timeout_s', DEFAULT_LIMITS.timeout_s, 'a /cmd_vel silent this long '
              '[s of sim time] means stop', 0.0, 10.0, low_open=True),
    Parameter('max_speed_mps', DEFAULT_LIMITS.max_speed_mps, 'largest forward speed /cmd_vel '
              'may ask [m/s] (more is clamped, with a warning)', 0.0, 3.0),
    Parameter('max_yaw_rate_radps', DEFAULT_LIMITS.max_yaw_rate_radps, 'largest yaw rate '
              '/cmd_vel may ask [rad/s], either way (more is clamped, with a warning)', 0.0,
              3.0),
    Parameter('cmd_vel_stamped', False, '/cmd_vel is geometry_msgs/TwistStamped (true) or '
              'Twist (false)', read_only=True),
)

#: gait_node's parameters that cannot change while it runs: the control period sets the
#: gait's filters and the sample sync.
GAIT_READ_ONLY = ('control_rate_hz',)


def gait_node_interface(gait_params: Any = None, balance_params: Any = None) -> NodeInterface:
    """
    Return gait_node's interface; the gait.* and balance.* defaults are the given sections.

    :param gait_params: a :class:`skate_ros.gait.params.GaitParams` (default: the
        package's ``config/skater.yaml``).
    :param balance_params: a :class:`skate_ros.gait.params.BalanceParams` (same default).
    """
    if gait_params is None or balance_params is None:
        from skate_ros.gait.params import balance_params as read_b, gait_params as read_g
        from skate_ros.robot.description import load_robot
        raw = load_robot().config.raw
        gait_params = gait_params or read_g(raw)
        balance_params = balance_params or read_b(raw)
    return NodeInterface(
        name='gait_node',
        summary='the six-step D gait with its balance loops, on each complete sensor sample',
        parameters=(
            CONFIG_FILE,
            Parameter('enabled', True, 'skate (true), or stand still in the skating crouch '
                      '(false)'),
            sensor_sample_parameter(GAIT_SENSORS),
        ) + DRIVE_PARAMETERS + _section('gait', GAIT_RANGES, gait_params, GAIT_READ_ONLY)
        + _section('balance', BALANCE_RANGES, balance_params),
        publishes=(TRAJECTORY, GAIT_STEP),
        subscribes=(SENSOR_SAMPLE, CMD_VEL),
        services=(Service('~/reset', 'std_srvs/srv/Trigger', 'start the gait again from '
                          'standing: phase clock, crouch, start ramp, filters'),),
    )


MONITOR_NODE = NodeInterface(
    name='monitor_node',
    summary="equation (17)'s terms live and their agreement with the simulation",
    parameters=(
        CONFIG_FILE,
        Parameter('rate_hz', 200.0, 'sampling rate of the estimators [Hz of sim time]', 1.0,
                  2000.0, read_only=True),
        sensor_sample_parameter(MONITOR_SENSORS),
    ),
    publishes=(EQ17, DIAGNOSTICS),
    subscribes=(SENSOR_SAMPLE, GAIT_STEP),
)


def nodes() -> List[NodeInterface]:
    """Return the three nodes' interfaces (gait_node's defaults from config/skater.yaml)."""
    return [SIM_NODE, gait_node_interface(), MONITOR_NODE]


# -- the tables ---------------------------------------------------------------------------------
#: The first line of each generated block.
GENERATED = ('<!-- generated by `skate ros-interface --update README.md` from '
             'skate_ros/ros_io/interface.py: edit that, not these tables -->')


def _rate_text(topic: Topic, by: NodeInterface) -> str:
    for p in by.parameters:
        if p.name == topic.rate:
            return f'{p.name} ({p.default:g} Hz)'
    if topic.rate == 'one per sample':
        return f'one per sample ({SIM_NODE.parameter(SAMPLE_RATE).default:g} Hz)'
    return topic.rate


def _default_text(value: Any) -> str:
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, str):
        return f'`"{value}"`' if value == '' else f'`{value}`'
    if isinstance(value, float) and math.isfinite(value):
        return f'{value:g}'
    return str(value)


def topic_tables(interfaces: Optional[List[NodeInterface]] = None) -> str:
    """Return the topic and service tables (GitHub markdown): the README's block."""
    interfaces = interfaces or nodes()
    topics: Dict[str, Dict[str, Any]] = {}
    for node in interfaces:
        for kind, group in (('pub', node.publishes), ('sub', node.subscribes)):
            for t in group:
                row = topics.setdefault(t.resolved, {'topic': t, 'pub': [], 'sub': [],
                                                     'rate': ''})
                row[kind].append(node.name)
                if kind == 'pub' and not row['rate']:
                    row['rate'] = _rate_text(t, node)
    lines = [GENERATED,
             '| topic | type | published by | subscribed by | QoS | frame | rate | what |',
             '|---|---|---|---|---|---|---|---|']
    for name, row in topics.items():
        t = row['topic']
        lines.append(f'| `{name}` | `{t.msg_type}` | {", ".join(row["pub"]) or "(you)"} | '
                     f'{", ".join(row["sub"]) or "(you)"} | {QOS[t.qos]} | '
                     f'{t.frame or "-"} | {row["rate"]} | {t.description} |')
    lines += ['', '| service | type | what |', '|---|---|---|']
    for node in interfaces:
        for s in node.services:
            full = f'/{node.name}/{s.name[2:]}' if s.name.startswith('~/') else s.name
            lines.append(f'| `{full}` | `{s.srv_type}` | {s.description} |')
    return '\n'.join(lines) + '\n'


def parameter_table(interfaces: Optional[List[NodeInterface]] = None) -> str:
    """Return the nodes' parameter table (GitHub markdown): docs/parameters.md's block."""
    lines = [GENERATED,
             '| node | parameter | default | range | meaning |', '|---|---|---|---|---|']
    for node in interfaces or nodes():
        for p in node.parameters:
            meaning = p.description + (' (read-only)' if p.read_only else '')
            lines.append(f'| {node.name} | `{p.name}` | {_default_text(p.default)} | '
                         f'{p.range_text()} | {meaning} |')
    return '\n'.join(lines) + '\n'


def markdown(interfaces: Optional[List[NodeInterface]] = None) -> str:
    """Return the topic, service and parameter tables (GitHub markdown) of ``interfaces``."""
    return topic_tables(interfaces) + '\n' + parameter_table(interfaces)


def text(interfaces: Optional[List[NodeInterface]] = None) -> str:
    """Return the interfaces as plain text: per node, its topics, services, parameters."""
    lines = []
    for node in interfaces or nodes():
        lines.append(f'{node.name}: {node.summary}')
        for kind, group in (('publishes', node.publishes), ('subscribes', node.subscribes)):
            for t in group:
                lines.append(f'  {kind:<10} {t.resolved:<20} {t.msg_type} ({t.qos})')
        for s in node.services:
            lines.append(f'  {"offers":<10} {s.name:<20} {s.srv_type}')
        for p in node.parameters:
            flags = ' read-only' if p.read_only else ''
            lines.append(f'  {"parameter":<10} {p.name:<20} {_default_text(p.default)} '
                         f'{p.range_text()}{flags}'.rstrip())
    return '\n'.join(lines) + '\n'


# -- README.md's and docs/parameters.md's blocks -----------------------------------------------
BEGIN = '<!-- ros-interface:begin -->'
END = '<!-- ros-interface:end -->'
PARAMETERS_BEGIN = '<!-- ros-parameters:begin -->'
PARAMETERS_END = '<!-- ros-parameters:end -->'


def readme_block(readme: str, begin: str = BEGIN, end: str = END) -> str:
    """Return what a page holds between ``begin`` and ``end`` (their lines apart)."""
    try:
        head, rest = readme.split(begin + '\n', 1)
        block, _ = rest.split(end, 1)
    except ValueError:
        raise ValueError(f'no {begin} ... {end} block') from None
    return block


def with_tables(readme: str, tables: str, begin: str = BEGIN, end: str = END) -> str:
    """Return ``readme`` with its block between ``begin`` and ``end`` replaced by ``tables``."""
    old = readme_block(readme, begin, end)
    return readme.replace(begin + '\n' + old + end, begin + '\n' + tables + end, 1)


def parameters_page(readme: Path) -> Path:
    """Return the page that holds the nodes' parameter table: docs/parameters.md beside it."""
    return Path(readme).parent / 'docs' / 'parameters.md'


def update(readme: Path) -> List[Path]:
    """
    Rewrite the README's topic and service tables and the nodes' parameter table.

    The README's block between :data:`BEGIN` and :data:`END` gets :func:`topic_tables`;
    :func:`parameters_page`'s block between :data:`PARAMETERS_BEGIN` and
    :data:`PARAMETERS_END` gets :func:`parameter_table`. Both pages are read and checked
    before either is written; return their paths.

    :raises ValueError: a page that cannot be read or has no block (nothing written).
    """
    pages = [(Path(readme), topic_tables(), BEGIN, END),
             (parameters_page(readme), parameter_table(), PARAMETERS_BEGIN, PARAMETERS_END)]
    new = []
    for path, tables, begin, end in pages:
        try:
            text = path.read_text(encoding='utf-8')
            new.append((path, with_tables(text, tables, begin, end)))
        except (OSError, UnicodeDecodeError, ValueError) as err:
            raise ValueError(f'{path}: {getattr(err, "strerror", None) or err}') from None
    for path, text in new:
        path.write_text(text, encoding='utf-8')
    return [path for path, _ in new]


def add_ros_interface_parser(sub: argparse._SubParsersAction) -> None:
    """Register ``skate ros-interface`` (see skate_ros.app.cli)."""
    p = sub.add_parser('ros-interface', help="the ROS 2 nodes' topics, services, parameters",
                       description="Print the ROS 2 nodes' topics, services and parameters, "
                                   'as the nodes declare them (no ROS needed).')
    p.add_argument('--markdown', action='store_true',
                   help='print the topic, service and parameter tables (GitHub markdown)')
    p.add_argument('--update', metavar='README', default=None,
                   help=f'rewrite the topic and service tables between {BEGIN} and {END} '
                        f'in this file, and the parameter table between {PARAMETERS_BEGIN} '
                        f'and {PARAMETERS_END} in docs/parameters.md beside it')
    p.set_defaults(func=_cmd_ros_interface)


def _cmd_ros_interface(args: argparse.Namespace) -> int:
    if args.update:
        try:
            update(Path(args.update))
        except ValueError as err:
            raise ConfigError(f'--update {err}') from None
        return 0
    print(markdown() if args.markdown else text(), end='')
    return 0
