"""
``skate run --out DIR`` writes ``DIR/run.mcap``: read back with mcap's reader, for real.

A 5 s run is recorded once for the module; its run.mcap is read with ``mcap``'s reader
and mcap-ros2-support's decoder (what Foxglove and rosbag2's MCAP storage read) and set
against the run's own run.csv: every topic's count and type, the frames, the stamps (sim
time), /joint_states sample by sample, /tf against the package's forward kinematics.
"""

from collections import defaultdict
import math
from pathlib import Path

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
import numpy as np
import pytest

from skate_ros.app.cli import main
from skate_ros.app.csvio import read_run_csv
from skate_ros.app.mcap_record import needed_columns, STATE_COLUMNS, write_run_mcap
from skate_ros.eq17.monitor import LABELS
from skate_ros.gait.kinematics import LegKinematics
from skate_ros.robot.description import load_robot, SIDES
from skate_ros.ros_io.cdr_layout import cdr_encode
from skate_ros.ros_io.link_transforms import quaternion_product, rotate
from skate_ros.ros_io.ros2_msgdefs import DELIMITER, full_text, MSGDEF_DIR
from skate_ros.run.runner import BASE_COLUMNS

#: Each topic the run's samples carry, with its type (as sim_node, robot_state_publisher
#: and monitor_node publish them).
PER_SAMPLE = {
    '/clock': 'rosgraph_msgs/msg/Clock',
    '/joint_states': 'sensor_msgs/msg/JointState',
    '/imu/data': 'sensor_msgs/msg/Imu',
    '/left_foot/wrench': 'geometry_msgs/msg/WrenchStamped',
    '/right_foot/wrench': 'geometry_msgs/msg/WrenchStamped',
    '/odom': 'nav_msgs/msg/Odometry',
    '/ground_truth/odom': 'nav_msgs/msg/Odometry',
    '/ground_truth/com': 'nav_msgs/msg/Odometry',
    '/skate/eq17': 'std_msgs/msg/Float64MultiArray',
}
OTHER = {
    '/tf': 'tf2_msgs/msg/TFMessage',
    '/tf_static': 'tf2_msgs/msg/TFMessage',
    '/robot_description': 'std_msgs/msg/String',
    '/skate/gait_step': 'std_msgs/msg/UInt8',
    '/cmd_vel': 'geometry_msgs/msg/Twist',
}
#: Each stamped topic's header.frame_id and (odometries) child_frame_id.
FRAMES = {
    '/joint_states': ('', None),
    '/imu/data': ('imu_link', None),
    '/left_foot/wrench': ('left_foot_link', None),
    '/right_foot/wrench': ('right_foot_link', None),
    '/odom': ('odom', 'base_link'),
    '/ground_truth/odom': ('odom', 'base_link'),
    '/ground_truth/com': ('odom', 'com'),
}


def read_bag(path: Path) -> dict:
    """Return topic -> list of (schema name, log_time, publish_time, decoded message)."""
    out = defaultdict(list)
    with path.open('rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == 'ros2'
        for schema, channel, message, msg in reader.iter_decoded_messages(log_time_order=False):
            assert schema.encoding == 'ros2msg' and channel.message_encoding == 'cdr'
            out[channel.topic].append((schema.name, message.log_time, message.publish_time,
                                       msg))
    return dict(out)


def ns_of(stamp) -> int:
    """Return a builtin_interfaces/Time in ns."""
    return stamp.sec * 1_000_000_000 + stamp.nanosec


@pytest.fixture(scope='module')
def run(tmp_path_factory):
    """Run ``skate run --duration 5 --out DIR --no-plots``; return (DIR, csv, bag)."""
    out = tmp_path_factory.mktemp('mcap_run')
    assert main(['run', '--duration', '5', '--out', str(out), '--no-plots', '--json']) == 0
    assert (out / 'run.mcap').is_file()
    return out, read_run_csv(out / 'run.csv'), read_bag(out / 'run.mcap')


def test_every_topic_is_there_with_its_type_and_count(run):
    """One message per sample of each state topic; /tf twice; latched ones once."""
    _, csv, bag = run
    n = len(csv['time_s'])
    assert n == 1000        # 5 s at the gait's 200 Hz
    assert set(bag) == set(PER_SAMPLE) | set(OTHER)
    for topic, msg_type in {**PER_SAMPLE, **OTHER}.items():
        assert {m[0] for m in bag[topic]} == {msg_type}, topic
    for topic in PER_SAMPLE:
        assert len(bag[topic]) == n, topic
    assert len(bag['/tf']) == 2 * n      # sim_node's odom → base_link, the links' own
    assert len(bag['/tf_static']) == len(bag['/robot_description']) == 1
    steps = csv['step'].astype(int)
    changes = 1 + int(np.count_nonzero(np.diff(steps)))
    assert [m[3].data for m in bag['/skate/gait_step']] == [steps[0]] + [
        s for a, s in zip(steps, steps[1:]) if s != a]
    assert len(bag['/skate/gait_step']) == changes > 6     # the six steps went round
    twist = bag['/cmd_vel']
    assert len(twist) == 1 and twist[0][1] == 0
    assert twist[0][3].linear.x == csv['target_speed_mps'][0] == 1.0
    assert twist[0][3].angular.z == 0.0
    assert load_robot().urdf_path.read_text() == bag['/robot_description'][0][3].data


def test_every_message_is_mcap_ros2_supports_own_encoding(run):
    """Decoded and encoded again by mcap-ros2-support, each message gives its bytes back."""
    out, csv, _ = run
    n = len(csv['time_s'])
    seen = defaultdict(int)
    with (out / 'run.mcap').open('rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for schema, channel, message, msg in reader.iter_decoded_messages(log_time_order=False):
            k = seen[channel.topic]
            seen[channel.topic] += 1
            if k < 3 or k > n - 3 or channel.topic in OTHER and channel.topic != '/tf':
                assert cdr_encode(schema.name, msg) == message.data, (channel.topic, k)
    assert seen['/joint_states'] == n


def test_ros_2_reads_every_message_as_its_own_type(run):
    """Where ROS 2 is sourced: rclpy's own type support reads each message, bytes and all."""
    serialization = pytest.importorskip('rclpy.serialization',
                                        reason='ROS 2 Jazzy is not sourced here')
    import importlib
    out, _, _ = run
    count = 0
    with (out / 'run.mcap').open('rb') as f:
        for schema, channel, message in make_reader(f).iter_messages(log_time_order=False):
            package, _, name = schema.name.split('/')
            cls = getattr(importlib.import_module(f'{package}.msg'), name)
            msg = serialization.deserialize_message(message.data, cls)
            assert serialization.serialize_message(msg) == message.data, channel.topic
            count += 1
    assert count > 11 * 1000       # 11 topics at each of the 1000 samples, and the rest


def test_stamps_are_sim_time_and_increase(run):
    """header.stamp, log time and publish time are each sample's sim time [ns]."""
    _, csv, bag = run
    want = np.rint(csv['time_s'] * 1e9).astype(np.int64)
    assert want[0] == 0 and want[-1] == pytest.approx(4.995e9)
    for topic in PER_SAMPLE:
        log = np.array([m[1] for m in bag[topic]])
        assert np.array_equal(log, want), topic
        assert np.array_equal(log, [m[2] for m in bag[topic]]), topic
        assert np.all(np.diff(log) > 0), topic
        if topic == '/clock':
            stamps = [ns_of(m[3].clock) for m in bag[topic]]
        elif topic == '/skate/eq17':
            continue        # no header
        else:
            stamps = [ns_of(m[3].header.stamp) for m in bag[topic]]
        assert np.array_equal(stamps, want), topic
    for m in bag['/tf']:
        assert {ns_of(t.header.stamp) for t in m[3].transforms} == {m[1]}
    for topic in ('/tf_static', '/robot_description', '/skate/gait_step', '/cmd_vel'):
        assert bag[topic][0][1] == 0, topic


def test_frames_are_sim_nodes(run):
    """Every header names the frame sim_node's message does; /tf links every URDF link."""
    _, _, bag = run
    for topic, (frame, child) in FRAMES.items():
        assert {m[3].header.frame_id for m in bag[topic]} == {frame}, topic
        if child is not None:
            assert {m[3].child_frame_id for m in bag[topic]} == {child}, topic
    robot = load_robot()
    sim_tf, links_tf = bag['/tf'][0::2], bag['/tf'][1::2]
    assert {tuple((t.header.frame_id, t.child_frame_id) for t in m[3].transforms)
            for m in sim_tf} == {(('odom', 'base_link'),)}
    moving = {(j.parent, j.child) for j in robot.joints.values() if j.type != 'fixed'}
    fixed = {(j.parent, j.child) for j in robot.joints.values() if j.type == 'fixed'}
    assert len(moving) == 16 and fixed == {('base_link', 'imu_link')}
    for m in links_tf:
        assert {(t.header.frame_id, t.child_frame_id) for t in m[3].transforms} == moving
    static = bag['/tf_static'][0][3].transforms
    assert {(t.header.frame_id, t.child_frame_id) for t in static} == fixed
    children = {c for _, c in moving | fixed}
    assert children | {'base_link'} == set(robot.links)


def test_joint_states_are_the_csvs_sample_by_sample(run):
    """Names in the world's order; positions and velocities the CSV's to the last digit."""
    _, csv, bag = run
    robot = load_robot()
    names = list(robot.leg_joint_names + robot.wheel_joint_names)
    msgs = [m[3] for m in bag['/joint_states']]
    assert all(list(m.name) == names for m in msgs)
    for k, name in enumerate(names):
        # run.csv writes repr(float): the shortest text that reads back to the same double.
        assert np.array_equal([m.position[k] for m in msgs], csv[f'{name}_pos']), name
        assert np.array_equal([m.velocity[k] for m in msgs], csv[f'{name}_vel']), name
        assert np.array_equal([m.effort[k] for m in msgs], csv[f'{name}_effort']), name
    # The leg servos hold the skater up: some effort at every sample after the first step
    # (none before it).
    efforts = np.abs(np.array([m.effort[:12] for m in msgs])).sum(axis=1)
    assert efforts[0] == 0.0 and np.all(efforts[1:] > 0.1)


def test_tf_chain_is_the_packages_forward_kinematics(run):
    """base_link → each foot, composed from /tf, is LegKinematics' ankle and foot frame."""
    _, csv, bag = run
    robot = load_robot()
    kin = LegKinematics(robot)
    for m in bag['/tf'][1::2][::97]:
        by_child = {t.child_frame_id: t for t in m[3].transforms}
        k = int(np.searchsorted(np.rint(csv['time_s'] * 1e9), m[1]))
        for side in SIDES:
            pos, q = np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0])
            chain = [robot.joints[n].child for n in robot.leg_joints(side)]
            for link in chain:
                t = by_child[link].transform
                step = np.array([t.translation.x, t.translation.y, t.translation.z])
                pos = pos + rotate(q, step)
                q = quaternion_product(q, [t.rotation.x, t.rotation.y, t.rotation.z,
                                           t.rotation.w])
            ankle, foot = kin.forward(side, [csv[f'{n}_pos'][k] for n in robot.leg_joints(side)])
            assert pos == pytest.approx(ankle, abs=1e-9)
            assert rotate(q, np.eye(3)).T == pytest.approx(foot, abs=1e-9)


def test_state_topics_hold_the_runs_readouts(run):
    """Odometry, truth, CoM, IMU, wrenches and eq. (17) are the CSV's, in their frames."""
    _, csv, bag = run
    odom = [m[3] for m in bag['/odom']]
    assert np.array_equal([o.pose.pose.position.x for o in odom], csv['odom_x_m'])
    assert np.array_equal([o.twist.twist.linear.x for o in odom], csv['odom_speed_mps'])
    yaw = [2 * math.atan2(o.pose.pose.orientation.z, o.pose.pose.orientation.w) for o in odom]
    assert yaw == pytest.approx(csv['odom_yaw_rad'], abs=1e-12)
    tf = [m[3].transforms[0].transform.translation for m in bag['/tf'][0::2]]
    assert np.array_equal([t.y for t in tf], csv['odom_y_m'])
    truth = [m[3] for m in bag['/ground_truth/odom']]
    assert np.array_equal([t.pose.pose.position.x for t in truth], csv['x_m'])
    assert np.array_equal([t.pose.pose.orientation.w for t in truth], csv['qw'])
    # The twist is in base_link: along the torso's heading, about as fast as the world's.
    speed = np.hypot(csv['vx_mps'], csv['vy_mps'])
    body_x = np.array([t.twist.twist.linear.x for t in truth])
    late = csv['time_s'] > 3.0
    assert np.abs(body_x[late] - speed[late]).max() < 0.15
    com = [m[3] for m in bag['/ground_truth/com']]
    assert np.array_equal([c.pose.pose.position.z for c in com], csv['com_z_m'])
    assert 0.15 < np.median(csv['com_z_m']) < csv['z_m'].max()
    # Standing still to calibrate (the first 0.7 s) the IMU reads +g up, both skates bear
    # the weight, each along its own foot's z.
    imu = [m[3] for m in bag['/imu/data']]
    still = (csv['time_s'] > 0.2) & (csv['time_s'] < 0.6)
    az = np.array([i.linear_acceleration.z for i in imu])
    assert np.median(az[still]) == pytest.approx(9.81, abs=0.3)
    assert imu[0].orientation_covariance[0] == -1.0
    weight = load_robot().total_mass_kg * 9.81
    fz = sum(np.array([m[3].wrench.force.z for m in bag[f'/{s}_foot/wrench']]) for s in SIDES)
    assert np.median(fz[still]) == pytest.approx(weight, rel=0.05)
    eq17 = [m[3] for m in bag['/skate/eq17']]
    assert [d.label for d in eq17[0].layout.dim] == list(LABELS)
    data = np.array([list(e.data) for e in eq17])
    for k, label in enumerate(LABELS):
        assert np.array_equal(data[:, k], csv[f'eq17_{label}'], equal_nan=True), label


def test_cmd_vel_at_each_target_change(run, tmp_path):
    """/cmd_vel (Twist) goes out at the first sample and at each change of the targets."""
    _, csv, _ = run
    cols = dict(csv)
    speed, yaw = cols['target_speed_mps'].copy(), cols['target_yaw_rate_radps'].copy()
    speed[300:] = 0.5
    yaw[600:] = 0.3
    cols['target_speed_mps'], cols['target_yaw_rate_radps'] = speed, yaw
    bag = read_bag(write_run_mcap(cols, tmp_path / 'run.mcap', load_robot()))
    twists = bag['/cmd_vel']
    assert [m[1] for m in twists] == [int(round(csv['time_s'][k] * 1e9)) for k in (0, 300, 600)]
    targets = [(m[3].linear.x, m[3].angular.z) for m in twists]
    assert targets == [(1.0, 0.0), (0.5, 0.0), (0.5, 0.3)]


def test_a_record_without_a_column_is_refused_naming_it(run, tmp_path):
    """A record short of a column, or out of time order, is refused before any file."""
    _, csv, _ = run
    assert set(STATE_COLUMNS) <= set(BASE_COLUMNS)
    assert set(needed_columns(load_robot().leg_joint_names)) <= set(csv)
    cols = {k: v for k, v in csv.items() if k not in ('imu_az_mps2', 'com_x_m')}
    with pytest.raises(ValueError, match='imu_az_mps2, com_x_m'):
        write_run_mcap(cols, tmp_path / 'run.mcap', load_robot())
    assert not (tmp_path / 'run.mcap').exists()
    cols = dict(csv)
    cols['time_s'] = cols['time_s'][::-1].copy()
    with pytest.raises(ValueError, match='time_s'):
        write_run_mcap(cols, tmp_path / 'run.mcap', load_robot())


def test_no_mcap_writes_none(tmp_path):
    """``--no-mcap`` leaves run.mcap out; the CSV and the summary are still written."""
    assert main(['run', '--duration', '0.2', '--out', str(tmp_path), '--no-plots',
                 '--no-mcap', '--json']) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ['run.csv', 'summary.json']


def test_message_definitions_are_rosbag2s_of_jazzy():
    """The schemas are rosbag2's ros2msg: the type first, each dependency once after it."""
    text = full_text('nav_msgs/msg/Odometry')
    parts = text.split('\n' + DELIMITER)
    assert parts[0].startswith('# This represents an estimate of a position and velocity')
    names = [p.split('\n', 1)[0] for p in parts[1:]]
    assert names == ['MSG: geometry_msgs/PoseWithCovariance', 'MSG: geometry_msgs/Pose',
                     'MSG: geometry_msgs/Point', 'MSG: geometry_msgs/Quaternion',
                     'MSG: geometry_msgs/TwistWithCovariance', 'MSG: geometry_msgs/Twist',
                     'MSG: geometry_msgs/Vector3', 'MSG: std_msgs/Header',
                     'MSG: builtin_interfaces/Time']
    # Each definition is Jazzy's own file, where a ROS 2 Jazzy install has them.
    share = Path('/opt/ros/jazzy/share')
    if not share.is_dir():
        pytest.skip('no ROS 2 Jazzy install at /opt/ros/jazzy to compare with')
    files = sorted(MSGDEF_DIR.glob('*/*.msg'))
    assert len(files) >= 20
    for f in files:
        jazzy = share / f.parent.name / 'msg' / f.name
        assert f.read_bytes() == jazzy.read_bytes(), f.name
