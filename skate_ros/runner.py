"""
The in-process skating run that ``skate run`` (and the benchmarks) use.

World and gait in one process, stepped in a fixed ratio: ``physics_rate_hz /
control_rate_hz`` physics steps per gait tick. The gait sees only what a real robot senses
(IMU, encoders, foot contact forces, wheel odometry); the run records ground truth beside it
for the summary, the CSV and the plots.
"""

from dataclasses import dataclass, field
import math
import time
from typing import Callable, Dict, List, Optional

import numpy as np

from skate_ros.gait.kinematics import LegKinematics
from skate_ros.gait.params import with_changes
from skate_ros.gait.skating import DShapeGait
from skate_ros.monitor import Eq17Monitor
from skate_ros.robot import load_robot, Robot
from skate_ros.world import SkateWorld

SCENARIOS = ('default', 'paper')


@dataclass
class RunOptions:
    """What to run: duration [s], seed, scenario, and where to sample the record."""

    duration_s: float = 20.0
    seed: int = 0
    scenario: str = 'default'
    gui: bool = False
    frames: Optional[int] = None      # record this many evenly spaced frames (paper: 100)
    stop_on_fall: bool = True


SUSTAINED_WINDOW_S = 5.0   # sustained_speed_mps: the mean speed over the run's last 5 s


@dataclass
class RunRecord:
    """Per-tick samples of a run (numpy arrays after :meth:`SkateRun.run`)."""

    columns: Dict[str, list] = field(default_factory=dict)

    def add(self, **values) -> None:
        """Append one sample."""
        for k, v in values.items():
            self.columns.setdefault(k, []).append(v)

    def array(self, key: str) -> np.ndarray:
        """Return one column as an array."""
        return np.asarray(self.columns.get(key, []), dtype=float)


def perturbation(seed: int) -> np.ndarray:
    """Return the seeded initial twist (vx, vy, wz) [m/s, m/s, rad/s]; seed 0 gives none."""
    if seed == 0:
        return np.zeros(3)
    rng = np.random.default_rng(seed)
    return rng.uniform([-0.05, -0.05, -0.1], [0.05, 0.05, 0.1])


class SkateRun:
    """A world, a gait and the equation-(17) monitor, run together in one process."""

    def __init__(self, options: RunOptions, robot: Optional[Robot] = None) -> None:
        """Build the world and the gait for ``options`` (scenario 'paper': 5 s, 2 cycles)."""
        if options.scenario not in SCENARIOS:
            raise ValueError(f'scenario must be one of {SCENARIOS}, got {options.scenario!r}')
        if not (math.isfinite(options.duration_s) and options.duration_s > 0):
            raise ValueError(f'duration must be > 0 s, got {options.duration_s!r}')
        self.options = options
        self.robot = robot or load_robot()
        self.gait = DShapeGait(self.robot)
        if options.scenario == 'paper':
            # The paper: 5 s in which the six steps run twice, sampled at 100 frames. The
            # strokes get longer; the air return keeps its configured duration.
            p = self.gait.params
            stroke = options.duration_s / 4.0
            air = (1.0 - p.ground_fraction) * p.stroke_period_s
            self.gait = DShapeGait(self.robot, with_changes(
                p, 'scenario paper', stroke_period_s=stroke,
                ground_fraction=max(0.05, 1.0 - air / stroke)))
            options.frames = options.frames or 100
        self.world = SkateWorld(self.robot, gui=options.gui)
        ratio = self.robot.config.world.physics_rate_hz / self.gait.params.control_rate_hz
        if abs(ratio - round(ratio)) > 1e-9:
            raise ValueError('world.physics_rate_hz must be a whole multiple of '
                             f'gait.control_rate_hz, got {ratio:g}')
        self.steps_per_tick = int(round(ratio))
        self.kin = LegKinematics(self.robot)
        self.monitor = Eq17Monitor(self.robot, 1.0 / self.gait.params.control_rate_hz)
        self.record = RunRecord()

    def run(self, progress: Optional[Callable[[float], None]] = None) -> dict:
        """Run to the end (or the first fall) and return the summary."""
        o, w, g = self.options, self.world, self.gait
        b = g.balance
        w.reset(perturbation=perturbation(o.seed))
        g.reset()
        self.monitor.reset()
        dt_tick = self.steps_per_tick * w.dt
        n_ticks = int(round(o.duration_s / dt_tick))
        every = max(1, n_ticks // o.frames) if o.frames else 1
        air_ticks = 0
        max_tilt = 0.0
        fell_at = None
        start = time.perf_counter()
        for tick in range(n_ticks):
            imu = w.imu()
            joints = w.joint_state()
            feet = w.foot_states()
            odom = w.odometry()
            cmd = g.command(w.time_s, imu, joints,
                            {s: f.normal_force for s, f in feet.items()}, odom.speed)
            w.set_joint_targets(cmd.positions, cmd.velocities)
            torso = w.torso_state()
            terms = self.monitor.update(cmd.phase, torso, joints, feet, imu)
            in_air = any(f.in_air() for f in feet.values())
            air_ticks += in_air
            max_tilt = max(max_tilt, torso.tilt_rad)
            if tick % every == 0:
                self._sample(w.time_s, torso, joints, feet, cmd, odom, terms, in_air)
            if progress and tick % 20 == 0:
                progress(w.time_s / o.duration_s)
            if (torso.tilt_rad > b.fallen_tilt_rad or torso.position[2] < b.fallen_height_m
                    or w.other_contacts()):
                fell_at = w.time_s
                if o.stop_on_fall:
                    break
            w.step(self.steps_per_tick)
        wall = time.perf_counter() - start
        if progress:
            progress(1.0)
        return self._summary(wall, air_ticks, max_tilt, fell_at)

    def _sample(self, t, torso, joints, feet, cmd, odom, terms, in_air) -> None:
        push = cmd.phase.pushing
        q = joints.positions
        hip = self.kin.hip[push]
        ankle = self.kin.forward(push, q[:6] if push == 'left' else q[6:12])[0] - hip
        row = {'time_s': t, 'step': cmd.phase.step,
               'x_m': torso.position[0], 'y_m': torso.position[1], 'z_m': torso.position[2],
               'qx': torso.orientation[0], 'qy': torso.orientation[1],
               'qz': torso.orientation[2], 'qw': torso.orientation[3],
               'vx_mps': torso.linear_velocity[0], 'vy_mps': torso.linear_velocity[1],
               'vz_mps': torso.linear_velocity[2], 'wz_radps': torso.angular_velocity[2],
               'tilt_deg': math.degrees(torso.tilt_rad), 'odom_x_m': odom.x,
               'odom_speed_mps': odom.speed, 'pushing_right': int(push == 'right'),
               'push_ankle_x_m': ankle[0], 'push_ankle_y_m': ankle[1],
               'push_ankle_z_m': ankle[2], 'splay_rad': cmd.splay_rad,
               'capture_inside_m': cmd.capture_inside_m, 'holding': int(cmd.holding),
               'roll_deg': math.degrees(cmd.roll_rad),
               'left_fz_n': feet['left'].normal_force,
               'right_fz_n': feet['right'].normal_force, 'foot_in_air': int(in_air)}
        for name, pos, vel in zip(joints.names, joints.positions, joints.velocities):
            row[f'{name}_pos'] = pos
            row[f'{name}_vel'] = vel
        row.update({f'eq17_{k}': v for k, v in terms.items()})
        self.record.add(**row)

    def _summary(self, wall: float, air_ticks: int, max_tilt: float,
                 fell_at: Optional[float]) -> dict:
        w = self.world
        torso = w.torso_state()
        sim = w.time_s
        distance = float(torso.position[0])
        speed = distance / sim if sim > 0 else 0.0
        g = self.robot.gravity_mps2
        ticks = max(1, int(round(sim / (self.steps_per_tick * w.dt))))
        return {
            'scenario': self.options.scenario,
            'seed': self.options.seed,
            'sim_time_s': sim,
            'distance_m': distance,
            'lateral_m': float(torso.position[1]),
            'mean_speed_mps': speed,
            'final_speed_mps': float(torso.linear_velocity[0]),
            'froude': speed * speed / (g * self.robot.leg_length_m),
            'sustained_speed_mps': self._sustained_speed(SUSTAINED_WINDOW_S),
            'push_friction_use': self._push_friction_use(),
            'cycles': int(sim // self.gait.params.cycle_period_s),
            'fell': fell_at is not None,
            'fell_at_s': fell_at,
            'max_tilt_deg': math.degrees(max_tilt),
            'air_fraction': air_ticks / ticks,
            'odometry_distance_m': w.odometry().x,
            'physics_steps_per_s': w.steps / wall if wall > 0 else None,
            'real_time_factor': sim / wall if wall > 0 else None,
            'eq17': self.monitor.summary(),
        }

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
                progress: Optional[Callable[[float], None]] = None) -> tuple:
    """Run once and return ``(summary, record)``; the world is closed afterwards."""
    run = SkateRun(options, robot)
    try:
        summary = run.run(progress)
    finally:
        run.close()
    return summary, run.record


def record_columns(record: RunRecord) -> List[str]:
    """Return the CSV column names of a record, in order."""
    return list(record.columns)
