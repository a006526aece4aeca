"""
The floor of a paced topic's jitter: a bare rclpy node publishing /joint_states at 500 Hz.

No physics, no controller: one ``SingleThreadedExecutor``, one wall timer of 2 ms, one
``sensor_msgs/JointState`` of sim_node's 16 joints stamped and published on each tick. What
bench/bench_ros.py measures of it (the period's sigma at the probe, beside the same watcher)
is what rclpy and the machine give any Python publisher here, the bound under sim_node's own
figure. Stopped by SIGINT. Run from the repository, ROS 2 sourced:
``python3 bench/ros_floor.py``.
"""

from pathlib import Path
import sys

from rclpy.node import Node
from rclpy.qos import QoSProfile
from sensor_msgs.msg import JointState

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from skate_ros.nodes.spin import run  # noqa: E402, I100

RATE_HZ = 500.0
JOINTS = 16


class Floor(Node):
    """Publishes a JointState of :data:`JOINTS` joints at :data:`RATE_HZ` on a wall timer."""

    def __init__(self) -> None:
        """Make the publisher and the timer."""
        super().__init__('bench_ros_floor')
        self.pub = self.create_publisher(JointState, '/joint_states', QoSProfile(depth=10))
        self.msg = JointState()
        self.msg.name = [f'joint_{i}' for i in range(JOINTS)]
        self.msg.position = [0.0] * JOINTS
        self.msg.velocity = [0.0] * JOINTS
        self.msg.effort = [0.0] * JOINTS
        self.create_timer(1.0 / RATE_HZ, self._tick)

    def _tick(self) -> None:
        self.msg.header.stamp = self.get_clock().now().to_msg()
        self.pub.publish(self.msg)


def main() -> None:
    """Publish until SIGINT (exit code 0), as the package's nodes do."""
    run(Floor)


if __name__ == '__main__':
    main()
