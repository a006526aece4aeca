"""
monitor_node: equation (17)'s terms live, on /skate/eq17, and their agreement on /diagnostics.

Subscribes /skate/sensor_sample (sim_node's sample in one message, the ground truth of
the torso and of the centre of mass in it; with ``sensor_sample`` false /joint_states,
/imu/data, /ground_truth/odom, /ground_truth/com, /left_foot/wrench and /right_foot/wrench
instead) and /skate/gait_step. The estimators are skate_ros.eq17.monitor.Eq17Monitor, exactly as
``skate run`` uses them, sampled at ``rate_hz`` of sim time on the samples' stamps (with
the standard topics, on /ground_truth/com's, which sim_node publishes after the sample's
other topics): no sim-time timer, whose wake-up on each /clock would cost the executor a
wait. The measured ÿ is the true centre of mass's. The torso's attitude is the IMU's where
it reports one, else (sim_node's raw IMU, its orientation covariance -1 as REP 145 says)
the ground truth's: the monitor observes the simulation, it is not the controller, so over
ROS the sensors-only estimate turns the foot wrenches by that attitude (``skate run``'s
monitor by the controller's estimate).
"""

from array import array
import math

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
import numpy as np
from rclpy.node import Node
from skate_ros.eq17.compare import SKIP_S
from skate_ros.eq17.monitor import Eq17Monitor, LABELS
from skate_ros.nodes import conversions as cv
from skate_ros.nodes.foot_wrenches import subscribe_foot_forces
from skate_ros.nodes.params import declare, load_robot_for, publisher, subscription
from skate_ros.nodes.sensor_sample import subscribe_sensor_sample
from skate_ros.nodes.spin import run
from skate_ros.robot.description import SIDES
from skate_ros.robot.readouts import quat_to_matrix
from skate_ros.ros_io.interface import (DIAGNOSTICS, EQ17, GAIT_STEP, IMU, JOINT_STATES,
                                        MONITOR_NODE, TRUTH, TRUTH_COM)
from skate_ros.ros_io.lockstep import PeriodGate
from skate_ros.ros_io.sample import SensorSample
from std_msgs.msg import Float64MultiArray, MultiArrayDimension

#: The span [s] of samples its /diagnostics compares (the first SKIP_S of it skipped): a
#: window, so that the report's cost does not grow with the run (Eq17Monitor.summary).
DIAGNOSTICS_WINDOW_S = 15.0


class MonitorNode(Node):
    """Samples the latest messages at ``rate_hz`` and publishes the equation-(17) terms."""

    def __init__(self) -> None:
        """Declare parameters and subscribe; sample on the ground truth's stamps."""
        super().__init__('monitor_node')
        p = declare(self, MONITOR_NODE.parameters)
        robot = load_robot_for(self, p['config_file'])
        self.robot = robot
        self.monitor = Eq17Monitor(robot, 1.0 / p['rate_hz'])
        self.step = 1
        self.legs = None
        self.wheels = None
        self.orientation = None
        self.imu_orientation = None     # the IMU's, if it reports one (REP 145)
        self.truth = None
        self.com_velocity = None
        if p['sensor_sample']:
            self.wrench = {}
            subscribe_sensor_sample(self, robot, self._on_sensor_sample)
        else:
            subscription(self, JOINT_STATES, self._on_joints)
            subscription(self, IMU, self._on_imu)
            subscription(self, TRUTH, self._on_truth)
            subscription(self, TRUTH_COM, self._on_com)
            self.wrench = subscribe_foot_forces(self)
        subscription(self, GAIT_STEP, self._on_step)
        self.pub_terms = publisher(self, EQ17)
        self.pub_diag = publisher(self, DIAGNOSTICS)
        # One /skate/eq17 message, filled in place: one dimension per entry, so that each
        # entry is named by its label.
        self.terms = Float64MultiArray()
        self.terms.layout.dim = [MultiArrayDimension(label=k, size=1, stride=1)
                                 for k in LABELS]
        self.gate = PeriodGate(1.0 / p['rate_hz'])
        self.create_timer(1.0, self._publish_diagnostics)

    def _on_sensor_sample(self, sample: SensorSample) -> None:
        joints = sample.joints
        self.legs = dict(zip(joints.names, joints.positions.tolist()))
        rates = dict(zip(joints.names, joints.velocities.tolist()))
        self._keep_wheels(rates)
        q = sample.imu.orientation
        self.orientation = q if np.all(np.isfinite(q)) else sample.truth_orientation
        self.wrench = sample.foot_forces
        self._keep_truth(sample.truth_orientation, sample.truth_velocity_body)
        self.com_velocity = sample.truth_com_velocity
        if self.gate.due(sample.stamp_s):
            self._tick()

    def _keep_wheels(self, rates) -> None:
        self.wheels = {s: (rates.get(f'{s}_front_wheel', 0.0), rates.get(f'{s}_rear_wheel', 0.0))
                       for s in SIDES}

    def _keep_truth(self, q: np.ndarray, v_body: np.ndarray) -> None:
        rot = quat_to_matrix(q)
        self.truth = (rot @ v_body, math.atan2(rot[1, 0], rot[0, 0]))

    def _on_joints(self, m) -> None:
        self.legs = dict(zip(m.name, m.position))
        self._keep_wheels(dict(zip(m.name, m.velocity)))

    def _on_imu(self, m) -> None:
        o = m.orientation
        self.imu_orientation = (np.array([o.x, o.y, o.z, o.w])
                                if m.orientation_covariance[0] >= 0.0 else None)

    def _on_truth(self, m) -> None:
        o, v = m.pose.pose.orientation, m.twist.twist.linear
        q = np.array([o.x, o.y, o.z, o.w])
        self.orientation = q if self.imu_orientation is None else self.imu_orientation
        self._keep_truth(q, np.array([v.x, v.y, v.z]))

    def _on_com(self, m) -> None:
        v = m.twist.twist.linear
        self.com_velocity = (v.x, v.y, v.z)
        if self.gate.due(cv.seconds(m.header.stamp.sec, m.header.stamp.nanosec)):
            self._tick()

    def _on_step(self, m) -> None:
        self.step = int(m.data)

    def _tick(self) -> None:
        if self.legs is None or self.orientation is None or self.truth is None or \
                self.com_velocity is None or len(self.wrench) < 2:
            return
        try:
            forces = cv.foot_forces_world(self.monitor.kin, self.legs, self.orientation,
                                          self.wrench)
            axes = self.monitor.skate_axes(self.legs, self.orientation)
        except KeyError as err:
            self.get_logger().error(f'/joint_states lacks joint {err}',
                                    throttle_duration_sec=5.0)
            return
        rot = quat_to_matrix(np.asarray(self.orientation, dtype=float))
        terms = self.monitor.estimate(self.step, forces, axes, self.wheels, self.com_velocity,
                                      self.truth[0], self.truth[1],
                                      sensed_heading=math.atan2(rot[1, 0], rot[0, 0]))
        self.terms.data = array('d', [terms[k] for k in LABELS])
        self.pub_terms.publish(self.terms)

    def _publish_diagnostics(self) -> None:
        s = self.monitor.summary(last_s=DIAGNOSTICS_WINDOW_S)
        status = DiagnosticStatus(name='skate_ros: eq17 monitor', hardware_id='model')
        status.level = DiagnosticStatus.OK
        status.message = ("models against the centre of mass's acceleration, per tick, over "
                          f'the last {DIAGNOSTICS_WINDOW_S - SKIP_S:g} s of samples')

        def fmt(v):
            return 'nan' if v is None else f'{v:.4g}'
        status.values = [KeyValue(key='samples', value=str(s['samples'])),
                         KeyValue(key='skipped_samples', value=str(self.gate.skipped))]
        for model in ('paper', 'consistent', 'sensed'):
            tick = s[model]['tick']
            status.values += [KeyValue(key=f'{model}_rmse_mps2', value=fmt(tick['rmse_mps2'])),
                              KeyValue(key=f'{model}_correlation',
                                       value=fmt(tick['correlation']))]
        arr = DiagnosticArray(status=[status])
        arr.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(arr)


def main(args=None) -> None:
    """Run monitor_node until Ctrl-C."""
    run(MonitorNode, args)


if __name__ == '__main__':
    main()
