"""
The same physics: a seeded run's state after a fixed number of steps equals a stored one.

``test/data/reference_state.json`` holds the torso pose and twist and the 16 joints of a
seeded skating run (gait, balance and world in one process) after ``STEPS`` physics steps.
A change that is only meant to make the code faster must leave them as they are, to 1e-9
(m, rad, m/s, rad/s). A change that is meant to alter behaviour regenerates the file
(``python3 test/test_reference_state.py --write``) and says in its commit which and why.
"""

import json
from pathlib import Path
import sys

import numpy as np

from skate_ros.run.runner import RunOptions, SkateRun

REFERENCE = Path(__file__).resolve().parent / 'data' / 'reference_state.json'
SEED = 3
DURATION_S = 6.0     # through the crouch, the start ramp and the first full strokes
TOLERANCE = 1e-9


def seeded_state() -> dict:
    """Run the seeded skater for DURATION_S and return its state (plain lists)."""
    run = SkateRun(RunOptions(duration_s=DURATION_S, seed=SEED, stop_on_fall=False))
    try:
        run.run()
        torso = run.world.torso_state()
        joints = run.world.joint_state()
        return {'steps': run.world.steps,
                'position': torso.position.tolist(),
                'orientation': torso.orientation.tolist(),
                'linear_velocity': torso.linear_velocity.tolist(),
                'angular_velocity': torso.angular_velocity.tolist(),
                'joint_positions': joints.positions.tolist(),
                'joint_velocities': joints.velocities.tolist()}
    finally:
        run.close()


def test_seeded_state_matches_reference():
    """After the stored number of steps the seeded run is where it was, to 1e-9."""
    ref = json.loads(REFERENCE.read_text())
    now = seeded_state()
    assert now['steps'] == ref['steps']
    # It skated: the reference is not a robot standing still.
    assert ref['position'][0] > 0.2
    for key in ('position', 'orientation', 'linear_velocity', 'angular_velocity',
                'joint_positions', 'joint_velocities'):
        diff = np.max(np.abs(np.asarray(now[key]) - np.asarray(ref[key])))
        assert diff <= TOLERANCE, f'{key} differs from the reference by {diff:.3g}'


if __name__ == '__main__':
    if '--write' in sys.argv:
        REFERENCE.write_text(json.dumps(seeded_state(), indent=1) + '\n')
        print(f'wrote {REFERENCE}')
