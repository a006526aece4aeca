"""
launch_testing integration test of launch/skate.launch.py under ROS 2 Jazzy (colcon test).

Launches the installed skate.launch.py with its default parameters file, subscribes to
every topic the nodes promise (with the publishers' QoS: /imu/data best effort, the rest
reliable) and checks what arrives: all topics, /joint_states at state_publish_rate_hz
within 10%, stamped; /odom x growing by at least 5 m in 10 s of sim time; sim_node and
gait_node in lockstep; /skate/eq17's labels, with A, B and C finite while a skate pushes,
adding up to the model's ÿ, and B the URDF's n·I / (M_t·r); a bad /joint_trajectory
refused (sim_node's /diagnostics counts it) while the sim keeps publishing; gait_node's
parameters checked when set (read-only, out of the legs' reach); sim_node's ~/reset
restarting gait_node too (its first commands are the standing pose again, and it does not
fall); each node's topics and services as skate_ros.ros_io.interface describes them; and exit
code 0 for each of the two processes (the three nodes in one, the launch's default, and
robot_state_publisher) after launch shuts them down.
Skipped with the reason where rclpy, launch_testing or launch_ros is not installed.
"""

import math
import os
import re
import time
import unittest

import pytest

from ros_required import require_ros  # noqa: I100

require_ros()

from ament_index_python.packages import get_package_share_directory  # noqa: E402, I100
from builtin_interfaces.msg import Duration  # noqa: E402
from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from geometry_msgs.msg import WrenchStamped  # noqa: E402
import launch  # noqa: E402
from launch.actions import IncludeLaunchDescription, SetEnvironmentVariable  # noqa: E402
from launch.launch_description_sources import PythonLaunchDescriptionSource  # noqa: E402
import launch_testing  # noqa: E402
import launch_testing.actions  # noqa: E402
import launch_testing.asserts  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
import numpy as np  # noqa: E402
from rcl_interfaces.msg import Log  # noqa: E402
from rcl_interfaces.srv import GetParameters, SetParameters  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402
from rclpy.qos import qos_profile_sensor_data, QoSProfile  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from sensor_msgs.msg import Imu, JointState  # noqa: E402
from std_msgs.msg import Float64MultiArray, MultiArrayDimension, UInt8  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint  # noqa: E402
import yaml  # noqa: E402

from ros_listener import interface_mismatches, stamp_rate_hz, TopicListener  # noqa: E402, I100
from skate_ros.robot.description import load_robot  # noqa: E402
from skate_ros.ros_io.interface import gait_node_interface, MONITOR_NODE, SIM_NODE  # noqa: E402

EQ17_LABELS = ['F_p', 'alpha', 'beta', 'theta_ddot', 'A', 'B_theta_ddot', 'C',
               'y_ddot_model', 'y_ddot_measured', 'y_ddot_consistent', 'y_ddot_torso',
               'y_ddot_contact', 'y_ddot_sensed']
RELIABLE = QoSProfile(depth=10)
TOPICS = {    # topic: (type, QoS of its publisher)
    '/joint_states': (JointState, RELIABLE),
    '/odom': (Odometry, RELIABLE),
    '/ground_truth/odom': (Odometry, RELIABLE),
    '/imu/data': (Imu, qos_profile_sensor_data),
    '/left_foot/wrench': (WrenchStamped, RELIABLE),
    '/right_foot/wrench': (WrenchStamped, RELIABLE),
    '/clock': (Clock, RELIABLE),
    '/skate/gait_step': (UInt8, RELIABLE),
    '/skate/sensor_sample': (Float64MultiArray, RELIABLE),
    '/skate/eq17': (Float64MultiArray, RELIABLE),
    '/joint_trajectory': (JointTrajectory, RELIABLE),
    '/diagnostics': (DiagnosticArray, RELIABLE),
    '/rosout': (Log, QoSProfile(depth=1000)),
}
STARTUP_TIMEOUT_S = 60.0


def share_path(*parts: str) -> str:
    """Return a path inside the installed skate_ros share directory."""
    return os.path.join(get_package_share_directory('skate_ros'), *parts)


def urdf_b():
    """Return B = n·I / (M_t·r) [m] from the installed URDF, parsed here."""
    from xml.etree import ElementTree
    path = os.path.join(get_package_share_directory('skate_ros'), 'urdf', 'skater.urdf')
    root = ElementTree.parse(path).getroot()
    links = {link.get('name'): link for link in root.iter('link')}
    mass = sum(float(m.get('value')) for m in root.iter('mass'))
    wheels = [j for j in root.iter('joint') if j.get('type') == 'continuous'
              and j.find('parent').get('link') == 'left_foot_link']
    wheel = links[wheels[0].find('child').get('link')]
    inertia = float(wheel.find('inertial/inertia').get('iyy'))      # about the axle (y)
    radius = float(wheel.find('collision/geometry/sphere').get('radius'))
    return len(wheels) * inertia / (mass * radius)


@pytest.mark.launch_test
def generate_test_description():
    """Launch skate.launch.py as installed, with its default arguments and parameters."""
    skate = IncludeLaunchDescription(
        PythonLaunchDescriptionSource(share_path('launch', 'skate.launch.py')))
    return launch.LaunchDescription([
        # A crash of a node then prints its Python stacks (an exit -11 at shutdown, once:
        # rclpy's signal thread, see skate_ros/nodes/spin.py).
        SetEnvironmentVariable('PYTHONFAULTHANDLER', '1'),
        skate,
        launch_testing.actions.ReadyToTest(),
    ]), {}


class TestSkateLaunch(TopicListener, unittest.TestCase):
    """Runs beside the launched nodes; one subscriber node spun on a thread of its own."""

    @classmethod
    def setUpClass(cls):
        """Start rclpy, subscribe to every topic, and spin in the background."""
        with open(share_path('config', 'skate_ros.yaml')) as f:
            params = yaml.safe_load(f)
        sim = params['sim_node']['ros__parameters']
        cls.publish_rate_hz = float(sim['publish_rate_hz'])
        cls.state_rate_hz = float(sim['state_publish_rate_hz'])
        cls.start_listening('skate_launch_test', TOPICS)
        cls.pub_traj = cls.node.create_publisher(JointTrajectory, '/joint_trajectory',
                                                 RELIABLE)
        cls.clients = {
            'reset': cls.node.create_client(Trigger, '/sim_node/reset'),
            'gait_set': cls.node.create_client(SetParameters, '/gait_node/set_parameters'),
            'gait_get': cls.node.create_client(GetParameters, '/gait_node/get_parameters'),
        }

    @classmethod
    def tearDownClass(cls):
        """Stop listening."""
        cls.stop_listening()

    # -- helpers ---------------------------------------------------------------------------
    def call(self, name, request, timeout_s=20.0):
        """Call a service by its key in ``clients`` and return the response."""
        return self.call_service(self.clients[name], request, timeout_s)

    def set_gait_parameters(self, **values):
        """Set gait_node parameters (dots as double underscores) at once; return the results."""
        request = SetParameters.Request(parameters=[
            Parameter(name.replace('__', '.'), value=v).to_parameter_msg()
            for name, v in values.items()])
        return self.call('gait_set', request).results

    def gait_parameter(self, name):
        """Return one gait_node parameter's value (a ParameterValue message)."""
        return self.call('gait_get', GetParameters.Request(names=[name])).values[0]

    def joint_states_in(self, seconds):
        """Return the /joint_states messages received over the next ``seconds``."""
        return self.received_in('/joint_states', seconds)

    # -- tests -----------------------------------------------------------------------------
    def test_every_topic_arrives(self):
        """Every topic the nodes promise carries messages (IMU heard best effort)."""
        missing = []
        end = time.monotonic() + STARTUP_TIMEOUT_S
        for topic in TOPICS:
            remaining = max(0.1, end - time.monotonic())
            try:
                self.wait_for(topic, remaining)
            except AssertionError:
                missing.append(topic)
        self.assertEqual(missing, [], f'no messages on {missing}')
        step = self.latest('/skate/gait_step').data
        self.assertIn(step, range(1, 7), 'gait step must be 1..6')

    def test_joint_states_arrive_at_the_state_rate_stamped(self):
        """
        /joint_states at state_publish_rate_hz (of sim time) within 10%; stamps set.

        The rate is the stamps' median spacing (sim time), so a loaded machine, which slows
        the whole simulation and may make this subscriber drop messages, does not change
        it; the wall-clock rate is a benchmark (bench/bench_ros.py).
        """
        self.wait_for('/joint_states')
        time.sleep(1.0)     # past start-up and any queued burst
        received = self.joint_states_in(3.0)
        self.assertGreater(len(received), 10, '/joint_states stopped arriving')
        rate = stamp_rate_hz(received)
        self.assertAlmostEqual(rate, self.state_rate_hz, delta=0.1 * self.state_rate_hz,
                               msg=f'/joint_states at {rate:.1f} Hz')
        with self.lock:
            msgs = [m for _, m in self.received['/joint_states'][-200:]]
        for m in msgs:
            self.assertTrue(m.header.stamp.sec or m.header.stamp.nanosec,
                            '/joint_states stamped 0 (robot_state_publisher ignores those)')
            self.assertEqual(len(m.name), 16)
            self.assertEqual(len(m.position), 16)
            self.assertEqual(len(m.velocity), 16)
            self.assertEqual(len(m.effort), 16)

    def test_odom_x_grows_by_five_metres_in_ten_seconds_of_sim_time(self):
        """
        The robot skates: /odom x (and the true torso) gain 5 m in 10 s of /clock time.

        At the default 1.0 m/s target from rest (skate run, seeds 1000 and 1001: 6.5 and
        6.6 m from 1 s to 11 s, the start's crouch, calibration and ramp included).
        """
        self.wait_for('/clock')
        self.wait_for('/odom')
        self.wait_for('/joint_trajectory')      # the gait is running
        t0, x0 = self.sim_time(), self.latest('/odom').pose.pose.position.x
        truth0 = self.latest('/ground_truth/odom').pose.pose.position.x
        self.wait_until(lambda: self.sim_time() >= t0 + 10.0, 120.0,
                        '10 s of sim time on /clock')
        x1 = self.latest('/odom').pose.pose.position.x
        truth1 = self.latest('/ground_truth/odom').pose.pose.position.x
        self.assertTrue(math.isfinite(x1))
        moved = (f'/odom x went {x0:.3f} -> {x1:.3f} m in 10 s of sim time '
                 f'(ground truth {truth0:.3f} -> {truth1:.3f} m)')
        self.assertGreaterEqual(x1 - x0, 5.0, moved)
        # Wheels spinning on a fallen robot also turn the odometry: the torso must have
        # gone the distance too.
        self.assertGreaterEqual(truth1 - truth0, 5.0, moved)

    def test_sim_and_gait_run_in_lockstep(self):
        """
        sim_node waits for gait_node's answer to each sample (lockstep engaged), on time.

        A timeout is a sample gait_node did not answer within lockstep_timeout_s of wall
        time; a few may happen on a loaded machine, not one in every few samples.
        """
        self.wait_for('/joint_trajectory')
        self.wait_until(lambda: self.sim_diagnostics
                        and self.sim_diagnostics['lockstep_engaged'] == 'True', 30.0,
                        "sim_node's /diagnostics to report lockstep engaged")
        t0 = self.sim_time()
        timeouts0 = int(self.sim_diagnostics['lockstep_timeouts'])
        self.wait_until(lambda: self.sim_time() >= t0 + 5.0, 60.0, '5 s of sim time')
        time.sleep(1.5)     # the next /diagnostics (1 Hz)
        timeouts = int(self.sim_diagnostics['lockstep_timeouts']) - timeouts0
        samples = 5.0 * self.publish_rate_hz
        self.assertLess(timeouts, 0.01 * samples,
                        f'{timeouts} lockstep timeouts in {samples:.0f} samples')

    def test_eq17_names_each_entry(self):
        """/skate/eq17's layout labels name its thirteen terms, one entry each."""
        msg = self.wait_for('/skate/eq17')
        self.assertEqual([d.label for d in msg.layout.dim], EQ17_LABELS)
        self.assertEqual(len(msg.data), len(EQ17_LABELS))

    def test_eq17_measured_is_the_centre_of_mass_s_acceleration(self):
        """
        Over ROS, /skate/eq17's measured ÿ is the CoM's: the contact forces over M_t follow it.

        400 samples while skating (Newton's check, r ≥ 0.9 per sample; the torso's ÿ, which
        the legs' swing moves, is no such match).
        """
        self.wait_for('/skate/eq17')
        self.wait_for('/joint_trajectory')
        end = time.monotonic() + 60.0
        while time.monotonic() < end:
            with self.lock:
                msgs = [m for _, m in self.received['/skate/eq17'][-400:]]
            moving = [m for m in msgs if dict(zip((d.label for d in m.layout.dim),
                                                  m.data))['F_p'] > 1e-3]
            if len(msgs) == 400 and len(moving) > 200:
                break
            time.sleep(0.5)
        self.assertEqual(len(msgs), 400, 'too few /skate/eq17 samples')
        rows = np.array([m.data for m in msgs])
        col = {k: rows[:, i] for i, k in enumerate(EQ17_LABELS)}
        r = np.corrcoef(col['y_ddot_measured'], col['y_ddot_contact'])[0, 1]
        self.assertGreaterEqual(r, 0.9)
        self.assertLess(np.corrcoef(col['y_ddot_torso'], col['y_ddot_contact'])[0, 1], r)

    def test_eq17_terms_are_finite_and_b_positive_while_a_skate_pushes(self):
        """
        While a skate pushes (F_p > 0, α defined), A, B·θ̈ and C are finite and add up.

        ÿ_model = A + B·θ̈ − C in every message, and B = n·I / (M_t·r) is the robot's: where
        θ̈ is not near 0, B·θ̈ / θ̈ is n·I / (M_t·r) from the installed URDF (n the wheels
        of a skate, I a wheel's inertia about its axle, r its radius, M_t every link's
        mass), worked out here from the file, not by the package.
        """
        self.wait_for('/skate/eq17')
        self.wait_for('/joint_trajectory')
        pushing = []
        end = time.monotonic() + 60.0
        while len(pushing) < 40 and time.monotonic() < end:
            with self.lock:
                msgs = [m for _, m in self.received['/skate/eq17'][-400:]]
            pushing = []
            for m in msgs:
                v = dict(zip((d.label for d in m.layout.dim), m.data))
                if v['F_p'] > 1e-3 and math.isfinite(v['alpha']):
                    pushing.append(v)
            time.sleep(0.5)
        self.assertGreaterEqual(len(pushing), 40, 'too few /skate/eq17 samples of a push')
        bs = []
        for v in pushing:
            for k in ('A', 'B_theta_ddot', 'C'):
                self.assertTrue(math.isfinite(v[k]), f'{k} = {v[k]} while pushing: {v}')
            total = v['A'] + v['B_theta_ddot'] - v['C']
            self.assertAlmostEqual(v['y_ddot_model'], total, delta=1e-9 * (1 + abs(total)))
            if abs(v['theta_ddot']) > 1e-2:
                bs.append(v['B_theta_ddot'] / v['theta_ddot'])
        self.assertGreater(len(bs), 10, 'theta_ddot stayed near 0 in every push sample')
        b = urdf_b()
        for got in bs:
            self.assertAlmostEqual(got, b, delta=1e-6 * b)

    def test_a_bad_trajectory_is_refused_and_the_sim_keeps_publishing(self):
        """Unknown joint, then NaN: each refused (sim_node's diagnostics), sim still running."""
        joints = list(self.wait_for('/joint_trajectory').joint_names)
        self.assertEqual(len(joints), 12)
        self.wait_until(lambda: self.sim_diagnostics, 30.0, "sim_node's /diagnostics")

        def trajectory(names, positions):
            msg = JointTrajectory(joint_names=names)
            msg.points = [JointTrajectoryPoint(positions=positions,
                                               time_from_start=Duration(nanosec=100_000_000))]
            return msg

        unknown = trajectory(joints[:-1] + ['no_such_joint'], [0.0] * 12)
        nan = trajectory(joints, [0.0] * 3 + [math.nan] + [0.0] * 8)
        for bad, words in ((unknown, 'unknown'), (nan, 'non-finite')):
            def refused():
                self.pub_traj.publish(bad)
                d = self.sim_diagnostics
                return (d and int(d['rejected_trajectories']) >= 1
                        and words in d['last_error'])
            self.wait_until(refused, 20.0, f'sim_node to report refusing a trajectory ({words})')
        self.assertGreaterEqual(int(self.sim_diagnostics['rejected_trajectories']), 2)
        # The sim runs on: /joint_states keeps coming, stamped later and later (its rate
        # is checked by test_joint_states_arrive_at_the_state_rate_stamped).
        stamp = self.latest('/joint_states').header.stamp
        before = stamp.sec + stamp.nanosec * 1e-9
        times = self.joint_states_in(1.0)
        self.assertGreater(len(times), 10,
                           '/joint_states must keep arriving after a refused trajectory')
        stamp = self.latest('/joint_states').header.stamp
        self.assertGreater(stamp.sec + stamp.nanosec * 1e-9, before,
                           'sim time must advance after a refused trajectory')

    def test_a_bad_sensor_sample_is_refused_by_name_and_the_loop_runs_on(self):
        """A sample of another layout, one stamped NaN: both readers log why; gait answers on."""
        good = self.wait_for('/skate/sensor_sample')
        other = Float64MultiArray(data=[0.5, 0.0, 0.0, 0.0])
        other.layout.dim = [MultiArrayDimension(label='stamp_s 1, speed 3', size=4, stride=4)]
        nan = Float64MultiArray(data=[math.nan] + list(good.data[1:]))
        nan.layout.dim = list(good.layout.dim)
        pub = self.node.create_publisher(Float64MultiArray, '/skate/sensor_sample', RELIABLE)
        for bad, words in ((other, "field 1 is 'speed 3'"), (nan, 'stamp must be finite')):
            for node in ('gait_node', 'monitor_node'):
                def logged():
                    pub.publish(bad)
                    with self.lock:
                        return any(node in m.name and words in m.msg
                                   for _, m in self.received['/rosout'])
                self.wait_until(logged, 20.0, f'{node} to log refusing a sample ({words})')
        self.node.destroy_publisher(pub)
        # The loop runs on: gait_node keeps answering, its answers stamped later and later.
        stamp = self.wait_for('/joint_trajectory').header.stamp
        before = stamp.sec + stamp.nanosec * 1e-9
        answers = self.received_in('/joint_trajectory', 1.0)
        self.assertGreater(len(answers), 10, 'gait_node must keep answering after a bad sample')
        stamp = answers[-1].header.stamp
        self.assertGreater(stamp.sec + stamp.nanosec * 1e-9, before)

    def test_gait_parameters_are_checked_when_set(self):
        """Read-only and unreachable values are refused with a reason; a good one applies."""
        self.wait_for('/joint_trajectory')
        rate = self.gait_parameter('gait.control_rate_hz').double_value
        refused = self.set_gait_parameters(gait__control_rate_hz=rate / 2)
        self.assertFalse(refused[0].successful, 'gait.control_rate_hz is read-only')
        width = self.gait_parameter('gait.push_width_m').double_value
        hip = self.gait_parameter('gait.hip_height_m').double_value
        for name, value in (('gait.push_width_m', 0.15), ('gait.hip_height_m', 0.3)):
            result = self.set_gait_parameters(**{name.replace('.', '__'): value})[0]
            self.assertFalse(result.successful, f'{name}={value} was accepted')
            self.assertIn('beyond', result.reason)
        self.assertEqual(self.gait_parameter('gait.push_width_m').double_value, width)
        self.assertEqual(self.gait_parameter('gait.hip_height_m').double_value, hip)
        gain = self.gait_parameter('balance.tilt_gain').double_value
        try:
            self.assertTrue(self.set_gait_parameters(balance__tilt_gain=gain + 0.1)[0]
                            .successful)
            self.assertAlmostEqual(self.gait_parameter('balance.tilt_gain').double_value,
                                   gain + 0.1)
        finally:
            self.assertTrue(self.set_gait_parameters(balance__tilt_gain=gain)[0].successful)

    def test_reset_restarts_the_gait_from_standing(self):
        """
        sim_node's ~/reset restarts gait_node too: its first commands are the standing pose.

        gait_node's first commands after a (re)start are within 0.1 rad of the configured
        standing pose on every leg joint (its crouch and ramp start from there; skating they
        are 0.3-0.7 rad from it), and the robot then does not fall in 3 s of sim time.
        """
        self.wait_for('/joint_trajectory')
        self.wait_until(lambda: (self.sim_time() or 0.0) > 3.0, 60.0, '3 s of sim time')
        response = self.call('reset', Trigger.Request())
        self.assertTrue(response.success, response.message)
        self.assertIn('gait restarted', response.message)
        t_reset = float(re.search(r'at sim time ([0-9.]+) s', response.message).group(1))
        robot = load_robot()
        pose = [robot.config.initial_pose.get(n, 0.0) for n in robot.leg_joint_names]

        # The answer to the last sample before the reset carries t_reset itself (the reply
        # gives it to 1 us): the first sample after it is a sample period later.
        after = t_reset + 0.5 / self.publish_rate_hz

        def first_commands():
            with self.lock:
                later = [m for _, m in self.received['/joint_trajectory'][-400:]
                         if m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 > after]
            return later[:5] if len(later) >= 5 else None
        for msg in self.wait_until(first_commands, 20.0, 'commands after the reset'):
            q = dict(zip(msg.joint_names, msg.points[0].positions))
            worst = max(abs(q[n] - p) for n, p in zip(robot.leg_joint_names, pose))
            self.assertLess(worst, 0.1, 'after ~/reset gait_node did not start from standing')
        lowest = []

        def three_seconds_on():
            lowest.append(self.latest('/ground_truth/odom').pose.pose.position.z)
            return self.sim_time() > t_reset + 3.0
        self.wait_until(three_seconds_on, 60.0, '3 s of sim time after the reset')
        self.assertGreater(min(lowest), robot.config.raw['fall']['height_m'],
                           'the robot fell after ~/reset')

    def test_each_node_offers_what_its_interface_describes(self):
        """Topics (names, types) and services as skate_ros.ros_io.interface lists them."""
        self.wait_for('/skate/eq17')
        for interface in (SIM_NODE, gait_node_interface(), MONITOR_NODE):
            self.assertEqual(interface_mismatches(self.node, interface), [])


@launch_testing.post_shutdown_test()
class TestSkateShutdown(unittest.TestCase):
    """After launch stops them, every process has exited cleanly."""

    def test_exit_codes(self, proc_info):
        """Exit code 0 for the nodes' one process (the default) and robot_state_publisher."""
        launch_testing.asserts.assertExitCodes(proc_info, allowable_exit_codes=[0])
        self.assertEqual(len(proc_info.process_names()), 2, proc_info.process_names())
