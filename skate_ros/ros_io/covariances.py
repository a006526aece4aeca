"""
What the standard messages' covariances say: the odometry's, the truth's, the IMU's.

Plain numbers, no rclpy: sim_node fills its messages from these (through
skate_ros.nodes.conversions) and ``skate run`` its ``run.mcap`` (skate_ros.app.mcap_record),
so both carry the same. Each variance is in the message's own units and frame: REP 105's
``odom`` → ``base_link`` for the odometries (x, y, z [m²], roll, pitch, yaw [rad²]; the
twist's in [m²/s², rad²/s²]), REP 145's sensor frame for the IMU.
"""

from typing import List, Sequence, Tuple

# Wheel odometry's variances: a skate slips sideways and its heading comes from the gyro.
ODOM_POSE_VARIANCE = (0.01, 0.01, 1e6, 1e6, 1e6, 0.05)      # x, y, z, roll, pitch, yaw
ODOM_TWIST_VARIANCE = (0.01, 0.05, 1e6, 1e6, 1e6, 0.01)     # vx, vy, vz, wx, wy, wz
TRUTH_VARIANCE = (1e-9,) * 6
#: The centre of mass's: its position and velocity exact; no orientation, no angular rate.
COM_VARIANCE = (1e-9,) * 3 + (1e6,) * 3
#: REP 145's covariance of an estimate the message does not carry (its first element -1).
NO_ESTIMATE = [-1.0] + [0.0] * 8


def diagonal(variances: Sequence[float]) -> List[float]:
    """Return a row-major covariance matrix (n×n, flattened) with ``variances`` on its diagonal."""
    n = len(variances)
    out = [0.0] * (n * n)
    for i, v in enumerate(variances):
        out[i * n + i] = float(v)
    return out


def imu_variances(sensors) -> Tuple[Tuple[float, ...], Tuple[float, ...]]:
    """
    Return the gyro's and the accelerometer's variances per axis, from the sensor model.

    Each is a sample's white noise (density² × rate) plus the turn-on bias² (the part is
    not calibrated: the controller calibrates it itself).

    :param sensors: a :class:`skate_ros.robot.sensors.SensorSpec`.
    """
    k, rate = sensors.noise_scale, sensors.imu_rate_hz
    gyro = (k * sensors.gyro_noise_density) ** 2 * rate + (k * sensors.gyro_bias_radps) ** 2
    accel = (k * sensors.accel_noise_density) ** 2 * rate + (k * sensors.accel_bias_mps2) ** 2
    return (gyro,) * 3, (accel,) * 3
