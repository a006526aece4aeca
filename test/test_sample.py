"""The one-message sensor sample (/skate/sensor_sample): its layout, packing and checks."""

import math

import numpy as np
import pytest

from skate_ros.nodes import conversions as cv
from skate_ros.robot.description import load_robot, SIDES
from skate_ros.ros_io.sample import SampleError, SampleLayout
from skate_ros.sim.world import SkateWorld


@pytest.fixture(scope='module')
def world():
    """Return a world stepped for 0.3 s from standing, so that no readout is trivial."""
    w = SkateWorld(load_robot())
    w.step(300)
    yield w
    w.close()


def _pack(world, layout):
    """Pack the world's readouts as sim_node does; return the array and what went in."""
    js, imu, feet = world.joint_state(), world.imu(), world.foot_states()
    wrenches = {side: cv.wrench_in_foot(foot) for side, foot in feet.items()}
    odom = world.odometry()
    t = world.torso_state()
    com = world.com_state()
    truth = (t.position.tolist() + t.orientation.tolist()
             + t.linear_velocity_body.tolist() + t.angular_velocity_body.tolist()
             + com.position.tolist() + com.velocity.tolist())
    out = np.zeros(layout.size)
    layout.pack(out, 0.3, js, imu, {s: f for s, (f, _) in wrenches.items()},
                {s: m for s, (_, m) in wrenches.items()},
                (odom.x, odom.y, odom.yaw, odom.speed, odom.yaw_rate), truth)
    return out, js, imu, wrenches, odom, t


def test_a_sample_unpacks_to_the_numbers_of_the_standard_topics(world):
    """Every number the gait and the monitor read comes back bit for bit."""
    layout = SampleLayout(world.joint_names)
    out, js, imu, wrenches, odom, t = _pack(world, layout)
    got = layout.unpack(out)
    assert got.stamp_s == 0.3
    assert got.joints.names == world.joint_names
    for field in ('positions', 'velocities', 'efforts'):
        np.testing.assert_array_equal(getattr(got.joints, field), getattr(js, field))
    np.testing.assert_array_equal(got.imu.orientation, imu.orientation)
    np.testing.assert_array_equal(got.imu.angular_velocity, imu.angular_velocity)
    np.testing.assert_array_equal(got.imu.linear_acceleration, imu.linear_acceleration)
    for side in SIDES:
        np.testing.assert_array_equal(got.foot_forces[side], wrenches[side][0])
        np.testing.assert_array_equal(got.foot_torques[side], wrenches[side][1])
    assert got.odom == (odom.x, odom.y, odom.yaw, odom.speed, odom.yaw_rate)
    np.testing.assert_array_equal(got.truth_position, t.position)
    np.testing.assert_array_equal(got.truth_orientation, t.orientation)
    np.testing.assert_array_equal(got.truth_velocity_body, t.linear_velocity_body)
    np.testing.assert_array_equal(got.truth_angular_velocity_body, t.angular_velocity_body)
    com = world.com_state()
    np.testing.assert_array_equal(got.truth_com_position, com.position)
    np.testing.assert_array_equal(got.truth_com_velocity, com.velocity)
    assert min(f[2] for f, _ in wrenches.values()) > 0, 'both skates carry weight at rest'


def test_unpacking_copies_so_the_next_sample_does_not_change_the_last(world):
    """A controller keeps the last sample while the message buffer is refilled."""
    layout = SampleLayout(world.joint_names)
    out, *_ = _pack(world, layout)
    got = layout.unpack(out)
    before = got.joints.positions.copy()
    out[:] = 0.0
    np.testing.assert_array_equal(got.joints.positions, before)


def test_the_label_names_each_field_with_its_size():
    """``ros2 topic echo`` shows what each number is; the sizes add up to the data."""
    layout = SampleLayout(load_robot().leg_joint_names + load_robot().wheel_joint_names)
    fields = [f.rsplit(' ', 1) for f in layout.label.split(', ')]
    assert fields[0] == ['stamp_s', '1']
    assert ['joint_position', '16'] in fields
    assert sum(int(n) for _, n in fields) == layout.size == 1 + 3 * 16 + 46


def test_a_sample_of_another_robot_or_layout_is_refused_by_name():
    """Another joint count, a field renamed, more fields, more dimensions, a short array."""
    layout = SampleLayout(['a', 'b', 'c'])
    other = SampleLayout(['a', 'b'])
    layout.check([(layout.label, layout.size)], layout.size)     # its own: accepted
    with pytest.raises(SampleError, match="field 1 is 'joint_position 2', expected "
                                          "'joint_position 3'"):
        layout.check([(other.label, other.size)], other.size)
    with pytest.raises(SampleError, match="field 2 is 'speed 3'"):
        layout.check([(layout.label.replace('joint_velocity', 'speed'), layout.size)],
                     layout.size)
    with pytest.raises(SampleError, match='more fields'):
        layout.check([(layout.label + ', extra 1', layout.size + 1)], layout.size + 1)
    with pytest.raises(SampleError, match='2 dimensions, expected one'):
        layout.check([(layout.label, layout.size), ('x', 1)], layout.size)
    with pytest.raises(SampleError, match=f'carries {layout.size - 1} numbers'):
        layout.check([(layout.label, layout.size)], layout.size - 1)
    with pytest.raises(SampleError, match='carries 3 numbers'):
        layout.unpack(np.zeros(3))


@pytest.mark.parametrize('stamp', [math.nan, math.inf, -0.005])
def test_a_sample_with_a_bad_stamp_is_refused(stamp):
    """The stamp becomes the answer's header stamp: a NaN or negative one is refused."""
    layout = SampleLayout(['a'])
    data = np.zeros(layout.size)
    data[0] = stamp
    with pytest.raises(SampleError, match='stamp must be finite'):
        layout.unpack(data)
