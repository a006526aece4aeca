"""The legs' FK: the scalar walk of the URDF's chains agrees with the general matrix walk."""

import numpy as np

from skate_ros.gait.kinematics import LegKinematics
from skate_ros.robot.description import load_robot


def test_scalar_and_matrix_walks_give_the_same_frames_and_com():
    """For random angles both FK paths give the same ankles, feet and CoM (1e-12)."""
    robot = load_robot()
    fast, general = LegKinematics(robot), LegKinematics(robot)
    assert fast._principal is not None          # the URDF's axes are frame axes
    general._principal = None                   # force the matrix walk
    rng = np.random.default_rng(7)
    for _ in range(50):
        q_left, q_right = rng.uniform(-1.0, 1.0, 6), rng.uniform(-1.0, 1.0, 6)
        a, b = fast.frames(q_left, q_right), general.frames(q_left, q_right)
        np.testing.assert_allclose(a.com, b.com, rtol=0, atol=1e-12)
        for side in ('left', 'right'):
            np.testing.assert_allclose(a.ankle(side), b.ankle(side), rtol=0, atol=1e-12)
            np.testing.assert_allclose(a.foot(side), b.foot(side), rtol=0, atol=1e-12)


def test_frames_are_recomputed_when_the_angles_change():
    """The per-tick cache answers the same angles, never different ones."""
    kin = LegKinematics(load_robot())
    q = np.zeros(6)
    first = kin.frames(q, q)
    assert kin.frames(q.copy(), q.copy()) is first
    bent = q.copy()
    bent[3] = 0.8                               # the left knee
    assert kin.frames(bent, q).ankle('left')[2] > first.ankle('left')[2]
