"""
The messages sim_node publishes, made once and filled in place from the world's readouts.

One message of each kind: every header shares one stamp object, so a sample's stamp is
written once; covariances and frame names are set once; array fields are filled in bulk
from numpy. :meth:`SimMessages.read` takes one sample's readouts from the world and packs
them into the one-message sample (/skate/sensor_sample, skate_ros.ros_io.sample) the controller
reads first; :meth:`SimMessages.fill_sensors` and :meth:`SimMessages.fill_state` then put the
same numbers into the standard messages, which sim_node publishes (at their own rate) while
the controller computes. Between two samples :meth:`SimMessages.read_state` reads what the
standard messages carry without touching the sample's sensors. Frames: REP 103/105/145 (see
skate_ros.nodes.conversions).
"""

from array import array
from dataclasses import dataclass
from typing import Dict, List, Optional, Sequence, Tuple

from builtin_interfaces.msg import Time
from geometry_msgs.msg import TransformStamped, WrenchStamped
from nav_msgs.msg import Odometry
import numpy as np
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState
from skate_ros.nodes import conversions as cv
from skate_ros.robot.readouts import ImuSample, JointReadout, WheelOdometry
from skate_ros.robot.sensors import SensorSpec
from skate_ros.ros_io.interface import IMU, TRUTH_COM, WRENCHES
from skate_ros.ros_io.sample import SampleLayout
from skate_ros.sim.world import SkateWorld
from std_msgs.msg import Float64MultiArray, MultiArrayDimension
from tf2_msgs.msg import TFMessage


def _truth(world: SkateWorld) -> List[float]:
    """
    Return the true state as :class:`SampleReadouts` holds it (19 numbers).

    The torso's position, orientation and body-frame twist (13), then the centre of mass's
    position and velocity in odom (6).
    """
    t, com = world.torso_state(), world.com_state()
    return (t.position.tolist() + t.orientation.tolist()
            + t.linear_velocity_body.tolist() + t.angular_velocity_body.tolist()
            + com.position.tolist() + com.velocity.tolist())


def _fill(target: array, values: np.ndarray) -> None:
    """Copy ``values`` into the float64 array ``target`` of a message, in place."""
    np.frombuffer(target, dtype=np.float64)[:] = values


@dataclass
class SampleReadouts:
    """
    One sample's readouts, as the messages are filled from them.

    ``wrenches`` maps each side to its contact force [N] and moment about the ankle [N·m]
    in ``<side>_foot_link``; ``truth`` holds the torso's position [m] and orientation
    (x, y, z, w) in odom and its linear [m/s] and angular [rad/s] velocity in base_link,
    then the whole robot's centre of mass [m] and its velocity [m/s] in odom, 19 numbers.
    """

    joints: JointReadout
    imu: ImuSample
    wrenches: Dict[str, Tuple[np.ndarray, np.ndarray]]
    odom: WheelOdometry
    truth: List[float]


class SimMessages:
    """One message of each kind sim_node publishes, filled in place per sample."""

    def __init__(self, joint_names: Sequence[str], sensors: SensorSpec) -> None:
        """
        Make the messages for a world whose joints are ``joint_names`` (in its order).

        :param sensors: the world's sensor model (the IMU's covariances say its errors).
        """
        self.stamp = Time()
        n = len(joint_names)
        self.layout = SampleLayout(joint_names)
        self.sample = Float64MultiArray()
        self.sample.layout.dim = [MultiArrayDimension(label=self.layout.label,
                                                      size=self.layout.size,
                                                      stride=self.layout.size)]
        self.sample.data = array('d', bytes(8 * self.layout.size))
        self.clock = Clock(clock=self.stamp)
        self.joints = JointState(name=list(joint_names))
        self.joints.position = array('d', bytes(8 * n))
        self.joints.velocity = array('d', bytes(8 * n))
        self.joints.effort = array('d', bytes(8 * n))
        self.joints.header.stamp = self.stamp
        self.imu = Imu()
        self.imu.header.stamp, self.imu.header.frame_id = self.stamp, IMU.frame
        # A raw IMU (REP 145): no orientation, its covariance's first element -1; the
        # rates' and accelerations' covariances say the part's noise and turn-on bias.
        self.imu.orientation.w = 1.0
        self.imu.orientation_covariance = cv.NO_ESTIMATE
        gyro, accel = cv.imu_variances(sensors)
        self.imu.angular_velocity_covariance = cv.diagonal(gyro)
        self.imu.linear_acceleration_covariance = cv.diagonal(accel)
        self.wrench = {}
        for topic in WRENCHES:
            w = WrenchStamped()
            w.header.stamp, w.header.frame_id = self.stamp, topic.frame
            self.wrench[topic.frame.split('_', 1)[0]] = w
        self.odom = Odometry(child_frame_id='base_link')
        self.odom.header.stamp, self.odom.header.frame_id = self.stamp, 'odom'
        self.odom.pose.covariance = cv.diagonal(cv.ODOM_POSE_VARIANCE)
        self.odom.twist.covariance = cv.diagonal(cv.ODOM_TWIST_VARIANCE)
        tf = TransformStamped(child_frame_id='base_link')
        tf.header.stamp, tf.header.frame_id = self.stamp, 'odom'
        self.tf = TFMessage(transforms=[tf])
        self.truth = Odometry(child_frame_id='base_link')
        self.truth.header.stamp, self.truth.header.frame_id = self.stamp, 'odom'
        self.truth.pose.covariance = cv.diagonal(cv.TRUTH_VARIANCE)
        self.truth.twist.covariance = cv.diagonal(cv.TRUTH_VARIANCE)
        # The centre of mass: a point, its frame ``com`` with odom's axes (orientation
        # identity), its twist's linear part the CoM's velocity, in odom (= com) axes.
        self.com = Odometry(child_frame_id=TRUTH_COM.frame.split(' → ')[1])
        self.com.header.stamp, self.com.header.frame_id = self.stamp, 'odom'
        self.com.pose.pose.orientation.w = 1.0
        self.com.pose.covariance = cv.diagonal(cv.COM_VARIANCE)
        self.com.twist.covariance = cv.diagonal(cv.COM_VARIANCE)
        self.last: Optional[SampleReadouts] = None

    def set_stamp(self, now_s: float) -> None:
        """Stamp every message (and /clock) ``now_s`` [s of sim time]."""
        self.stamp.sec, self.stamp.nanosec = cv.stamp(now_s)

    def read(self, world: SkateWorld, now_s: float) -> SampleReadouts:
        """
        Stamp every message ``now_s`` [s of sim time], read the world, pack the sample.

        The sample's ``stamp_s`` is the headers' stamp as a reader computes it from sec
        and nanosec, so the controller runs on the same time from either.
        """
        self.set_stamp(now_s)
        r = SampleReadouts(
            joints=world.joint_state(), imu=world.imu(),
            wrenches={side: cv.wrench_in_foot(foot)
                      for side, foot in world.foot_states().items()},
            odom=world.odometry(), truth=_truth(world))
        self.last = r
        o = r.odom
        self.layout.pack(np.frombuffer(self.sample.data, dtype=np.float64),
                         cv.seconds(self.stamp.sec, self.stamp.nanosec), r.joints, r.imu,
                         {side: f for side, (f, _) in r.wrenches.items()},
                         {side: m for side, (_, m) in r.wrenches.items()},
                         (o.x, o.y, o.yaw, o.speed, o.yaw_rate), r.truth)
        return r

    def read_state(self, world: SkateWorld, now_s: float) -> SampleReadouts:
        """
        Stamp every message ``now_s`` [s]; read what the standard topics carry between samples.

        The joints, the odometry and the truth are read afresh, the IMU's latest sample
        (its own rate); the foot wrenches are the last sample's: the force sensors average
        over a control period and are read once a sample, so that reading them here would
        change what the controller gets (before the first sample: none, the messages stay
        zero).
        """
        self.set_stamp(now_s)
        wrenches = self.last.wrenches if self.last is not None else {}
        return SampleReadouts(joints=world.joint_state(), imu=world.imu(), wrenches=wrenches,
                              odom=world.odometry(), truth=_truth(world))

    def fill_sensors(self, r: SampleReadouts) -> None:
        """Fill /joint_states, /imu/data, both foot wrenches and /odom from ``r``."""
        _fill(self.joints.position, r.joints.positions)
        _fill(self.joints.velocity, r.joints.velocities)
        _fill(self.joints.effort, r.joints.efforts)
        m = self.imu
        m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z = \
            r.imu.angular_velocity.tolist()
        m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z = \
            r.imu.linear_acceleration.tolist()
        for side, (force, torque) in r.wrenches.items():
            ws = self.wrench[side].wrench
            ws.force.x, ws.force.y, ws.force.z = force.tolist()
            ws.torque.x, ws.torque.y, ws.torque.z = torque.tolist()
        odom = r.odom
        q = cv.yaw_quaternion(odom.yaw)
        o = self.odom
        o.pose.pose.position.x, o.pose.pose.position.y = odom.x, odom.y
        rot = o.pose.pose.orientation
        rot.x, rot.y, rot.z, rot.w = q
        o.twist.twist.linear.x, o.twist.twist.angular.z = odom.speed, odom.yaw_rate

    def fill_state(self, r: SampleReadouts) -> None:
        """Fill /tf (odom → base_link, the odometry) and the ground truths from ``r``."""
        tf = self.tf.transforms[0].transform
        tf.translation.x, tf.translation.y = r.odom.x, r.odom.y
        rot = tf.rotation
        rot.x, rot.y, rot.z, rot.w = cv.yaw_quaternion(r.odom.yaw)
        truth, msg = r.truth, self.truth
        pp, po = msg.pose.pose.position, msg.pose.pose.orientation
        pp.x, pp.y, pp.z = truth[0:3]
        po.x, po.y, po.z, po.w = truth[3:7]
        tl, ta = msg.twist.twist.linear, msg.twist.twist.angular
        tl.x, tl.y, tl.z = truth[7:10]
        ta.x, ta.y, ta.z = truth[10:13]
        cp, cl = self.com.pose.pose.position, self.com.twist.twist.linear
        cp.x, cp.y, cp.z = truth[13:16]
        cl.x, cl.y, cl.z = truth[16:19]
