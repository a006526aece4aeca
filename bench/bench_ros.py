"""
Benchmark the ROS 2 nodes as launched (needs ROS 2 Jazzy and this checkout built, sourced).

Every figure is the **minimum over ``--windows`` windows of ``--seconds``** (5 of 20 s) of
one launch of ``skate.launch.py`` as shipped (robot_state_publisher included), its
parameters file the package's with the row's changes, measured twice: with one watcher
process subscribed to /joint_states, /imu/data and /ground_truth/odom the whole time
(bench/ros_watcher.py, what ``ros2 topic echo`` or PlotJuggler adds), and without.

1. Real time: ``real_time_factor`` 1, /clock sim seconds per wall second in each window.
2. As fast as it can: ``real_time_factor`` 0, the same figure, over ``skate run``'s own
   real-time factor measured just before and just after that launch (a 20 s run each,
   their mean: the machine's speed drifts over a bench run); and the true torso's distance
   at the end of the launch against ``skate run``'s at the same sim time.
3. /joint_states at ``state_publish_rate_hz`` 500 with 1 kHz physics, paced
   (``real_time_factor`` 1): its mean rate and the standard deviation of its period (wall
   time) in each window. First the floor: the same figures of bench/ros_floor.py, a bare
   rclpy node publishing a JointState on a 2 ms wall timer, beside the same watcher.

Each goal is measured with the three nodes in three processes and in one
(``single_process:=true``); the launch's default is marked. The lockstep round trip (a
sample published to its answer in) and the lag sim_node gave up are sim_node's
/diagnostics at the end of each launch.

Run from the repository, this checkout built with colcon and its workspace sourced:
``python3 bench/bench_ros.py``. It prints the figures and writes them to the ``ros``
section of bench/RESULTS.md.
"""

import argparse
import filecmp
import os
from pathlib import Path
import signal
import subprocess
import sys
import tempfile
import threading
import time
from typing import Dict, List, Optional, Tuple, Union

import numpy as np
import yaml

try:
    from ament_index_python.packages import get_package_share_directory, PackageNotFoundError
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
from skate_ros.run.runner import run_skating, RunOptions  # noqa: E402

SETTLE_S = 5.0      # wall seconds after the first /clock before the first window opens
BASELINE_S = 20.0   # sim seconds of each skate run that times the in-process speed
WINDOWS = 5
SECONDS = 20.0
#: What the launch file is, and the nodes, installed: compared with this checkout's.
SHIPPED = ('launch/skate.launch.py', 'config/skate_ros.yaml')


def _installed_share() -> Path:
    """Return the installed skate_ros share folder; exit if it is not this checkout's."""
    try:
        share = Path(get_package_share_directory('skate_ros'))
    except PackageNotFoundError:
        sys.exit('bench_ros: skate_ros is not installed here: build this checkout with colcon '
                 'and source its install/setup.bash')
    found = sorted(share.parent.parent.glob('lib/python3*/site-packages/skate_ros'))
    if not found:
        sys.exit(f'bench_ros: no skate_ros Python package beside {share}')
    installed = found[0]
    differ = [f for f in SHIPPED if not filecmp.cmp(share / f, ROOT / f, shallow=False)]
    for path in sorted((ROOT / 'skate_ros').rglob('*.py')):
        other = installed / path.relative_to(ROOT / 'skate_ros')
        if not other.is_file() or not filecmp.cmp(path, other, shallow=False):
            differ.append(str(path.relative_to(ROOT)))
    if differ:
        sys.exit(f'bench_ros: the installed skate_ros ({share}) is not this checkout '
                 f'({len(differ)} files differ, e.g. {differ[0]}): build it again')
    return share


def _stop(proc: subprocess.Popen, timeout_s: float = 30.0):
    """SIGINT ``proc`` (its own PID, not its group) and wait; return its exit code."""
    proc.send_signal(signal.SIGINT)
    try:
        return proc.wait(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
        return 'killed'


class Launch:
    """``ros2 launch skate_ros skate.launch.py`` with sim_node's parameters changed."""

    def __init__(self, share: Path, sim: Dict[str, object],
                 single_process: Optional[bool]) -> None:
        """
        Write the parameters file (the package's, ``sim`` changed) and launch.

        ``single_process`` None: sim_node alone (its installed executable), no controller.
        """
        params = yaml.safe_load((share / 'config' / 'skate_ros.yaml').read_text())
        params['sim_node']['ros__parameters'].update(sim)
        with tempfile.NamedTemporaryFile('w', suffix='.yaml', delete=False) as f:
            yaml.safe_dump(params, f)
        self.params_file = f.name
        self.log = tempfile.TemporaryFile('w+')
        sim_node = share.parent.parent / 'lib' / 'skate_ros' / 'sim_node'
        command = ([str(sim_node), '--ros-args', '--params-file', f.name]
                   if single_process is None else
                   ['ros2', 'launch', 'skate_ros', 'skate.launch.py', f'params_file:={f.name}',
                    f'single_process:={str(single_process).lower()}'])
        self.proc = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=self.log,
                                     stderr=subprocess.STDOUT)

    def stop(self, failed: bool = False) -> str:
        """
        Stop the launch; return its exit code and any line of its log that says error.

        ``failed``: the measurement failed; print the end of the launch's log.
        """
        code = _stop(self.proc)
        self.log.seek(0)
        lines = self.log.readlines()
        if failed:
            print(''.join(lines[-40:]), file=sys.stderr, flush=True)
        errors = [line.strip() for line in lines if 'rror' in line or 'Traceback' in line]
        os.unlink(self.params_file)
        return f'exit {code}' + (f'; {errors[0]}' if errors else '')


def _bench_script(name: str, stdout) -> subprocess.Popen:
    """Start bench/``name`` in a process of its own (stdin and stderr closed)."""
    return subprocess.Popen([sys.executable, str(ROOT / 'bench' / name)],
                            stdin=subprocess.DEVNULL, stdout=stdout,
                            stderr=subprocess.DEVNULL, text=True)


class Floor:
    """bench/ros_floor.py in a process of its own: a bare 500 Hz /joint_states publisher."""

    def __init__(self) -> None:
        """Start it."""
        self.proc = _bench_script('ros_floor.py', subprocess.DEVNULL)

    def stop(self, failed: bool = False) -> str:
        """Stop it; return its exit code."""
        return f'exit {_stop(self.proc)}'


class Watcher:
    """bench/ros_watcher.py in a process of its own."""

    def __init__(self) -> None:
        """Start it."""
        self.proc = _bench_script('ros_watcher.py', subprocess.PIPE)

    def stop(self) -> str:
        """Stop it; return what it counted."""
        _stop(self.proc)
        return self.proc.stdout.read().strip()


class Probe(Node):
    """
    Listens on /diagnostics, and on /clock, /joint_states or /ground_truth/odom when asked.

    The probe is a Python process too, so it listens to /clock and the ground truth only
    at a window's ends (the first message after subscribing, with its wall time of
    arrival), and to /joint_states only while it measures their rate.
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

    def first(self, clock: bool = True, truth: bool = False, joints: bool = False,
              timeout_s: float = 60.0) -> tuple:
        """Return the first /clock and ground truth sample heard from now on, then quiet."""
        with self.lock:
            n_clock, n_truth, n_joints = len(self.clock), len(self.truth), len(self.joints)
        self.listen(clock=clock, truth=truth, joints=joints)
        end = time.perf_counter() + timeout_s
        while True:
            with self.lock:
                got_clock = self.clock[n_clock] if len(self.clock) > n_clock else None
                got_truth = self.truth[n_truth] if len(self.truth) > n_truth else None
                got_joints = len(self.joints) > n_joints
            if (got_clock or not clock) and (got_truth or not truth) and (got_joints
                                                                          or not joints):
                break
            if time.perf_counter() > end:
                self.quiet()
                raise RuntimeError('no /clock or ground truth: did the nodes start?')
            time.sleep(0.005)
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
            self.joints.append((time.perf_counter(),
                                m.header.stamp.sec + m.header.stamp.nanosec * 1e-9))

    def _on_truth(self, m) -> None:
        p = m.pose.pose.position
        with self.lock:
            self.truth.append((m.header.stamp.sec + m.header.stamp.nanosec * 1e-9, p.x, p.z))

    def _on_diag(self, m) -> None:
        for s in m.status:
            if s.name == 'skate_ros: sim_node':
                with self.lock:
                    self.diag = {kv.key: kv.value for kv in s.values}


def rtf_windows(probe: Probe, windows: int, seconds: float) -> List[float]:
    """Return /clock sim seconds per wall second in each of ``windows`` back-to-back windows."""
    marks = [probe.first()[0]]
    for _ in range(windows):
        time.sleep(seconds)
        marks.append(probe.first()[0])
    return [(s1 - s0) / (w1 - w0) for (w0, s0), (w1, s1) in zip(marks, marks[1:])]


def rate_windows(probe: Probe, windows: int,
                 seconds: float) -> List[Tuple[float, float, int]]:
    """
    Return (mean rate [Hz], period sigma [ms], messages missed) of /joint_states per window.

    The rate and sigma are of the arrivals' wall times at the probe; missed counts the
    sample instants (stamps 2 ms apart) of which no message arrived.
    """
    out = []
    for _ in range(windows):
        with probe.lock:
            probe.joints = []
        probe.listen(joints=True)
        time.sleep(seconds)
        probe.quiet()
        with probe.lock:
            arrivals = np.array(probe.joints)
        periods = np.diff(arrivals[:, 0])
        stamps = np.diff(arrivals[:, 1])
        missed = int(np.sum(np.round(stamps / np.median(stamps)) - 1))
        out.append((1.0 / periods.mean(), periods.std() * 1e3, missed))
    return out


def measure(probe: Probe, share: Path, sim: Dict[str, object], layout: Union[bool, None, str],
            watched: bool, a: argparse.Namespace, rates: bool = False) -> dict:
    """
    Launch, wait for /clock and settle, measure the windows, stop; return the figures.

    ``layout``: ``single_process`` of :class:`Launch` (None: sim_node alone), or
    ``'floor'``: bench/ros_floor.py in place of the launch (its /joint_states rate only).
    """
    probe.clear()
    watcher = Watcher() if watched else None
    floor = layout == 'floor'
    launch = Floor() if floor else Launch(share, sim, layout)
    f, failed = {'diag': {}}, True
    try:
        probe.first(clock=not floor, joints=floor, timeout_s=120.0)
        time.sleep(SETTLE_S)
        if rates:
            f['rates'] = rate_windows(probe, a.windows, a.seconds)
        else:
            f['rtf'] = rtf_windows(probe, a.windows, a.seconds)
        if not floor:
            _, end = probe.first(clock=False, truth=True)
            f['end_sim_s'], f['end_x_m'], f['end_z_m'] = end
            time.sleep(1.5)     # the next /diagnostics
            with probe.lock:
                f['diag'] = dict(probe.diag)
        failed = False
    finally:
        f['exit'] = launch.stop(failed)
        f['watcher'] = watcher.stop() if watcher else ''
    return f


def own_speed() -> float:
    """Return ``skate run``'s real-time factor over BASELINE_S of sim time, in-process."""
    return float(run_skating(RunOptions(duration_s=BASELINE_S))[0]['real_time_factor'])


def _where(single: bool) -> str:
    return 'one process' if single else 'three processes'


def _diag_text(f: dict) -> str:
    d = f['diag']
    return (f"round trip median {d.get('lockstep_round_trip_median_ms', '?')} ms, p90 "
            f"{d.get('lockstep_round_trip_p90_ms', '?')} ms, "
            f"{d.get('lockstep_timeouts', '?')} timeouts, "
            f"{d.get('real_time_given_up_s', '?')} s given up")


def scheduling() -> str:
    """Say how loaded the machine was (load averages, as uptime gives them)."""
    one, five, fifteen = os.getloadavg()
    return f'load average {one:.2f}, {five:.2f}, {fifteen:.2f}'


def launch_default() -> bool:
    """Return the launch file's default for single_process (read from the checkout's file)."""
    text = (ROOT / 'launch' / 'skate.launch.py').read_text()
    head = text.split("DeclareLaunchArgument('single_process', default_value='", 1)[1]
    return head.startswith('true')


def main() -> None:
    """Run the measurements, print them and record them in bench/RESULTS.md."""
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--seconds', type=float, default=SECONDS, help='window [s wall] (20)')
    ap.add_argument('--windows', type=int, default=WINDOWS, help='windows per figure (5)')
    ap.add_argument('--only', choices=('rtf1', 'rtf0', 'hz500'), action='append',
                    help='measure only these figures (repeatable; then nothing is recorded)')
    ap.add_argument('--processes', choices=('both', 'default'), default='both',
                    help='the launch in three and one process(es), or the default only')
    ap.add_argument('--no-record', action='store_true', help='do not write RESULTS.md')
    a = ap.parse_args()
    share = _installed_share()
    default_single = launch_default()
    load = [scheduling()]
    print(f'bench_ros: {load[0]}; {a.windows} windows of {a.seconds:g} s; the launch default: '
          f'{_where(default_single)}', flush=True)
    only = set(a.only or ('rtf1', 'rtf0', 'hz500'))
    layouts = [default_single] + ([not default_single] if a.processes == 'both' else [])
    rclpy.init()
    probe = Probe()
    rows, fast = [], {}
    try:
        for rtf, key in ((1.0, 'rtf1'), (0.0, 'rtf0')):
            if key not in only:
                continue
            for single in layouts:
                for watched in (True, False):
                    before = own_speed() if rtf == 0.0 else None
                    f = measure(probe, share, {'real_time_factor': rtf}, single, watched, a)
                    if before is not None:
                        f['own'] = (before, own_speed())
                    worst = min(f['rtf'])
                    who = 'with the watcher' if watched else 'no watcher'
                    mark = ' (the default)' if single == default_single else ''
                    print(f'{_where(single)}{mark}, real_time_factor {rtf:g}, {who}: minimum '
                          f'{worst:.3f} sim s per wall s, windows '
                          f'{", ".join(f"{v:.3f}" for v in f["rtf"])}; {_diag_text(f)}; '
                          f'x {f["end_x_m"]:.2f} m at {f["end_sim_s"]:.1f} s of sim time; '
                          f'{f["exit"]}{"; watcher " + f["watcher"] if watched else ""}',
                          flush=True)
                    if rtf == 0.0:
                        fast[(single, watched)] = f
                    rows.append({'what': f'{_where(single)}{mark}, real_time_factor {rtf:g}, '
                                         f'{who}: /clock sim s per wall s, minimum of '
                                         f'{a.windows} windows of {a.seconds:g} s',
                                 'measured': f'{worst:.3f} (windows '
                                             f'{", ".join(f"{v:.3f}" for v in f["rtf"])}; '
                                             f'{_diag_text(f)})',
                                 'goal': '>= 1.0' if rtf else '-', 'f': f, 'rtf': rtf,
                                 'single': single, 'watched': watched})
        load.append(scheduling())
        if fast:
            until = max(f['end_sim_s'] for f in fast.values())
            summary, record = run_skating(RunOptions(duration_s=until + 0.1))
            own = summary['real_time_factor']
            t, x = record.array('time_s'), record.array('x_m')
            print(f'skate run in-process over {until:.1f} s of sim time: real-time factor '
                  f'{own:.2f}', flush=True)
            rows.append({'what': "skate run in-process over the longest launch's sim time "
                                 '(for its distance): real-time factor',
                         'measured': f'{own:.2f}', 'goal': '-'})
            for (single, watched), f in fast.items():
                worst = min(f['rtf'])
                pair = f['own']
                base = 0.5 * (pair[0] + pair[1])
                theirs = float(np.interp(f['end_sim_s'], t, x))
                off = (f['end_x_m'] - theirs) / theirs
                who = 'with the watcher' if watched else 'no watcher'
                mark = ' (the default)' if single == default_single else ''
                print(f'{_where(single)}{mark}, {who}: {worst:.3f} / {base:.2f} (skate run '
                      f'{pair[0]:.2f} before, {pair[1]:.2f} after) = {worst / base:.3f} of the '
                      f'in-process speed; {f["end_x_m"]:.2f} m in {f["end_sim_s"]:.1f} s of sim '
                      f"time against skate run's {theirs:.2f} m ({100 * off:+.2f} %)",
                      flush=True)
                rows.append({'what': f'{_where(single)}{mark}, real_time_factor 0, {who}: '
                                     "its minimum over skate run's real-time factor just "
                                     f'before and after it ({BASELINE_S:g} s runs, their mean)',
                             'measured': f'{worst / base:.3f} ({worst:.3f} / {base:.2f}; '
                                         f'{pair[0]:.2f} before, {pair[1]:.2f} after)',
                             'goal': '>= 0.5'})
                rows.append({'what': f"{_where(single)}{mark}, {who}: the true torso's x at "
                                     f'{f["end_sim_s"]:.1f} s of sim time against '
                                     "skate run's",
                             'measured': f'{f["end_x_m"]:.2f} m vs {theirs:.2f} m '
                                         f'({100 * off:+.2f} %)',
                             'goal': 'within 1 %'})
        if 'hz500' in only:
            for layout, watched in [('floor', True), ('floor', False), (None, True),
                                    (None, False)] + [
                    (single, watched) for single in layouts for watched in (True, False)]:
                floor = layout == 'floor'
                f = measure(probe, share, {'real_time_factor': 1.0,
                                           'state_publish_rate_hz': 500.0,
                                           'physics_rate_hz': 1000.0},
                            layout, watched, a, rates=True)
                low = min(r for r, _, _ in f['rates'])
                sigma = max(s for _, s, _ in f['rates'])
                who = 'with the watcher' if watched else 'no watcher'
                mark = ' (the default)' if layout == default_single else ''
                if floor:
                    what = ('a bare rclpy publisher (bench/ros_floor.py: no physics, no '
                            'controller; the floor)')
                elif layout is None:
                    what = 'sim_node alone'
                else:
                    what = f'the launch ({_where(layout)}{mark}, in lockstep)'
                text = ', '.join(f'{r:.1f} Hz {s:.2f} ms {m} missed' for r, s, m in f['rates'])
                head = ('/joint_states at 500 Hz' if floor else
                        '/joint_states at state_publish_rate_hz 500, 1 kHz physics, paced')
                print(f'{head}, {what}, {who}: lowest {low:.1f} Hz, largest sigma '
                      f'{sigma:.3f} ms (windows {text}); '
                      f'{"" if floor else _diag_text(f) + "; "}{f["exit"]}',
                      flush=True)
                rows.append({'what': f'{head}, {what}, {who}: the lowest rate and the '
                                     f'largest period sigma of {a.windows} windows of '
                                     f'{a.seconds:g} s',
                             'measured': f'{low:.1f} Hz, sigma {sigma:.2f} ms (windows {text})',
                             'goal': '-' if floor else '500 Hz +- 2 %, sigma < 0.5 ms'})
        load.append(scheduling())
    finally:
        probe.close()
        rclpy.try_shutdown()
    print(f'bench_ros: {"; ".join(load)} (start; after goals 1-2; end)', flush=True)
    if not a.no_record and not a.only:
        command = 'python3 bench/bench_ros.py' + (
            f' --seconds {a.seconds:g}' if a.seconds != SECONDS else '') + (
            f' --windows {a.windows}' if a.windows != WINDOWS else '') + (
            f' --processes {a.processes}' if a.processes != 'both' else '')
        table = [{k: r[k] for k in ('what', 'measured', 'goal')} for r in rows]
        path = results.record('ros', table, command, note=(
            'Needs ROS 2 Jazzy sourced (Cyclone DDS on loopback) and this checkout built with '
            'colcon. Each launch is skate.launch.py as shipped (robot_state_publisher '
            "included), its parameters file the package's with the row's changes; the "
            'watcher is bench/ros_watcher.py (/joint_states, /imu/data, /ground_truth/odom). '
            'Round trip: sim_node publishing a sample to its answer arriving; given up: the '
            'wall time sim_node could not make up (both its /diagnostics at the end). On a '
            f'machine shared with other jobs: {"; ".join(load)} (start; after goals 1-2; '
            'end).'))
        print(f'recorded in {path}')


if __name__ == '__main__':
    main()
