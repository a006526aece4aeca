"""
Benchmark: SkateWorld's physics steps per second against raw pybullet stepping.

Both loops run the same URDF with the same client settings (time step, solver iterations,
friction, contact stiffness, wheel motors off) in the same process, and the same per-step
work: a 200 Hz control loop (12 position targets in, 16 joint states out, every 5
physics steps) and, every step, the reads ``SkateWorld.step`` makes internally (torso
velocity, 4 wheel states, the floor's contact points). The world does that through its
API, the raw loop with bare pybullet calls. Both live side by side and take turns in
chunks of ``--chunk`` steps, so they share the machine's noise; the best of the repeats
is reported, by wall clock (and real-time factor) and by this process's CPU time (which
a loaded machine disturbs less). Both end in the same, bit-identical state: the same
physics was done. Usage::

    python3 bench/bench_world.py [--steps 20000] [--repeats 3] [--chunk 500]
"""

import argparse
import gc
import math
from pathlib import Path
import sys
import time
from typing import Callable, Dict, List, Tuple

import numpy as np
import pybullet as pb

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # run from a checkout

from skate_ros.robot.description import load_robot, Robot  # noqa: E402
from skate_ros.sim.world import SkateWorld  # noqa: E402

CONTROL_EVERY = 5  # physics steps per control step: 1 kHz / 200 Hz


def control_targets(robot: Robot, n_updates: int, dt_control: float) -> np.ndarray:
    """Return ``n_updates`` × 12 leg targets [rad]: the standing pose with a slow squat."""
    names = list(robot.leg_joint_names)
    pose = np.array([robot.config.initial_pose.get(n, 0.0) for n in names])
    squat = np.zeros(12)
    for side in ('left', 'right'):
        squat[names.index(f'{side}_hip_pitch')] = -1.0
        squat[names.index(f'{side}_knee_pitch')] = 2.0
        squat[names.index(f'{side}_ankle_pitch')] = -1.0
    t = np.arange(n_updates) * dt_control
    return pose + 0.03 * np.sin(2 * math.pi * 1.0 * t)[:, None] * squat


class RawSkater:
    """The skater in a pybullet client set up with bare calls, as SkateWorld sets it up."""

    def __init__(self, robot: Robot) -> None:
        """Connect DIRECT and build the floor and the skater from ``robot``'s numbers."""
        wc = robot.config.world
        self.dt = 1.0 / wc.physics_rate_hz
        c = self.cid = pb.connect(pb.DIRECT)
        pb.setRealTimeSimulation(0, physicsClientId=c)
        pb.setGravity(0, 0, -wc.gravity_mps2, physicsClientId=c)
        pb.setPhysicsEngineParameter(fixedTimeStep=self.dt,
                                     numSolverIterations=wc.solver_iterations,
                                     contactBreakingThreshold=wc.contact_breaking_threshold_m,
                                     deterministicOverlappingPairs=1, physicsClientId=c)
        plane = pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=c)
        self.floor = pb.createMultiBody(0, plane, physicsClientId=c)
        pb.changeDynamics(self.floor, -1, lateralFriction=1.0, rollingFriction=0.0,
                          spinningFriction=0.0, restitution=0.0, physicsClientId=c)
        b = self.body = pb.loadURDF(str(robot.urdf_path), [0, 0, 1],
                                    flags=pb.URDF_USE_INERTIA_FROM_FILE, physicsClientId=c)
        index = {pb.getJointInfo(b, j, physicsClientId=c)[1].decode(): j
                 for j in range(pb.getNumJoints(b, physicsClientId=c))}
        self.leg = [index[n] for n in robot.leg_joint_names]
        self.wheels = [index[n] for n in robot.wheel_joint_names]
        self.all = self.leg + self.wheels
        pb.changeDynamics(b, -1, linearDamping=0.0, angularDamping=0.0,
                          maxJointVelocity=max([100.0] + [j.velocity
                                                          for j in robot.joints.values()]),
                          physicsClientId=c)
        for j in range(pb.getNumJoints(b, physicsClientId=c)):
            pb.changeDynamics(b, j, lateralFriction=robot.mu_f, restitution=0.0,
                              jointDamping=0.0, physicsClientId=c)
        for j in self.wheels:
            pb.changeDynamics(b, j, rollingFriction=robot.c_rr * robot.wheel_radius_m,
                              spinningFriction=0.0,
                              contactStiffness=wc.wheel_stiffness_npm,
                              contactDamping=wc.wheel_damping_nspm, physicsClientId=c)
        pb.setJointMotorControlArray(b, self.wheels, pb.VELOCITY_CONTROL,
                                     forces=[0.0] * len(self.wheels), physicsClientId=c)
        self.kp = robot.config.servo.position_gain
        self.kd = robot.config.servo.velocity_gain
        self.effort = [robot.joints[n].effort for n in robot.leg_joint_names]
        self.vmax = [robot.joints[n].velocity for n in robot.leg_joint_names]
        pose = [robot.config.initial_pose.get(n, 0.0) for n in robot.leg_joint_names]
        for j, q in zip(self.leg, pose):
            pb.resetJointState(b, j, q, 0.0, physicsClientId=c)
        lowest = min(s[0][2] for s in pb.getLinkStates(b, self.wheels, physicsClientId=c))
        pb.resetBasePositionAndOrientation(b, [0, 0, 1 - (lowest - robot.wheel_radius_m)],
                                           [0, 0, 0, 1], physicsClientId=c)
        self.set_targets(pose)

    def set_targets(self, q) -> None:
        """Send 12 position targets [rad] to the leg motors, as SkateWorld does."""
        c, b = self.cid, self.body
        for k, j in enumerate(self.leg):
            pb.setJointMotorControl2(b, j, pb.POSITION_CONTROL, targetPosition=float(q[k]),
                                     targetVelocity=0.0, positionGain=self.kp,
                                     velocityGain=self.kd, force=self.effort[k],
                                     maxVelocity=self.vmax[k], physicsClientId=c)

    def close(self) -> None:
        """Disconnect the client."""
        pb.disconnect(physicsClientId=self.cid)


def world_chunk(world: SkateWorld, targets: np.ndarray) -> Callable[[int, int], None]:
    """Return a function running SkateWorld steps k0..k1 with the 200 Hz control loop."""
    def run(k0: int, k1: int) -> None:
        for k in range(k0, k1):
            if k % CONTROL_EVERY == 0:
                world.set_joint_targets(targets[k // CONTROL_EVERY])
                world.joint_state()
            world.step(1)
    return run


def raw_chunk(raw: RawSkater, targets: np.ndarray) -> Callable[[int, int], None]:
    """Return a function running bare pybullet steps k0..k1 with the same per-step work."""
    c, b, floor, wheels, every = raw.cid, raw.body, raw.floor, raw.wheels, raw.all

    def run(k0: int, k1: int) -> None:
        for k in range(k0, k1):
            if k % CONTROL_EVERY == 0:
                raw.set_targets(targets[k // CONTROL_EVERY])
                pb.getJointStates(b, every, physicsClientId=c)
            pb.stepSimulation(physicsClientId=c)
            pb.getBaseVelocity(b, physicsClientId=c)
            pb.getJointStates(b, wheels, physicsClientId=c)
            pb.getContactPoints(b, floor, physicsClientId=c)
    return run


def world_state(world: SkateWorld) -> np.ndarray:
    """Return the world's joint positions and torso pose."""
    t = world.torso_state()
    return np.concatenate([world.joint_state().positions, t.position, t.orientation])


def raw_state(raw: RawSkater) -> np.ndarray:
    """Return the raw skater's joint positions and torso pose, in the same order."""
    pos, orn = pb.getBasePositionAndOrientation(raw.body, physicsClientId=raw.cid)
    joints = [s[0] for s in pb.getJointStates(raw.body, raw.all, physicsClientId=raw.cid)]
    return np.concatenate([joints, pos, orn])


def one_repeat(robot: Robot, targets: np.ndarray, steps: int, chunk: int,
               flip: bool) -> Tuple[Dict[str, float], Dict[str, float], Dict[str, np.ndarray]]:
    """Run both loops from fresh, alternating chunks; return wall and CPU seconds, states."""
    world, raw = SkateWorld(robot), RawSkater(robot)
    try:
        loops = {'world': world_chunk(world, targets), 'raw': raw_chunk(raw, targets)}
        wall = dict.fromkeys(loops, 0.0)
        cpu = dict.fromkeys(loops, 0.0)
        gc.collect()
        gc.disable()
        try:
            for n, k0 in enumerate(range(0, steps, chunk)):
                k1 = min(steps, k0 + chunk)
                for name in (('world', 'raw') if (n % 2 == 0) != flip else ('raw', 'world')):
                    w0, c0 = time.perf_counter(), time.process_time()
                    loops[name](k0, k1)
                    wall[name] += time.perf_counter() - w0
                    cpu[name] += time.process_time() - c0
        finally:
            gc.enable()
        states = {'world': world_state(world), 'raw': raw_state(raw)}
    finally:
        world.close()
        raw.close()
    return wall, cpu, states


def main(argv: List[str] = None) -> int:
    """Run the benchmark and print both rates, their ratio and the real-time factors."""
    parser = argparse.ArgumentParser(description=__doc__.strip().split('\n')[0])
    parser.add_argument('--steps', type=int, default=20000,
                        help='physics steps per run (default 20000 = 20 s simulated)')
    parser.add_argument('--repeats', type=int, default=3,
                        help='runs of both loops; the best counts (default 3)')
    parser.add_argument('--chunk', type=int, default=500,
                        help='steps each loop runs before the other takes its turn')
    args = parser.parse_args(argv)
    if args.steps < CONTROL_EVERY or args.repeats < 1 or args.chunk < 1:
        parser.error('--steps must be >= 5, --repeats and --chunk >= 1')
    robot = load_robot()
    dt = 1.0 / robot.config.world.physics_rate_hz
    targets = control_targets(robot, args.steps // CONTROL_EVERY + 1, CONTROL_EVERY * dt)
    best_wall = {'world': math.inf, 'raw': math.inf}
    best_cpu = dict(best_wall)
    for r in range(args.repeats):
        wall, cpu, states = one_repeat(robot, targets, args.steps, args.chunk, r % 2 == 1)
        for name in best_wall:
            best_wall[name] = min(best_wall[name], wall[name])
            best_cpu[name] = min(best_cpu[name], cpu[name])
        print(f'  repeat {r + 1}: world {args.steps / wall["world"]:6.0f} steps/s, '
              f'raw {args.steps / wall["raw"]:6.0f} steps/s (wall clock)', flush=True)
    same = np.array_equal(states['world'], states['raw'])
    gap = float(np.max(np.abs(states['world'] - states['raw'])))
    rate = {name: args.steps / s for name, s in best_wall.items()}
    cpu_rate = {name: args.steps / s for name, s in best_cpu.items()}
    print(f'steps per run      {args.steps} ({args.steps * dt:g} s simulated, dt {dt:g} s), '
          f'chunks of {args.chunk} alternating, best of {args.repeats}')
    print('                   wall clock        real-time factor   CPU time')
    for name, label in (('world', 'SkateWorld'), ('raw', 'raw pybullet')):
        print(f'{label:<18} {rate[name]:8.0f} steps/s  {rate[name] * dt:8.2f}         '
              f'{cpu_rate[name]:8.0f} steps/s')
    print(f'ratio world / raw  {rate["world"] / rate["raw"]:8.3f}          (goal >= 0.9)'
          f'      {cpu_rate["world"] / cpu_rate["raw"]:8.3f}')
    print(f'same final state   {"yes, bit-identical" if same else f"no (max gap {gap:.3g})"}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
