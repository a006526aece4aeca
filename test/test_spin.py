"""
How a node's run ends (skate_ros.nodes.spin): a Ctrl-C gives exit code 0, a crash does not.

The classification is plain Python and tested here without ROS; the nodes' ``run`` is
tested under a real rclpy (skipped where it is not installed) in child processes that
interrupt themselves with SIGINT and then either stop quietly or crash.
"""

import os
from pathlib import Path
import subprocess
import sys
import textwrap

import pytest

from skate_ros.nodes.shutdown import is_shutdown_error, SHUTDOWN_MESSAGES

ROOT = Path(__file__).resolve().parent.parent
#: The RuntimeError rclpy raised at a SIGINT inside a message's conversion (seen on Jazzy).
PYBIND_CAST = ('Unable to convert call argument to Python object (#define '
               'PYBIND11_DETAILED_ERROR_MESSAGES or compile in debug mode for details)')


def test_a_keyboard_interrupt_always_ends_the_run_quietly():
    assert is_shutdown_error(KeyboardInterrupt(), interrupted=False)
    assert is_shutdown_error(KeyboardInterrupt(), interrupted=True)


def test_rclpy_shutdown_errors_count_only_after_a_sigint():
    for text in (PYBIND_CAST, "Failed to publish: publisher's context is invalid, at rcl"):
        assert is_shutdown_error(RuntimeError(text), interrupted=True), text
        assert not is_shutdown_error(RuntimeError(text), interrupted=False), text
    assert all(isinstance(m, str) and m for m in SHUTDOWN_MESSAGES)


def test_other_errors_are_crashes_even_after_a_sigint():
    for err in (ValueError('boom'), RuntimeError('a real bug'), KeyError('x'),
                ZeroDivisionError(), TypeError(PYBIND_CAST)):
        assert not is_shutdown_error(err, interrupted=True), repr(err)


NODE = """
import os, signal, sys, time
from rclpy.node import Node
from skate_ros.nodes.spin import run


class Probe(Node):
    def __init__(self):
        super().__init__('spin_probe')
        self.ticks = 0
        self.create_timer(0.01, self.tick)

    def tick(self):
        self.ticks += 1
        if self.ticks < 5:
            return
        try:
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(2.0)
        except KeyboardInterrupt:
            {on_interrupt}
        raise SystemExit('the SIGINT did not interrupt the probe')


run(Probe)
"""


def _run_probe(tmp_path: Path, on_interrupt: str,
               node: str = NODE) -> subprocess.CompletedProcess:
    pytest.importorskip('rclpy', reason='ROS 2 Jazzy (rclpy) is not installed here; '
                        'this test runs under colcon test')
    script = tmp_path / 'probe.py'
    script.write_text(textwrap.dedent(node).replace('{on_interrupt}', on_interrupt))
    env = dict(os.environ)
    env['PYTHONPATH'] = os.pathsep.join([str(ROOT), env.get('PYTHONPATH', '')])
    env.setdefault('ROS_DOMAIN_ID', '77')
    return subprocess.run([sys.executable, str(script)], env=env, capture_output=True,
                          text=True, timeout=60, stdin=subprocess.DEVNULL, check=False)


def test_run_exits_0_on_a_sigint(tmp_path):
    proc = _run_probe(tmp_path, 'raise')
    assert proc.returncode == 0, proc.stderr


def test_run_exits_0_on_rclpy_s_runtime_error_of_a_sigint(tmp_path):
    proc = _run_probe(tmp_path, f'raise RuntimeError({PYBIND_CAST!r})')
    assert proc.returncode == 0, proc.stderr


def test_run_reports_a_crash_after_a_sigint_with_a_non_zero_exit_code(tmp_path):
    proc = _run_probe(tmp_path, "raise ValueError('crashed while stopping')")
    assert proc.returncode == 1, proc.stderr
    assert 'ValueError: crashed while stopping' in proc.stderr


def test_run_reports_a_runtime_error_before_any_sigint_as_a_crash(tmp_path):
    crash = NODE.replace('if self.ticks < 5:', 'if self.ticks == 5:\n'
                         f'            raise RuntimeError({PYBIND_CAST!r})\n'
                         '        if self.ticks < 5:')
    proc = _run_probe(tmp_path, 'raise', crash)
    assert proc.returncode == 1, proc.stderr
    assert 'RuntimeError' in proc.stderr


def test_rclpy_s_signal_thread_is_stopped_before_the_nodes_are_destroyed(tmp_path):
    # rclpy's SIGINT handler wakes a thread that triggers the executors' guard conditions
    # unlocked: still to run when the executor is shut down, it triggers a freed one (a
    # SIGSEGV at shutdown, once in a CI run). By the time a node is destroyed, after the
    # executor's shutdown, rclpy's handlers must be uninstalled (its thread joined).
    init = "        super().__init__('spin_probe')"
    probe = NODE.replace(init, init + """
        import rclpy.signals
        self.signals = rclpy.signals""").replace('\n\nrun(Probe)', """

    def destroy_node(self):
        print('handlers at destroy:', self.signals.get_current_signal_handlers_options(),
              file=sys.stderr)
        super().destroy_node()


run(Probe)""")
    proc = _run_probe(tmp_path, 'raise', probe)
    assert proc.returncode == 0, proc.stderr
    assert 'handlers at destroy: SignalHandlerOptions.NO' in proc.stderr, proc.stderr
