"""
gait_node's logic without rclpy: sensor samples in, trajectory points out; reset; live tuning.

gait_node (rclpy) only moves message fields into a :class:`GaitLoop` and its points out.
A sample is complete once every source has brought the same stamp (SampleSync); the loop
then computes a command from it, at most once per control period of sim time, or answers
with the last one. With a :class:`~skate_ros.drive.command.DriveCommand` (the /cmd_vel commands),
each stamp gives the gait the drive's forward speed and yaw rate for that time.
:meth:`GaitLoop.restart` starts everything again from standing, as ``~/reset`` asks;
:func:`retune` applies a parameter change live, checked as the robot's configuration file
is.
"""

from dataclasses import asdict
from typing import Any, List, Mapping, Optional, Tuple

from skate_ros.drive.command import DriveCommand
from skate_ros.gait.balance import TiltCompensation
from skate_ros.gait.params import balance_params, gait_params
from skate_ros.gait.skating import DShapeGait, GaitCommand
from skate_ros.gait.speed import SpeedLoop
from skate_ros.robot.config import ConfigError
from skate_ros.robot.description import Robot, SIDES
from skate_ros.robot.readouts import ImuSample, JointReadout
from skate_ros.ros_io.interface import GAIT_READ_ONLY
from skate_ros.ros_io.lockstep import SampleSync
from skate_ros.ros_io.trajectory import command_points, Point

#: The sensor sources of one sample, as gait_node names them, from the standard topics.
SOURCES: Tuple[str, ...] = ('imu', 'joints', 'odom') + SIDES
#: The one source of a sample from /skate/sensor_sample.
PACKED: Tuple[str, ...] = ('sample',)
#: Control periods a command is continued for along its rates before it is held.
PERIODS_AHEAD = 2


class GaitLoop:
    """The gait on complete sensor samples, with the answer to each sample."""

    def __init__(self, gait: DShapeGait, drive: Optional[DriveCommand] = None,
                 sources: Tuple[str, ...] = SOURCES) -> None:
        """
        Run ``gait`` (its ``enabled`` flag is kept across restarts), driven by ``drive``.

        :param drive: the /cmd_vel commands whose targets the gait holds (None: the gait
            keeps its own targets).
        :param sources: what brings a sample's parts (:data:`SOURCES`, or :data:`PACKED`
            for one message a sample).
        """
        self.gait = gait
        self.drive = drive
        self.sources = tuple(sources)
        self.restart()

    def restart(self) -> None:
        """
        Start again from standing at the next sample.

        The gait's phase clock, crouch and start ramp (they run on the time since the first
        sample), its filters and loops, and the sample sync all start afresh; the drive
        forgets its last command.
        """
        enabled = self.gait.enabled
        if self.drive is not None:
            self.drive.reset()
        self.gait.reset()
        self.gait.enabled = enabled
        self.sync = SampleSync(self.sources, self.gait.dt)
        self.start_s: Optional[float] = None
        self.command: Optional[GaitCommand] = None
        self.points: List[Point] = []

    def on_stamp(self, source: str, stamp_s: float) -> Optional[bool]:
        """
        Record that ``source`` brought ``stamp_s`` [s]; say what the sample asks for.

        With a drive, the gait's ``target_speed_mps`` [m/s] and ``target_yaw_rate_radps``
        [rad/s] become the drive's targets at ``stamp_s`` first. None: the sample is not
        complete yet (or was handled). True: compute a command (:meth:`compute`). False:
        answer with the last command, restamped (if there is none yet, compute one).
        """
        if self.drive is not None:
            target = self.drive.target(stamp_s)
            self.gait.target_speed_mps = target.speed_mps
            self.gait.target_yaw_rate_radps = target.yaw_rate_radps
        what = self.sync.update(source, stamp_s)
        if what is False and self.command is None:
            return True
        return what

    def compute(self, stamp_s: float, imu: ImuSample, joints: JointReadout,
                foot_forces_z: Mapping[str, float], speed_mps: float) -> GaitCommand:
        """
        Compute the command for the sample stamped ``stamp_s`` [s]; keep its points.

        :param imu: the IMU sample; :param joints: the joint encoders (read by name);
        :param foot_forces_z: each skate's vertical contact force in odom [N];
        :param speed_mps: the wheel odometry's forward speed [m/s].
        """
        if self.start_s is None:
            self.start_s = stamp_s
        cmd = self.gait.command(stamp_s - self.start_s, imu, joints, foot_forces_z, speed_mps)
        self.command = cmd
        self.points = command_points(cmd.positions, cmd.velocities, self.gait.dt,
                                     PERIODS_AHEAD)
        return cmd


def build_gait(robot: Robot, values: Mapping[str, Any],
               source: str = 'gait_node parameter') -> DShapeGait:
    """
    Return the gait for ``robot`` with the ``gait.*`` and ``balance.*`` ``values`` given.

    The values override the robot configuration file's sections and are checked as they
    are (read-only ones included: this is the start).

    :raises ConfigError: naming the value refused and why.
    """
    default = DShapeGait(robot)
    g = {k[5:]: v for k, v in values.items() if k.startswith('gait.')}
    b = {k[8:]: v for k, v in values.items() if k.startswith('balance.')}
    if not g and not b:
        return default
    gp = gait_params({'gait': {**asdict(default.params), **g}}, source)
    bp = balance_params({'balance': {**asdict(default.balance), **b}}, source)
    return DShapeGait(robot, gp, bp)


def retune(gait: DShapeGait, values: Mapping[str, Any], source: str = 'parameter') -> None:
    """
    Apply ``gait.*`` and ``balance.*`` values to a running gait, or refuse them all.

    Each value is checked as the configuration file's is (range, capture gate order), and the D
    they give must be within the legs' reach. Applied live: the gait and balance sections
    (read on every tick) and the loops built from them at reset (the tilt loop's gains and
    filter, the speed loop's gains and filter),
    whose state carries on.

    :raises ConfigError: naming the first value refused and why; nothing changes then.
    """
    fixed = sorted(k for k in values if k.split('.', 1)[-1] in GAIT_READ_ONLY
                   and k.startswith('gait.'))
    if fixed:
        raise ConfigError(f'{source}: {fixed[0]} is read-only while the node runs')
    g = {k[5:]: v for k, v in values.items() if k.startswith('gait.')}
    b = {k[8:]: v for k, v in values.items() if k.startswith('balance.')}
    if not g and not b:
        return
    gp = gait_params({'gait': {**asdict(gait.params), **g}}, source)
    bp = balance_params({'balance': {**asdict(gait.balance), **b}}, source)
    DShapeGait(gait.robot, gp, bp)      # raises ConfigError if the D is out of reach
    gait.params, gait.balance = gp, bp
    _rebuild_loops(gait)


def _rebuild_loops(gait: DShapeGait) -> None:
    """Rebuild the loops that copy parameters at reset, carrying their state over."""
    old_tilt, old_speed = gait.tilt, gait.speed_loop
    tilt = TiltCompensation(gait.balance, gait.dt)
    tilt.filter.value = old_tilt.filter.value
    tilt.roll, tilt.pitch = old_tilt.roll, old_tilt.pitch
    speed = SpeedLoop.from_params(gait.params, gait.dt)
    speed.filter.value = old_speed.filter.value
    speed.integral, speed.effort = old_speed.integral, old_speed.effort
    speed.speed_mps, speed.lever = old_speed.speed_mps, old_speed.lever
    gait.tilt, gait.speed_loop = tilt, speed
    # The clock reads its gates live, as before; this stroke keeps its own period.
    for part in (gait.clock, gait.steering):
        part.params, part.balance = gait.params, gait.balance
