"""Declaring a node's parameters, topics and services from ros_io.interface (rclpy, Jazzy)."""

import importlib
from typing import Any, Callable, Dict, Iterable

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.event_handler import PublisherEventCallbacks, SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, qos_profile_sensor_data, QoSProfile

from skate_ros.robot.config import ConfigError
from skate_ros.robot.description import load_robot, Robot
from skate_ros.ros_io.interface import Parameter, Topic

#: The QoS profiles of skate_ros.ros_io.interface.QOS.
QOS_PROFILES = {
    'reliable': QoSProfile(depth=10),
    'sensor_data': qos_profile_sensor_data,
    'tf': QoSProfile(depth=100),
    'latched': QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL),
}
_NO_PUB_EVENTS = PublisherEventCallbacks(use_default_callbacks=False)
_NO_SUB_EVENTS = SubscriptionEventCallbacks(use_default_callbacks=False)


def descriptor(p: Parameter) -> ParameterDescriptor:
    """
    Return the descriptor of ``p``: its meaning, read-only flag and range.

    Ints get an integer range, floats a float range. An open bound is not expressible in a
    descriptor; the node's own check refuses it when it applies a value.
    """
    d = ParameterDescriptor(description=p.description, read_only=p.read_only)
    if p.low is not None and p.high is not None:
        if isinstance(p.default, int) and not isinstance(p.default, bool):
            d.integer_range = [IntegerRange(from_value=int(p.low), to_value=int(p.high),
                                            step=1)]
        else:
            d.floating_point_range = [FloatingPointRange(
                from_value=float(p.low), to_value=float(p.high), step=0.0)]
    return d


def declare(node: Node, parameters: Iterable[Parameter]) -> Dict[str, Any]:
    """Declare each of ``parameters`` on ``node``; return the values in force, by name."""
    return {p.name: node.declare_parameter(p.name, p.default, descriptor(p)).value
            for p in parameters}


def message_class(msg_type: str) -> type:
    """Return the message or service class of ``'pkg/msg/Name'`` (or ``'pkg/srv/Name'``)."""
    package, kind, name = msg_type.split('/')
    return getattr(importlib.import_module(f'{package}.{kind}'), name)


def publisher(node: Node, topic: Topic):
    """
    Create ``node``'s publisher of ``topic`` with its type and QoS.

    Without rclpy's default event handlers (the incompatible-QoS and -type warnings): each
    is a waitable that every wait of the executor walks in Python, about 5 us apiece a wait
    with nine publishers, and a subscriber that asks for an incompatible QoS warns in its
    own node all the same.
    """
    return node.create_publisher(message_class(topic.msg_type), topic.name,
                                 QOS_PROFILES[topic.qos], event_callbacks=_NO_PUB_EVENTS)


def subscription(node: Node, topic: Topic, callback: Callable[[Any], None],
                 warn_incompatible: bool = False):
    """
    Subscribe ``node`` to ``topic`` with its type and QoS.

    ``warn_incompatible``: keep rclpy's default warning about a publisher that offers an
    incompatible QoS or type (an input a user may publish, /cmd_vel, /joint_trajectory);
    without it (the topics the nodes publish to each other) the subscription adds no
    waitables to the executor's every wait (see :func:`publisher`).
    """
    return node.create_subscription(
        message_class(topic.msg_type), topic.name, callback, QOS_PROFILES[topic.qos],
        event_callbacks=None if warn_incompatible else _NO_SUB_EVENTS)


def load_robot_for(node: Node, config_file: str) -> Robot:
    """Load the robot named by ``config_file``; a bad file ends the node with its reason."""
    try:
        return load_robot(config_file or None)
    except ConfigError as err:
        raise SystemExit(f'{node.get_name()}: {err}') from err
