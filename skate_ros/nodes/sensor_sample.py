"""Subscribing to /skate/sensor_sample: each good sample handed on, a bad one refused by name."""

from typing import Callable

import numpy as np
from rclpy.node import Node

from skate_ros.nodes.params import subscription
from skate_ros.robot.description import Robot
from skate_ros.ros_io.interface import SENSOR_SAMPLE
from skate_ros.ros_io.sample import SampleError, SampleLayout, SensorSample


def subscribe_sensor_sample(node: Node, robot: Robot,
                            on_sample: Callable[[SensorSample], None]) -> SampleLayout:
    """
    Subscribe ``node`` to /skate/sensor_sample laid out for ``robot``; return the layout.

    Each message is checked against the layout (its label and size) and unpacked; a good
    one goes to ``on_sample``, a bad one (another robot's or version's layout, a stamp
    that is not finite) is logged with the reason, throttled, and dropped: the node runs on.
    """
    layout = SampleLayout(robot.leg_joint_names + robot.wheel_joint_names)

    def take(m) -> None:
        try:
            layout.check([(d.label, d.size) for d in m.layout.dim], len(m.data))
            sample = layout.unpack(np.frombuffer(m.data, dtype=np.float64))
        except SampleError as err:
            node.get_logger().error(f'/skate/sensor_sample refused: {err}',
                                    throttle_duration_sec=1.0)
            return
        on_sample(sample)

    subscription(node, SENSOR_SAMPLE, take)
    return layout
