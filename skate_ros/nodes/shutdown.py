"""
Which errors end a node's run as a Ctrl-C does, and which are crashes (plain Python, no rclpy).

A SIGINT's KeyboardInterrupt is raised wherever Python code runs. Inside rclpy's C++ code
(a message's conversion to or from Python, a publish on a context rclpy's own SIGINT handler
has just shut down) it comes out as a RuntimeError with one of the messages below. Only
those, and only once a SIGINT has come, count as the end of the run; any other error is a
crash, logged and reported with a non-zero exit code.
"""

from typing import Tuple

#: RuntimeError messages that rclpy raises when a SIGINT interrupts it (Jazzy, seen on a
#: real install): pybind11's cast error when the KeyboardInterrupt lands inside a message's
#: conversion; rcl's refusals once the context is shut down; rclpy's on a destroyed entity.
SHUTDOWN_MESSAGES: Tuple[str, ...] = (
    'Unable to convert call argument to Python object',
    'Unable to convert function return value to a Python type',
    'context is invalid',
    'rcl_shutdown() was called',
    'cannot use Destroyable because destruction was requested',
)


def is_shutdown_error(err: BaseException, interrupted: bool) -> bool:
    """
    Return True if ``err`` is the end of a run rather than a crash.

    :param err: what ended the spin.
    :param interrupted: whether a SIGINT has come.
    """
    if isinstance(err, KeyboardInterrupt):
        return True
    if not interrupted or not isinstance(err, RuntimeError):
        return False
    text = str(err)
    return any(m in text for m in SHUTDOWN_MESSAGES)
