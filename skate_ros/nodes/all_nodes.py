"""
sim_node, gait_node and monitor_node in one process, spun by one executor.

rclpy has no intra-process transport: the messages still go through the middleware, but
no process switch is needed between the nodes. ``python3 -m skate_ros.nodes.all_nodes
--ros-args -p use_sim_time:=true -p sim_node:use_sim_time:=false`` runs them so (sim_node
makes /clock and runs on the wall clock); bench/bench_ros.py measures what it buys.
"""

from skate_ros.nodes.gait_node import GaitNode
from skate_ros.nodes.monitor_node import MonitorNode
from skate_ros.nodes.sim_node import SimNode
from skate_ros.nodes.spin import run_all


def main(args=None) -> None:
    """Run the three nodes in one executor until Ctrl-C."""
    run_all([SimNode, GaitNode, MonitorNode], args)


if __name__ == '__main__':
    main()
