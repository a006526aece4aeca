"""Declaring ROS parameters with descriptions and ranges (rclpy, Jazzy)."""

from typing import Any, Dict, Optional, Tuple

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.node import Node

from skate_ros.config import ConfigError
from skate_ros.robot import load_robot, Robot


def descriptor(text: str, low: Optional[float] = None, high: Optional[float] = None,
               read_only: bool = False) -> ParameterDescriptor:
    """Return a descriptor with ``text``; ints get an integer range, floats a float range."""
    d = ParameterDescriptor(description=text, read_only=read_only)
    if low is not None and high is not None:
        if isinstance(low, int) and isinstance(high, int):
            d.integer_range = [IntegerRange(from_value=low, to_value=high, step=1)]
        else:
            d.floating_point_range = [FloatingPointRange(from_value=float(low),
                                                         to_value=float(high), step=0.0)]
    return d


def declare(node: Node, spec: Dict[str, Tuple[Any, ParameterDescriptor]]) -> Dict[str, Any]:
    """Declare every ``name: (default, descriptor)`` of ``spec``; return the values in force."""
    out = {}
    for name, (default, desc) in spec.items():
        out[name] = node.declare_parameter(name, default, desc).value
    return out


def range_spec(ranges: Dict[str, tuple], values: Dict[str, float],
               prefix: str) -> Dict[str, Tuple[Any, ParameterDescriptor]]:
    """
    Return a spec for a config section's fields: defaults from the YAML, ranges as checked.

    Open bounds are not expressible in a descriptor; the section's own check still refuses
    them when the node applies a value (see ``skate_ros.gait.params.with_changes``).
    """
    spec = {}
    for name, (low, high, _, _, text) in ranges.items():
        spec[f'{prefix}.{name}'] = (float(values[name]), descriptor(text, low, high))
    return spec


def config_file_parameter() -> Tuple[str, ParameterDescriptor]:
    """Return the spec of the read-only ``config_file`` parameter every node declares."""
    return ('', descriptor('robot configuration YAML ("" = the package\'s '
                           'config/skater.yaml)', read_only=True))


def load_robot_for(node: Node, config_file: str) -> Robot:
    """Load the robot named by ``config_file``; a bad file ends the node with its reason."""
    try:
        return load_robot(config_file or None)
    except ConfigError as err:
        raise SystemExit(f'{node.get_name()}: {err}') from err
