"""Skip a launch-test module where ROS 2 Jazzy is missing: call before any ROS import."""

import pytest

#: The ROS 2 Python packages a launch test needs.
MODULES = ('rclpy', 'launch_testing', 'launch_ros')


def require_ros() -> None:
    """Skip the calling test module, naming what is missing, without ROS 2 Jazzy."""
    for module in MODULES:
        pytest.importorskip(module, reason=f'ROS 2 Jazzy ({module}) is not installed here; '
                                           'this test runs under colcon test')
