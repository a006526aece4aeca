"""
Benchmark: ``skate run``'s loop against raw pybullet stepping with the same pybullet work.

The skate run (world + gait + monitor + record, one process) and a bare pybullet client
of the same URDF with the same settings run side by side in this process, in alternating
chunks of control ticks, so they share the machine's noise. The raw loop makes exactly
the pybullet calls the run makes (per physics step: ``stepSimulation``, the base
velocity, the wheels' joint states, the floor's contact points; per control tick: 12
servo targets in, the 16 joint states, the base pose and twist, the six foot links'
states and the wheel states out) and replays the run's own servo targets, so it does the
same physics; everything the run does beyond those calls (gait, balance, kinematics,
monitor, readout processing, recording) is what the ratio charges. Goal (issue 9): the
run's physics steps/s at least 0.8 × the raw loop's. The ratio reported is the median
over the chunks (each chunk's raw time over its run time), which a burst of load on a
shared machine moves less than the totals; the best of the repeats counts.

It then times what ``skate run --out`` adds after the loop: the CSV and summary, and the
plots (goal: all figures together at most 3 s). Usage::

    python3 bench/bench_loop.py [--duration 20] [--chunk 50] [--repeats 2]
"""

import argparse
import gc
import json
from pathlib import Path
import sys
import tempfile
import time
from typing import Dict, List

import numpy as np
import pybullet as pb

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # run from a checkout
sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_world import RawSkater  # noqa: E402, I100
from results import record  # noqa: E402, I100
from skate_ros.robot.description import load_robot, Robot  # noqa: E402
from skate_ros.run.runner import RunOptions, SkateRun  # noqa: E402

GOAL_RATIO = 0.8
GOAL_PLOTS_S = 3.0


class RawLoop:
    """A bare pybullet skater that replays servo targets with the run's pybullet calls."""

    def __init__(self, robot: Robot, steps_per_tick: int) -> None:
        """Set the client up as SkateWorld does (bench_world.RawSkater)."""
        self.raw = RawSkater(robot)
        self.n = steps_per_tick
        r = self.raw
        index = {pb.getJointInfo(r.body, j, physicsClientId=r.cid)[1].decode(): j
                 for j in range(pb.getNumJoints(r.body, physicsClientId=r.cid))}
        self.feet = [index[f'{s}_{j}'] for s in ('left', 'right')
                     for j in ('ankle_roll', 'front_wheel', 'rear_wheel')]

    def tick(self, targets: List[float], rates: List[float]) -> None:
        """One control tick: the run's reads, 12 targets in, then its physics steps."""
        r = self.raw
        c, b = r.cid, r.body
        pb.getBasePositionAndOrientation(b, physicsClientId=c)      # imu, torso truth
        pb.getBaseVelocity(b, physicsClientId=c)
        pb.getJointStates(b, r.all, physicsClientId=c)              # encoders
        pb.getLinkStates(b, self.feet, computeForwardKinematics=True, physicsClientId=c)
        pb.getJointStates(b, r.wheels, physicsClientId=c)           # foot states
        for k, j in enumerate(r.leg):                               # servo targets
            pb.setJointMotorControl2(b, j, pb.POSITION_CONTROL, targetPosition=targets[k],
                                     targetVelocity=rates[k], positionGain=r.kp,
                                     velocityGain=r.kd, force=r.effort[k],
                                     maxVelocity=r.vmax[k], physicsClientId=c)
        for _ in range(self.n):
            pb.stepSimulation(physicsClientId=c)
            pb.getBaseVelocity(b, physicsClientId=c)
            pb.getJointStates(b, r.wheels, physicsClientId=c)
            pb.getContactPoints(b, r.floor, physicsClientId=c)

    def close(self) -> None:
        """Disconnect."""
        self.raw.close()


def loop_ratio(duration_s: float, chunk: int) -> Dict[str, float]:
    """Run the skate run and the raw loop in alternating chunks; return their rates."""
    robot = load_robot()
    run = SkateRun(RunOptions(duration_s=duration_s, seed=0))
    raw = RawLoop(robot, run.steps_per_tick)
    wall = {'run': 0.0, 'raw': 0.0}
    cpu = dict(wall)
    ticks = 0
    chunk_ratios = []
    world = run.world
    try:
        run.start()
        gc.collect()
        gc.disable()
        going = True
        while going:
            # The run's chunk first: the raw loop replays the targets it sent.
            sent = []
            w0, c0 = time.perf_counter(), time.process_time()
            w_run = w0
            for _ in range(chunk):
                going = run.tick()
                sent.append((world.joint_targets.tolist(), world.joint_target_rates.tolist()))
                if not going:
                    break
            wall['run'] += time.perf_counter() - w0
            cpu['run'] += time.process_time() - c0
            w_run = time.perf_counter() - w_run
            w0, c0 = time.perf_counter(), time.process_time()
            for targets, rates in sent:
                raw.tick(targets, rates)
            wall['raw'] += time.perf_counter() - w0
            cpu['raw'] += time.process_time() - c0
            if len(sent) == chunk:
                chunk_ratios.append((time.perf_counter() - w0) / w_run)
            ticks += len(sent)
    finally:
        gc.enable()
    summary = run.finish()
    same = world.torso_state().position.tolist() == list(
        pb.getBasePositionAndOrientation(raw.raw.body, physicsClientId=raw.raw.cid)[0])
    run.close()
    raw.close()
    steps = ticks * run.steps_per_tick
    return {'steps': steps, 'run_wall': steps / wall['run'], 'raw_wall': steps / wall['raw'],
            'run_cpu': steps / cpu['run'], 'raw_cpu': steps / cpu['raw'],
            'summary_rate': summary['physics_steps_per_s'], 'fell': summary['fell'],
            'same_state': same, 'ratio_median': float(np.median(chunk_ratios))}


def output_costs(duration_s: float) -> Dict[str, float]:
    """Return the seconds ``skate run --out`` spends after its loop: CSV + summary, plots."""
    from skate_ros.app.commands import write_outputs
    run = SkateRun(RunOptions(duration_s=duration_s, seed=0))
    try:
        summary = run.run()
    finally:
        run.close()
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        write_outputs(summary, run.record, Path(tmp) / 'a', plots=False)
        t1 = time.perf_counter()
        write_outputs(summary, run.record, Path(tmp) / 'b', plots=True)
        t2 = time.perf_counter()
    return {'csv_summary_s': t1 - t0, 'plots_s': (t2 - t1) - (t1 - t0)}


def main(argv: List[str] = None) -> int:
    """Run the benchmark and print the figures (and a JSON line of them)."""
    ap = argparse.ArgumentParser(description=__doc__.strip().split('\n')[0])
    ap.add_argument('--duration', type=float, default=20.0, help='simulated seconds per run')
    ap.add_argument('--chunk', type=int, default=50, help='control ticks per turn')
    ap.add_argument('--repeats', type=int, default=2, help='runs; the best ratio counts')
    a = ap.parse_args(argv)
    if a.duration <= 0 or a.chunk < 1 or a.repeats < 1:
        ap.error('--duration must be > 0, --chunk and --repeats >= 1')
    best = None
    for r in range(a.repeats):
        res = loop_ratio(a.duration, a.chunk)
        res['ratio_wall'] = res['run_wall'] / res['raw_wall']
        res['ratio_cpu'] = res['run_cpu'] / res['raw_cpu']
        print(f'  repeat {r + 1}: skate run {res["run_wall"]:6.0f} steps/s, raw '
              f'{res["raw_wall"]:6.0f} steps/s, ratio {res["ratio_wall"]:.3f} (wall), '
              f'{res["ratio_cpu"]:.3f} (CPU), median over chunks {res["ratio_median"]:.3f}',
              flush=True)
        if best is None or res['ratio_median'] > best['ratio_median']:
            best = res
    costs = output_costs(a.duration)
    print(f'skate run loop     {best["run_wall"]:8.0f} steps/s (summary physics_steps_per_s '
          f'{best["summary_rate"]:.0f}), {a.duration:g} s simulated, fell: {best["fell"]}')
    print(f'raw pybullet       {best["raw_wall"]:8.0f} steps/s, same pybullet calls, the '
          f'run\'s targets replayed (same final torso position: {best["same_state"]})')
    ok = 'met' if best['ratio_median'] >= GOAL_RATIO else 'NOT met'
    print(f'goal 1 ratio       {best["ratio_median"]:8.3f} median over chunks of '
          f'{a.chunk} ticks (whole run: {best["ratio_wall"]:.3f} wall clock, '
          f'{best["ratio_cpu"]:.3f} CPU time; goal >= {GOAL_RATIO}: {ok})')
    ok = 'met' if costs['plots_s'] <= GOAL_PLOTS_S else 'NOT met'
    print(f'goal 4 plots       {costs["plots_s"]:8.2f} s for all figures; CSV + summary '
          f'{costs["csv_summary_s"]:.2f} s (goal <= {GOAL_PLOTS_S:g} s: {ok})')
    print(json.dumps({'loop_ratio_median': best['ratio_median'],
                      'loop_ratio_wall': best['ratio_wall'], 'loop_ratio_cpu': best['ratio_cpu'],
                      'run_steps_per_s': best['run_wall'], 'raw_steps_per_s': best['raw_wall'],
                      'plots_s': costs['plots_s'], 'csv_summary_s': costs['csv_summary_s']}))
    command = 'python3 bench/bench_loop.py' + ''.join(f' {x}' for x in (argv or sys.argv[1:]))
    path = record('loop', [
        {'what': f'skate run loop vs raw pybullet (same calls, its targets replayed), '
                 f'{a.duration:g} s, best of {a.repeats}',
         'measured': f'ratio {best["ratio_median"]:.3f} (median over {a.chunk}-tick chunks; '
                     f'whole run {best["run_wall"]:.0f} vs {best["raw_wall"]:.0f} steps/s, '
                     f'{best["ratio_wall"]:.3f}; CPU time {best["ratio_cpu"]:.3f})',
         'goal': f'>= {GOAL_RATIO}'},
        {'what': 'all figures of skate run --out', 'measured': f'{costs["plots_s"]:.2f} s',
         'goal': f'<= {GOAL_PLOTS_S:g} s'},
        {'what': 'run.csv + summary.json', 'measured': f'{costs["csv_summary_s"]:.2f} s',
         'goal': '-'}], command)
    print(f'wrote {path}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
