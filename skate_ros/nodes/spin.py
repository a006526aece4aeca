"""Running a node until Ctrl-C, the Jazzy way, with exit code 0."""

import signal
from typing import Callable, List, Optional

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node

_interrupted = []     # holds True once SIGINT has come


def _on_sigint(signum: int, frame) -> None:
    _interrupted.append(True)
    raise KeyboardInterrupt


def run(make_node: Callable[[], Node], args: Optional[List[str]] = None) -> None:
    """
    Create a node with ``make_node``, spin it until shutdown, and clean up.

    ``ros2 launch`` forwards Ctrl-C to each node, and a terminal sends it to the whole
    process group too, so a node may get two: once shutting down, further SIGINTs are
    ignored so that the clean-up completes and the node exits with code 0. A second one
    that lands inside the clean-up, before it is ignored, ends the clean-up early, still
    with code 0: the node was stopping anyway.

    The KeyboardInterrupt of a SIGINT is raised wherever Python code runs, rclpy's C++
    message conversion included, which turns it into a RuntimeError: so once SIGINT has
    come any error that ends the spin counts as the end of the run. rclpy chains to the
    Python handler installed here before rclpy.init.
    """
    signal.signal(signal.SIGINT, _on_sigint)
    try:
        _spin(make_node, args)
    except KeyboardInterrupt:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        rclpy.try_shutdown()


def _spin(make_node: Callable[[], Node], args: Optional[List[str]]) -> None:
    rclpy.init(args=args)
    node = None
    try:
        node = make_node()
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        # A callback caught by Ctrl-C mid-publish fails on the shut-down context, or the
        # KeyboardInterrupt inside a message's conversion comes out as a RuntimeError;
        # that is the end of the run, not an error. Anything else is.
        if rclpy.ok() and not _interrupted:
            raise
    finally:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
