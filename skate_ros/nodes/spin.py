"""Running nodes until Ctrl-C, the Jazzy way: exit code 0 on a SIGINT, non-zero on a crash."""

import signal
import sys
import traceback
from typing import Callable, List, Optional, Sequence

import rclpy
from rclpy.executors import (Executor, ExternalShutdownException, MultiThreadedExecutor,
                             SingleThreadedExecutor)
from rclpy.node import Node
from rclpy.signals import uninstall_signal_handlers

from skate_ros.nodes.shutdown import is_shutdown_error

_interrupted = []     # holds True once SIGINT has come


def _on_sigint(signum: int, frame) -> None:
    _interrupted.append(True)
    raise KeyboardInterrupt


def run(make_node: Callable[[], Node], args: Optional[List[str]] = None) -> None:
    """Create a node with ``make_node``, spin it until shutdown, and clean up (see run_all)."""
    run_all([make_node], args)


def run_all(makers: Sequence[Callable[[], Node]], args: Optional[List[str]] = None,
            threads: int = 1) -> None:
    """
    Create one node per maker, spin them in one executor until shutdown, and clean up.

    ``threads`` 1: a SingleThreadedExecutor; more: a MultiThreadedExecutor of that many
    threads (each node's callbacks stay in its default, mutually exclusive, group).

    ``ros2 launch`` forwards Ctrl-C to each node, and a terminal sends it to the whole
    process group too, so a node may get two: once shutting down, further SIGINTs are
    ignored so that the clean-up completes and the process exits with code 0. A second one
    that lands inside the clean-up, before it is ignored, ends the clean-up early, still
    with code 0: the node was stopping anyway.

    What ends the spin decides the exit code: a SIGINT (its KeyboardInterrupt, or the
    RuntimeError rclpy's C++ code makes of it, see skate_ros.nodes.shutdown) or an external
    shutdown gives 0; any other error is logged with its traceback and gives 1, SIGINT or
    not. rclpy chains to the Python handler installed here before rclpy.init.
    """
    signal.signal(signal.SIGINT, _on_sigint)
    try:
        code = _spin(makers, args, threads)
    except KeyboardInterrupt:
        code = 0
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    rclpy.try_shutdown()
    if code:
        sys.exit(code)


def _spin(makers: Sequence[Callable[[], Node]], args: Optional[List[str]],
          threads: int = 1) -> int:
    rclpy.init(args=args)
    nodes: List[Node] = []
    executor: Executor = (SingleThreadedExecutor() if threads <= 1
                          else MultiThreadedExecutor(num_threads=threads))
    code = 0
    try:
        for make in makers:
            nodes.append(make())
            executor.add_node(nodes[-1])
        while rclpy.ok():
            executor.spin_once()
    except ExternalShutdownException:
        pass
    except SystemExit as err:       # a node refusing its configuration: its message, code 1
        if err.code is not None and not isinstance(err.code, int):
            print(err.code, file=sys.stderr, flush=True)
        code = _exit_code(err)
    except BaseException as err:    # sorted here: the end of a Ctrl-C, or a crash
        if not is_shutdown_error(err, bool(_interrupted)):
            name = nodes[-1].get_name() if nodes else 'skate_ros'
            print(f'[{name}] crashed: ' + ''.join(traceback.format_exception(err)),
                  file=sys.stderr, flush=True)
            code = 1
    finally:
        # rclpy's SIGINT handler wakes a thread of its own that triggers the executors'
        # guard conditions without a lock; shut down while it is still to run, it
        # triggers a freed one (a sim_node died of SIGSEGV 19 ms after a Ctrl-C, in a
        # thread other than Python's). Uninstalling the handlers joins that thread first.
        uninstall_signal_handlers()
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        executor.shutdown(timeout_sec=0.0)
        for node in reversed(nodes):
            node.destroy_node()
        rclpy.try_shutdown()
    return code


def _exit_code(err: SystemExit) -> int:
    """Return the exit code a SystemExit asks for (1 for a message, as Python gives)."""
    if err.code is None:
        return 0
    return err.code if isinstance(err.code, int) else 1
