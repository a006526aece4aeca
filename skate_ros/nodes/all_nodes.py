"""
sim_node, gait_node and monitor_node in one process, spun by one executor.

rclpy has no intra-process transport: the messages still go through the middleware, but
no process switch is needed between the nodes. ``ros2 launch skate_ros skate.launch.py
single_process:=true`` runs them so; by hand, ``ros2 run skate_ros all_nodes --ros-args -p
use_sim_time:=true -p sim_node:use_sim_time:=false`` (sim_node makes /clock and runs on
the wall clock). ``SKATE_ROS_THREADS`` > 1 spins them in a MultiThreadedExecutor of that
many threads instead of the SingleThreadedExecutor (each node's callbacks stay in its own
mutually exclusive group); bench/bench_ros.py measures what each buys.
"""

import os

from skate_ros.nodes.gait_node import GaitNode
from skate_ros.nodes.monitor_node import MonitorNode
from skate_ros.nodes.sim_node import SimNode
from skate_ros.nodes.spin import run_all


def main(args=None) -> None:
    """Run the three nodes in one executor until Ctrl-C."""
    run_all([SimNode, GaitNode, MonitorNode], args,
            threads=int(os.environ.get('SKATE_ROS_THREADS', '1') or 1))


if __name__ == '__main__':
    main()
