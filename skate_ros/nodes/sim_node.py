"""
sim_node: the pybullet world in its own process, with ROS 2 sensors, /clock and a command.

Publishes /joint_states, /odom (+ /tf odom→base_link), /ground_truth/odom,
/ground_truth/com (the whole robot's centre of mass), /imu/data,
/left_foot/wrench, /right_foot/wrench, the same sample in one message on
/skate/sensor_sample (skate_ros.ros_io.sample), /clock and /diagnostics; follows /joint_trajectory;
offers ``~/reset``, ``~/pause`` and ``~/step``. Its interface is
skate_ros.ros_io.interface.SIM_NODE. All physics lives in skate_ros.sim.world; this file only moves
numbers in and out.

The sample goes out at ``publish_rate_hz`` (the control rate), the standard topics at
``state_publish_rate_hz`` of their own (skate_ros.ros_io.pacing): the world steps in chunks that
end on both, paced to the wall clock at ``real_time_factor`` (a late chunk made up). Paced,
it works up to one sample period ahead: the sample goes out as soon as it is stepped, the
standard topics and /clock are held until their wall time. In
lockstep (parameter ``lockstep``, on by default) it waits, once a controller answers each
sample (gait_node does), for the trajectory stamped with its last sample before it steps
on; see skate_ros.ros_io.lockstep. ``~/reset`` first restarts the controller through its
``std_srvs/Trigger`` service (``gait_reset_service``), then the world.
"""

from collections import deque
import math
import statistics
import time
from typing import Optional

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rcl_interfaces.msg import SetParametersResult
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.node import Node
from rclpy.task import Future
from skate_ros.nodes import conversions as cv
from skate_ros.nodes.overrides import with_physics_rate
from skate_ros.nodes.params import declare, load_robot_for, publisher, subscription
from skate_ros.nodes.sim_messages import SampleReadouts, SimMessages
from skate_ros.nodes.spin import run
from skate_ros.robot.config import ConfigError
from skate_ros.ros_io.interface import (CLOCK, DIAGNOSTICS, IMU, JOINT_STATES, ODOM, SENSOR_SAMPLE,
                                        SIM_NODE, TF, TRAJECTORY, TRUTH, TRUTH_COM, WRENCHES)
from skate_ros.ros_io.lockstep import Lockstep
from skate_ros.ros_io.pacing import Outbox, Pacer, PublishPlan, steps_per
from skate_ros.ros_io.trajectory import TrajectoryError, TrajectoryFollower, validate
from skate_ros.sim.viewer import FollowView
from skate_ros.sim.world import SkateWorld
from std_srvs.srv import SetBool, Trigger

#: Wall time [s] ~/reset waits for the controller's reset before it resets the world alone.
CONTROLLER_RESET_TIMEOUT_S = 2.0
#: Lockstep round trips kept for /diagnostics (sample published → its answer in).
ROUND_TRIPS_KEPT = 1000
#: Paced, a lag of the steps behind the wall clock up to this [s wall] is made up, so that
#: sim time keeps real_time_factor over a minute on a machine that is busy now and then;
#: beyond it (a stall, a debugger) it is given up (real_time_given_up_s on /diagnostics).
MAX_LAG_S = 1.0


class SimNode(Node):
    """Owns one SkateWorld and steps it on a wall-clock timer."""

    def __init__(self) -> None:
        """Declare parameters, load the robot, and start the publishers and the timer."""
        super().__init__('sim_node')
        p = declare(self, SIM_NODE.parameters)
        robot = load_robot_for(self, p['config_file'])
        try:
            robot = with_physics_rate(robot, p['physics_rate_hz'])
        except ConfigError as err:
            raise SystemExit(f'sim_node: {err}') from err
        physics = robot.config.world.physics_rate_hz
        for name in ('publish_rate_hz', 'state_publish_rate_hz'):
            if p[name] > physics:
                raise SystemExit(f'sim_node: {name} {p[name]:g} exceeds the physics rate '
                                 f'{physics:g} Hz')
        self.world = SkateWorld(robot, gui=p['gui'])
        # With the GUI: the camera follows, panels hidden, the trail and the torso's heading
        # drawn (sim_node has no command to draw). The timer paces the run, not the view.
        self.view = FollowView(self.world.client_id, real_time=False) if p['gui'] else None
        # Sim time keeps running across ~/reset (the world restarts at 0): /clock never
        # jumps back, which would confuse every node on use_sim_time and the TF buffers.
        self.time_offset = 0.0
        self.follower = TrajectoryFollower(self.world.joint_targets)
        self.paused = False
        self.resetting = False
        self.rejected = 0
        self.last_error = ''
        self.round_trips = deque(maxlen=ROUND_TRIPS_KEPT)     # [s] wall
        self.lockstep = Lockstep(p['lockstep'], p['lockstep_timeout_s'],
                                 tolerance_s=0.5 * self.world.dt)
        self.out = SimMessages(self.world.joint_names, self.world.sensors)
        self.publish_clock = bool(p['publish_clock'])
        self.clock_period_s = 1.0 / p['clock_rate_hz']
        self.clock_sent: Optional[float] = None     # sim time of the last /clock [s]
        self.pub_sample = publisher(self, SENSOR_SAMPLE)
        self.pub_joints = publisher(self, JOINT_STATES)
        self.pub_odom = publisher(self, ODOM)
        self.pub_truth = publisher(self, TRUTH)
        self.pub_com = publisher(self, TRUTH_COM)
        self.pub_tf = publisher(self, TF)
        self.pub_imu = publisher(self, IMU)
        self.pub_wrench = {t.frame.split('_', 1)[0]: publisher(self, t) for t in WRENCHES}
        self.pub_clock = publisher(self, CLOCK)
        self.pub_diag = publisher(self, DIAGNOSTICS)
        subscription(self, TRAJECTORY, self._on_trajectory, warn_incompatible=True)
        # ~/reset awaits the controller's reset: it and what it waits on (the client's
        # answer, its timeout) get groups of their own, or the node's default group, busy
        # with the waiting service, would never run them.
        self.reset_group = ReentrantCallbackGroup()
        self.create_service(Trigger, SIM_NODE.service('~/reset').name, self._on_reset,
                            callback_group=MutuallyExclusiveCallbackGroup())
        self.create_service(SetBool, SIM_NODE.service('~/pause').name, self._on_pause)
        self.create_service(Trigger, SIM_NODE.service('~/step').name, self._on_step)
        self.reset_client = None
        self._make_reset_client(p['gait_reset_service'])
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self.timer = None
        self.wake = None
        self.paused_ticks = 0
        # Paced: the standard topics and /clock of chunks stepped ahead of the wall clock,
        # (sim time, readouts or None) each, held until the chunk's deadline.
        self.outbox = Outbox()
        self._make_timer(p['publish_rate_hz'], p['state_publish_rate_hz'],
                         p['real_time_factor'])
        self.create_timer(1.0, self._publish_diagnostics)

    # -- parameters and timer -----------------------------------------------------------
    def _make_timer(self, publish_rate_hz: float, state_rate_hz: float, rtf: float) -> None:
        if self.timer is not None:
            self.destroy_timer(self.timer)
        self._release(math.inf)
        physics = self.world.robot.config.world.physics_rate_hz
        self.plan = PublishPlan(steps_per(physics, publish_rate_hz),
                                steps_per(physics, state_rate_hz))
        period = self.plan.chunk_steps * self.world.dt / rtf if rtf > 0 else 0.0
        # Paced (rtf > 0) the timer fires once a chunk, and each chunk has a deadline of
        # the pacer's on the timer's own grid, so a late one is made up. A chunk may be
        # stepped up to one sample period before its deadline (then the next sample's
        # answer is needed): what it publishes on the wall clock waits in the outbox.
        lead = self.plan.sample_steps * self.world.dt / rtf if rtf > 0 else 0.0
        self.pacer = (Pacer(period, max_lag_s=max(MAX_LAG_S, period), lead_s=lead)
                      if rtf > 0 else None)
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
        timing = {name: values.get(name, self.get_parameter(name).value)
                  for name in ('publish_rate_hz', 'state_publish_rate_hz', 'real_time_factor')}
        physics = self.world.robot.config.world.physics_rate_hz
        for name in ('publish_rate_hz', 'state_publish_rate_hz'):
            if name in values and timing[name] > physics:
                return SetParametersResult(successful=False, reason=(
                    f'{name} {timing[name]:g} exceeds the physics rate {physics:g} Hz'))
        if any(name in values for name in timing):
            self._make_timer(timing['publish_rate_hz'], timing['state_publish_rate_hz'],
                             timing['real_time_factor'])
        if 'lockstep' in values:
            self.lockstep.enabled = bool(values['lockstep'])
            self.lockstep.disengage()
        if 'lockstep_timeout_s' in values:
            self.lockstep.timeout_s = float(values['lockstep_timeout_s'])
            self._make_wake_timer()
        if 'publish_clock' in values:
            self.publish_clock = bool(values['publish_clock'])
        if 'clock_rate_hz' in values:
            self.clock_period_s = 1.0 / float(values['clock_rate_hz'])
        if 'gait_reset_service' in values:
            self._make_reset_client(values['gait_reset_service'])
        return SetParametersResult(successful=True)

    def _make_reset_client(self, name: str) -> None:
        if self.reset_client is not None:
            self.destroy_client(self.reset_client)
        self.reset_client = (self.create_client(Trigger, name,
                                                callback_group=self.reset_group)
                             if name else None)

    # -- commands -------------------------------------------------------------------------
    def _on_trajectory(self, msg) -> None:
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
        ls = self.lockstep
        if ls.samples and not ls.answered and abs(ls.samples[-1][0] - start) <= ls.tolerance_s:
            self.round_trips.append(time.monotonic() - ls.sample_wall)
        if ls.answer(start) and not self.paused and not self.resetting:
            if self.pacer is not None:
                self._run_due()             # paced: the chunks now due, made up
                return
            self._run_sample_period()
            if not ls.may_step(time.monotonic()):
                # As fast as possible: the answer to this sample steps on again, the timer
                # stays cancelled (no wake-up of the executor for it), the timeout restarts.
                self.wake.reset()
            else:
                self._restart_timer()

    def now(self) -> float:
        """Return the simulation time [s] (monotonic across resets)."""
        return self.time_offset + self.world.time_s

    async def _on_reset(self, request, response):
        """Restart the controller (its ~/reset), then the world; sim time runs on."""
        self.resetting = True
        self.timer.cancel()
        self._release(math.inf)
        try:
            note = await self._reset_controller()
        finally:
            self.time_offset += self.world.time_s
            self.world.reset()
            if self.view is not None:
                self.view.clear()
            self.follower = TrajectoryFollower(self.world.joint_targets)
            self.lockstep.disengage()
            self.plan.restart()
            if self.pacer is not None:
                self.pacer.stop()
            self.resetting = False
            self.timer.reset()
        response.success = True
        response.message = (f'world reset to the standing pose at sim time '
                            f'{self.time_offset:.6f} s; {note}')
        return response

    async def _reset_controller(self) -> str:
        client = self.reset_client
        if client is None:
            return 'no controller reset (gait_reset_service "")'
        if not client.service_is_ready():
            return f'no controller reset: {client.srv_name} is not offered'
        done = Future()
        call = client.call_async(Trigger.Request())
        call.add_done_callback(lambda f: done.done() or done.set_result(f.result()))
        timer = self.create_timer(CONTROLLER_RESET_TIMEOUT_S,
                                  lambda: done.done() or done.set_result(None),
                                  callback_group=self.reset_group)
        try:
            answer: Optional[Trigger.Response] = await done
        finally:
            self.destroy_timer(timer)
        if answer is None:
            return (f'{client.srv_name} did not answer within '
                    f'{CONTROLLER_RESET_TIMEOUT_S:g} s')
        return f'{client.srv_name}: {answer.message}' if answer.success else \
            f'{client.srv_name} refused: {answer.message}'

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
        self._set_targets()
        self.world.step(n)
        self._publish_all()
        response.success, response.message = True, f'stepped {n} physics steps'
        return response

    # -- stepping and publishing ----------------------------------------------------------
    def _set_targets(self) -> None:
        """Hold the command's targets at now until the next sample (the control period)."""
        pos, vel = self.follower.sample(self.now())
        self.world.set_joint_targets(pos, vel)

    def _tick(self) -> None:
        if self.resetting:
            return
        if self.paused:
            self._release(math.inf)
            # The one sample again, once a sample period.
            self.paused_ticks += 1
            if self.paused_ticks * self.plan.chunk_steps >= self.plan.sample_steps:
                self.paused_ticks = 0
                self._publish_all()
            if self.pacer is not None:
                self.pacer.stop()
            return
        if self.pacer is None:
            self._run_sample_period()
        else:
            self._run_due()

    def _chunk(self, deadline: Optional[float] = None) -> bool:
        """
        Step one chunk and publish what falls due at its end; False if lockstep waits.

        After a sample the next chunk needs the controller's answer to it (lockstep), and
        takes its targets from the command in force, held until the next sample. With a
        ``deadline`` [s wall] the standard topics and /clock wait for it in the outbox.
        """
        plan = self.plan
        if plan.at_sample:
            if not self.lockstep.may_step(time.monotonic()):
                return False
            self._set_targets()
        self.world.step(plan.chunk_steps)
        self._publish(*plan.advance(), deadline=deadline)
        return True

    def _run_sample_period(self) -> None:
        """As fast as possible: step to the next sample; while lockstep waits, sleep."""
        while self._chunk():
            if self.plan.at_sample:
                return
        if self.wake_on_answer:
            self.timer.cancel()
            self.wake.reset()

    def _run_due(self) -> None:
        """
        Paced: publish what has come due, and step every chunk the pacer lets (ahead).

        Between two chunks what has come due meanwhile goes out. For two chunk periods of
        wall time at most: then the executor runs what else is waiting (a service, a
        parameter) before the timer or the answer resumes it.
        """
        pacer, wall = self.pacer, time.monotonic()
        if pacer.next is None:
            # The deadline this tick of the timer was due at: the pacer on the timer's grid.
            until = self.timer.time_until_next_call()
            pacer.start(wall if until is None else wall + 1e-9 * until - pacer.period_s)
        stop = wall + 2.0 * pacer.period_s
        self._release(wall)
        while wall < stop and pacer.due(wall) and self._chunk(pacer.next):
            pacer.done()
            wall = time.monotonic()
            self._release(wall)

    def _release(self, wall: float) -> None:
        """Publish what the outbox holds for deadlines up to ``wall`` [s] (inf: all)."""
        for now, readouts in self.outbox.due(wall):
            self._publish_state(now, readouts)

    def _on_wake(self) -> None:
        self._restart_timer()

    def _restart_timer(self) -> None:
        self.wake.cancel()
        if self.timer.is_canceled():
            self.timer.reset()

    def _publish_all(self) -> None:
        """Publish the sample and the standard topics now; the plan starts from here."""
        self._publish(True, True)
        self.plan.restart()

    def _publish(self, sample: bool, state: bool, deadline: Optional[float] = None) -> None:
        """
        Publish what is due: first what the controller computes from, then the rest.

        The sample goes out in one message first (gait_node and monitor_node read it);
        the standard topics, filled with the same numbers (between samples, read afresh),
        after it while the controller computes (with a ``deadline`` [s wall], held until
        it), then /tf, the ground truths (the torso's, then the centre of mass's) and
        /clock. All share one stamp.
        """
        out, now = self.out, self.now()
        readouts = None
        if sample:
            readouts = out.read(self.world, now)
            self.pub_sample.publish(out.sample)
            self.lockstep.published(now, time.monotonic())
            if self.view is not None:
                t = self.world.torso_state()
                self.view.update(now, t.position, t.yaw_rad)
        elif state:
            readouts = out.read_state(self.world, now)
        readouts = readouts if state else None
        if deadline is None:
            self._publish_state(now, readouts)
        else:
            self.outbox.hold(deadline, (now, readouts))

    def _publish_state(self, now: float, readouts: Optional[SampleReadouts]) -> None:
        """Publish the standard topics of ``readouts`` (None: none) and /clock if due."""
        out = self.out
        out.set_stamp(now)
        if readouts is not None:
            out.fill_sensors(readouts)
            self.pub_joints.publish(out.joints)
            self.pub_imu.publish(out.imu)
            for side, pub in self.pub_wrench.items():
                pub.publish(out.wrench[side])
            self.pub_odom.publish(out.odom)
            out.fill_state(readouts)
            self.pub_tf.publish(out.tf)
            self.pub_truth.publish(out.truth)
            self.pub_com.publish(out.com)
        last = self.clock_sent
        if self.publish_clock and (last is None or self.paused or now < last
                                   or now >= last + self.clock_period_s - 0.5 * self.world.dt):
            self.pub_clock.publish(out.clock)
            self.clock_sent = now

    def _publish_diagnostics(self) -> None:
        status = DiagnosticStatus(name='skate_ros: sim_node', hardware_id='pybullet')
        status.level = DiagnosticStatus.WARN if self.rejected else DiagnosticStatus.OK
        status.message = (f'{self.rejected} trajectories refused' if self.rejected
                          else 'running')
        trips = sorted(self.round_trips)
        median = f'{1e3 * statistics.median(trips):.2f}' if trips else 'nan'
        p90 = f'{1e3 * trips[int(0.9 * (len(trips) - 1))]:.2f}' if trips else 'nan'
        status.values = [KeyValue(key='sim_time_s', value=f'{self.now():.3f}'),
                         KeyValue(key='rejected_trajectories', value=str(self.rejected)),
                         KeyValue(key='last_error', value=self.last_error),
                         KeyValue(key='paused', value=str(self.paused)),
                         KeyValue(key='lockstep_engaged', value=str(self.lockstep.engaged)),
                         KeyValue(key='lockstep_timeouts', value=str(self.lockstep.timeouts)),
                         KeyValue(key='lockstep_round_trip_median_ms', value=median),
                         KeyValue(key='lockstep_round_trip_p90_ms', value=p90),
                         KeyValue(key='real_time_given_up_s', value=(
                             f'{self.pacer.given_up_s:.3f}' if self.pacer else '0.000'))]
        arr = DiagnosticArray(status=[status])
        arr.header.stamp.sec, arr.header.stamp.nanosec = cv.stamp(self.now())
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
