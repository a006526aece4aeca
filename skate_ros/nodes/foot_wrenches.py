"""Subscribing to both skates' contact wrenches (/left_foot/wrench, /right_foot/wrench)."""

from typing import Callable, Dict, Optional

import numpy as np
from rclpy.node import Node

from skate_ros.nodes import conversions as cv
from skate_ros.nodes.params import subscription
from skate_ros.ros_io.interface import WRENCHES


def subscribe_foot_forces(
        node: Node,
        on_stamp: Optional[Callable[[str, float], None]] = None) -> Dict[str, np.ndarray]:
    """
    Subscribe ``node`` to both skates' wrenches; return the dict they keep up to date.

    The dict maps 'left' and 'right' to the latest contact force [N] in that skate's
    ``<side>_foot_link`` frame; a side is missing until its first message. ``on_stamp``,
    if given, is called with the side and the message's stamp [s] after each update.
    """
    latest: Dict[str, np.ndarray] = {}

    def keep(side: str, msg) -> None:
        f = msg.wrench.force
        latest[side] = np.array((f.x, f.y, f.z))
        if on_stamp is not None:
            on_stamp(side, cv.seconds(msg.header.stamp.sec, msg.header.stamp.nanosec))

    for topic in WRENCHES:
        side = topic.name.split('_', 1)[0]
        subscription(node, topic, lambda m, s=side: keep(s, m))
    return latest
