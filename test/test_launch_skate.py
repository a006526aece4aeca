"""
launch_testing integration test of launch/skate.launch.py under ROS 2 Jazzy (colcon test).

Launches the installed skate.launch.py with its default parameters file, subscribes to
every topic the nodes promise (with the publishers' QoS: /imu/data best effort, the rest
reliable) and checks what arrives: all topics, /joint_states at publish_rate_hz within 10%,
stamped; /odom x growing by at least 1 m in 10 s of sim time; sim_node and gait_node in
lockstep; /skate/eq17's labels; a bad /joint_trajectory refused (sim_node's /diagnostics
counts it) while the sim keeps publishing; and exit code 0 for every process after launch
shuts them down.
Skipped with the reason where rclpy, launch_testing or launch_ros is not installed.
"""

import math
import os
import time
import unittest

import pytest

rclpy = pytest.importorskip(
    'rclpy', reason='ROS 2 Jazzy (rclpy) is not installed here; this test runs under colcon test')
pytest.importorskip(
    'launch_testing',
    reason='launch_testing (ROS 2 Jazzy) is not installed here; this test runs under colcon test')
pytest.importorskip(
    'launch_ros',
    reason='launch_ros (ROS 2 Jazzy) is not installed here; this test runs under colcon test')

from ament_index_python.packages import get_package_share_directory  # noqa: E402, I100
from builtin_interfaces.msg import Duration  # noqa: E402
from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from geometry_msgs.msg import WrenchStamped  # noqa: E402
import launch  # noqa: E402
from launch.actions import IncludeLaunchDescription  # noqa: E402
from launch.launch_description_sources import PythonLaunchDescriptionSource  # noqa: E402
import launch_testing  # noqa: E402
import launch_testing.actions  # noqa: E402
import launch_testing.asserts  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from rclpy.qos import qos_profile_sensor_data, QoSProfile  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from sensor_msgs.msg import Imu, JointState  # noqa: E402
from std_msgs.msg import Float64MultiArray, UInt8  # noqa: E402
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint  # noqa: E402
import yaml  # noqa: E402

from ros_listener import stamp_rate_hz, TopicListener  # noqa: E402, I100

EQ17_LABELS = ['F_p', 'alpha', 'beta', 'theta_ddot', 'A', 'B_theta_ddot', 'C',
               'y_ddot_model', 'y_ddot_measured']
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
    '/skate/eq17': (Float64MultiArray, RELIABLE),
    '/joint_trajectory': (JointTrajectory, RELIABLE),
    '/diagnostics': (DiagnosticArray, RELIABLE),
}
STARTUP_TIMEOUT_S = 60.0


def share_path(*parts: str) -> str:
    """Return a path inside the installed skate_ros share directory."""
    return os.path.join(get_package_share_directory('skate_ros'), *parts)


@pytest.mark.launch_test
def generate_test_description():
    """Launch skate.launch.py as installed, with its default arguments and parameters."""
    skate = IncludeLaunchDescription(
        PythonLaunchDescriptionSource(share_path('launch', 'skate.launch.py')))
    return launch.LaunchDescription([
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
        cls.publish_rate_hz = float(params['sim_node']['ros__parameters']['publish_rate_hz'])
        cls.start_listening('skate_launch_test', TOPICS)
        cls.pub_traj = cls.node.create_publisher(JointTrajectory, '/joint_trajectory',
                                                 RELIABLE)

    @classmethod
    def tearDownClass(cls):
        """Stop listening."""
        cls.stop_listening()

    # -- helpers ---------------------------------------------------------------------------
    def sim_time(self):
        """Return the latest /clock time [s], or None."""
        clock = self.latest('/clock')
        return None if clock is None else clock.clock.sec + clock.clock.nanosec * 1e-9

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

    def test_joint_states_arrive_at_the_publish_rate_stamped(self):
        """
        /joint_states at publish_rate_hz (of sim time) within 10%; stamps set.

        The rate is the stamps' median spacing (sim time), so a loaded machine, which slows
        the whole simulation and may make this subscriber drop messages, does not change
        it; the wall-clock rate is a benchmark (bench/bench_ros.py).
        """
        self.wait_for('/joint_states')
        time.sleep(1.0)     # past start-up and any queued burst
        received = self.joint_states_in(3.0)
        self.assertGreater(len(received), 10, '/joint_states stopped arriving')
        rate = stamp_rate_hz(received)
        self.assertAlmostEqual(rate, self.publish_rate_hz, delta=0.1 * self.publish_rate_hz,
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

    def test_odom_x_grows_by_a_metre_in_ten_seconds_of_sim_time(self):
        """The robot skates: /odom x (and the true torso) gain 1 m in 10 s of /clock time."""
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
        self.assertGreaterEqual(x1 - x0, 1.0, moved)
        # Wheels spinning on a fallen robot also turn the odometry: the torso must have
        # gone the metre too.
        self.assertGreaterEqual(truth1 - truth0, 1.0, moved)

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
        """/skate/eq17's layout labels name the nine terms, one entry each."""
        msg = self.wait_for('/skate/eq17')
        self.assertEqual([d.label for d in msg.layout.dim], EQ17_LABELS)
        self.assertEqual(len(msg.data), len(EQ17_LABELS))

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
        # is checked by test_joint_states_arrive_at_the_publish_rate_stamped).
        stamp = self.latest('/joint_states').header.stamp
        before = stamp.sec + stamp.nanosec * 1e-9
        times = self.joint_states_in(1.0)
        self.assertGreater(len(times), 10,
                           '/joint_states must keep arriving after a refused trajectory')
        stamp = self.latest('/joint_states').header.stamp
        self.assertGreater(stamp.sec + stamp.nanosec * 1e-9, before,
                           'sim time must advance after a refused trajectory')


@launch_testing.post_shutdown_test()
class TestSkateShutdown(unittest.TestCase):
    """After launch stops them, every process has exited cleanly."""

    def test_exit_codes(self, proc_info):
        """Exit code 0 for sim_node, gait_node, monitor_node and robot_state_publisher."""
        launch_testing.asserts.assertExitCodes(proc_info, allowable_exit_codes=[0])
