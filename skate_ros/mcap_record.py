"""
A run's record as a ROS 2 bag: ``run.mcap``, the topics sim_node and the launch publish.

``skate run --out DIR`` writes ``DIR/run.mcap`` from the run's record (skate_ros.runner,
one sample per record row) with the field's libraries: ``mcap`` and
``mcap-ros2-support``, CDR messages with ROS 2 Jazzy's definitions
(skate_ros.ros2_msgdefs), no ROS needed. Foxglove opens it; rosbag2's MCAP storage plays
it (``ros2 bag play -s mcap DIR/run.mcap``). Every stamp is sim time: each message's
``header.stamp`` and the MCAP log and publish times are the sample's time [ns].

At each sample, as sim_node, robot_state_publisher and monitor_node publish them (the
names, types and frames of skate_ros.interface): /clock, /joint_states, /imu/data,
/left_foot/wrench, /right_foot/wrench, /odom, /tf (twice: sim_node's odom → base_link
from the odometry, and robot_state_publisher's every moving joint's link from the
URDF, skate_ros.link_transforms), /ground_truth/odom, /ground_truth/com, /skate/eq17.
/skate/gait_step at the first sample and when the step changes (as gait_node), /cmd_vel
(geometry_msgs/Twist) at the first sample and when the targets change. Once at the
first sample, as robot_state_publisher latches them: /robot_description (the URDF) and
/tf_static (the fixed joints).
"""

from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

from mcap_ros2.writer import Writer
import numpy as np

from skate_ros.covariances import (COM_VARIANCE, diagonal, imu_variances, NO_ESTIMATE,
                                   ODOM_POSE_VARIANCE, ODOM_TWIST_VARIANCE, TRUTH_VARIANCE)
from skate_ros.csvio import as_arrays, Columns
from skate_ros.interface import (CLOCK, CMD_VEL, EQ17, GAIT_STEP, IMU, JOINT_STATES, ODOM, TF,
                                 TRUTH, TRUTH_COM, WRENCHES)
from skate_ros.link_transforms import LinkTransform, moving_transforms, static_transforms
from skate_ros.monitor import LABELS
from skate_ros.randomize import draw, world_sensors
from skate_ros.robot import Robot, SIDES
from skate_ros.ros2_msgdefs import full_text
from skate_ros.sensors import sensor_spec, SensorSpec
from skate_ros.topic_columns import topic_columns

#: robot_state_publisher's latched topics: (name, type).
ROBOT_DESCRIPTION = ('/robot_description', 'std_msgs/msg/String')
TF_STATIC = ('/tf_static', 'tf2_msgs/msg/TFMessage')
#: The runner's own columns the topics are made of (skate_ros.runner.BASE_COLUMNS').
STATE_COLUMNS = ('time_s', 'step', 'x_m', 'y_m', 'z_m', 'qx', 'qy', 'qz', 'qw', 'vx_mps',
                 'vy_mps', 'vz_mps', 'wz_radps', 'odom_x_m', 'odom_speed_mps')


def _child(frame: str) -> str:
    """Return the child frame of an interface frame 'parent → child'."""
    return frame.split(' → ')[1]


def _header(frame_id: str) -> Dict[str, Any]:
    return {'stamp': {'sec': 0, 'nanosec': 0}, 'frame_id': frame_id}


def _xyz(v: Sequence[float]) -> Dict[str, float]:
    return {'x': v[0], 'y': v[1], 'z': v[2]}


def _xyzw(q: Sequence[float]) -> Dict[str, float]:
    return {'x': q[0], 'y': q[1], 'z': q[2], 'w': q[3]}


def _odometry(child: str, pose_variance, twist_variance) -> Dict[str, Any]:
    return {'header': _header('odom'), 'child_frame_id': child,
            'pose': {'pose': {'position': _xyz((0.0, 0.0, 0.0)),
                              'orientation': _xyzw((0.0, 0.0, 0.0, 1.0))},
                     'covariance': diagonal(pose_variance)},
            'twist': {'twist': {'linear': _xyz((0.0, 0.0, 0.0)),
                                'angular': _xyz((0.0, 0.0, 0.0))},
                      'covariance': diagonal(twist_variance)}}


def _transform(parent: str, child: str, translation, rotation) -> Dict[str, Any]:
    return {'header': _header(parent), 'child_frame_id': child,
            'transform': {'translation': _xyz(translation), 'rotation': _xyzw(rotation)}}


def _in_body(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Return odom-frame vectors ``v`` in the frames whose orientations are ``q``, by row."""
    u, w = -q[:, :3], q[:, 3:4]         # the conjugate turns odom into the body
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def needed_columns(joints: Sequence[str]) -> List[str]:
    """Return the record columns run.mcap is written from, for the joints ``joints``."""
    return (list(STATE_COLUMNS) + [f'{j}_{q}' for j in joints for q in ('pos', 'vel')]
            + topic_columns(joints) + [f'eq17_{k}' for k in LABELS]
            + ['target_speed_mps', 'target_yaw_rate_radps'])


def _column(cols: Mapping[str, np.ndarray], name: str) -> np.ndarray:
    return cols[name]


def _stack(cols: Mapping[str, np.ndarray], names: Sequence[str]) -> List[list]:
    """Return the columns ``names`` side by side, one Python list per row."""
    return np.column_stack([_column(cols, n) for n in names]).tolist()


class _Bag:
    """The writer, each topic's schema registered once, and the stamp of the message."""

    def __init__(self, writer: Writer) -> None:
        self.writer = writer
        self.schemas: Dict[str, Any] = {}
        self.ns = 0

    def write(self, topic: str, msg_type: str, message: Mapping[str, Any]) -> None:
        schema = self.schemas.get(msg_type)
        if schema is None:
            schema = self.schemas[msg_type] = self.writer.register_msgdef(
                msg_type, full_text(msg_type))
        self.writer.write_message(topic, schema, message, log_time=self.ns,
                                  publish_time=self.ns)


def run_sensors(robot: Robot, summary: Mapping[str, Any]) -> SensorSpec:
    """
    Return the sensor model a run ran with, from its summary's ``sensors`` and ``world``.

    As skate_ros.runner builds it: the configuration's ``sensors:`` as the model named
    ('realistic' or 'ideal'), with ``--randomize``'s drawn mounting error and noise scale.
    """
    spec = sensor_spec(robot.config.raw, robot.config.path.name,
                       model=summary.get('sensors', 'realistic'))
    world = summary.get('world')
    if world:
        spec = world_sensors(spec, draw(robot, world['band'], world['seed']))
    return spec


def start_run_mcap(record: Columns, path: Union[str, Path], robot: Robot,
                   sensors: Optional[SensorSpec] = None) -> 'Future[Path]':
    """
    Start :func:`write_run_mcap` in a background thread; return its future.

    ``skate run --out`` writes run.csv and the plots meanwhile: the plots are drawn in
    forked processes (skate_ros.plots.render), and the thread encodes while this process
    waits for them. ``result()`` returns the path, or raises what the writing raised.
    """
    pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix='run.mcap')
    try:
        return pool.submit(write_run_mcap, record, path, robot, sensors)
    finally:
        pool.shutdown(wait=False)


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
        not increasing and >= 0.
    """
    path = Path(path)
    cols = as_arrays(record)
    joints = tuple(robot.leg_joint_names + robot.wheel_joint_names)
    missing = [c for c in needed_columns(joints) if c not in cols]
    if missing:
        raise ValueError(f'the record has no column {", ".join(missing)}: run.mcap needs '
                         'the columns skate_ros.runner records (skate_ros.topic_columns)')
    time_s = cols['time_s']
    if len(time_s) and not (time_s[0] >= 0.0 and np.all(np.diff(time_s) > 0)):
        raise ValueError("the record's time_s must be >= 0 and increasing")
    ns = np.rint(time_s * 1e9).astype(np.int64)
    sensors = sensors or sensor_spec(robot.config.raw, robot.config.path.name)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open('wb') as f, Writer(f) as writer:
        bag = _Bag(writer)
        if len(ns):
            _write_samples(bag, cols, ns, joints, robot, sensors)
    return path


def _write_samples(bag: _Bag, cols: Mapping[str, np.ndarray], ns: np.ndarray,
                   joints: Sequence[str], robot: Robot, sensors: SensorSpec) -> None:
    """Write the latched topics at the first sample, then each sample's messages."""
    n = len(ns)
    bag.ns = int(ns[0])
    stamp = {'sec': int(ns[0] // 1_000_000_000), 'nanosec': int(ns[0] % 1_000_000_000)}
    bag.write(*ROBOT_DESCRIPTION, {'data': robot.urdf_path.read_text(encoding='utf-8')})
    static = [_transform(t.parent, t.child, t.translation.tolist(), t.rotation.tolist())
              for t in static_transforms(robot)]
    for tf in static:
        tf['header']['stamp'] = stamp
    bag.write(*TF_STATIC, {'transforms': static})

    # Each topic's message, made once and filled in place per sample; every header shares
    # one stamp.
    joint_msg = {'header': _header(JOINT_STATES.frame), 'name': list(joints)}
    imu_msg = {'header': _header(IMU.frame), 'orientation': _xyzw((0.0, 0.0, 0.0, 1.0)),
               'orientation_covariance': NO_ESTIMATE}
    gyro, accel = imu_variances(sensors)
    imu_msg['angular_velocity_covariance'] = diagonal(gyro)
    imu_msg['linear_acceleration_covariance'] = diagonal(accel)
    wrench_msg = {side: {'header': _header(t.frame)}
                  for side, t in zip(SIDES, WRENCHES)}
    odom_msg = _odometry(_child(ODOM.frame), ODOM_POSE_VARIANCE, ODOM_TWIST_VARIANCE)
    truth_msg = _odometry(_child(TRUTH.frame), TRUTH_VARIANCE, TRUTH_VARIANCE)
    com_msg = _odometry(_child(TRUTH_COM.frame), COM_VARIANCE, COM_VARIANCE)
    odom_tf = _transform('odom', _child(TF.frame), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
    eq17_msg = {'layout': {'dim': [{'label': k, 'size': 1, 'stride': 1} for k in LABELS],
                           'data_offset': 0}}
    headers = [joint_msg, imu_msg, odom_msg, truth_msg, com_msg, odom_tf] + list(
        wrench_msg.values())

    # The samples, one Python list (or number) per row.
    position = _stack(cols, [f'{j}_pos' for j in joints])
    velocity = _stack(cols, [f'{j}_vel' for j in joints])
    effort = _stack(cols, [f'{j}_effort' for j in joints])
    gyro_rows = _stack(cols, ['imu_wx_radps', 'imu_wy_radps', 'imu_wz_radps'])
    accel_rows = _stack(cols, ['imu_ax_mps2', 'imu_ay_mps2', 'imu_az_mps2'])
    wrench_rows = {side: _stack(cols, [f'{side}_foot_{q}' for q in (
        'fx_n', 'fy_n', 'fz_n', 'tx_nm', 'ty_nm', 'tz_nm')]) for side in SIDES}
    yaw = _column(cols, 'odom_yaw_rad')
    odom_rows = np.column_stack([_column(cols, 'odom_x_m'), _column(cols, 'odom_y_m'),
                                 np.sin(0.5 * yaw), np.cos(0.5 * yaw),
                                 _column(cols, 'odom_speed_mps'),
                                 _column(cols, 'odom_yaw_rate_radps')]).tolist()
    q = np.column_stack([_column(cols, k) for k in ('qx', 'qy', 'qz', 'qw')])
    v_body = _in_body(q, np.column_stack([_column(cols, k) for k in (
        'vx_mps', 'vy_mps', 'vz_mps')]))
    w_body = _in_body(q, np.column_stack([_column(cols, k) for k in (
        'wx_radps', 'wy_radps', 'wz_radps')]))
    truth_rows = np.hstack([np.column_stack([_column(cols, k) for k in ('x_m', 'y_m', 'z_m')]),
                            q, v_body, w_body]).tolist()
    com_rows = _stack(cols, ['com_x_m', 'com_y_m', 'com_z_m', 'com_vx_mps', 'com_vy_mps',
                             'com_vz_mps'])
    eq17_rows = _stack(cols, [f'eq17_{k}' for k in LABELS])
    links = moving_transforms(robot, {j: _column(cols, f'{j}_pos') for j in joints})
    link_msgs = [_transform(t.parent, t.child, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
                 for t in links]
    headers += link_msgs
    link_rows = _link_rows(links, n)
    step = np.asarray(_column(cols, 'step'), dtype=np.int64).tolist()
    targets = _stack(cols, ['target_speed_mps', 'target_yaw_rate_radps'])

    sec = (ns // 1_000_000_000).tolist()
    nanosec = (ns % 1_000_000_000).tolist()
    ns_list = ns.tolist()
    last_step: Optional[int] = None
    last_targets: Optional[list] = None
    for k in range(n):
        bag.ns = ns_list[k]
        stamp = {'sec': sec[k], 'nanosec': nanosec[k]}
        for h in headers:
            h['header']['stamp'] = stamp
        bag.write(CLOCK.resolved, CLOCK.msg_type, {'clock': stamp})
        joint_msg['position'], joint_msg['velocity'], joint_msg['effort'] = (
            position[k], velocity[k], effort[k])
        bag.write(JOINT_STATES.resolved, JOINT_STATES.msg_type, joint_msg)
        imu_msg['angular_velocity'] = _xyz(gyro_rows[k])
        imu_msg['linear_acceleration'] = _xyz(accel_rows[k])
        bag.write(IMU.resolved, IMU.msg_type, imu_msg)
        for side, topic in zip(SIDES, WRENCHES):
            w = wrench_rows[side][k]
            wrench_msg[side]['wrench'] = {'force': _xyz(w[0:3]), 'torque': _xyz(w[3:6])}
            bag.write(topic.resolved, topic.msg_type, wrench_msg[side])
        x, y, qz, qw, speed, yaw_rate = odom_rows[k]
        pose, twist = odom_msg['pose']['pose'], odom_msg['twist']['twist']
        pose['position'] = {'x': x, 'y': y, 'z': 0.0}
        pose['orientation'] = {'x': 0.0, 'y': 0.0, 'z': qz, 'w': qw}
        twist['linear'] = {'x': speed, 'y': 0.0, 'z': 0.0}
        twist['angular'] = {'x': 0.0, 'y': 0.0, 'z': yaw_rate}
        bag.write(ODOM.resolved, ODOM.msg_type, odom_msg)
        odom_tf['transform'] = {'translation': pose['position'],
                                'rotation': pose['orientation']}
        bag.write(TF.resolved, TF.msg_type, {'transforms': [odom_tf]})
        for msg, (t, r) in zip(link_msgs, link_rows[k]):
            msg['transform'] = {'translation': _xyz(t), 'rotation': _xyzw(r)}
        bag.write(TF.resolved, TF.msg_type, {'transforms': link_msgs})
        r = truth_rows[k]
        truth_msg['pose']['pose'] = {'position': _xyz(r[0:3]), 'orientation': _xyzw(r[3:7])}
        truth_msg['twist']['twist'] = {'linear': _xyz(r[7:10]), 'angular': _xyz(r[10:13])}
        bag.write(TRUTH.resolved, TRUTH.msg_type, truth_msg)
        c = com_rows[k]
        com_msg['pose']['pose']['position'] = _xyz(c[0:3])
        com_msg['twist']['twist']['linear'] = _xyz(c[3:6])
        bag.write(TRUTH_COM.resolved, TRUTH_COM.msg_type, com_msg)
        eq17_msg['data'] = eq17_rows[k]
        bag.write(EQ17.resolved, EQ17.msg_type, eq17_msg)
        if step[k] != last_step:
            last_step = step[k]
            bag.write(GAIT_STEP.resolved, GAIT_STEP.msg_type, {'data': last_step})
        if targets[k] != last_targets:
            last_targets = targets[k]
            bag.write(CMD_VEL.resolved, CMD_VEL.msg_type,
                      {'linear': _xyz((last_targets[0], 0.0, 0.0)),
                       'angular': _xyz((0.0, 0.0, last_targets[1]))})


def _link_rows(links: Sequence[LinkTransform], n: int) -> List[list]:
    """Return, per sample (``n``), each link's (translation, rotation) as Python lists."""
    if not links:
        return [[] for _ in range(n)]
    t = np.stack([lk.translation for lk in links], axis=1)      # (n, links, 3)
    r = np.stack([lk.rotation for lk in links], axis=1)         # (n, links, 4)
    return [list(zip(tk, rk)) for tk, rk in zip(t.tolist(), r.tolist())]
