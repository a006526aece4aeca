"""
A watcher, as a user adds one (``ros2 topic echo``, PlotJuggler, RViz): one process of its own.

Subscribes to /joint_states and /ground_truth/odom (reliable) and /imu/data (best effort,
as its publisher offers it), takes every message and counts it; on SIGINT it prints the
counts, one line, and exits 0. bench/bench_ros.py runs it beside the nodes for the whole
of a measurement. Run from the repository, ROS 2 sourced: ``python3 bench/ros_watcher.py``.
"""

import collections
import signal
import sys

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import qos_profile_sensor_data, QoSProfile

from nav_msgs.msg import Odometry  # noqa: I100
from sensor_msgs.msg import Imu, JointState

#: What it watches: topic, type, QoS.
WATCHED = (('/joint_states', JointState, QoSProfile(depth=10)),
           ('/imu/data', Imu, qos_profile_sensor_data),
           ('/ground_truth/odom', Odometry, QoSProfile(depth=10)))


class Watcher(Node):
    """Counts the messages of :data:`WATCHED`."""

    def __init__(self) -> None:
        """Subscribe to each watched topic."""
        super().__init__('bench_ros_watcher')
        self.counts = collections.Counter()
        for topic, msg_type, qos in WATCHED:
            self.create_subscription(msg_type, topic,
                                     lambda m, t=topic: self.counts.update((t,)), qos)


def main() -> None:
    """Watch until SIGINT, then print the counts."""
    rclpy.init()
    node = Watcher()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        print(' '.join(f'{t}={node.counts[t]}' for t, _, _ in WATCHED), flush=True)
        node.destroy_node()
        rclpy.try_shutdown()
    sys.exit(0)


if __name__ == '__main__':
    main()
