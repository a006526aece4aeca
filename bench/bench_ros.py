"""
Benchmark the ROS 2 nodes (needs ROS 2 Jazzy sourced): /joint_states rate, launch RTF.

1. sim_node alone at ``publish_rate_hz`` 500 with 1 kHz physics paced to the wall clock:
   the mean rate of /joint_states and the standard deviation of its period (wall time).
2. sim_node + gait_node + monitor_node with ``real_time_factor`` 0 (as fast as possible):
   the real-time factor reached (sim seconds on /clock per wall second), against
   ``skate run``'s in-process loop in the same run.

Run from the repository: ``python3 bench/bench_ros.py --seconds 10``.
"""

import argparse
import signal
import subprocess
import sys
import time

import numpy as np

try:
    import rclpy
    from rclpy.node import Node
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import JointState
except ImportError:  # pragma: no cover - depends on the machine
    sys.exit('bench_ros: ROS 2 Jazzy (rclpy) is not sourced here')

from skate_ros.runner import run_skating, RunOptions


def _start(module: str, *params: str) -> subprocess.Popen:
    args = [sys.executable, '-m', f'skate_ros.nodes.{module}', '--ros-args']
    for p in params:
        args += ['-p', p]
    return subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def _stop(procs) -> list:
    for p in procs:
        p.send_signal(signal.SIGINT)
    return [p.wait(timeout=20) for p in procs]


def joint_state_rate(node: Node, seconds: float) -> tuple:
    """Return (mean rate [Hz], period std [ms], samples) of /joint_states over ``seconds``."""
    stamps = []
    sub = node.create_subscription(JointState, 'joint_states',
                                   lambda m: stamps.append(time.perf_counter()), 50)
    end = time.perf_counter() + 3.0
    while time.perf_counter() < end:  # let it settle
        rclpy.spin_once(node, timeout_sec=0.1)
    stamps.clear()
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        rclpy.spin_once(node, timeout_sec=0.1)
    node.destroy_subscription(sub)
    periods = np.diff(stamps)
    return 1.0 / periods.mean(), periods.std() * 1e3, len(stamps)


def launch_rtf(node: Node, seconds: float) -> float:
    """Return sim seconds per wall second on /clock over ``seconds`` of wall time."""
    clock = []
    sub = node.create_subscription(
        Clock, '/clock', lambda m: clock.append(m.clock.sec + m.clock.nanosec * 1e-9), 10)
    end = time.perf_counter() + 3.0
    while time.perf_counter() < end or not clock:
        rclpy.spin_once(node, timeout_sec=0.1)
    t0, c0 = time.perf_counter(), clock[-1]
    while time.perf_counter() < t0 + seconds:
        rclpy.spin_once(node, timeout_sec=0.1)
    node.destroy_subscription(sub)
    return (clock[-1] - c0) / (time.perf_counter() - t0)


def main() -> None:
    """Run both measurements and print them."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--seconds', type=float, default=10.0)
    a = ap.parse_args()
    rclpy.init()
    node = Node('bench_ros')
    try:
        sim = _start('sim_node', 'publish_rate_hz:=500.0', 'physics_rate_hz:=1000.0',
                     'real_time_factor:=1.0')
        rate, std_ms, n = joint_state_rate(node, a.seconds)
        codes = _stop([sim])
        print(f'/joint_states at publish_rate_hz 500, 1 kHz physics, paced: mean {rate:.1f} Hz, '
              f'period std {std_ms:.3f} ms over {n} messages (exit {codes})', flush=True)
        procs = [_start('sim_node', 'real_time_factor:=0.0'),
                 _start('gait_node', 'use_sim_time:=true'),
                 _start('monitor_node', 'use_sim_time:=true')]
        rtf = launch_rtf(node, a.seconds)
        codes = _stop(procs)
        print(f'three nodes, real_time_factor 0: real-time factor {rtf:.2f} (exit {codes})',
              flush=True)
        summary, _ = run_skating(RunOptions(duration_s=a.seconds))
        print(f'skate run in-process: real-time factor {summary["real_time_factor"]:.2f}')
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
