"""
sim_node: the pybullet world in its own process, with ROS 2 sensors, /clock and a command.

Publishes /joint_states, /odom (+ /tf odom→base_link), /ground_truth/odom, /imu/data,
/left_foot/wrench, /right_foot/wrench, /clock and /diagnostics; follows /joint_trajectory.
All physics lives in skate_ros.world; this file only moves numbers in and out.

In lockstep (parameter ``lockstep``, on by default) it waits, once a controller answers
each sample (gait_node does), for the trajectory stamped with its last sample before it
steps on; see skate_ros.lockstep.
"""

from dataclasses import replace
import time

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import TransformStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from rclpy.qos import qos_profile_sensor_data, QoSProfile
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState
from skate_ros.lockstep import Lockstep
from skate_ros.nodes import conversions as cv
from skate_ros.nodes.params import (config_file_parameter, declare, descriptor,
                                    load_robot_for)
from skate_ros.nodes.spin import run
from skate_ros.robot import SIDES
from skate_ros.trajectory import TrajectoryError, TrajectoryFollower, validate
from skate_ros.world import SkateWorld
from std_srvs.srv import SetBool, Trigger
from tf2_msgs.msg import TFMessage
from trajectory_msgs.msg import JointTrajectory


def _time(t: float) -> Time:
    sec, nanosec = cv.stamp(t)
    return Time(sec=sec, nanosec=nanosec)


class SimNode(Node):
    """Owns one SkateWorld and steps it on a wall-clock timer."""

    def __init__(self) -> None:
        """Declare parameters, load the robot, and start the publishers and the timer."""
        super().__init__('sim_node')
        p = declare(self, {
            'config_file': config_file_parameter(),
            'physics_rate_hz': (1000.0, descriptor("physics rate [Hz]; the YAML's if 0",
                                                   0.0, 20000.0, read_only=True)),
            'publish_rate_hz': (200.0, descriptor('sensor publish rate [Hz]', 1.0, 2000.0)),
            'real_time_factor': (1.0, descriptor('sim seconds per wall second; 0 = as fast '
                                                 'as possible', 0.0, 100.0)),
            'gui': (False, descriptor('open the pybullet GUI', read_only=True)),
            'publish_clock': (True, descriptor('publish sim time on /clock')),
            'step_count': (10, descriptor('physics steps that ~/step advances', 1, 100000)),
            'lockstep': (True, descriptor('wait for the answer to each sample of a controller '
                                          'that answers every one (gait_node)')),
            'lockstep_timeout_s': (0.25, descriptor('wall time [s] lockstep waits for an '
                                                    'answer before it steps on without one',
                                                    0.001, 10.0)),
        })
        robot = load_robot_for(self, p['config_file'])
        rate = p['physics_rate_hz']
        if rate > 0 and rate != robot.config.world.physics_rate_hz:
            self.get_logger().warn('physics_rate_hz overrides the YAML: '
                                   f'{p["physics_rate_hz"]:g} Hz')
            config = replace(robot.config, world=replace(robot.config.world,
                                                         physics_rate_hz=p['physics_rate_hz']))
            robot = replace(robot, config=config)
        self.world = SkateWorld(robot, gui=p['gui'])
        # Sim time keeps running across ~/reset (the world restarts at 0): /clock never
        # jumps back, which would confuse every node on use_sim_time and the TF buffers.
        self.time_offset = 0.0
        self.follower = TrajectoryFollower(self.world.joint_targets)
        self.paused = False
        self.rejected = 0
        self.last_error = ''
        self.lockstep = Lockstep(p['lockstep'], p['lockstep_timeout_s'],
                                 tolerance_s=0.5 * self.world.dt)
        reliable = QoSProfile(depth=10)
        self.pub_joints = self.create_publisher(JointState, 'joint_states', reliable)
        self.pub_odom = self.create_publisher(Odometry, 'odom', reliable)
        self.pub_truth = self.create_publisher(Odometry, 'ground_truth/odom', reliable)
        self.pub_tf = self.create_publisher(TFMessage, '/tf', QoSProfile(depth=100))
        self.pub_imu = self.create_publisher(Imu, 'imu/data', qos_profile_sensor_data)
        self.pub_wrench = {s: self.create_publisher(WrenchStamped, f'{s}_foot/wrench', reliable)
                           for s in SIDES}
        self.pub_clock = self.create_publisher(Clock, '/clock', reliable)
        self.pub_diag = self.create_publisher(DiagnosticArray, '/diagnostics', reliable)
        self.create_subscription(JointTrajectory, 'joint_trajectory', self._on_trajectory,
                                 reliable)
        self.create_service(Trigger, '~/reset', self._on_reset)
        self.create_service(SetBool, '~/pause', self._on_pause)
        self.create_service(Trigger, '~/step', self._on_step)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self.timer = None
        self.wake = None
        self._make_timer(p['publish_rate_hz'], p['real_time_factor'])
        self.create_timer(1.0, self._publish_diagnostics)

    # -- parameters and timer -----------------------------------------------------------
    def _make_timer(self, publish_rate_hz: float, rtf: float) -> None:
        if self.timer is not None:
            self.destroy_timer(self.timer)
        ratio = self.world.robot.config.world.physics_rate_hz / publish_rate_hz
        self.steps_per_tick = max(1, int(round(ratio)))
        period = self.steps_per_tick * self.world.dt / rtf if rtf > 0 else 0.0
        self.timer = self.create_timer(period, self._tick)
        # As fast as possible (rtf 0) the timer fires at once, again and again: while
        # lockstep waits it is cancelled instead, and the answer (or this wake-up, after
        # the lockstep timeout) restarts it.
        self.wake_on_answer = rtf <= 0
        if self.wake is None:
            self._make_wake_timer()

    def _make_wake_timer(self) -> None:
        if self.wake is not None:
            self.destroy_timer(self.wake)
        self.wake = self.create_timer(self.lockstep.timeout_s, self._on_wake)
        self.wake.cancel()

    def _on_set_parameters(self, params) -> SetParametersResult:
        values = {q.name: q.value for q in params}
        rate = values.get('publish_rate_hz', self.get_parameter('publish_rate_hz').value)
        rtf = values.get('real_time_factor', self.get_parameter('real_time_factor').value)
        physics = self.world.robot.config.world.physics_rate_hz
        if 'publish_rate_hz' in values and rate > physics:
            return SetParametersResult(successful=False, reason=(
                f'publish_rate_hz {rate:g} exceeds the physics rate {physics:g} Hz'))
        if 'publish_rate_hz' in values or 'real_time_factor' in values:
            self._make_timer(rate, rtf)
        if 'lockstep' in values:
            self.lockstep.enabled = bool(values['lockstep'])
            self.lockstep.disengage()
        if 'lockstep_timeout_s' in values:
            self.lockstep.timeout_s = float(values['lockstep_timeout_s'])
            self._make_wake_timer()
        return SetParametersResult(successful=True)

    # -- commands -------------------------------------------------------------------------
    def _on_trajectory(self, msg: JointTrajectory) -> None:
        now = self.now()
        start = cv.seconds(msg.header.stamp.sec, msg.header.stamp.nanosec) or now
        try:
            points = [(pt.positions, pt.velocities,
                       cv.seconds(pt.time_from_start.sec, pt.time_from_start.nanosec))
                      for pt in msg.points]
            plan = validate(msg.joint_names, points, self.world.robot.leg_joint_names, start)
        except TrajectoryError as err:
            self.rejected += 1
            self.last_error = str(err)
            self.get_logger().error(f'/joint_trajectory refused: {err}; keeping the last '
                                    'good command', throttle_duration_sec=1.0)
            return
        self.follower.replace(plan, now)
        if self.lockstep.answer(start) and not self.paused:
            self._step_and_publish()
            self._restart_timer()

    def now(self) -> float:
        """Return the simulation time [s] (monotonic across resets)."""
        return self.time_offset + self.world.time_s

    def _on_reset(self, request, response):
        self.time_offset += self.world.time_s
        self.world.reset()
        self.follower = TrajectoryFollower(self.world.joint_targets)
        self.lockstep.disengage()
        response.success, response.message = True, 'world reset to the standing pose'
        return response

    def _on_pause(self, request, response):
        self.paused = bool(request.data)
        response.success = True
        response.message = 'paused' if self.paused else 'running'
        return response

    def _on_step(self, request, response):
        if not self.paused:
            response.success, response.message = False, 'pause first (~/pause true)'
            return response
        n = int(self.get_parameter('step_count').value)
        self._advance(n)
        self._publish()
        response.success, response.message = True, f'stepped {n} physics steps'
        return response

    # -- stepping and publishing ----------------------------------------------------------
    def _advance(self, steps: int) -> None:
        pos, vel = self.follower.sample(self.now())
        self.world.set_joint_targets(pos, vel)
        self.world.step(steps)

    def _tick(self) -> None:
        if self.paused:
            self._publish()
            return
        if not self.lockstep.may_step(time.monotonic()):
            if self.wake_on_answer:
                self.timer.cancel()
                self.wake.reset()
            return
        self._step_and_publish()

    def _step_and_publish(self) -> None:
        self._advance(self.steps_per_tick)
        self._publish()

    def _on_wake(self) -> None:
        self._restart_timer()

    def _restart_timer(self) -> None:
        self.wake.cancel()
        if self.timer.is_canceled():
            self.timer.reset()

    def _publish(self) -> None:
        w = self.world
        now = self.now()
        stamp = _time(now)
        if self.get_parameter('publish_clock').value:
            self.pub_clock.publish(Clock(clock=stamp))
        js = w.joint_state()
        msg = JointState()
        msg.header.stamp = stamp
        msg.name = list(js.names)
        msg.position, msg.velocity, msg.effort = (js.positions.tolist(),
                                                  js.velocities.tolist(), js.efforts.tolist())
        self.pub_joints.publish(msg)
        self._publish_odometry(stamp)
        imu = w.imu()
        m = Imu()
        m.header.stamp, m.header.frame_id = stamp, 'imu_link'
        (m.orientation.x, m.orientation.y, m.orientation.z,
         m.orientation.w) = imu.orientation.tolist()
        m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z = \
            imu.angular_velocity.tolist()
        m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z = \
            imu.linear_acceleration.tolist()
        m.orientation_covariance = cv.diagonal(cv.IMU_ORIENTATION_VARIANCE)
        m.angular_velocity_covariance = cv.diagonal(cv.IMU_GYRO_VARIANCE)
        m.linear_acceleration_covariance = cv.diagonal(cv.IMU_ACCEL_VARIANCE)
        self.pub_imu.publish(m)
        for side, foot in w.foot_states().items():
            force, torque = cv.wrench_in_foot(foot)
            ws = WrenchStamped()
            ws.header.stamp, ws.header.frame_id = stamp, f'{side}_foot_link'
            ws.wrench.force.x, ws.wrench.force.y, ws.wrench.force.z = force.tolist()
            ws.wrench.torque.x, ws.wrench.torque.y, ws.wrench.torque.z = torque.tolist()
            self.pub_wrench[side].publish(ws)
        self.lockstep.published(now, time.monotonic())

    def _publish_odometry(self, stamp: Time) -> None:
        odom = self.world.odometry()
        msg = Odometry()
        msg.header.stamp, msg.header.frame_id, msg.child_frame_id = stamp, 'odom', 'base_link'
        msg.pose.pose.position.x, msg.pose.pose.position.y = odom.x, odom.y
        q = cv.yaw_quaternion(odom.yaw)
        o = msg.pose.pose.orientation
        o.x, o.y, o.z, o.w = q
        msg.twist.twist.linear.x, msg.twist.twist.angular.z = odom.speed, odom.yaw_rate
        msg.pose.covariance = cv.diagonal(cv.ODOM_POSE_VARIANCE)
        msg.twist.covariance = cv.diagonal(cv.ODOM_TWIST_VARIANCE)
        self.pub_odom.publish(msg)
        tf = TransformStamped()
        tf.header.stamp, tf.header.frame_id, tf.child_frame_id = stamp, 'odom', 'base_link'
        tf.transform.translation.x, tf.transform.translation.y = odom.x, odom.y
        r = tf.transform.rotation
        r.x, r.y, r.z, r.w = q
        self.pub_tf.publish(TFMessage(transforms=[tf]))
        t = self.world.torso_state()
        truth = Odometry()
        truth.header.stamp, truth.header.frame_id = stamp, 'odom'
        truth.child_frame_id = 'base_link'
        pp, po = truth.pose.pose.position, truth.pose.pose.orientation
        pp.x, pp.y, pp.z = t.position.tolist()
        po.x, po.y, po.z, po.w = t.orientation.tolist()
        tl, ta = truth.twist.twist.linear, truth.twist.twist.angular
        tl.x, tl.y, tl.z = t.linear_velocity_body.tolist()
        ta.x, ta.y, ta.z = t.angular_velocity_body.tolist()
        truth.pose.covariance = cv.diagonal(cv.TRUTH_VARIANCE)
        truth.twist.covariance = cv.diagonal(cv.TRUTH_VARIANCE)
        self.pub_truth.publish(truth)

    def _publish_diagnostics(self) -> None:
        status = DiagnosticStatus(name='skate_ros: sim_node', hardware_id='pybullet')
        status.level = DiagnosticStatus.WARN if self.rejected else DiagnosticStatus.OK
        status.message = (f'{self.rejected} trajectories refused' if self.rejected
                          else 'running')
        status.values = [KeyValue(key='sim_time_s', value=f'{self.now():.3f}'),
                         KeyValue(key='rejected_trajectories', value=str(self.rejected)),
                         KeyValue(key='last_error', value=self.last_error),
                         KeyValue(key='paused', value=str(self.paused)),
                         KeyValue(key='lockstep_engaged', value=str(self.lockstep.engaged)),
                         KeyValue(key='lockstep_timeouts', value=str(self.lockstep.timeouts))]
        arr = DiagnosticArray(status=[status])
        arr.header.stamp = _time(self.now())
        self.pub_diag.publish(arr)

    def destroy_node(self) -> None:
        """Close the world, then the node."""
        self.world.close()
        super().destroy_node()


def main(args=None) -> None:
    """Run sim_node until Ctrl-C."""
    run(SimNode, args)


if __name__ == '__main__':
    main()
