"""
A run's record as a ROS 2 bag: ``run.mcap``, the topics sim_node and the launch publish.

``skate run --out DIR`` writes ``DIR/run.mcap`` from the run's record (skate_ros.run.runner,
one sample per record row) with the field's libraries: ``mcap`` and
``mcap-ros2-support``, CDR messages with ROS 2 Jazzy's definitions
(skate_ros.ros_io.ros2_msgdefs), no ROS needed; each topic's samples encoded at once in the
library's layout (skate_ros.ros_io.cdr_layout). Foxglove opens it; rosbag2's MCAP storage plays
it (``ros2 bag play -s mcap DIR/run.mcap``). Every stamp is sim time: each message's
``header.stamp`` and the MCAP log and publish times are the sample's time [ns].

At each sample, as sim_node, robot_state_publisher and monitor_node publish them (the
names, types and frames of skate_ros.ros_io.interface): /clock, /joint_states, /imu/data,
/left_foot/wrench, /right_foot/wrench, /odom, /tf (twice: sim_node's odom → base_link
from the odometry, and robot_state_publisher's every moving joint's link from the
URDF, skate_ros.ros_io.link_transforms), /ground_truth/odom, /ground_truth/com, /skate/eq17.
/skate/gait_step at the first sample and when the step changes (as gait_node), /cmd_vel
(geometry_msgs/Twist) at the first sample and when the targets change. Once at the
first sample, as robot_state_publisher latches them: /robot_description (the URDF) and
/tf_static (the fixed joints).
"""

from pathlib import Path
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

from mcap.well_known import MessageEncoding, Profile, SchemaEncoding
from mcap.writer import Writer
import numpy as np

from skate_ros.app.csvio import as_arrays, Columns
from skate_ros.eq17.monitor import LABELS
from skate_ros.robot.description import Robot, SIDES
from skate_ros.robot.sensors import sensor_spec, SensorSpec
from skate_ros.ros_io.cdr_layout import cdr_encode, CdrLayout
from skate_ros.ros_io.covariances import (COM_VARIANCE, diagonal, imu_variances, NO_ESTIMATE,
                                          ODOM_POSE_VARIANCE, ODOM_TWIST_VARIANCE, TRUTH_VARIANCE)
from skate_ros.ros_io.interface import (CLOCK, CMD_VEL, EQ17, GAIT_STEP, IMU, JOINT_STATES, ODOM,
                                        TF, TRUTH, TRUTH_COM, WRENCHES)
from skate_ros.ros_io.link_transforms import moving_transforms, static_transforms
from skate_ros.ros_io.ros2_msgdefs import full_text
from skate_ros.run.topic_columns import topic_columns
from skate_ros.sim.randomize import draw, world_sensors

#: robot_state_publisher's latched topics: (name, type).
ROBOT_DESCRIPTION = ('/robot_description', 'std_msgs/msg/String')
TF_STATIC = ('/tf_static', 'tf2_msgs/msg/TFMessage')
#: The runner's own columns the topics are made of (skate_ros.run.runner.BASE_COLUMNS').
STATE_COLUMNS = ('time_s', 'step', 'x_m', 'y_m', 'z_m', 'qx', 'qy', 'qz', 'qw', 'vx_mps',
                 'vy_mps', 'vz_mps', 'wz_radps', 'odom_x_m', 'odom_speed_mps')
F8, I4, U4 = '<f8', '<i4', '<u4'
STAMP = (I4, U4)    # builtin_interfaces/Time: sec, nanosec


def needed_columns(joints: Sequence[str]) -> List[str]:
    """Return the record columns run.mcap is written from, for the joints ``joints``."""
    return (list(STATE_COLUMNS) + [f'{j}_{q}' for j in joints for q in ('pos', 'vel')]
            + topic_columns(joints) + [f'eq17_{k}' for k in LABELS]
            + ['target_speed_mps', 'target_yaw_rate_radps'])


def _child(frame: str) -> str:
    """Return the child frame of an interface frame 'parent → child'."""
    return frame.split(' → ')[1]


def _xyz(v: Sequence[float]) -> Dict[str, float]:
    return {'x': v[0], 'y': v[1], 'z': v[2]}


def _xyzw(q: Sequence[float]) -> Dict[str, float]:
    return {'x': q[0], 'y': q[1], 'z': q[2], 'w': q[3]}


def _header(frame_id: str, v: Sequence[Any]) -> Dict[str, Any]:
    """Return a std_msgs/Header stamped (sec, nanosec) = ``v[0:2]``."""
    return {'stamp': {'sec': v[0], 'nanosec': v[1]}, 'frame_id': frame_id}


def _transform(parent: str, child: str, v: Sequence[Any]) -> Dict[str, Any]:
    """Return a TransformStamped from ``v``: stamp (2), translation (3), rotation (4)."""
    return {'header': _header(parent, v), 'child_frame_id': child,
            'transform': {'translation': _xyz(v[2:5]), 'rotation': _xyzw(v[5:9])}}


def _odometry(child: str, pose_variance, twist_variance) -> Callable[[Sequence], dict]:
    """Return the maker of an Odometry from stamp, position, orientation, linear, angular."""
    pose_cov, twist_cov = diagonal(pose_variance), diagonal(twist_variance)

    def make(v):
        return {'header': _header('odom', v), 'child_frame_id': child,
                'pose': {'pose': {'position': _xyz(v[2:5]), 'orientation': _xyzw(v[5:9])},
                         'covariance': pose_cov},
                'twist': {'twist': {'linear': _xyz(v[9:12]), 'angular': _xyz(v[12:15])},
                          'covariance': twist_cov}}
    return make


def _in_body(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Return odom-frame vectors ``v`` in the frames whose orientations are ``q``, by row."""
    u, w = -q[:, :3], q[:, 3:4]         # the conjugate turns odom into the body
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


class _Stream:
    """A topic written at every sample: its layout and its numbers, one row per sample."""

    def __init__(self, topic: str, msg_type: str, make: Callable[[Sequence], dict],
                 kinds: Sequence[str], numbers: np.ndarray) -> None:
        self.topic, self.msg_type = topic, msg_type
        self.messages = CdrLayout(msg_type, make, kinds).encode(numbers)


def _streams(cols: Mapping[str, np.ndarray], stamps: np.ndarray, joints: Sequence[str],
             robot: Robot, sensors: SensorSpec) -> List[_Stream]:
    """Return every per-sample topic's messages, in the order they go out in a sample."""
    n = len(stamps)

    def stack(*parts) -> np.ndarray:
        return np.column_stack([stamps] + [np.asarray(p, dtype=float).reshape(n, -1)
                                           for p in parts])

    def col(*names: str) -> np.ndarray:
        return np.column_stack([cols[k] for k in names])

    zeros = np.zeros((n, 1))
    streams = [_Stream(CLOCK.resolved, CLOCK.msg_type,
                       lambda v: {'clock': {'sec': v[0], 'nanosec': v[1]}}, STAMP, stamps)]
    m = len(joints)
    streams.append(_Stream(
        JOINT_STATES.resolved, JOINT_STATES.msg_type,
        lambda v: {'header': _header(JOINT_STATES.frame, v), 'name': list(joints),
                   'position': list(v[2:2 + m]), 'velocity': list(v[2 + m:2 + 2 * m]),
                   'effort': list(v[2 + 2 * m:2 + 3 * m])},
        STAMP + (F8,) * (3 * m),
        stack(*(col(*[f'{j}_{q}' for j in joints]) for q in ('pos', 'vel', 'effort')))))
    gyro, accel = (diagonal(v) for v in imu_variances(sensors))
    streams.append(_Stream(
        IMU.resolved, IMU.msg_type,
        lambda v: {'header': _header(IMU.frame, v),
                   'orientation': _xyzw((0.0, 0.0, 0.0, 1.0)),
                   'orientation_covariance': NO_ESTIMATE,
                   'angular_velocity': _xyz(v[2:5]), 'angular_velocity_covariance': gyro,
                   'linear_acceleration': _xyz(v[5:8]),
                   'linear_acceleration_covariance': accel},
        STAMP + (F8,) * 6,
        stack(col('imu_wx_radps', 'imu_wy_radps', 'imu_wz_radps', 'imu_ax_mps2',
                  'imu_ay_mps2', 'imu_az_mps2'))))
    for side, topic in zip(SIDES, WRENCHES):
        streams.append(_Stream(
            topic.resolved, topic.msg_type,
            lambda v, frame=topic.frame: {'header': _header(frame, v), 'wrench': {
                'force': _xyz(v[2:5]), 'torque': _xyz(v[5:8])}},
            STAMP + (F8,) * 6,
            stack(col(*[f'{side}_foot_{q}' for q in ('fx_n', 'fy_n', 'fz_n', 'tx_nm',
                                                     'ty_nm', 'tz_nm')]))))
    # The wheel odometry: x, y and heading in odom; speed along the heading, yaw rate.
    yaw = cols['odom_yaw_rad']
    odom_pose = np.column_stack([cols['odom_x_m'], cols['odom_y_m'], zeros[:, 0], zeros[:, 0],
                                 zeros[:, 0], np.sin(0.5 * yaw), np.cos(0.5 * yaw)])
    odom_twist = np.column_stack([cols['odom_speed_mps']] + [zeros[:, 0]] * 4
                                 + [cols['odom_yaw_rate_radps']])
    odom_kinds = STAMP + (F8,) * 13
    streams.append(_Stream(ODOM.resolved, ODOM.msg_type,
                           _odometry(_child(ODOM.frame), ODOM_POSE_VARIANCE,
                                     ODOM_TWIST_VARIANCE),
                           odom_kinds, stack(odom_pose, odom_twist)))
    # sim_node's /tf: odom → base_link from the odometry; robot_state_publisher's: the links.
    streams.append(_Stream(TF.resolved, TF.msg_type,
                           lambda v: {'transforms': [_transform('odom', _child(TF.frame), v)]},
                           STAMP + (F8,) * 7, stack(odom_pose)))
    links = moving_transforms(robot, {j: cols[f'{j}_pos'] for j in joints})
    link_numbers = np.column_stack(
        [np.column_stack([stamps, lk.translation, lk.rotation]) for lk in links])
    streams.append(_Stream(
        TF.resolved, TF.msg_type,
        lambda v: {'transforms': [_transform(lk.parent, lk.child, v[9 * i:9 * i + 9])
                                  for i, lk in enumerate(links)]},
        (STAMP + (F8,) * 7) * len(links), link_numbers))
    # The ground truth: the torso's pose in odom, its twist in base_link; the CoM's point.
    q = col('qx', 'qy', 'qz', 'qw')
    streams.append(_Stream(
        TRUTH.resolved, TRUTH.msg_type,
        _odometry(_child(TRUTH.frame), TRUTH_VARIANCE, TRUTH_VARIANCE), odom_kinds,
        stack(col('x_m', 'y_m', 'z_m'), q,
              _in_body(q, col('vx_mps', 'vy_mps', 'vz_mps')),
              _in_body(q, col('wx_radps', 'wy_radps', 'wz_radps')))))
    identity = np.tile([0.0, 0.0, 0.0, 1.0], (n, 1))
    streams.append(_Stream(
        TRUTH_COM.resolved, TRUTH_COM.msg_type,
        _odometry(_child(TRUTH_COM.frame), COM_VARIANCE, COM_VARIANCE), odom_kinds,
        stack(col('com_x_m', 'com_y_m', 'com_z_m'), identity,
              col('com_vx_mps', 'com_vy_mps', 'com_vz_mps'), np.zeros((n, 3)))))
    dims = [{'label': k, 'size': 1, 'stride': 1} for k in LABELS]
    streams.append(_Stream(
        EQ17.resolved, EQ17.msg_type,
        lambda v: {'layout': {'dim': dims, 'data_offset': 0}, 'data': list(v)},
        (F8,) * len(LABELS), col(*[f'eq17_{k}' for k in LABELS])))
    return streams


def _changes(values: np.ndarray) -> np.ndarray:
    """Return the rows where ``values`` (samples × k) differ from the row before; row 0 too."""
    values = np.asarray(values)
    if len(values) == 0:
        return np.zeros(0, dtype=int)
    differ = np.any(values[1:] != values[:-1], axis=1)
    return np.concatenate([[0], 1 + np.flatnonzero(differ)])


def _events(cols: Mapping[str, np.ndarray]) -> Dict[int, List[Tuple[str, str, bytes]]]:
    """Return /skate/gait_step and /cmd_vel at the first sample and at their changes, by row."""
    out: Dict[int, List[Tuple[str, str, bytes]]] = {}
    step = np.asarray(cols['step'], dtype=np.int64)
    encoded: Dict[int, bytes] = {}
    for k in _changes(step[:, None]):
        s = int(step[k])
        if s not in encoded:
            encoded[s] = cdr_encode(GAIT_STEP.msg_type, {'data': s})
        out.setdefault(int(k), []).append((GAIT_STEP.resolved, GAIT_STEP.msg_type, encoded[s]))
    targets = np.column_stack([cols['target_speed_mps'], cols['target_yaw_rate_radps']])
    rows = _changes(targets)
    twist = CdrLayout(CMD_VEL.msg_type,
                      lambda v: {'linear': _xyz((v[0], 0.0, 0.0)),
                                 'angular': _xyz((0.0, 0.0, v[1]))}, (F8, F8))
    for k, data in zip(rows, twist.encode(targets[rows])):
        out.setdefault(int(k), []).append((CMD_VEL.resolved, CMD_VEL.msg_type, data))
    return out


def run_sensors(robot: Robot, summary: Mapping[str, Any]) -> SensorSpec:
    """
    Return the sensor model a run ran with, from its summary's ``sensors`` and ``world``.

    As skate_ros.run.runner builds it: the configuration's ``sensors:`` as the model named
    ('realistic' or 'ideal'), with ``--randomize``'s drawn mounting error and noise scale.
    """
    spec = sensor_spec(robot.config.raw, robot.config.path.name,
                       model=summary.get('sensors', 'realistic'))
    world = summary.get('world')
    if world:
        spec = world_sensors(spec, draw(robot, world['band'], world['seed']))
    return spec


def write_run_mcap(record: Columns, path: Union[str, Path], robot: Robot,
                   sensors: Optional[SensorSpec] = None) -> Path:
    """
    Write ``record`` (a RunRecord, or columns such as read_run_csv's) to ``path`` as MCAP.

    :param robot: the robot the run ran (its URDF: /robot_description, /tf, /tf_static;
        its joints, in the world's order: /joint_states).
    :param sensors: the run's sensor model, for /imu/data's covariances (None: the
        robot configuration's realistic sensors).
    :returns: ``path``.
    :raises ValueError: when the record lacks a column the topics need, or its times are
        not increasing and >= 0 (no file is written then).
    """
    path = Path(path)
    cols = as_arrays(record)
    joints = tuple(robot.leg_joint_names + robot.wheel_joint_names)
    missing = [c for c in needed_columns(joints) if c not in cols]
    if missing:
        raise ValueError(f'the record has no column {", ".join(missing)}: run.mcap needs '
                         'the columns skate_ros.run.runner records (skate_ros.run.topic_columns)')
    time_s = cols['time_s']
    if len(time_s) and not (time_s[0] >= 0.0 and np.all(np.diff(time_s) > 0)):
        raise ValueError("the record's time_s must be >= 0 and increasing")
    ns = np.rint(time_s * 1e9).astype(np.int64)
    stamps = np.column_stack([ns // 1_000_000_000, ns % 1_000_000_000])
    sensors = sensors or sensor_spec(robot.config.raw, robot.config.path.name)
    streams = _streams(cols, stamps, joints, robot, sensors) if len(ns) else []
    events = _events(cols) if len(ns) else {}
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open('wb') as f:
        writer = Writer(f)
        writer.start(profile=Profile.ROS2, library=_library())
        channels = _Channels(writer)
        if len(ns):
            t0 = int(ns[0])
            first = [int(v) for v in stamps[0]]
            channels.add(*ROBOT_DESCRIPTION, t0, cdr_encode(ROBOT_DESCRIPTION[1], {
                'data': robot.urdf_path.read_text(encoding='utf-8')}))
            channels.add(*TF_STATIC, t0, cdr_encode(TF_STATIC[1], {'transforms': [
                _transform(t.parent, t.child, first + t.translation.tolist()
                           + t.rotation.tolist()) for t in static_transforms(robot)]}))
        ids = [channels.channel(s.topic, s.msg_type) for s in streams]
        add = writer.add_message
        for k, t in enumerate(ns.tolist()):
            for channel, s in zip(ids, streams):
                add(channel, log_time=t, data=s.messages[k], publish_time=t)
            for topic, msg_type, data in events.get(k, ()):
                channels.add(topic, msg_type, t, data)
        writer.finish()
    return path


def _library() -> str:
    """Return the MCAP header's library: the writers of the container and the messages."""
    from importlib.metadata import version
    return (f'skate_ros run.mcap; mcap {version("mcap")}, '
            f'mcap-ros2-support {version("mcap-ros2-support")}')


class _Channels:
    """Each message type's schema (ros2msg) and each topic's channel (cdr), registered once."""

    def __init__(self, writer: Writer) -> None:
        self.writer = writer
        self.schemas: Dict[str, int] = {}
        self.channels: Dict[str, int] = {}

    def channel(self, topic: str, msg_type: str) -> int:
        """Return the channel of ``topic`` (of ``msg_type``), registered on first use."""
        if topic not in self.channels:
            if msg_type not in self.schemas:
                self.schemas[msg_type] = self.writer.register_schema(
                    msg_type, SchemaEncoding.ROS2, full_text(msg_type).encode())
            self.channels[topic] = self.writer.register_channel(
                topic, MessageEncoding.CDR, self.schemas[msg_type])
        return self.channels[topic]

    def add(self, topic: str, msg_type: str, time_ns: int, data: bytes) -> None:
        """Write one message of ``topic`` at ``time_ns`` (log and publish time) [ns]."""
        self.writer.add_message(self.channel(topic, msg_type), log_time=time_ns, data=data,
                                publish_time=time_ns)
