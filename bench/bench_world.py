"""
Benchmark: SkateWorld's physics steps per second against raw pybullet stepping.

Both loops run the same URDF with the same client settings (time step, solver iterations,
friction, contact stiffness, wheel motors off) in the same process, and the same per-step
work: a 200 Hz control loop (12 position targets in, 16 joint states out, every 5
physics steps) and, every step, the reads ``SkateWorld.step`` makes internally (torso
velocity, 4 wheel states, the floor's contact points). The world does that through its
API, the raw loop with bare pybullet calls. Runs are interleaved to share the machine's
noise; the best of the repeats is reported. Usage::

    python3 bench/bench_world.py [--steps 20000] [--repeats 3]
"""

import argparse
import gc
import math
from pathlib import Path
import sys
import time
from typing import Callable, List, Tuple

import numpy as np
import pybullet as pb

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # run from a checkout

from skate_ros.robot import load_robot, Robot  # noqa: E402
from skate_ros.world import SkateWorld  # noqa: E402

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


def run_world(robot: Robot, targets: np.ndarray, steps: int) -> Tuple[float, np.ndarray]:
    """Time ``steps`` SkateWorld steps with the 200 Hz loop; return (seconds, state)."""
    world = SkateWorld(robot)
    try:
        gc.collect()
        t0 = time.perf_counter()
        for k in range(steps):
            if k % CONTROL_EVERY == 0:
                world.set_joint_targets(targets[k // CONTROL_EVERY])
                world.joint_state()
            world.step(1)
        elapsed = time.perf_counter() - t0
        t = world.torso_state()
        state = np.concatenate([world.joint_state().positions, t.position, t.orientation])
    finally:
        world.close()
    return elapsed, state


def run_raw(robot: Robot, targets: np.ndarray, steps: int) -> Tuple[float, np.ndarray]:
    """Time ``steps`` bare pybullet steps with the same per-step work; (seconds, state)."""
    raw = RawSkater(robot)
    c, b, floor, wheels, every = raw.cid, raw.body, raw.floor, raw.wheels, raw.all
    try:
        gc.collect()
        t0 = time.perf_counter()
        for k in range(steps):
            if k % CONTROL_EVERY == 0:
                raw.set_targets(targets[k // CONTROL_EVERY])
                pb.getJointStates(b, every, physicsClientId=c)
            pb.stepSimulation(physicsClientId=c)
            pb.getBaseVelocity(b, physicsClientId=c)
            pb.getJointStates(b, wheels, physicsClientId=c)
            pb.getContactPoints(b, floor, physicsClientId=c)
        elapsed = time.perf_counter() - t0
        pos, orn = pb.getBasePositionAndOrientation(b, physicsClientId=c)
        joints = [s[0] for s in pb.getJointStates(b, every, physicsClientId=c)]
        state = np.concatenate([joints, pos, orn])
    finally:
        raw.close()
    return elapsed, state


def main(argv: List[str] = None) -> int:
    """Run the benchmark and print both rates, their ratio and the real-time factors."""
    parser = argparse.ArgumentParser(description=__doc__.strip().split('\n')[0])
    parser.add_argument('--steps', type=int, default=20000,
                        help='physics steps per run (default 20000 = 20 s simulated)')
    parser.add_argument('--repeats', type=int, default=3,
                        help='runs of each loop, interleaved; the best counts (default 3)')
    args = parser.parse_args(argv)
    if args.steps < CONTROL_EVERY or args.repeats < 1:
        parser.error('--steps must be >= 5 and --repeats >= 1')
    robot = load_robot()
    dt = 1.0 / robot.config.world.physics_rate_hz
    targets = control_targets(robot, args.steps // CONTROL_EVERY + 1, CONTROL_EVERY * dt)
    runners: List[Tuple[str, Callable]] = [('world', run_world), ('raw', run_raw)]
    times = {name: [] for name, _ in runners}
    states = {}
    for r in range(args.repeats):
        for name, run in (runners if r % 2 == 0 else runners[::-1]):
            elapsed, states[name] = run(robot, targets, args.steps)
            times[name].append(elapsed)
            print(f'  run {r + 1} {name:<5} {args.steps / elapsed:8.0f} steps/s', flush=True)
    rate = {name: args.steps / min(t) for name, t in times.items()}
    same = np.array_equal(states['world'], states['raw'])
    gap = float(np.max(np.abs(states['world'] - states['raw'])))
    print(f'steps per run      {args.steps} ({args.steps * dt:g} s simulated, dt {dt:g} s), '
          f'best of {args.repeats}')
    print(f'SkateWorld         {rate["world"]:8.0f} steps/s   real-time factor '
          f'{rate["world"] * dt:6.2f}')
    print(f'raw pybullet       {rate["raw"]:8.0f} steps/s   real-time factor '
          f'{rate["raw"] * dt:6.2f}')
    print(f'ratio world / raw  {rate["world"] / rate["raw"]:8.3f}   (goal >= 0.9)')
    print(f'same final state   {"yes, bit-identical" if same else f"no (max gap {gap:.3g})"}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
