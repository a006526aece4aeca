"""
launch_testing test of ``skate.launch.py single_process:=false`` under ROS 2 Jazzy (colcon test).

The launch file runs the three nodes in one process by default (test_launch_skate.py tests
that); this launches the installed skate.launch.py with one process per node and checks
what a user would: sim_node, gait_node and monitor_node each with the topics and services
skate_ros.ros_io.interface describes; gait_node and monitor_node on sim time and sim_node on the
wall clock (their parameters); the two in lockstep and the skater 1 m further on in 10 s of
sim time; and four processes (robot_state_publisher too), each exiting with code 0.
Skipped with the reason where rclpy, launch_testing or launch_ros is not installed.
"""

import os
import unittest

import pytest

from ros_required import require_ros  # noqa: I100

require_ros()

from ament_index_python.packages import get_package_share_directory  # noqa: E402, I100
from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
import launch  # noqa: E402
from launch.actions import IncludeLaunchDescription  # noqa: E402
from launch.launch_description_sources import PythonLaunchDescriptionSource  # noqa: E402
import launch_testing  # noqa: E402
import launch_testing.actions  # noqa: E402
import launch_testing.asserts  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from rcl_interfaces.srv import GetParameters  # noqa: E402
from rclpy.qos import QoSProfile  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402

from ros_listener import interface_mismatches, TopicListener  # noqa: E402, I100
from skate_ros.ros_io.interface import gait_node_interface, MONITOR_NODE, SIM_NODE  # noqa: E402

RELIABLE = QoSProfile(depth=10)
TOPICS = {'/ground_truth/odom': (Odometry, RELIABLE), '/clock': (Clock, RELIABLE),
          '/diagnostics': (DiagnosticArray, RELIABLE)}


@pytest.mark.launch_test
def generate_test_description():
    """Launch skate.launch.py as installed, one process per node."""
    skate = IncludeLaunchDescription(
        PythonLaunchDescriptionSource(os.path.join(
            get_package_share_directory('skate_ros'), 'launch', 'skate.launch.py')),
        launch_arguments={'single_process': 'false'}.items())
    return launch.LaunchDescription([skate, launch_testing.actions.ReadyToTest()]), {}


class TestThreeProcesses(TopicListener, unittest.TestCase):
    """Looks at the launch of one process per node from outside, as any ROS user would."""

    @classmethod
    def setUpClass(cls):
        """Listen to the ground truth, the clock and the diagnostics."""
        cls.start_listening('three_processes_test', TOPICS)

    @classmethod
    def tearDownClass(cls):
        """Stop listening."""
        cls.stop_listening()

    def use_sim_time(self, node):
        """Return ``node``'s use_sim_time parameter."""
        client = self.node.create_client(GetParameters, f'/{node}/get_parameters')
        try:
            response = self.call_service(client, GetParameters.Request(names=['use_sim_time']),
                                         20.0)
        finally:
            self.node.destroy_client(client)
        return response.values[0].bool_value

    def test_the_three_nodes_run_each_with_its_interface(self):
        """sim_node, gait_node and monitor_node answer; gait and monitor on sim time."""
        self.wait_for('/clock')
        for interface in (SIM_NODE, gait_node_interface(), MONITOR_NODE):
            self.assertEqual(interface_mismatches(self.node, interface), [])
        self.assertFalse(self.use_sim_time('sim_node'), 'sim_node makes /clock: wall clock')
        self.assertTrue(self.use_sim_time('gait_node'))
        self.assertTrue(self.use_sim_time('monitor_node'))

    def test_the_skater_goes_a_metre_in_ten_seconds_in_lockstep(self):
        """Lockstep engaged, and the true torso 1 m further on in 10 s of sim time."""
        self.wait_until(lambda: self.sim_diagnostics
                        and self.sim_diagnostics['lockstep_engaged'] == 'True', 60.0,
                        "sim_node's /diagnostics to report lockstep engaged")
        t0 = self.sim_time(wait=True)
        x0 = self.wait_for('/ground_truth/odom').pose.pose.position.x
        self.wait_until(lambda: self.sim_time() >= t0 + 10.0, 120.0,
                        '10 s of sim time on /clock')
        x1 = self.latest('/ground_truth/odom').pose.pose.position.x
        self.assertGreaterEqual(x1 - x0, 1.0, f'the torso went {x0:.3f} -> {x1:.3f} m')


@launch_testing.post_shutdown_test()
class TestThreeProcessesShutdown(unittest.TestCase):
    """After launch stops them, every process has exited cleanly."""

    def test_exit_codes(self, proc_info):
        """Exit code 0 for each node's process and robot_state_publisher's."""
        launch_testing.asserts.assertExitCodes(proc_info, allowable_exit_codes=[0])
        self.assertEqual(len(proc_info.process_names()), 4, proc_info.process_names())
