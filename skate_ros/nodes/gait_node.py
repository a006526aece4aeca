"""
gait_node: the six-step D-shape gait on /joint_trajectory, its balance loop closed over ROS.

Subscribes /imu/data, /joint_states, /left_foot/wrench, /right_foot/wrench and /odom;
publishes /joint_trajectory and the current step on /skate/gait_step. The gait itself is
skate_ros.gait.skating.DShapeGait, exactly as ``skate run`` uses it.

It runs on the sensor samples, as a robot's controller runs on its sensors' cycle: once
every topic has brought the same stamp T, it computes a command (at most once per control
period of sim time) and publishes it stamped T; a sample that comes sooner is answered
with the last command, restamped. sim_node in lockstep waits for that answer before it
steps on (skate_ros.lockstep), so over ROS the loop has the in-process run's timing.
"""

from dataclasses import fields

from builtin_interfaces.msg import Duration
from nav_msgs.msg import Odometry
import numpy as np
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from rclpy.qos import qos_profile_sensor_data, QoSProfile
from sensor_msgs.msg import Imu, JointState
from skate_ros.config import ConfigError
from skate_ros.gait.params import BALANCE_RANGES, GAIT_RANGES, with_changes
from skate_ros.gait.skating import DShapeGait
from skate_ros.lockstep import SampleSync
from skate_ros.nodes import conversions as cv
from skate_ros.nodes.foot_wrenches import subscribe_foot_forces
from skate_ros.nodes.params import (config_file_parameter, declare, descriptor,
                                    load_robot_for, range_spec)
from skate_ros.nodes.spin import run
from skate_ros.readouts import ImuSample, JointReadout
from skate_ros.robot import SIDES
from std_msgs.msg import UInt8
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

POINTS_AHEAD = 3


class GaitNode(Node):
    """Runs DShapeGait on each complete sensor sample, at most at the gait's control rate."""

    def __init__(self) -> None:
        """Declare parameters (the YAML's gait and balance sections), subscribe, publish."""
        super().__init__('gait_node')
        p = declare(self, {
            'config_file': config_file_parameter(),
            'enabled': (True, descriptor('skate (true) or hold the standing pose (false)')),
        })
        robot = load_robot_for(self, p['config_file'])
        try:
            self.gait = DShapeGait(robot)
        except ConfigError as err:
            raise SystemExit(f'gait_node: {err}') from err
        gp, bp = self.gait.params, self.gait.balance
        declare(self, range_spec(GAIT_RANGES, {f.name: getattr(gp, f.name) for f in fields(gp)},
                                 'gait'))
        declare(self, range_spec(BALANCE_RANGES,
                                 {f.name: getattr(bp, f.name) for f in fields(bp)}, 'balance'))
        given = {f'gait.{k}': v.value for k, v in self.get_parameters_by_prefix('gait').items()}
        given.update({f'balance.{k}': v.value
                      for k, v in self.get_parameters_by_prefix('balance').items()})
        given['enabled'] = p['enabled']
        try:
            self._apply(given)
        except (ConfigError, ValueError) as err:
            raise SystemExit(f'gait_node: {err}') from err
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self.robot = robot
        self.imu = None
        self.joints = None
        self.speed = 0.0
        self.start = None
        self.last_msg = None
        self.last_step = None
        self.sync = SampleSync(('imu', 'joints', 'odom') + SIDES, self.gait.dt)
        reliable = QoSProfile(depth=10)
        self.create_subscription(Imu, 'imu/data', self._on_imu, qos_profile_sensor_data)
        self.create_subscription(JointState, 'joint_states', self._on_joints, reliable)
        self.create_subscription(Odometry, 'odom', self._on_odom, reliable)
        self.wrench = subscribe_foot_forces(self, reliable, self._on_sample)
        self.pub_traj = self.create_publisher(JointTrajectory, 'joint_trajectory', reliable)
        self.pub_step = self.create_publisher(UInt8, 'skate/gait_step', reliable)

    def _apply(self, values: dict) -> None:
        g = {k[5:]: v for k, v in values.items() if k.startswith('gait.')}
        b = {k[8:]: v for k, v in values.items() if k.startswith('balance.')}
        gp = with_changes(self.gait.params, 'parameter', **g) if g else self.gait.params
        bp = with_changes(self.gait.balance, 'parameter', **b) if b else self.gait.balance
        if 'enabled' in values:
            self.gait.enabled = bool(values['enabled'])
        self.gait.params, self.gait.balance = gp, bp

    def _on_set_parameters(self, params) -> SetParametersResult:
        try:
            self._apply({q.name: q.value for q in params})
        except (ConfigError, ValueError) as err:
            return SetParametersResult(successful=False, reason=str(err))
        return SetParametersResult(successful=True)

    def _on_imu(self, m: Imu) -> None:
        o, w, a = m.orientation, m.angular_velocity, m.linear_acceleration
        self.imu = ImuSample(stamp_s=cv.seconds(m.header.stamp.sec, m.header.stamp.nanosec),
                             orientation=np.array([o.x, o.y, o.z, o.w]),
                             angular_velocity=np.array([w.x, w.y, w.z]),
                             linear_acceleration=np.array([a.x, a.y, a.z]), accel_window_s=0.0)
        self._on_sample('imu', self.imu.stamp_s)

    def _on_joints(self, m: JointState) -> None:
        n = len(m.name)
        self.joints = JointReadout(names=tuple(m.name), positions=np.array(m.position),
                                   velocities=np.array(m.velocity or [0.0] * n),
                                   efforts=np.array(m.effort or [0.0] * n))
        self._on_sample('joints', cv.seconds(m.header.stamp.sec, m.header.stamp.nanosec))

    def _on_odom(self, m: Odometry) -> None:
        self.speed = m.twist.twist.linear.x
        self._on_sample('odom', cv.seconds(m.header.stamp.sec, m.header.stamp.nanosec))

    def _on_sample(self, source: str, stamp_s: float) -> None:
        what = self.sync.update(source, stamp_s)
        if what is None:
            return
        if what or self.last_msg is None:
            self._compute(stamp_s)
        else:       # sooner than a control period: answer with the last command
            header = self.last_msg.header
            header.stamp.sec, header.stamp.nanosec = cv.stamp(stamp_s)
        self.pub_traj.publish(self.last_msg)
        self.pub_step.publish(UInt8(data=self.last_step))

    def _compute(self, t: float) -> None:
        if self.start is None:
            self.start = t
        legs = dict(zip(self.joints.names, self.joints.positions.tolist()))
        world = cv.foot_forces_world(self.gait.kin, legs, self.imu.orientation, self.wrench)
        cmd = self.gait.command(t - self.start, self.imu, self.joints,
                                {s: float(f[2]) for s, f in world.items()}, self.speed)
        msg = JointTrajectory()
        msg.header.stamp.sec, msg.header.stamp.nanosec = cv.stamp(t)
        msg.joint_names = list(self.robot.leg_joint_names)
        # The first point is the command for now (time_from_start 0), as the in-process run
        # applies it; the next ones hold it (extrapolating with the joint rates made the
        # robot fall when a trajectory arrived a tick late, as it does on a loaded machine).
        dt = self.gait.dt
        for k in range(POINTS_AHEAD):
            pos = cmd.positions
            sec, nanosec = cv.stamp(k * dt)
            msg.points.append(JointTrajectoryPoint(
                positions=pos.tolist(), velocities=cmd.velocities.tolist(),
                time_from_start=Duration(sec=sec, nanosec=nanosec)))
        self.last_msg, self.last_step = msg, cmd.phase.step


def main(args=None) -> None:
    """Run gait_node until Ctrl-C."""
    run(GaitNode, args)


if __name__ == '__main__':
    main()
