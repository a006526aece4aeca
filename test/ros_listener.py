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
#: What rclpy itself gives every node: /rosout and /parameter_events out, /clock in on sim
#: time, and the parameter and type-description services.
IMPLICIT_PUBLISHED = {'/rosout', '/parameter_events'}
IMPLICIT_SUBSCRIBED = {'/parameter_events', '/clock'}
IMPLICIT_SERVICES = ('describe_parameters', 'get_parameter_types', 'get_parameters',
                     'list_parameters', 'set_parameters', 'set_parameters_atomically',
                     'get_type_description')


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


def interface_mismatches(node, interface, timeout_s=30.0):
    """
    Return how a running node's graph differs from its skate_ros.ros_io.interface description.

    The publishers, subscriptions and services the ROS graph shows for the node named
    ``interface.name`` (waiting up to ``timeout_s`` for discovery) against the interface's
    names and types, rclpy's own entities (:data:`IMPLICIT_PUBLISHED`, ...
    :data:`IMPLICIT_SERVICES`) aside. An empty list: they agree.
    """
    def expected(topics):
        return {(t.resolved, t.msg_type) for t in topics}

    def seen(names_and_types, implicit):
        return {(n, t) for n, types in names_and_types for t in types if n not in implicit}

    def services(name):
        return {(f'/{name}/{s.name[2:]}' if s.name.startswith('~/') else s.name, s.srv_type)
                for s in interface.services}

    ours = f'/{interface.name}/'
    implicit_services = {ours + s for s in IMPLICIT_SERVICES}
    end = time.monotonic() + timeout_s
    while True:
        problems = []
        graph = {
            'publishes': (seen(node.get_publisher_names_and_types_by_node(
                interface.name, '/'), IMPLICIT_PUBLISHED), expected(interface.publishes)),
            'subscribes': (seen(node.get_subscriber_names_and_types_by_node(
                interface.name, '/'), IMPLICIT_SUBSCRIBED), expected(interface.subscribes)),
            'offers': (seen(node.get_service_names_and_types_by_node(
                interface.name, '/'), implicit_services), services(interface.name)),
        }
        for what, (actual, described) in graph.items():
            if actual - described:
                problems.append(f'{interface.name} {what} {sorted(actual - described)}, '
                                'which its interface does not list')
            if described - actual:
                problems.append(f'{interface.name} does not show {sorted(described - actual)}, '
                                f'which its interface says it {what}')
        if not problems or time.monotonic() > end:
            return problems
        time.sleep(0.5)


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

    def sim_time(self, wait=False):
        """Return the latest /clock time [s] (None before one, unless ``wait``: wait for it)."""
        clock = self.wait_for('/clock') if wait else self.latest('/clock')
        return None if clock is None else clock.clock.sec + clock.clock.nanosec * 1e-9

    def call_service(self, client, request, timeout_s):
        """Call ``client`` (waiting up to TIMEOUT_S for its service) and return the response."""
        self.assertTrue(client.wait_for_service(timeout_sec=self.TIMEOUT_S),
                        f'service {client.srv_name} never appeared')
        future = client.call_async(request)
        self.wait_until(future.done, timeout_s, f'a response from {client.srv_name}')
        return future.result()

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
