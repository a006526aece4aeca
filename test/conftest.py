"""
Fixtures shared by the tests: real worlds, standing readouts, a check of a drawn PNG.

``world`` has the configuration's (realistic) sensors; ``ideal_world`` the same robot
with :meth:`SensorSpec.ideal` sensors, for tests of the physics and of the readouts'
arithmetic rather than of the sensor model.
"""

from pathlib import Path
from typing import Callable

import matplotlib.image
import numpy as np
import pytest

from skate_ros.robot.sensors import SensorSpec
from skate_ros.sim.world import SkateWorld

PNG_MAGIC = b'\x89PNG\r\n\x1a\n'


@pytest.fixture(scope='module')
def world():
    """Yield one SkateWorld (default robot, pybullet DIRECT) for the module, then close it."""
    w = SkateWorld()
    yield w
    w.close()


@pytest.fixture(scope='module')
def ideal_world():
    """Yield one SkateWorld with ideal sensors (no noise, bias, quantisation or delay)."""
    w = SkateWorld(sensors=SensorSpec.ideal())
    assert w.sensors.is_ideal
    yield w
    w.close()


@pytest.fixture(scope='module')
def standing_inputs():
    """
    Return what the gait senses of the default robot standing still for 0.2 s.

    ``(imu, joints, forces)``: the IMU sample, the joint encoders and each skate's normal
    force [N] by side; the IMU reads the torso level and not turning.
    """
    with SkateWorld() as w:
        w.step(200)
        feet = w.foot_states()
        return w.imu(), w.joint_state(), {s: f.normal_force for s, f in feet.items()}


def assert_drawn_png(path: Path) -> None:
    """
    Assert that ``path`` is a PNG that shows a plot with data drawn on it.

    The image is decoded, not just sniffed: it must be at least 300 × 200 pixels, not
    blank (luminance standard deviation over 0.05) and carry colour: over 0.3 % of its
    pixels coloured (max − min channel over 0.2). Axes, ticks and text are black or grey;
    the data lines and fills are in colour. A figure with its axes, labels and legends
    but no data (every line NaN) has about 0.07 % coloured pixels (its legend swatches);
    the package's figures have 0.7-2 %.
    """
    path = Path(path)
    assert path.is_file(), path
    assert path.read_bytes()[:8] == PNG_MAGIC, f'{path} is not a PNG'
    image = matplotlib.image.imread(str(path))
    assert image.ndim == 3 and image.shape[0] >= 200 and image.shape[1] >= 300, (
        path, image.shape)
    rgb = image[..., :3].astype(float)
    assert float(np.std(rgb.mean(axis=2))) > 0.05, f'{path} is blank'
    coloured = float(np.mean(rgb.max(axis=2) - rgb.min(axis=2) > 0.2))
    assert coloured > 0.003, f'{path}: only {coloured:.2%} of its pixels carry data colours'


@pytest.fixture
def drawn_png() -> Callable[[Path], None]:
    """Return :func:`assert_drawn_png`: call it with a PNG's path."""
    return assert_drawn_png
