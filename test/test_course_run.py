"""
``skate run --scenario course`` in process: the runner gives the gait each segment's targets.

One real run of the course's first 12.5 s (pybullet DIRECT): through its first change, from
the straight to the left turn. It checks that the targets the gait is given, and the record
of them, are the course's at every tick. A second runs the whole course, seed 0, against a
floor of how near its targets' end it stops (the bench measures the goal).
"""

import math

import numpy as np
import pytest

from skate_ros.app.csvio import read_run_csv, write_run_csv
from skate_ros.drive.course import COURSE
from skate_ros.drive.track import drive_summary
from skate_ros.run.runner import DEFAULT_DURATION_S, run_skating, RunOptions, SkateRun


@pytest.fixture(scope='module')
def course_run():
    """Return the ticks' (time, speed target, yaw-rate target), the summary, the run."""
    run = SkateRun(RunOptions(duration_s=12.5, scenario='course'))
    try:
        run.start()
        given = []
        while not run.done:
            t = run.world.time_s
            run.tick()
            given.append((t, run.gait.target_speed_mps, run.gait.target_yaw_rate_radps))
        summary = run.finish()
    finally:
        run.close()
    return np.array(given), summary, run


def test_every_tick_gives_the_gait_the_targets_in_force(course_run):
    given, _, _ = course_run
    assert given[-1, 0] > 12.0, 'the run must reach the first turn'
    speed, yaw = COURSE.targets(given[:, 0])
    np.testing.assert_array_equal(given[:, 1], speed)
    np.testing.assert_array_equal(given[:, 2], yaw)
    turning = given[:, 2] == 0.3
    assert given[turning, 0].min() == pytest.approx(12.0, abs=1e-6)
    assert not given[~turning, 0].max() > 12.0


def test_the_record_and_the_summary_carry_the_course(course_run, tmp_path):
    """The target columns, the summary's keys; the CSV read back gives the same numbers."""
    _, summary, run = course_run
    rec = run.record
    speed, yaw = COURSE.targets(rec.array('time_s'))
    np.testing.assert_array_equal(rec.array('target_speed_mps'), speed)
    np.testing.assert_array_equal(rec.array('target_yaw_rate_radps'), yaw)
    assert summary['scenario'] == 'course' and not summary['fell']
    assert summary['target_speed_mps'] is None and summary['target_yaw_rate_radps'] is None
    assert summary['stopped_at_s'] is None and summary['turn_radius_m'] is None
    assert math.isfinite(summary['end_error_m']) and math.isfinite(summary['speed_error_mps'])
    columns = read_run_csv(write_run_csv(rec, tmp_path / 'run.csv'))
    again = drive_summary(columns, COURSE)
    for key, value in again.items():
        assert summary[key] == pytest.approx(value, rel=1e-12), key


def test_the_whole_course_ends_standing_near_where_its_targets_put_it():
    """
    The whole course, seed 0: no fall, stopped, the end within 1.5 m of the targets'.

    A floor, not the goal (1 m; ``bench/bench_course.py --seeds 10`` measures it): until
    2026-12-18 the slow start and the turns' speed loss put seed 0's end 1.44 m off (0.79 m
    since, 0.76 m with the speed laws). On the realistic sensors and the controller's own
    attitude estimate it ends 1.31 m off (1.21 m on ideal sensors): the goal is not met on
    this seed, and the floor was 1.2 m before the sensors (issue 26's note).
    """
    summary, _ = run_skating(RunOptions(duration_s=DEFAULT_DURATION_S['course'],
                                        scenario='course'))
    assert not summary['fell'], summary['fell_at_s']
    assert summary['stopped_at_s'] is not None
    assert abs(summary['heading_change_deg']) < 15.0
    assert summary['end_error_m'] < 1.5, summary['end_error_m']
