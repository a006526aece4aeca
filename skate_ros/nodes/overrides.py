"""sim_node's overrides of the robot configuration, checked as the file's values are (no rclpy)."""

from dataclasses import replace

from skate_ros.robot.config import number, PHYSICS_RATE_RANGE_HZ
from skate_ros.robot.description import Robot


def with_physics_rate(robot: Robot, rate_hz: float,
                      where: str = 'sim_node') -> Robot:
    """
    Return ``robot`` with the physics rate ``rate_hz`` [Hz]; 0 keeps the configuration's.

    :raises ConfigError: naming ``<where>.physics_rate_hz`` when the rate is outside the
        range the configuration file allows (``config.PHYSICS_RATE_RANGE_HZ``).
    """
    if rate_hz == 0:
        return robot
    rate = number({'physics_rate_hz': rate_hz}, 'physics_rate_hz', where,
                  *PHYSICS_RATE_RANGE_HZ)
    world = replace(robot.config.world, physics_rate_hz=rate)
    return replace(robot, config=replace(robot.config, world=world))
