"""CdrLayout: many samples of one message layout, byte for byte mcap-ros2-support's CDR."""

import numpy as np
import pytest

from skate_ros.ros_io.cdr_layout import cdr_encode, CdrLayout


def _wrench(v):
    return {'header': {'stamp': {'sec': v[0], 'nanosec': v[1]}, 'frame_id': 'left_foot_link'},
            'wrench': {'force': {'x': v[2], 'y': v[3], 'z': v[4]},
                       'torque': {'x': v[5], 'y': v[6], 'z': v[7]}}}


def test_each_sample_is_the_librarys_encoding_of_its_message():
    layout = CdrLayout('geometry_msgs/msg/WrenchStamped', _wrench,
                       ('<i4', '<u4') + ('<f8',) * 6)
    rng = np.random.default_rng(1)
    rows = np.column_stack([rng.integers(0, 2 ** 31 - 1, 5), rng.integers(0, 10 ** 9, 5),
                            rng.normal(size=(5, 6)) * 100])
    rows[0, 2:] = (np.nan, np.inf, -0.0, 0.0, 1e-320, -1e300)
    for row, data in zip(rows, layout.encode(rows)):
        v = [int(row[0]), int(row[1])] + row[2:].tolist()
        assert data == cdr_encode('geometry_msgs/msg/WrenchStamped', _wrench(v))


def test_a_number_the_message_leaves_out_is_refused():
    """A maker that drops a number cannot be laid out: the error names which."""
    with pytest.raises(ValueError, match='number 7'):
        CdrLayout('geometry_msgs/msg/WrenchStamped', lambda v: _wrench(list(v[:7]) + [0.0]),
                  ('<i4', '<u4') + ('<f8',) * 6)


def test_rows_of_the_wrong_width_are_refused():
    layout = CdrLayout('rosgraph_msgs/msg/Clock',
                       lambda v: {'clock': {'sec': v[0], 'nanosec': v[1]}}, ('<i4', '<u4'))
    assert layout.size == 12        # the CDR header and two 4-byte integers
    with pytest.raises(ValueError, match='expected 2 numbers per sample'):
        layout.encode(np.zeros((3, 3)))
