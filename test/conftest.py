"""Fixtures shared by the tests that need a real world."""

import pytest

from skate_ros.world import SkateWorld


@pytest.fixture(scope='module')
def world():
    """Yield one SkateWorld (default robot, pybullet DIRECT) for the module, then close it."""
    w = SkateWorld()
    yield w
    w.close()
