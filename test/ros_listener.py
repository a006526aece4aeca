"""
A test-side ROS 2 listener shared by the launch tests (imported only where rclpy exists).

It subscribes to the topics a test names, with the QoS of their publishers, spins one
node on a thread of its own, keeps what arrives with its wall receipt time, and reads
sim_node's /diagnostics status.
"""

import statistics
import threading
import time

import rclpy
from rclpy.executors import SingleThreadedExecutor

SIM_DIAGNOSTICS = 'skate_ros: sim_node'


def stamp_rate_hz(messages):
    """
    Return the publish rate [Hz] of sim time from the messages' header stamps.

    The rate is one over the median spacing of the distinct stamps: a subscriber that falls
    behind on a loaded machine drops messages from its KEEP_LAST queue, which leaves gaps
    (that a count over the time span would turn into a lower rate) but does not change the
    spacing of the messages it did receive.
    """
    stamps = sorted({m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 for m in messages})
    gaps = [b - a for a, b in zip(stamps, stamps[1:])]
    return 1.0 / statistics.median(gaps) if gaps else float('nan')


class TopicListener:
    """Mixin for a unittest.TestCase: ``start_listening`` in setUpClass, ``stop`` after."""

    TIMEOUT_S = 60.0

    @classmethod
    def start_listening(cls, node_name, topics):
        """Start rclpy, subscribe to ``topics`` ({topic: (type, qos)}), spin on a thread."""
        rclpy.init()
        cls.node = rclpy.create_node(node_name)
        cls.lock = threading.Lock()
        cls.received = {topic: [] for topic in topics}     # (wall time, message)
        cls.counts = dict.fromkeys(topics, 0)
        cls.sim_diagnostics = None
        for topic, (kind, qos) in topics.items():
            cls.node.create_subscription(kind, topic,
                                         lambda m, t=topic: cls._on_message(t, m), qos)
        cls.executor = SingleThreadedExecutor()
        cls.executor.add_node(cls.node)
        cls.stop = threading.Event()
        cls.spinner = threading.Thread(target=cls._spin, daemon=True)
        cls.spinner.start()

    @classmethod
    def stop_listening(cls):
        """Stop spinning, destroy the node, shut rclpy down."""
        cls.stop.set()
        cls.spinner.join(timeout=10.0)
        cls.executor.shutdown()
        cls.node.destroy_node()
        rclpy.shutdown()

    @classmethod
    def _spin(cls):
        # spin_once in a loop, so that teardown stops the thread before it shuts down
        # the executor (shutting it down under a spinning thread races its wait set).
        while not cls.stop.is_set():
            cls.executor.spin_once(timeout_sec=0.05)

    @classmethod
    def _on_message(cls, topic, msg):
        with cls.lock:
            cls.counts[topic] += 1
            kept = cls.received[topic]
            kept.append((time.monotonic(), msg))
            if len(kept) > 4000:
                del kept[:2000]
            if topic == '/diagnostics':
                for status in msg.status:
                    if status.name == SIM_DIAGNOSTICS:
                        cls.sim_diagnostics = {kv.key: kv.value for kv in status.values}

    def latest(self, topic):
        """Return the last message received on ``topic``, or None."""
        with self.lock:
            kept = self.received[topic]
            return kept[-1][1] if kept else None

    def wait_until(self, predicate, timeout_s, what):
        """Poll ``predicate`` every 20 ms until it is true; fail naming ``what`` otherwise."""
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            value = predicate()
            if value:
                return value
            time.sleep(0.02)
        self.fail(f'timed out after {timeout_s:g} s waiting for {what}')

    def wait_for(self, topic, timeout_s=None):
        """Return the latest message on ``topic``, waiting for a first one."""
        return self.wait_until(lambda: self.latest(topic), timeout_s or self.TIMEOUT_S,
                               f'a message on {topic}')

    def received_in(self, topic, seconds):
        """Return the messages received on ``topic`` over the next ``seconds`` (wall)."""
        start = time.monotonic()
        time.sleep(seconds)
        with self.lock:
            return [m for t, m in self.received[topic] if t >= start]
