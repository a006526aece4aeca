"""
launch_testing integration test of sim_node alone under ROS 2 Jazzy (colcon test).

Launches the installed sim_node with the package's parameters file (no gait), then checks
its contract from outside, over ROS: frames and covariances of what it publishes; ~/pause
stops sim time, ~/step advances exactly step_count physics steps (physics_rate_hz 0: at
the robot configuration's rate), ~/reset returns the robot to the origin (and says there
was no controller to restart); parameters outside their range (or read-only) are refused
with a reason and the old value kept; /skate/sensor_sample at publish_rate_hz and the
standard topics at state_publish_rate_hz, each changed when set; a good
/joint_trajectory moves a joint there, a bad one changes nothing; the node's topics and
services are those skate_ros.ros_io.interface.SIM_NODE describes; exit code 0.
Skipped with the reason where rclpy, launch_testing or launch_ros is not installed.
"""

import math
import os
import statistics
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
import launch_ros.actions  # noqa: E402
import launch_testing  # noqa: E402
import launch_testing.actions  # noqa: E402
import launch_testing.asserts  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
import numpy as np  # noqa: E402
from rcl_interfaces.srv import GetParameters, SetParameters  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402
from rclpy.qos import qos_profile_sensor_data, QoSProfile  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from sensor_msgs.msg import Imu, JointState  # noqa: E402
from std_msgs.msg import Float64MultiArray  # noqa: E402
from std_srvs.srv import SetBool, Trigger  # noqa: E402
from tf2_msgs.msg import TFMessage  # noqa: E402
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint  # noqa: E402
import yaml  # noqa: E402

from ros_listener import interface_mismatches, stamp_rate_hz, TopicListener  # noqa: E402, I100
from skate_ros.nodes import conversions as cv  # noqa: E402
from skate_ros.robot.description import load_robot  # noqa: E402
from skate_ros.robot.sensors import sensor_spec  # noqa: E402
from skate_ros.ros_io.interface import SIM_NODE  # noqa: E402
from skate_ros.ros_io.sample import SampleLayout  # noqa: E402

RELIABLE = QoSProfile(depth=10)
TOPICS = {
    '/joint_states': (JointState, RELIABLE),
    '/odom': (Odometry, RELIABLE),
    '/ground_truth/odom': (Odometry, RELIABLE),
    '/ground_truth/com': (Odometry, RELIABLE),
    '/imu/data': (Imu, qos_profile_sensor_data),
    '/left_foot/wrench': (WrenchStamped, RELIABLE),
    '/right_foot/wrench': (WrenchStamped, RELIABLE),
    '/clock': (Clock, RELIABLE),
    '/tf': (TFMessage, QoSProfile(depth=100)),
    '/diagnostics': (DiagnosticArray, RELIABLE),
    '/skate/sensor_sample': (Float64MultiArray, RELIABLE),
}


def params_file() -> str:
    """Return the installed parameters file of the three nodes."""
    return os.path.join(get_package_share_directory('skate_ros'), 'config', 'skate_ros.yaml')


@pytest.mark.launch_test
def generate_test_description():
    """Launch sim_node by itself with the package's parameters (no gait publishing)."""
    sim = launch_ros.actions.Node(package='skate_ros', executable='sim_node', name='sim_node',
                                  output='screen', parameters=[params_file()],
                                  additional_env={'PYTHONFAULTHANDLER': '1'})
    return launch.LaunchDescription([sim, launch_testing.actions.ReadyToTest()]), {'sim': sim}


class TestSimNode(TopicListener, unittest.TestCase):
    """Talks to sim_node over topics, services and parameters, as any ROS user would."""

    @classmethod
    def setUpClass(cls):
        """Start rclpy, subscribe, make the service clients, and spin on a thread."""
        with open(params_file()) as f:
            cls.params = yaml.safe_load(f)['sim_node']['ros__parameters']
        cls.start_listening('sim_node_test', TOPICS)
        cls.pub_traj = cls.node.create_publisher(JointTrajectory, '/joint_trajectory',
                                                 RELIABLE)
        cls.clients = {
            'pause': cls.node.create_client(SetBool, '/sim_node/pause'),
            'step': cls.node.create_client(Trigger, '/sim_node/step'),
            'reset': cls.node.create_client(Trigger, '/sim_node/reset'),
            'set': cls.node.create_client(SetParameters, '/sim_node/set_parameters'),
            'get': cls.node.create_client(GetParameters, '/sim_node/get_parameters'),
        }

    @classmethod
    def tearDownClass(cls):
        """Stop listening."""
        cls.stop_listening()

    # -- helpers ---------------------------------------------------------------------------
    def sim_time(self):
        """Return the latest /clock time [s] (waiting for /clock)."""
        return super().sim_time(wait=True)

    def call(self, name, request, timeout_s=10.0):
        """Call one of sim_node's services and return the response."""
        return self.call_service(self.clients[name], request, timeout_s)

    def set_parameter(self, name, value):
        """Set one parameter of sim_node; return its SetParametersResult."""
        request = SetParameters.Request(
            parameters=[Parameter(name, value=value).to_parameter_msg()])
        return self.call('set', request).results[0]

    def get_parameter(self, name):
        """Return one parameter value of sim_node (a ParameterValue message)."""
        return self.call('get', GetParameters.Request(names=[name])).values[0]

    def physics_rate_hz(self):
        """Return the physics rate in force: the parameter's, or the configuration's if 0."""
        rate = float(self.params['physics_rate_hz'])
        return rate or load_robot().config.world.physics_rate_hz

    def joint_states_rate(self, seconds):
        """
        Return the /joint_states rate [Hz] of sim time, from ``seconds`` of wall time.

        The stamps' median spacing (sim time), not a count over the wall clock, so that a
        loaded machine, which slows the whole simulation and may make this subscriber drop
        messages, does not change the answer; the wall-clock rate is a benchmark
        (bench/bench_ros.py).
        """
        received = self.received_in('/joint_states', seconds)
        self.assertGreater(len(received), 2, '/joint_states stopped arriving')
        return stamp_rate_hz(received)

    def sample_rate(self, seconds):
        """Return the /skate/sensor_sample rate [Hz] of sim time (its stamp_s, the first field)."""
        received = self.received_in('/skate/sensor_sample', seconds)
        self.assertGreater(len(received), 2, '/skate/sensor_sample stopped arriving')
        return 1.0 / statistics.median(np.diff(sorted({m.data[0] for m in received})))

    def leg_positions(self):
        """Return {joint: position} of the latest /joint_states."""
        js = self.wait_for('/joint_states')
        return dict(zip(js.name, js.position))

    # -- what it publishes -----------------------------------------------------------------
    def test_messages_carry_their_frames_stamps_and_covariances(self):
        """Frames as the URDF and REP 105/145 name them; 16 joints; stamps non-zero."""
        js = self.wait_for('/joint_states')
        self.assertEqual(len(js.name), 16)
        self.assertTrue(js.header.stamp.sec or js.header.stamp.nanosec)
        odom = self.wait_for('/odom')
        self.assertEqual((odom.header.frame_id, odom.child_frame_id), ('odom', 'base_link'))
        self.assertTrue(all(odom.pose.covariance[7 * i] > 0 for i in range(6)))
        truth = self.wait_for('/ground_truth/odom')
        self.assertEqual((truth.header.frame_id, truth.child_frame_id), ('odom', 'base_link'))
        com = self.wait_for('/ground_truth/com')
        self.assertEqual((com.header.frame_id, com.child_frame_id), ('odom', 'com'))
        self.assertEqual(com.header.stamp, truth.header.stamp)
        o = com.pose.pose.orientation
        self.assertEqual((o.x, o.y, o.z, o.w), (0.0, 0.0, 0.0, 1.0))
        # The CoM of the skater standing or skating: between its hips and the floor.
        self.assertTrue(0.05 < com.pose.pose.position.z < truth.pose.pose.position.z)
        imu = self.wait_for('/imu/data')
        self.assertEqual(imu.header.frame_id, 'imu_link')
        # A raw IMU (REP 145): no orientation estimate, its covariance's first element -1;
        # the rates' and accelerations' covariances the part's noise and bias (config).
        self.assertEqual(imu.orientation_covariance[0], -1.0)
        gyro, accel = cv.imu_variances(sensor_spec(load_robot().config.raw))
        for cov, want in ((imu.angular_velocity_covariance, gyro),
                          (imu.linear_acceleration_covariance, accel)):
            np.testing.assert_allclose([cov[4 * i] for i in range(3)], want)
            self.assertTrue(all(v > 0 for v in want))
        for side in ('left', 'right'):
            w = self.wait_for(f'/{side}_foot/wrench')
            self.assertEqual(w.header.frame_id, f'{side}_foot_link')
        tf = self.wait_for('/tf').transforms[0]
        self.assertEqual((tf.header.frame_id, tf.child_frame_id), ('odom', 'base_link'))

    def test_joint_states_and_the_sample_at_their_configured_rates(self):
        """/joint_states at state_publish_rate_hz, the sample at publish_rate_hz, within 10%."""
        self.wait_for('/joint_states')
        self.wait_for('/skate/sensor_sample')
        time.sleep(0.5)
        for rate, name in ((self.joint_states_rate(3.0), 'state_publish_rate_hz'),
                           (self.sample_rate(3.0), 'publish_rate_hz')):
            expected = float(self.params[name])
            self.assertAlmostEqual(rate, expected, delta=0.1 * expected,
                                   msg=f'{name} {expected:g}: {rate:.1f} Hz')

    def test_the_sensor_sample_carries_the_numbers_of_the_standard_topics(self):
        """/skate/sensor_sample: the sample's joints, wrenches and truth, labelled, as sent."""
        self.assertTrue(self.call('pause', SetBool.Request(data=True)).success)
        try:
            time.sleep(0.5)     # every latest message is of the one paused sample
            js = self.wait_for('/joint_states')
            truth = self.wait_for('/ground_truth/odom')
            com = self.wait_for('/ground_truth/com')
            left = self.wait_for('/left_foot/wrench')
            msg = self.wait_for('/skate/sensor_sample')
        finally:
            self.assertTrue(self.call('pause', SetBool.Request(data=False)).success)
        layout = SampleLayout(js.name)
        self.assertEqual([(d.label, d.size) for d in msg.layout.dim],
                         [(layout.label, layout.size)])
        sample = layout.unpack(np.array(msg.data))
        self.assertEqual(sample.stamp_s, js.header.stamp.sec + js.header.stamp.nanosec * 1e-9)
        np.testing.assert_array_equal(sample.joints.positions, js.position)
        np.testing.assert_array_equal(sample.joints.velocities, js.velocity)
        f = left.wrench.force
        np.testing.assert_array_equal(sample.foot_forces['left'], [f.x, f.y, f.z])
        p = truth.pose.pose.position
        np.testing.assert_array_equal(sample.truth_position, [p.x, p.y, p.z])
        v = truth.twist.twist.linear
        np.testing.assert_array_equal(sample.truth_velocity_body, [v.x, v.y, v.z])
        p, v = com.pose.pose.position, com.twist.twist.linear
        np.testing.assert_array_equal(sample.truth_com_position, [p.x, p.y, p.z])
        np.testing.assert_array_equal(sample.truth_com_velocity, [v.x, v.y, v.z])

    def test_clock_at_clock_rate_hz(self):
        """/clock at clock_rate_hz of sim time within 10 % (its values' median spacing)."""
        self.wait_for('/clock')
        received = self.received_in('/clock', 2.0)
        times = sorted({m.clock.sec + m.clock.nanosec * 1e-9 for m in received})
        self.assertGreater(len(times), 5, '/clock stopped arriving')
        rate = 1.0 / statistics.median(np.diff(times))
        expected = float(self.params['clock_rate_hz'])
        self.assertAlmostEqual(rate, expected, delta=0.1 * expected,
                               msg=f'/clock at {rate:.1f} Hz of sim time')

    # -- services --------------------------------------------------------------------------
    def test_pause_stops_sim_time_and_step_advances_exactly_step_count_steps(self):
        """~/pause true freezes /clock; ~/step adds step_count/physics_rate_hz seconds."""
        self.wait_for('/clock')
        refused = self.call('step', Trigger.Request())
        self.assertFalse(refused.success, '~/step must refuse while running')
        self.assertTrue(self.call('pause', SetBool.Request(data=True)).success)
        try:
            time.sleep(0.3)     # the last running tick's /clock is in
            t0 = self.sim_time()
            time.sleep(0.5)
            self.assertEqual(self.sim_time(), t0, 'sim time advanced while paused')
            response = self.call('step', Trigger.Request())
            self.assertTrue(response.success, response.message)
            t1 = self.wait_until(lambda: self.sim_time() != t0 and self.sim_time(), 5.0,
                                 '/clock after ~/step')
            dt = self.params['step_count'] / self.physics_rate_hz()
            self.assertAlmostEqual(t1 - t0, dt, delta=1e-6)
        finally:
            self.assertTrue(self.call('pause', SetBool.Request(data=False)).success)
        t2 = self.sim_time()
        self.wait_until(lambda: self.sim_time() > t2 + 0.1, 10.0, 'sim time after unpausing')

    def test_reset_returns_the_robot_to_the_origin(self):
        """~/reset answers success and the ground truth is back at the origin at rest."""
        self.wait_for('/ground_truth/odom')
        response = self.call('reset', Trigger.Request())
        self.assertTrue(response.success, response.message)
        self.assertIn('no controller reset', response.message)   # no gait_node here
        time.sleep(0.3)
        p = self.latest('/ground_truth/odom').pose.pose.position
        self.assertLess(math.hypot(p.x, p.y), 0.01)
        odom = self.latest('/odom').pose.pose.position
        self.assertLess(math.hypot(odom.x, odom.y), 0.01)

    # -- parameters ------------------------------------------------------------------------
    def test_the_node_offers_what_its_interface_describes(self):
        """Topics (names, types) and services as skate_ros.ros_io.interface.SIM_NODE lists them."""
        self.wait_for('/joint_states')
        self.assertEqual(interface_mismatches(self.node, SIM_NODE), [])

    def test_physics_rate_hz_0_is_the_configuration_s(self):
        """The parameter's default is 0, and the world then steps at the YAML's rate."""
        self.assertEqual(SIM_NODE.parameter('physics_rate_hz').default, 0.0)
        self.assertEqual(self.get_parameter('physics_rate_hz').double_value,
                         float(self.params['physics_rate_hz']))

    def test_parameters_out_of_range_or_read_only_are_refused_and_kept(self):
        """Refusals carry a reason; the value in force does not change."""
        rate = self.get_parameter('publish_rate_hz').double_value
        state_rate = self.get_parameter('state_publish_rate_hz').double_value
        for name, value in (('publish_rate_hz', 5000.0),      # beyond the descriptor range
                            ('publish_rate_hz', 1500.0),      # above the physics rate
                            ('state_publish_rate_hz', 1500.0),
                            ('real_time_factor', -1.0),
                            ('physics_rate_hz', 500.0)):      # read-only
            result = self.set_parameter(name, value)
            self.assertFalse(result.successful, f'{name}={value} was accepted')
            self.assertTrue(result.reason, f'{name}={value} refused without a reason')
        self.assertEqual(self.get_parameter('publish_rate_hz').double_value, rate)
        self.assertEqual(self.get_parameter('state_publish_rate_hz').double_value, state_rate)
        self.assertEqual(self.get_parameter('physics_rate_hz').double_value,
                         float(self.params['physics_rate_hz']))
        time.sleep(0.5)
        self.assertAlmostEqual(self.joint_states_rate(2.0), state_rate, delta=0.1 * state_rate)
        self.assertAlmostEqual(self.sample_rate(2.0), rate, delta=0.1 * rate)

    def test_accepted_rates_change_the_sample_and_the_standard_topics_apart(self):
        """
        publish_rate_hz 50 gives samples at 50 Hz; state_publish_rate_hz 500 /joint_states at 500.

        A state rate above the sample rate gets every one of its instants (2 ms apart in
        sim time at 500 Hz with 1 kHz physics), and the sample keeps its own rate.
        """
        original = {name: self.get_parameter(name).double_value
                    for name in ('publish_rate_hz', 'state_publish_rate_hz')}
        try:
            self.assertTrue(self.set_parameter('publish_rate_hz', 50.0).successful)
            time.sleep(0.5)
            self.assertAlmostEqual(self.sample_rate(3.0), 50.0, delta=5.0)
            self.assertAlmostEqual(self.joint_states_rate(2.0), original['state_publish_rate_hz'],
                                   delta=0.1 * original['state_publish_rate_hz'])
            self.assertTrue(self.set_parameter('publish_rate_hz',
                                               original['publish_rate_hz']).successful)
            self.assertTrue(self.set_parameter('state_publish_rate_hz', 500.0).successful)
            time.sleep(0.5)
            self.assertAlmostEqual(self.joint_states_rate(2.0), 500.0, delta=50.0)
            self.assertAlmostEqual(self.sample_rate(2.0), original['publish_rate_hz'],
                                   delta=0.1 * original['publish_rate_hz'])
        finally:
            for name, value in original.items():
                self.assertTrue(self.set_parameter(name, value).successful)

    # -- /joint_trajectory -----------------------------------------------------------------
    def test_a_good_trajectory_is_followed_and_a_bad_one_changes_nothing(self):
        """A hip-yaw move of 0.1 rad is reached; a NaN trajectory after it is refused."""
        legs = self.leg_positions()
        names = [n for n in legs if not n.endswith('_wheel')]
        self.assertEqual(len(names), 12)
        target = dict(legs)
        target['left_hip_yaw'] = legs['left_hip_yaw'] + 0.1
        msg = JointTrajectory(joint_names=list(reversed(names)))    # order is free
        msg.points = [JointTrajectoryPoint(positions=[target[n] for n in msg.joint_names],
                                           time_from_start=Duration(nanosec=500_000_000))]
        self.pub_traj.publish(msg)

        def reached():
            return abs(self.leg_positions()['left_hip_yaw'] - target['left_hip_yaw']) < 0.02
        self.wait_until(reached, 10.0, 'left_hip_yaw to reach the trajectory point')
        before = self.sim_diagnostics or {'rejected_trajectories': '0'}
        bad = JointTrajectory(joint_names=names)
        bad.points = [JointTrajectoryPoint(positions=[math.nan] * 12,
                                           time_from_start=Duration(nanosec=100_000_000))]

        def refused():
            self.pub_traj.publish(bad)
            d = self.sim_diagnostics
            return d and int(d['rejected_trajectories']) > int(before['rejected_trajectories'])
        self.wait_until(refused, 15.0, 'sim_node to count the refused trajectory')
        self.assertIn('non-finite', self.sim_diagnostics['last_error'])
        time.sleep(0.5)
        self.assertTrue(reached(), 'a refused trajectory moved the joint')


@launch_testing.post_shutdown_test()
class TestSimNodeShutdown(unittest.TestCase):
    """sim_node exits cleanly when launch stops it."""

    def test_exit_code(self, proc_info):
        """Exit code 0."""
        launch_testing.asserts.assertExitCodes(proc_info, allowable_exit_codes=[0])
