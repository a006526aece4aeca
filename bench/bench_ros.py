"""
Benchmark the ROS 2 nodes (needs ROS 2 Jazzy sourced); wall-clock figures, not tests.

1. sim_node alone, ``publish_rate_hz`` 500 with 1 kHz physics, paced (real_time_factor 1):
   the mean rate of /joint_states and the standard deviation of its period (wall time).
2. sim_node + gait_node + monitor_node in lockstep, each in its process, at
   ``real_time_factor`` 1 and 0: /clock sim seconds per wall second over the window, the
   lockstep round trip (sim_node's /diagnostics: a sample published to its answer in),
   and how far the true torso went in sim time, against ``skate run`` over the same sim
   time.
3. The same three nodes in one process, one executor (skate_ros.nodes.all_nodes).

Run from the repository, ROS 2 sourced: ``python3 bench/bench_ros.py [--seconds 30]``.
It prints the figures and writes them to the ``ros`` section of bench/RESULTS.md.
"""

import argparse
import os
from pathlib import Path
import signal
import subprocess
import sys
import threading
import time

import numpy as np

try:
    from diagnostic_msgs.msg import DiagnosticArray
    from nav_msgs.msg import Odometry
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.qos import QoSProfile
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import JointState
except ImportError:  # pragma: no cover - depends on the machine
    sys.exit('bench_ros: ROS 2 Jazzy (rclpy) is not sourced here')

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / 'bench'))

import results  # noqa: E402, I100
from skate_ros.runner import run_skating, RunOptions  # noqa: E402

SETTLE_S = 3.0      # wall seconds after the first /clock before a window opens


def _start(module: str, *params: str) -> subprocess.Popen:
    """Start ``skate_ros.nodes.<module>`` with ``-p`` parameters, from this checkout."""
    env = dict(os.environ)
    env['PYTHONPATH'] = os.pathsep.join([str(ROOT), env.get('PYTHONPATH', '')])
    args = [sys.executable, '-m', f'skate_ros.nodes.{module}', '--ros-args']
    for p in params:
        args += ['-p', p]
    return subprocess.Popen(args, env=env, stdin=subprocess.DEVNULL,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


def _stop(procs) -> list:
    """SIGINT each process, wait; return the exit codes."""
    for p in procs:
        p.send_signal(signal.SIGINT)
    codes = []
    for p in procs:
        try:
            codes.append(p.wait(timeout=30))
        except subprocess.TimeoutExpired:
            p.kill()
            codes.append('killed')
    return codes


class Probe(Node):
    """
    Listens on /diagnostics, and on /clock, /joint_states or /ground_truth/odom when asked.

    The probe is a Python process too: subscribed to /clock, /joint_states and the ground
    truth all the time it woke up three times a sample and took CPU from the loop it
    measured. So it listens to /clock and the ground truth only at a window's ends (the
    first message after subscribing, with its wall time of arrival), and to /joint_states
    only while it measures their rate.
    """

    def __init__(self) -> None:
        """Subscribe to /diagnostics; spin on a thread of its own."""
        super().__init__('bench_ros_probe')
        self.lock = threading.Lock()
        self.qos = QoSProfile(depth=50)
        self.subs = []
        self.clear()
        self.create_subscription(DiagnosticArray, '/diagnostics', self._on_diag, self.qos)
        self.executor_ = SingleThreadedExecutor()
        self.executor_.add_node(self)
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._spin, daemon=True)
        self.thread.start()

    def clear(self) -> None:
        """Forget everything heard so far."""
        with self.lock:
            self.clock = []         # (wall, sim)
            self.joints = []        # wall
            self.truth = []         # (sim, x, z)
            self.diag = {}

    def listen(self, clock: bool = False, joints: bool = False, truth: bool = False) -> None:
        """Subscribe to the topics asked for, in place of those subscribed to before."""
        self.quiet()
        for on, msg_type, topic, callback in (
                (clock, Clock, '/clock', self._on_clock),
                (joints, JointState, '/joint_states', self._on_joints),
                (truth, Odometry, '/ground_truth/odom', self._on_truth)):
            if on:
                self.subs.append(self.create_subscription(msg_type, topic, callback,
                                                          self.qos))

    def quiet(self) -> None:
        """Stop listening to /clock, /joint_states and the ground truth."""
        for sub in self.subs:
            self.destroy_subscription(sub)
        self.subs = []

    def first(self, clock: bool = True, truth: bool = False,
              timeout_s: float = 60.0) -> tuple:
        """Return the first /clock and ground truth sample heard from now on, then quiet."""
        with self.lock:
            n_clock, n_truth = len(self.clock), len(self.truth)
        self.listen(clock=clock, truth=truth)
        end = time.perf_counter() + timeout_s
        while True:
            with self.lock:
                got_clock = self.clock[n_clock] if len(self.clock) > n_clock else None
                got_truth = self.truth[n_truth] if len(self.truth) > n_truth else None
            if (got_clock or not clock) and (got_truth or not truth):
                break
            if time.perf_counter() > end:
                self.quiet()
                raise RuntimeError('no /clock or ground truth: did the nodes start?')
            time.sleep(0.01)
        self.quiet()
        return got_clock, got_truth

    def _spin(self) -> None:
        while not self.stop.is_set():
            self.executor_.spin_once(timeout_sec=0.05)

    def close(self) -> None:
        """Stop spinning and destroy the node."""
        self.stop.set()
        self.thread.join(timeout=5)
        self.executor_.shutdown()
        self.destroy_node()

    def _on_clock(self, m) -> None:
        with self.lock:
            self.clock.append((time.perf_counter(), m.clock.sec + m.clock.nanosec * 1e-9))

    def _on_joints(self, m) -> None:
        with self.lock:
            self.joints.append(time.perf_counter())

    def _on_truth(self, m) -> None:
        p = m.pose.pose.position
        with self.lock:
            self.truth.append((m.header.stamp.sec + m.header.stamp.nanosec * 1e-9, p.x, p.z))

    def _on_diag(self, m) -> None:
        for s in m.status:
            if s.name == 'skate_ros: sim_node':
                with self.lock:
                    self.diag = {kv.key: kv.value for kv in s.values}


def joint_state_rate(probe: Probe, seconds: float) -> tuple:
    """Return (mean rate [Hz], period std [ms], messages) of /joint_states over ``seconds``."""
    probe.first()
    time.sleep(SETTLE_S)
    probe.listen(joints=True)
    time.sleep(seconds)
    probe.quiet()
    with probe.lock:
        stamps = list(probe.joints)
    periods = np.diff(stamps)
    return 1.0 / periods.mean(), periods.std() * 1e3, len(stamps)


def loop_figures(probe: Probe, seconds: float) -> dict:
    """
    Return the real-time factor, round trip and distance over a ``seconds`` window.

    The real-time factor is the /clock advance between the window's ends over the wall
    time between their arrivals; the distance is the true torso's from its first sample
    after the start to the window's end, in that much sim time.
    """
    _, start = probe.first(truth=True)
    time.sleep(SETTLE_S)
    (w0, s0), _ = probe.first()
    time.sleep(seconds)
    (w1, s1), end = probe.first(truth=True)
    time.sleep(1.5)     # the next /diagnostics, of the window's end
    with probe.lock:
        diag = dict(probe.diag)
    return {
        'rtf': (s1 - s0) / (w1 - w0),
        'sim_s': end[0] - start[0],
        'distance_m': end[1] - start[1],
        'torso_end_m': end[2],
        'round_trip_ms': (diag.get('lockstep_round_trip_median_ms', 'nan'),
                          diag.get('lockstep_round_trip_p90_ms', 'nan')),
        'timeouts': diag.get('lockstep_timeouts', '?'),
        'engaged': diag.get('lockstep_engaged', '?'),
    }


def run_loop(probe: Probe, seconds: float, rtf: float, one_process: bool) -> dict:
    """Start the three nodes (rtf, lockstep), measure a window, stop them."""
    probe.clear()
    rtf_p = f'real_time_factor:={rtf:.1f}'
    if one_process:
        procs = [_start('all_nodes', 'use_sim_time:=true', 'sim_node:use_sim_time:=false',
                        f'sim_node:{rtf_p}')]
    else:
        procs = [_start('sim_node', rtf_p),
                 _start('gait_node', 'use_sim_time:=true'),
                 _start('monitor_node', 'use_sim_time:=true')]
    try:
        figures = loop_figures(probe, seconds)
    finally:
        figures['exit'] = _stop(procs)
    return figures


def scheduling() -> str:
    """
    Say how loaded the machine was and what share this process's autogroup gets.

    On Linux with autogroups, nice only orders the processes of one session: the jobs of
    other sessions, niced or not, take an equal share per session.
    """
    said = f'load average {os.getloadavg()[0]:.1f} at the start'
    try:
        with open('/proc/self/autogroup', encoding='ascii') as f:
            group = f.read().split()
        said += f'; the autogroup of this session at nice {group[-1]}'
    except (OSError, IndexError):
        pass
    return said


def main() -> None:
    """Run the measurements, print them and record them in bench/RESULTS.md."""
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--seconds', type=float, default=30.0, help='window [s wall] (30)')
    ap.add_argument('--no-record', action='store_true', help='do not write RESULTS.md')
    a = ap.parse_args()
    load = scheduling()
    rclpy.init()
    probe = Probe()
    rows = []
    try:
        sim = _start('sim_node', 'publish_rate_hz:=500.0', 'physics_rate_hz:=1000.0',
                     'real_time_factor:=1.0', 'lockstep:=false')
        try:
            rate, std_ms, n = joint_state_rate(probe, a.seconds)
        finally:
            codes = _stop([sim])
        print(f'/joint_states at publish_rate_hz 500, 1 kHz physics, paced: {rate:.1f} Hz, '
              f'period sigma {std_ms:.3f} ms over {n} messages (exit {codes})', flush=True)
        rows.append({'what': '/joint_states at 500 Hz, 1 kHz physics, paced (sim_node alone)',
                     'measured': f'{rate:.1f} Hz, period sigma {std_ms:.2f} ms',
                     'goal': '500 Hz +- 2 %, sigma < 0.5 ms'})
        loops = {}
        for one in (False, True):
            for rtf in (1.0, 0.0):
                f = run_loop(probe, a.seconds, rtf, one)
                where = 'one process, one executor' if one else 'three processes'
                loops[(one, rtf)] = f
                rt = f['round_trip_ms']
                print(f'{where}, real_time_factor {rtf:g}: {f["rtf"]:.3f} sim s per wall s; '
                      f'lockstep round trip median {rt[0]} ms, p90 {rt[1]} ms, '
                      f'{f["timeouts"]} timeouts; {f["distance_m"]:.2f} m in '
                      f'{f["sim_s"]:.1f} s of sim time, torso height at the end '
                      f'{f["torso_end_m"]:.3f} m '
                      f'(exit {f["exit"]})', flush=True)
                goal = '>= 0.95' if rtf else '>= 1.5'
                rows.append({'what': f'{where}, real_time_factor {rtf:g}, lockstep: /clock '
                                     f'sim s per wall s over {a.seconds:g} s',
                             'measured': f'{f["rtf"]:.3f} (round trip median {rt[0]} ms, '
                                         f'p90 {rt[1]} ms; {f["timeouts"]} timeouts)',
                             'goal': goal})
        fast = loops[(False, 0.0)]
        summary, _ = run_skating(RunOptions(duration_s=fast['sim_s']))
        print(f'skate run in-process over {fast["sim_s"]:.1f} s: {summary["distance_m"]:.2f} m, '
              f'real-time factor {summary["real_time_factor"]:.2f}', flush=True)
        rows.append({'what': f'distance in the first {fast["sim_s"]:.1f} s of sim time: three '
                             'processes at real_time_factor 0 vs skate run',
                     'measured': f'{fast["distance_m"]:.2f} m vs {summary["distance_m"]:.2f} m',
                     'goal': 'as far'})
        rows.append({'what': 'skate run in-process: real-time factor',
                     'measured': f'{summary["real_time_factor"]:.2f}', 'goal': '-'})
    finally:
        probe.close()
        rclpy.try_shutdown()
    if not a.no_record:
        command = 'python3 bench/bench_ros.py' + (
            f' --seconds {a.seconds:g}' if a.seconds != 30.0 else '')
        path = results.record('ros', rows, command, note=(
            'Needs ROS 2 Jazzy sourced (Cyclone DDS on loopback). Round trip: sim_node '
            'publishing a sample to its answer arriving (its /diagnostics). One run per '
            f'row, on a machine shared with other jobs ({load}).'))
        print(f'recorded in {path}')


if __name__ == '__main__':
    main()
