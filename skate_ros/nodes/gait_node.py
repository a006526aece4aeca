"""
gait_node: the six-step D-shape gait on /joint_trajectory, its balance loop closed over ROS.

Subscribes /skate/sensor_sample (sim_node's sample in one message; with ``sensor_sample``
false, /imu/data, /joint_states, /left_foot/wrench, /right_foot/wrench and /odom instead,
as from another simulator or a robot), and /cmd_vel (its linear.x and angular.z are the
gait's speed and yaw-rate targets; skate_ros.drive.command checks them and times them out);
publishes /joint_trajectory and, when it changes, the step on /skate/gait_step; offers
``~/reset`` (std_srvs/Trigger: start again from standing). Its interface is
skate_ros.ros_io.interface.gait_node_interface; its logic skate_ros.nodes.gait_loop.GaitLoop
over skate_ros.gait.skating.DShapeGait, exactly as ``skate run`` uses it.

It runs on the sensor samples, as a robot's controller runs on its sensors' cycle: once
the sample stamped T is complete (its one message, or every topic with that stamp), it
computes a command (at most once per control period of sim time) and publishes it
stamped T; a sample that comes sooner is answered with the last command, restamped.
sim_node in lockstep waits for that answer before it steps on (skate_ros.ros_io.lockstep), so
over ROS the loop has the in-process run's timing.
"""

from array import array
from dataclasses import replace

from builtin_interfaces.msg import Duration
import numpy as np
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from skate_ros.drive.command import DriveCommand, DriveLimits
from skate_ros.nodes import conversions as cv
from skate_ros.nodes.foot_wrenches import subscribe_foot_forces
from skate_ros.nodes.gait_loop import (build_gait, GaitLoop, PACKED, PERIODS_AHEAD, retune,
                                       SOURCES)
from skate_ros.nodes.params import declare, load_robot_for, publisher, subscription
from skate_ros.nodes.sensor_sample import subscribe_sensor_sample
from skate_ros.nodes.spin import run
from skate_ros.robot.config import ConfigError
from skate_ros.robot.readouts import ImuSample, JointReadout
from skate_ros.ros_io.interface import (CMD_VEL, CONFIG_FILE, DRIVE_PARAMETERS,
                                        gait_node_interface, GAIT_STEP, IMU, JOINT_STATES, ODOM,
                                        TRAJECTORY)
from skate_ros.ros_io.sample import SensorSample
from std_msgs.msg import UInt8
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint


class GaitNode(Node):
    """Runs DShapeGait on each complete sensor sample, at most at the gait's control rate."""

    def __init__(self) -> None:
        """Declare parameters (the YAML's gait and balance sections), subscribe, publish."""
        super().__init__('gait_node')
        config_file = declare(self, [CONFIG_FILE])['config_file']
        robot = load_robot_for(self, config_file)
        try:
            defaults = build_gait(robot, {})
        except ConfigError as err:
            raise SystemExit(f'gait_node: {err}') from err
        interface = gait_node_interface(defaults.params, defaults.balance)
        values = declare(self, [p for p in interface.parameters if p is not CONFIG_FILE])
        try:
            gait = build_gait(robot, values)
        except ConfigError as err:
            raise SystemExit(f'gait_node: {err}') from err
        gait.enabled = bool(values['enabled'])
        self.robot = robot
        self.drive = DriveCommand(DriveLimits(values['max_speed_mps'],
                                              values['max_yaw_rate_radps'],
                                              values['cmd_vel_timeout_s']),
                                  idle_speed_mps=gait.params.target_speed_mps)
        packed = bool(values['sensor_sample'])
        self.loop = GaitLoop(gait, self.drive, PACKED if packed else SOURCES)
        self.last_stamp = 0.0
        self.imu = None
        self.joints = None
        self._joint_names = None
        self.speed = 0.0
        self.wrench = {}
        self.add_on_set_parameters_callback(self._on_set_parameters)
        if packed:
            subscribe_sensor_sample(self, robot, self._on_sensor_sample)
        else:
            subscription(self, IMU, self._on_imu)
            subscription(self, JOINT_STATES, self._on_joints)
            subscription(self, ODOM, self._on_odom)
            self.wrench = subscribe_foot_forces(self, self._on_sample)
        stamped = bool(values['cmd_vel_stamped'])
        cmd_vel = replace(CMD_VEL, msg_type='geometry_msgs/msg/TwistStamped') if stamped \
            else CMD_VEL
        subscription(self, cmd_vel, self._on_cmd_vel_stamped if stamped else self._on_cmd_vel,
                     warn_incompatible=True)
        self.pub_traj = publisher(self, TRAJECTORY)
        self.pub_step = publisher(self, GAIT_STEP)
        self.create_service(Trigger, interface.service('~/reset').name, self._on_reset)
        # One message of each, filled in place for every answer.
        self.msg = JointTrajectory(joint_names=list(robot.leg_joint_names))
        for k in range(PERIODS_AHEAD + 1):
            sec, nanosec = cv.stamp(k * gait.dt)
            self.msg.points.append(JointTrajectoryPoint(
                time_from_start=Duration(sec=sec, nanosec=nanosec)))
        self.step_msg = UInt8()
        self.step_sent = None

    def _on_set_parameters(self, params) -> SetParametersResult:
        values = {q.name: q.value for q in params}
        drive = {k: values.pop(k) for k in [p.name for p in DRIVE_PARAMETERS] if k in values}
        try:
            retune(self.loop.gait, values)
            if drive:
                lim = self.drive.limits._replace(**{
                    {'cmd_vel_timeout_s': 'timeout_s'}.get(k, k): float(v)
                    for k, v in drive.items() if k != 'cmd_vel_stamped'})
                DriveCommand(lim, 0.0)      # raises ValueError naming a bad limit
        except (ConfigError, ValueError) as err:
            return SetParametersResult(successful=False, reason=str(err))
        if drive:
            self.drive.limits = lim
        if 'gait.target_speed_mps' in values:
            self.drive.idle_speed = float(values['gait.target_speed_mps'])
        if 'enabled' in values:
            self.loop.gait.enabled = bool(values['enabled'])
        return SetParametersResult(successful=True)

    def _on_reset(self, request, response):
        self.loop.restart()             # the drive's command too
        self.step_sent = None
        response.success = True
        response.message = 'gait restarted: standing, phase clock, crouch, ramp and filters'
        return response

    def _on_sensor_sample(self, sample: SensorSample) -> None:
        self.imu, self.joints, self.speed = sample.imu, sample.joints, sample.odom[3]
        self.wrench = sample.foot_forces
        self._on_sample('sample', sample.stamp_s)

    def _on_imu(self, m) -> None:
        o, w, a = m.orientation, m.angular_velocity, m.linear_acceleration
        stamp = cv.seconds(m.header.stamp.sec, m.header.stamp.nanosec)
        self.imu = ImuSample(stamp_s=stamp, orientation=np.array((o.x, o.y, o.z, o.w)),
                             angular_velocity=np.array((w.x, w.y, w.z)),
                             linear_acceleration=np.array((a.x, a.y, a.z)),
                             accel_window_s=0.0)
        self._on_sample('imu', stamp)

    def _on_joints(self, m) -> None:
        if self._joint_names is None or m.name != list(self._joint_names):
            self._joint_names = tuple(m.name)    # one tuple while the names stay the same
        n = len(m.name)
        pos = np.frombuffer(m.position, dtype=float) if len(m.position) else np.zeros(n)
        vel = np.frombuffer(m.velocity, dtype=float) if len(m.velocity) else np.zeros(n)
        eff = np.frombuffer(m.effort, dtype=float) if len(m.effort) else np.zeros(n)
        self.joints = JointReadout(names=self._joint_names, positions=pos, velocities=vel,
                                   efforts=eff)
        self._on_sample('joints', cv.seconds(m.header.stamp.sec, m.header.stamp.nanosec))

    def _on_odom(self, m) -> None:
        self.speed = m.twist.twist.linear.x
        self._on_sample('odom', cv.seconds(m.header.stamp.sec, m.header.stamp.nanosec))

    def _on_cmd_vel(self, m) -> None:
        reason = self.drive.receive(m.linear.x, m.angular.z, self.last_stamp)
        if reason:
            self.get_logger().warn(reason, throttle_duration_sec=2.0)

    def _on_cmd_vel_stamped(self, m) -> None:
        self._on_cmd_vel(m.twist)

    def _on_sample(self, source: str, stamp_s: float) -> None:
        self.last_stamp = stamp_s
        what = self.loop.on_stamp(source, stamp_s)      # the drive's targets to the gait
        if what is None:
            return
        msg = self.msg
        if what:
            legs = dict(zip(self.joints.names, self.joints.positions.tolist()))
            # The torso's attitude as the controller estimates it (the IMU reports none).
            world = cv.foot_forces_world(self.loop.gait.kin, legs,
                                         self.loop.gait.attitude.quaternion, self.wrench)
            cmd = self.loop.compute(stamp_s, self.imu, self.joints,
                                    {s: float(f[2]) for s, f in world.items()}, self.speed)
            for point, (pos, vel, _) in zip(msg.points, self.loop.points):
                point.positions = array('d', pos)
                point.velocities = array('d', vel)
        # Sooner than a control period: the last command, restamped.
        msg.header.stamp.sec, msg.header.stamp.nanosec = cv.stamp(stamp_s)
        self.pub_traj.publish(msg)
        if what and cmd.phase.step != self.step_sent:
            self.step_sent = self.step_msg.data = cmd.phase.step
            self.pub_step.publish(self.step_msg)


def main(args=None) -> None:
    """Run gait_node until Ctrl-C."""
    run(GaitNode, args)


if __name__ == '__main__':
    main()
