"""The sensor models (skate_ros.robot.sensors) as the world applies them, and their settings."""

import math
import random

import numpy as np
import pybullet as pb
import pytest

from skate_ros.robot.config import ConfigError
from skate_ros.robot.description import load_robot
from skate_ros.robot.sensors import ImuModel, joint_step_rad, sensor_spec, SensorSpec
from skate_ros.sim.world import SkateWorld

G = 9.81


def _standing(spec: SensorSpec, seconds: float = 1.0, seed: int = 0):
    """
    Return the IMU samples of the skater standing still for ``seconds``, one per 5 ms.

    After 1.5 s of settling: placed on the floor, the skater pitches on its compliant
    wheels at up to 4e-3 rad/s for about a second.
    """
    with SkateWorld(sensors=spec) as w:
        w.reset(seed=seed)
        w.step(1500)
        out = []
        for _ in range(int(round(seconds / 0.005))):
            w.step(5)
            out.append(w.imu())
        return out


def test_a_raw_imu_reports_no_orientation_and_its_ideal_part_reads_g_up():
    """Ideal: +g along z and no rate at rest; the orientation is NaN (REP 145: none)."""
    samples = _standing(SensorSpec.ideal(), 0.2)
    last = samples[-1]
    assert np.all(np.isnan(last.orientation))
    np.testing.assert_allclose(last.linear_acceleration, [0.0, 0.0, G], atol=0.02)
    np.testing.assert_allclose(last.angular_velocity, [0.0, 0.0, 0.0], atol=1e-3)
    assert last.accel_window_s == pytest.approx(0.005)


def test_the_realistic_imu_has_its_datasheet_noise_and_a_turn_on_bias():
    """
    Standing still 2 s, the gyro spreads as its noise density says, about a seeded bias.

    The spread is density·sqrt(rate) (BMI088: 3.4e-3 rad/s at 200 Hz); the mean is a
    turn-on bias drawn per seed (another seed, another bias).
    """
    spec = SensorSpec()
    a = np.array([s.angular_velocity for s in _standing(spec, 2.0, seed=1001)])
    b = np.array([s.angular_velocity for s in _standing(spec, 2.0, seed=1002)])
    sigma = spec.gyro_noise_density * math.sqrt(spec.imu_rate_hz)
    assert np.all(np.abs(a.std(axis=0) / sigma - 1.0) < 0.2), a.std(axis=0)
    assert np.abs(a.mean(axis=0) - b.mean(axis=0)).max() > 5 * sigma / math.sqrt(len(a))
    accel = np.array([s.linear_acceleration for s in _standing(spec, 2.0, seed=1001)])
    assert abs(np.linalg.norm(accel.mean(axis=0)) - G) < 0.2


def test_a_mounting_error_turns_the_gyro_and_the_accelerometer_alike():
    """Mounted 2 deg off in roll, the ideal part reads gravity turned by 2 deg about x."""
    spec = SensorSpec.ideal().with_changes(mount_rpy_deg=[2.0, 0.0, 0.0])
    f = _standing(spec, 0.2)[-1].linear_acceleration
    roll = math.degrees(math.atan2(f[1], f[2]))     # read as a torso rolled by +2 deg
    assert roll == pytest.approx(2.0, abs=0.05)
    # A yaw rate read in axes rolled by 2 deg leaks into the part's y axis.
    gyro, accel = ImuModel(spec, random.Random(0)).sample((0.0, 0.0, 1.0), (0.0, 0.0, G))
    c, s = math.cos(math.radians(2.0)), math.sin(math.radians(2.0))
    np.testing.assert_allclose(gyro, (0.0, s, c), atol=1e-12)
    np.testing.assert_allclose(accel, (0.0, G * s, G * c), atol=1e-12)


def test_joint_encoders_count_whole_steps_and_read_one_step_late():
    """14-bit positions (multiples of 2 pi / 2**14), as the joints were 1 ms (a step) ago."""
    spec = SensorSpec.ideal().with_changes(joint_resolution_bits=14.0, joint_latency_s=0.001)
    step = joint_step_rad(spec)
    with SkateWorld(sensors=spec) as w:
        w.reset(forward_speed=0.5)
        w.step(4)
        before = [s[0] for s in pb.getJointStates(w.body, w._all, physicsClientId=w.client_id)]
        w.step(1)
        read = w.joint_state().positions
    counts = read / step
    np.testing.assert_allclose(counts, np.round(counts), atol=1e-9)
    np.testing.assert_allclose(read, before, atol=step / 2 + 1e-12)
    assert np.abs(read[-4:] - np.asarray(before[-4:])).max() < step   # the wheels' too


def test_the_wheel_odometry_counts_the_encoders():
    """Rolling at 0.5 m/s on 12-bit wheel encoders, the odometry's speed is within a count."""
    spec = SensorSpec.ideal().with_changes(wheel_counts_per_rev=4096.0)
    with SkateWorld(sensors=spec) as w:
        w.reset(forward_speed=0.5)
        w.step(100)
        odom = w.odometry()
        true = w.torso_state().linear_velocity[0]
    count = 2 * math.pi / 4096 * w.robot.wheel_radius_m / (5 * w.dt)
    assert abs(odom.speed - true) < count + 0.01


@pytest.mark.parametrize('change, words', [
    ({'gyro_noise_density': -1.0}, 'sensors.gyro_noise_density must be in'),
    ({'mount_rpy_deg': [0.5, 0.0]}, 'sensors.mount_rpy_deg must be [roll, pitch, yaw]'),
    ({'mount_rpy_deg': [0.5, 0.0, 45.0]}, 'sensors.mount_rpy_deg[2] must be in'),
    ({'gyro_nosie_density': 1e-4}, "unknown sensor figure(s) ['gyro_nosie_density']"),
    ({'model': 'perfect'}, "sensors.model must be one of ('realistic', 'ideal')"),
])
def test_a_bad_sensors_section_is_refused_by_name(change, words):
    """Each bad figure is refused with its name and why."""
    raw = dict(load_robot().config.raw)
    raw['sensors'] = dict(raw['sensors'], **change)
    with pytest.raises(ConfigError) as err:
        sensor_spec(raw, 'skater.yaml')
    assert words in str(err.value)


def test_the_configuration_is_the_realistic_model_and_ideal_has_no_error():
    """config/skater.yaml's sensors: is the realistic model; ideal adds no error at all."""
    spec = sensor_spec(load_robot().config.raw)
    assert spec == SensorSpec() and not spec.is_ideal
    assert sensor_spec(load_robot().config.raw, model='ideal').is_ideal


def test_an_imu_rate_the_physics_cannot_keep_is_refused():
    """The physics rate must be a whole multiple of the IMU's."""
    with pytest.raises(ValueError, match='sensors.imu_rate_hz'):
        SkateWorld(sensors=SensorSpec.ideal().with_changes(imu_rate_hz=300.0))
