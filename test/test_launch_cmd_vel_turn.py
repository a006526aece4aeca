"""
launch_testing test of turning the skater with /cmd_vel under ROS 2 Jazzy (colcon test).

Launches the installed skate.launch.py, with gait_node and monitor_node reading the
standard sensor topics (``sensor_sample`` false, as on another simulator or a robot)
instead of /skate/sensor_sample, those at the control rate (``state_publish_rate_hz`` =
``publish_rate_hz``), and drives it straight at linear.x 0.4 m/s until
/ground_truth/odom shows 0.3 m/s; then publishes linear.x 0.4 with angular.z 0.3 rad/s (a
left turn, REP 103). Within 10 s of sim time the torso's true heading must have turned
left by at least 60 % of what the rate asks (0.3 rad/s for 10 s: 172°, so 103°), without a
fall; every process exits 0.
It needs the gait to turn (DShapeGait.target_yaw_rate_radps). Skipped with the reason where
rclpy, launch_testing or launch_ros is not installed.
"""

import math
import os
import tempfile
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
from rclpy.qos import QoSProfile  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
import yaml  # noqa: E402

from ros_listener import TopicListener  # noqa: E402, I100

RELIABLE = QoSProfile(depth=10)
TOPICS = {'/ground_truth/odom': (Odometry, RELIABLE), '/clock': (Clock, RELIABLE)}
SPEED_MPS = 0.4
YAW_RATE_RADPS = 0.3
TURN_S = 10.0           # sim time given to the turn [s]
#: At least 60 % of the turn the asked rate implies over TURN_S (skate run's turn trial
#: from rest, seeds 1000 and 1001: 129° and 155° of 172°).
MIN_TURN_DEG = 0.6 * math.degrees(YAW_RATE_RADPS * TURN_S)


@pytest.mark.launch_test
def generate_test_description():
    """Launch skate.launch.py as installed; the controller and monitor on the standard topics."""
    share = get_package_share_directory('skate_ros')
    with open(os.path.join(share, 'config', 'skate_ros.yaml')) as f:
        params = yaml.safe_load(f)
    for node in ('gait_node', 'monitor_node'):
        params[node]['ros__parameters']['sensor_sample'] = False
    # A controller on the standard topics answers each of their samples: they go out at
    # the control rate then, as a robot's drivers would publish them.
    sim = params['sim_node']['ros__parameters']
    sim['state_publish_rate_hz'] = sim['publish_rate_hz']
    with tempfile.NamedTemporaryFile('w', suffix='.yaml', delete=False) as f:
        yaml.safe_dump(params, f)
    skate = IncludeLaunchDescription(
        PythonLaunchDescriptionSource(os.path.join(share, 'launch', 'skate.launch.py')),
        launch_arguments={'params_file': f.name}.items())
    return launch.LaunchDescription([skate, launch_testing.actions.ReadyToTest()]), {}


class TestCmdVelTurn(TopicListener, unittest.TestCase):
    """Turns the launched skater with /cmd_vel and watches its true heading."""

    @classmethod
    def setUpClass(cls):
        """Listen to the ground truth and the clock; make a /cmd_vel publisher."""
        cls.start_listening('cmd_vel_turn_test', TOPICS)
        cls.pub = cls.node.create_publisher(Twist, '/cmd_vel', RELIABLE)

    @classmethod
    def tearDownClass(cls):
        """Stop listening."""
        cls.stop_listening()

    def truth(self):
        """Return the torso's true forward speed [m/s], heading [rad] and height [m]."""
        m = self.latest('/ground_truth/odom')
        q = m.pose.pose.orientation
        yaw = math.atan2(2.0 * (q.x * q.y + q.z * q.w), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
        return m.twist.twist.linear.x, yaw, m.pose.pose.position.z

    def publish(self, linear_x, angular_z):
        """Publish one /cmd_vel Twist."""
        self.pub.publish(Twist(linear=Vector3(x=linear_x), angular=Vector3(z=angular_z)))

    def test_angular_z_turns_the_skater_left(self):
        """At 0.4 m/s, angular.z 0.3 rad/s turns the true heading 103° left within 10 s."""
        self.wait_for('/clock')
        self.wait_for('/ground_truth/odom')

        def skating():
            self.publish(SPEED_MPS, 0.0)
            return self.truth()[0] > 0.3
        self.wait_until(skating, 600.0, 'the skater reaching 0.3 m/s straight on')
        t0 = self.sim_time()
        last = self.truth()[1]
        turned = [0.0]             # the heading's change since t0, unwrapped [rad]

        def turning():
            nonlocal last
            self.publish(SPEED_MPS, YAW_RATE_RADPS)
            yaw = self.truth()[1]
            turned[0] += math.remainder(yaw - last, 2.0 * math.pi)
            last = yaw
            return (math.degrees(turned[0]) >= MIN_TURN_DEG
                    or self.sim_time() > t0 + TURN_S)
        self.wait_until(turning, 600.0, f'{TURN_S:g} s of sim time turning')
        took = self.sim_time() - t0
        height = self.truth()[2]
        self.assertGreaterEqual(
            math.degrees(turned[0]), MIN_TURN_DEG,
            f'the heading turned {math.degrees(turned[0]):+.1f}° in {took:.1f} s of sim '
            f'time at angular.z {YAW_RATE_RADPS:g} rad/s (at least +{MIN_TURN_DEG:g}° left)')
        self.assertGreater(height, 0.25, f'the torso is down at {height:.3f} m: it fell')
        self.publish(0.0, 0.0)


@launch_testing.post_shutdown_test()
class TestCmdVelTurnShutdown(unittest.TestCase):
    """After launch stops them, every process has exited cleanly."""

    def test_exit_codes(self, proc_info):
        """Exit code 0 for every launched process."""
        launch_testing.asserts.assertExitCodes(proc_info, allowable_exit_codes=[0])
