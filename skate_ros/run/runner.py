"""
The in-process skating run that ``skate run`` (and the benchmarks) use.

World and gait in one process, stepped in a fixed ratio: ``physics_rate_hz /
control_rate_hz`` physics steps per gait tick. The gait sees only what a real robot senses
(IMU, encoders, foot contact forces, wheel odometry); the run records ground truth beside it
for the summary, the CSV and the plots.
"""

from array import array
from collections import deque
from dataclasses import dataclass, replace
import math
import time
from typing import Callable, Dict, Iterator, List, Optional, Sequence

import numpy as np

from skate_ros.drive.course import COURSE, COURSE_DURATION_S
from skate_ros.drive.schedule import DriveSchedule, TIME_TOLERANCE_S
from skate_ros.drive.track import drive_summary
from skate_ros.eq17.monitor import Eq17Monitor, INPUTS, TERMS
from skate_ros.gait.params import fall_params, gait_params, with_changes
from skate_ros.gait.skating import DShapeGait, GaitCommand
from skate_ros.robot.description import load_robot, Robot
from skate_ros.robot.sensors import MODELS, sensor_spec
from skate_ros.run.memory import available_bytes, format_bytes
from skate_ros.run.topic_columns import fill_topic_columns, topic_columns
from skate_ros.sim.randomize import draw, world_robot, world_sensors
from skate_ros.sim.viewer import FollowView
from skate_ros.sim.world import SkateWorld

SCENARIOS = ('default', 'paper', 'course')
#: Each scenario's duration [s] when none is asked for ('course': the course and 6 s to stop).
DEFAULT_DURATION_S = {'default': 20.0, 'paper': 5.0, 'course': COURSE_DURATION_S}
#: The frames the paper's scenario records (RunOptions.frames).
PAPER_FRAMES = 100


@dataclass
class RunOptions:
    """
    What to run: duration [s], seed, scenario, targets, and where to sample the record.

    ``target_speed_mps`` [m/s] and ``target_yaw_rate_radps`` [rad/s, REP 103: positive
    turns left] are held for the whole run (None: the YAML's speed, straight ahead);
    scenario 'course' drives the targets of skate_ros.drive.course instead.

    ``sensors`` is 'realistic' (the YAML's ``sensors:`` figures) or 'ideal' (no error).
    ``randomize`` names a band of the YAML's ``randomize:`` section ('nominal', 'wide'):
    the seed then draws the floor, payload, slope and sensor errors from it
    (skate_ros.sim.randomize); None: the configured world.
    """

    duration_s: float = 20.0
    seed: int = 0
    scenario: str = 'default'
    gui: bool = False
    frames: Optional[int] = None      # record this many evenly spaced frames (paper: 100)
    stop_on_fall: bool = True
    target_speed_mps: Optional[float] = None   # the speed loop's target; None: the YAML's
    target_yaw_rate_radps: Optional[float] = None   # the yaw-rate target; None: straight
    sensors: str = 'realistic'        # or 'ideal'
    randomize: Optional[str] = None   # a band of the YAML's randomize: section


SUSTAINED_WINDOW_S = 5.0   # sustained_speed_mps: the mean speed over the run's last 5 s


#: Rows per block of a RunRecord's storage: 4096 rows of the 59 sampled columns are 1.9 MB.
CHUNK_ROWS = 4096


class RunRecord:
    """
    Per-tick samples of a run: one row per sample, one column per quantity.

    Rows go into blocks of ``chunk_rows`` rows, each a numpy array made when the last is
    full (no per-tick dicts or lists), so the memory follows the rows recorded rather than
    the duration asked for. ``columns`` gives the filled part by name, integer columns
    (the gait step, flags) as integers; :meth:`blocks` gives it block by block.
    """

    def __init__(self, names: Sequence[str] = (), chunk_rows: int = CHUNK_ROWS,
                 integer: Sequence[str] = ()) -> None:
        """Record the columns ``names`` in blocks of ``chunk_rows`` rows (at least 1)."""
        self.names = list(names)
        self.integer = frozenset(integer)
        self.chunk_rows = max(1, int(chunk_rows))
        self._chunks: List[np.ndarray] = []
        self._fill = self.chunk_rows      # rows used in the last block (none yet: "full")
        self._rows = 0
        self._extra: Dict[str, np.ndarray] = {}

    def __len__(self) -> int:
        """Return the number of rows recorded."""
        return self._rows

    @property
    def column_names(self) -> List[str]:
        """Return the names of the columns: the sampled ones, then those set after the run."""
        return self.names + [k for k in self._extra if k not in self.names]

    @property
    def nbytes(self) -> int:
        """Return the bytes the record's blocks and added columns take."""
        return (sum(c.nbytes for c in self._chunks)
                + sum(v.nbytes for v in self._extra.values()))

    def row(self) -> np.ndarray:
        """Return the next row to fill (a new block when the last is full) and count it."""
        if self._fill == self.chunk_rows:
            self._chunks.append(np.empty((self.chunk_rows, len(self.names))))
            self._fill = 0
        r = self._chunks[-1][self._fill]
        self._fill += 1
        self._rows += 1
        return r

    def set_column(self, name: str, values: np.ndarray) -> None:
        """Add (or replace) a whole column computed after the run, one value per row."""
        values = np.asarray(values, dtype=float)
        if values.shape != (self._rows,):
            raise ValueError(f'column {name!r}: expected {self._rows} values, '
                             f'got shape {values.shape}')
        self._extra[name] = values

    def _filled(self) -> List[np.ndarray]:
        """Return the blocks cut to their filled rows."""
        if not self._chunks:
            return []
        return self._chunks[:-1] + [self._chunks[-1][:self._fill]]

    def _sampled(self, k: int) -> np.ndarray:
        """Return the sampled column ``k`` as one new float array."""
        parts = [c[:, k] for c in self._filled()]
        return np.concatenate(parts) if parts else np.zeros(0)

    @property
    def columns(self) -> Dict[str, np.ndarray]:
        """Return the columns by name, in order (integer columns as integers)."""
        out = {}
        for k, name in enumerate(self.names):
            col = self._sampled(k)
            out[name] = col.astype(np.int64) if name in self.integer else col
        out.update(self._extra)
        return out

    def blocks(self) -> Iterator[Dict[str, np.ndarray]]:
        """
        Yield the columns block by block: consecutive rows, at most ``chunk_rows`` each.

        Each block maps every name of :attr:`column_names` to its rows (views, integer
        columns as integers): a writer goes through a long record without a copy of it.
        """
        start = 0
        for chunk in self._filled():
            stop = start + len(chunk)
            out = {}
            for k, name in enumerate(self.names):
                out[name] = chunk[:, k].astype(np.int64) if name in self.integer else chunk[:, k]
            for name, values in self._extra.items():
                out[name] = values[start:stop]
            yield out
            start = stop

    def array(self, key: str) -> np.ndarray:
        """Return the column ``key`` as floats (empty for an unknown column)."""
        if key in self._extra:
            return self._extra[key]
        if key in self.names:
            return self._sampled(self.names.index(key))
        return np.zeros(0)


def perturbation(seed: int) -> np.ndarray:
    """Return the seeded initial twist (vx, vy, wz) [m/s, m/s, rad/s]; seed 0 gives none."""
    if seed == 0:
        return np.zeros(3)
    rng = np.random.default_rng(seed)
    return rng.uniform([-0.05, -0.05, -0.1], [0.05, 0.05, 0.1])


#: Ground-truth, gait and readout columns of the record, in order (joints follow).
BASE_COLUMNS = (
    'time_s', 'step', 'x_m', 'y_m', 'z_m', 'qx', 'qy', 'qz', 'qw', 'vx_mps', 'vy_mps',
    'vz_mps', 'wz_radps', 'tilt_deg', 'odom_x_m', 'odom_speed_mps', 'pushing_right',
    'push_ankle_x_m', 'push_ankle_y_m', 'push_ankle_z_m', 'splay_rad', 'capture_inside_m',
    'holding', 'roll_deg', 'left_fz_n', 'right_fz_n', 'foot_in_air')
INTEGER_COLUMNS = ('step', 'pushing_right', 'holding', 'foot_in_air')


def memory_estimate_bytes(options: RunOptions, robot: Robot) -> float:
    """
    Return about the most memory [bytes] a run of ``options`` takes for what it keeps.

    Its record (the sampled columns, those of the standard topics and those added at the
    end, 8 bytes a value, one row a control tick unless ``frames``) and the monitor's
    samples (its inputs and step, once packed and once as arrays at the end, and its
    terms); not the process's fixed cost
    (pybullet, numpy, matplotlib: some 150-250 MB), nor the plots'.
    """
    ticks = options.duration_s * gait_params(robot.config.raw).control_rate_hz
    frames = options.frames or (PAPER_FRAMES if options.scenario == 'paper' else None)
    rows = ticks / max(1, ticks // frames) + 1 if frames else ticks + 1
    names = list(robot.leg_joint_names) + list(robot.wheel_joint_names)
    per_row = (len(BASE_COLUMNS) + 2 * len(names) + len(topic_columns(names)) + len(INPUTS)
               + len(TERMS) + 2)
    per_tick = 2 * (len(INPUTS) + 1) + len(TERMS) + 1
    return 8.0 * (rows * per_row + ticks * per_tick)


def memory_problem(options: RunOptions, robot: Robot,
                   available: Optional[float] = None) -> Optional[str]:
    """
    Return why the machine cannot hold a run of ``options``, or None when it can.

    :param available: the memory free for it [bytes]; default: what the kernel reports
        (skate_ros.run.memory.available_bytes); when that is unknown, no limit.
    """
    have = available_bytes() if available is None else available
    need = memory_estimate_bytes(options, robot)
    if have is None or need <= have:
        return None
    return (f'a run of {options.duration_s:g} s keeps about {format_bytes(need)} (its record '
            f"and the monitor's samples), more than the {format_bytes(have)} of memory "
            'available')


KEEP_TICKS = 1024    # ticks of readouts kept for one batch (the servos' work)


class SkateRun:
    """
    A world, a gait and the equation-(17) monitor, run together in one process.

    :meth:`run` runs it whole; :meth:`start`, :meth:`tick` and :meth:`finish` run it one
    control tick at a time (benchmarks and tests that disturb it between ticks).
    """

    def __init__(self, options: RunOptions, robot: Optional[Robot] = None) -> None:
        """Build the world and the gait for ``options`` (scenario 'paper': 5 s, 2 cycles)."""
        if options.scenario not in SCENARIOS:
            raise ValueError(f'scenario must be one of {SCENARIOS}, got {options.scenario!r}')
        if not (math.isfinite(options.duration_s) and options.duration_s > 0):
            raise ValueError(f'duration must be > 0 s, got {options.duration_s!r}')
        yaw_rate = options.target_yaw_rate_radps
        if yaw_rate is not None and not math.isfinite(yaw_rate):
            raise ValueError(f'target_yaw_rate_radps must be finite, got {yaw_rate!r}')
        if options.scenario == 'course' and (yaw_rate is not None
                                             or options.target_speed_mps is not None):
            raise ValueError('scenario course drives its own targets: no target_speed_mps '
                             'or target_yaw_rate_radps with it')
        self.options = options
        self.robot = robot or load_robot()
        problem = memory_problem(options, self.robot)
        if problem is not None:
            raise ValueError(problem)
        self.gait = DShapeGait(self.robot)
        # The fall rule the run is judged by (config section fall), not the controller's.
        self.fall = fall_params(self.robot.config.raw, self.robot.config.path.name)
        if options.target_speed_mps is not None:
            self.gait = DShapeGait(self.robot, with_changes(
                self.gait.params, '--speed', target_speed_mps=options.target_speed_mps))
        if options.scenario == 'paper':
            # The paper: 5 s in which the six steps run twice, sampled at 100 frames. The
            # strokes get longer; the air return keeps its configured duration.
            p = self.gait.params
            stroke = options.duration_s / 4.0
            air = (1.0 - p.ground_fraction) * p.stroke_period_s
            self.gait = DShapeGait(self.robot, with_changes(
                p, 'scenario paper', stroke_period_s=stroke,
                ground_fraction=max(0.05, 1.0 - air / stroke)))
            options.frames = options.frames or PAPER_FRAMES
        # The targets over time: the course's, or the options' held for the whole run.
        self.schedule = COURSE if options.scenario == 'course' else DriveSchedule.constant(
            self.gait.params.target_speed_mps, yaw_rate or 0.0)
        self.gait.target_yaw_rate_radps = yaw_rate
        # The span of sim time [s] in which the targets applied stay in force: a constant
        # run's for ever (the gait's own target speed); the course's applied each change.
        self._targets_from_s, self._targets_until_s = (
            (math.inf, -math.inf) if options.scenario == 'course' else (-math.inf, math.inf))
        if options.sensors not in MODELS:
            raise ValueError(f'sensors must be one of {MODELS}, got {options.sensors!r}')
        sensors = sensor_spec(self.robot.config.raw, self.robot.config.path.name,
                              model=options.sensors)
        # The world the physics runs in. The controller (gait) keeps the nominal robot: it
        # is not told the drawn floor, payload, slope or sensor errors.
        self.world_draw = None
        world_bot, payload, slope = self.robot, 0.0, 0.0
        if options.randomize is not None:
            d = self.world_draw = draw(self.robot, options.randomize, options.seed)
            world_bot, sensors = world_robot(self.robot, d), world_sensors(sensors, d)
            payload, slope = d.payload_kg, math.radians(d.slope_deg)
        self.world = SkateWorld(world_bot, gui=options.gui, sensors=sensors,
                                payload_kg=payload, slope_rad=slope)
        ratio = self.robot.config.world.physics_rate_hz / self.gait.params.control_rate_hz
        if abs(ratio - round(ratio)) > 1e-9:
            raise ValueError('world.physics_rate_hz must be a whole multiple of '
                             f'gait.control_rate_hz, got {ratio:g}')
        self.steps_per_tick = int(round(ratio))
        # One kinematics for the gait, the monitor and the record: one FK per tick.
        self.kin = self.gait.kin
        self.monitor = Eq17Monitor(self.robot, 1.0 / self.gait.params.control_rate_hz,
                                   kin=self.kin)
        self.joint_names = tuple(self.world.joint_names)
        # With the GUI: a camera that follows, the trail and heading drawn, real time.
        self.view = FollowView(self.world.client_id) if options.gui else None
        self._hips = {side: self.kin.hip[side].tolist() for side in self.kin.hip}
        self.record = RunRecord()
        self.interrupted = False
        self.n_ticks = 0
        self.tick_index = 0
        self.last_command: Optional[GaitCommand] = None

    # -- one tick at a time ---------------------------------------------------------------
    def start(self) -> None:
        """Reset the world, the gait and the monitor to the start; make room for the record."""
        o, w = self.options, self.world
        w.reset(perturbation=perturbation(o.seed), seed=o.seed)
        self.gait.reset()
        self.monitor.reset()
        duration = o.duration_s
        if o.scenario == 'paper':
            # The paper's 5 s are the strokes': the calibration's standing comes first.
            duration += self.gait.attitude.start_s
        self.n_ticks = int(round(duration / (self.steps_per_tick * w.dt)))
        self._every = max(1, self.n_ticks // o.frames) if o.frames else 1
        names = list(BASE_COLUMNS)
        for n in self.joint_names:
            names += [f'{n}_pos', f'{n}_vel']
        self._topic_col = len(names)    # then what the standard topics carry (run.mcap)
        names += topic_columns(self.joint_names)
        self.record = RunRecord(names, min(CHUNK_ROWS, self.n_ticks // self._every + 1),
                                INTEGER_COLUMNS)
        self._n_joints = len(self.joint_names)
        self._joint_col = len(BASE_COLUMNS)
        self._tick_rows = array('q')          # the tick of each record row
        self.tick_index = 0
        self.interrupted = False
        self._air_ticks = 0
        self._max_tilt = 0.0
        self._work_j = 0.0
        self._power: List[tuple] = []     # each tick's joint efforts and rates, for _work_j
        self.fell_at: Optional[float] = None
        self._wall = 0.0
        self._mass_g = self.robot.total_mass_kg * self.robot.gravity_mps2
        self._tick_s = self.steps_per_tick * w.dt
        # The speed loop's demand (its effort before the clip to 0..1), each tick of the
        # last window.
        self._demands = deque(maxlen=max(1, int(round(SUSTAINED_WINDOW_S / self._tick_s))))

    @property
    def done(self) -> bool:
        """Return True once the run has reached its duration or stopped at a fall."""
        return self.tick_index >= self.n_ticks or (
            self.fell_at is not None and self.options.stop_on_fall)

    def tick(self) -> bool:
        """
        Run one control tick: sense, command, monitor, record, check for a fall, step.

        Returns False once the run is over (its duration reached, or a fall that stops it).
        """
        if self.done:
            return False
        t0 = time.perf_counter()
        w, g = self.world, self.gait
        if not self._targets_from_s <= w.time_s < self._targets_until_s:
            self._apply_targets(w.time_s)
        imu = w.imu()
        joints = w.joint_state()
        feet = w.foot_states()
        left, right = feet['left'], feet['right']
        odom = w.odometry()
        cmd = g.command(w.time_s, imu, joints,
                        {'left': left.normal_force, 'right': right.normal_force}, odom.speed)
        w.set_joint_targets(cmd.positions, cmd.velocities)
        self.last_command = cmd
        torso = w.torso_state()
        legs = g.last_legs
        # The monitor's estimators and the servos' work (the cost of transport) run in
        # batches of ticks, vectorised.
        # The monitor sees the attitude as the controller estimates it (the IMU reports none).
        self.monitor.observe_readouts(cmd.phase, torso, joints, feet,
                                      replace(imu, orientation=g.attitude.quaternion),
                                      w.com_state(), legs)
        self._demands.append(g.speed_loop.demand)
        self._power.append((joints.efforts, joints.velocities))
        if len(self._power) == KEEP_TICKS:
            self._add_work()
        in_air = left.in_air() or right.in_air()
        self._air_ticks += in_air
        tilt = torso.tilt_rad
        if tilt > self._max_tilt:
            self._max_tilt = tilt
        if self.tick_index % self._every == 0:
            self._sample(w.time_s, torso, joints, feet, cmd, odom, legs, in_air, tilt)
        fall = self.fall
        if (tilt > fall.tilt_rad or torso.values[2] < fall.height_m
                or w.other_contacts()):
            if self.fell_at is None:
                self.fell_at = w.time_s
            if self.options.stop_on_fall:
                self._wall += time.perf_counter() - t0
                return False
        w.step(self.steps_per_tick)
        self.tick_index += 1
        self._wall += time.perf_counter() - t0
        if self.view is not None:
            self.view.update(w.time_s, torso.position, cmd.heading_rad)
        return not self.done

    def _apply_targets(self, time_s: float) -> None:
        """Give the gait the targets of the schedule's segment at ``time_s`` [s]."""
        k = self.schedule.index_at(time_s)
        segment = self.schedule.segments[k]
        self.gait.target_speed_mps = segment.speed_mps
        self.gait.target_yaw_rate_radps = segment.yaw_rate_radps
        start, end = self.schedule.bounds(k)
        self._targets_from_s = start - TIME_TOLERANCE_S
        self._targets_until_s = end - TIME_TOLERANCE_S

    def finish(self) -> dict:
        """Complete the record (the monitor's terms, the targets); return the summary."""
        terms = self.monitor.history
        rows = np.asarray(self._tick_rows, dtype=int)
        # One row a tick: the terms as they are, else those of the rows' ticks.
        every_tick = len(rows) == len(terms['F_p']) and self._every == 1
        for k, v in terms.items():
            v = np.asarray(v, dtype=float)
            self.record.set_column(f'eq17_{k}', v if every_tick else v[rows])
        speed, yaw_rate = self.schedule.targets(self.record.array('time_s'))
        self.record.set_column('target_speed_mps', speed)
        self.record.set_column('target_yaw_rate_radps', yaw_rate)
        self._add_work()
        return self._summary()

    def _add_work(self) -> None:
        """Add the servos' positive mechanical work [J] over the ticks kept in ``_power``."""
        if self._power:
            efforts, rates = (np.array(v)[:, :12] for v in zip(*self._power))
            self._work_j += float(np.maximum(efforts * rates, 0.0).sum()) * self._tick_s
            self._power = []

    def run(self, progress: Optional[Callable[[float], None]] = None,
            stop: Optional[Callable[[], bool]] = None) -> dict:
        """
        Run to the end (or the first fall) and return the summary.

        :param progress: called with the share of the ticks run, every 20 ticks and at 1.0
            when the run has reached its end.
        :param stop: asked after each tick; once it returns True the run ends there, and
            its summary says ``interrupted`` (see skate_ros.app.interrupt).
        """
        self.start()
        n = self.n_ticks
        while self.tick():
            if stop is not None and stop():
                self.interrupted = True
                break
            if progress and self.tick_index % 20 == 0:
                progress(self.tick_index / n)
        if progress and not self.interrupted:
            progress(1.0)
        return self.finish()

    def _sample(self, t, torso, joints, feet, cmd, odom, legs, in_air, tilt) -> None:
        push = cmd.phase.pushing
        ax, ay, az = legs.ankles[0 if push == 'left' else 1]
        hx, hy, hz = self._hips[push]
        x, y, z, qx, qy, qz, qw, vx, vy, vz, _, _, wz = torso.values
        row = self.record.row()
        row[:len(BASE_COLUMNS)] = (
            t, cmd.phase.step, x, y, z, qx, qy, qz, qw, vx, vy, vz, wz, math.degrees(tilt),
            odom.x, odom.speed, push == 'right', ax - hx, ay - hy, az - hz, cmd.splay_rad,
            cmd.capture_inside_m, cmd.holding, math.degrees(cmd.roll_rad),
            feet['left'].normal_force, feet['right'].normal_force, in_air)
        j, n = self._joint_col, self._n_joints
        row[j:j + 2 * n:2] = joints.positions
        row[j + 1:j + 2 * n:2] = joints.velocities
        w = self.world
        fill_topic_columns(row[self._topic_col:], torso, joints, feet, odom, w.imu(),
                           w.com_state())
        self._tick_rows.append(self.tick_index)

    def _summary(self) -> dict:
        w = self.world
        wall = self._wall
        torso = w.torso_state()
        sim = w.time_s
        distance = float(torso.position[0])
        speed = distance / sim if sim > 0 else 0.0
        g = self.robot.gravity_mps2
        ticks = max(1, int(round(sim / (self.steps_per_tick * w.dt))))
        travelled = float(np.hypot(torso.position[0], torso.position[1]))
        constant = self.schedule.is_constant
        drive = drive_summary(self.record, None if constant else self.schedule)
        return {
            'scenario': self.options.scenario,
            'seed': self.options.seed,
            'sim_time_s': sim,
            'interrupted': self.interrupted,
            'target_speed_mps': self.gait.params.target_speed_mps if constant else None,
            'target_yaw_rate_radps': (self.schedule.segments[0].yaw_rate_radps if constant
                                      else None),
            'distance_m': distance,
            'lateral_m': float(torso.position[1]),
            'mean_speed_mps': speed,
            'final_speed_mps': float(torso.linear_velocity[0]),
            'froude': speed * speed / (g * self.robot.leg_length_m),
            'sustained_speed_mps': self._sustained_speed(SUSTAINED_WINDOW_S),
            'speed_loop_saturated': self._speed_loop_saturated(),
            'speed_error_mps': drive['speed_error_mps'],
            'heading_change_deg': drive['heading_change_deg'],
            'turn_radius_m': drive['turn_radius_m'],
            'stopped_at_s': drive['stopped_at_s'],
            'end_error_m': drive['end_error_m'],
            'push_friction_use': self._push_friction_use(),
            'cycles': int(sim // self.gait.params.cycle_period_s),
            'fell': self.fell_at is not None,
            'fell_at_s': self.fell_at,
            'max_tilt_deg': math.degrees(self._max_tilt),
            'air_fraction': self._air_ticks / ticks,
            'cost_of_transport': (self._work_j / (self._mass_g * travelled)
                                  if travelled > 0.01 else None),
            'odometry_distance_m': w.odometry().x,
            'physics_steps_per_s': w.steps / wall if wall > 0 else None,
            'real_time_factor': sim / wall if wall > 0 else None,
            'eq17': self.monitor.summary(),
            'sensors': self.options.sensors,
            'world': self.world_draw.as_dict() if self.world_draw is not None else None,
        }

    def _speed_loop_saturated(self) -> bool:
        """
        Return True when the speed loop asked, on average, for more than its hardest stroke.

        Its demand (the effort before the clip to 0..1: integral plus proportional part)
        averaged more than 1 over the last :data:`SUSTAINED_WINDOW_S`: the skater pushed as
        hard as it can and the speed stayed short of the target, so a target it does not
        hold is beyond it in this world (friction, resistance, slope, payload). Not the
        effort's mean: short of the target the speed swings up within each stroke, the
        proportional part dips, and the clipped effort averaged 0.87-0.89 in two wide worlds
        at 0.92-0.94 m/s whose demand averaged 1.1-1.4.
        """
        demands = self._demands
        if not demands:
            return False
        return sum(demands) > len(demands)

    def _sustained_speed(self, window_s: float) -> float:
        """Return the torso's mean speed along x [m/s] over the run's last ``window_s``."""
        t, x = self.record.array('time_s'), self.record.array('x_m')
        if len(t) < 2:
            return 0.0
        k = int(np.searchsorted(t, t[-1] - window_s))
        k = min(k, len(t) - 2)
        return float((x[-1] - x[k]) / (t[-1] - t[k]))

    def _push_friction_use(self) -> float:
        """
        Return the median of F_p / N of the pushing skate while it pushes (steps 1-2, 4-5).

        F_p is its horizontal contact force, N its normal force (samples with N > 2 N).
        Near μ_f, the pushes are as hard as the skate's grip allows: its wheels begin to
        slide sideways.
        """
        step = self.record.array('step')
        right = self.record.array('pushing_right') > 0
        normal = np.where(right, self.record.array('right_fz_n'), self.record.array('left_fz_n'))
        f_p = self.record.array('eq17_F_p')
        pushing = np.isin(step, (1, 2, 4, 5)) & (normal > 2.0)
        return float(np.median(f_p[pushing] / normal[pushing])) if pushing.any() else 0.0

    def close(self) -> None:
        """Close the world."""
        self.world.close()


def run_skating(options: RunOptions, robot: Optional[Robot] = None,
                progress: Optional[Callable[[float], None]] = None,
                stop: Optional[Callable[[], bool]] = None) -> tuple:
    """
    Run once and return ``(summary, record)``; the world is closed afterwards.

    ``progress`` and ``stop`` are :meth:`SkateRun.run`'s: with ``stop`` (e.g. a
    :class:`skate_ros.app.interrupt.SignalStop`'s ``requested``) the run can end early, its
    summary and record then covering what was run.
    """
    run = SkateRun(options, robot)
    try:
        summary = run.run(progress, stop)
    finally:
        run.close()
    return summary, run.record
