"""
launch_testing test of driving the skater with /cmd_vel under ROS 2 Jazzy (colcon test).

Launches the installed skate.launch.py, lets the skater reach speed, then publishes
geometry_msgs/Twist on /cmd_vel: linear.x 0 must bring /ground_truth/odom's forward speed
below 0.05 m/s within 8 s of sim time, without a fall (the torso stays up); a NaN command
is refused, with a warning on /rosout that names it, and the skater skates on; and every
process exits 0. Skipped with the reason
where rclpy, launch_testing or launch_ros is not installed.
"""

import math
import os
import unittest

import pytest

from ros_required import require_ros  # noqa: I100

require_ros()

from ament_index_python.packages import get_package_share_directory  # noqa: E402, I100
from geometry_msgs.msg import Twist, Vector3  # noqa: E402
import launch  # noqa: E402
from launch.actions import IncludeLaunchDescription  # noqa: E402
from launch.launch_description_sources import PythonLaunchDescriptionSource  # noqa: E402
import launch_testing  # noqa: E402
import launch_testing.actions  # noqa: E402
import launch_testing.asserts  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from rcl_interfaces.msg import Log  # noqa: E402
from rclpy.qos import QoSProfile  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402

from ros_listener import TopicListener  # noqa: E402, I100

RELIABLE = QoSProfile(depth=10)
TOPICS = {'/ground_truth/odom': (Odometry, RELIABLE), '/clock': (Clock, RELIABLE),
          '/rosout': (Log, RELIABLE)}


@pytest.mark.launch_test
def generate_test_description():
    """Launch skate.launch.py as installed, with its default arguments and parameters."""
    skate = IncludeLaunchDescription(PythonLaunchDescriptionSource(
        os.path.join(get_package_share_directory('skate_ros'), 'launch', 'skate.launch.py')))
    return launch.LaunchDescription([skate, launch_testing.actions.ReadyToTest()]), {}


class TestCmdVel(TopicListener, unittest.TestCase):
    """Drives the launched skater with /cmd_vel and watches the ground truth."""

    @classmethod
    def setUpClass(cls):
        """Listen to the ground truth and the clock; make a /cmd_vel publisher."""
        cls.start_listening('cmd_vel_test', TOPICS)
        cls.pub = cls.node.create_publisher(Twist, '/cmd_vel', RELIABLE)

    @classmethod
    def tearDownClass(cls):
        """Stop listening."""
        cls.stop_listening()

    def forward_speed(self):
        """Return the torso's true forward speed [m/s] and height [m]."""
        m = self.latest('/ground_truth/odom')
        return m.twist.twist.linear.x, m.pose.pose.position.z

    def drive_until(self, linear_x, done, sim_seconds, what):
        """Publish linear.x (every 20 ms of wall time) until ``done()`` or ``sim_seconds``."""
        t0 = self.sim_time()

        def check():
            self.pub.publish(Twist(linear=Vector3(x=linear_x)))
            return done() or self.sim_time() > t0 + sim_seconds
        self.wait_until(check, 600.0, what)
        return self.sim_time() - t0

    def test_cmd_vel_zero_stops_the_skater_standing(self):
        """
        Skating at speed, linear.x 0 brings it below 0.05 m/s within 8 s, standing.

        Before that a NaN linear.x is refused with a warning on /rosout naming it, and the
        skater skates on.
        """
        self.wait_for('/clock')
        self.wait_for('/ground_truth/odom')
        # Skate up to speed on the configured target (no command yet).
        self.wait_until(lambda: self.forward_speed()[0] > 0.3, 600.0,
                        'the skater reaching 0.3 m/s')
        # A NaN command is refused, with a warning that names it, and the skater keeps
        # going on the configured target (no command has been taken yet).

        def refused():
            self.pub.publish(Twist(linear=Vector3(x=math.nan)))
            with self.lock:
                logs = [m for _, m in self.received['/rosout']]
            return any(m.name.endswith('gait_node') and m.level == Log.WARN
                       and 'cmd_vel refused' in m.msg and 'linear.x nan' in m.msg
                       for m in logs)
        self.wait_until(refused, 60.0, "gait_node's warning that the NaN /cmd_vel is refused")
        # 3 s on, still accelerating, it is above 0.3 m/s (0.39-0.65 in-process, seeds 0-2);
        # stopped there, it would be below 0.01. One second on, the torso's speed within a
        # stroke dipped to 0.28 m/s, and a stop at that moment could still read 0.31.
        t0 = self.sim_time()
        self.wait_until(lambda: self.sim_time() > t0 + 3.0, 60.0, '3 s of sim time')
        self.assertGreater(self.forward_speed()[0], 0.3, 'the NaN command slowed the skater')
        took = self.drive_until(0.0, lambda: abs(self.forward_speed()[0]) < 0.05, 8.0,
                                'the speed falling below 0.05 m/s')
        speed, height = self.forward_speed()
        self.assertLess(abs(speed), 0.05, f'still at {speed:.3f} m/s after {took:.1f} s')
        self.assertGreater(height, 0.25, f'the torso is down at {height:.3f} m: it fell')


@launch_testing.post_shutdown_test()
class TestCmdVelShutdown(unittest.TestCase):
    """After launch stops them, every process has exited cleanly."""

    def test_exit_codes(self, proc_info):
        """Exit code 0 for every launched process."""
        launch_testing.asserts.assertExitCodes(proc_info, allowable_exit_codes=[0])
