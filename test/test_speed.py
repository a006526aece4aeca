"""
The speed loop: the gait holds the speed it is asked for (``skate run --speed V``).

Real runs from rest (pybullet, free torso); floors of behaviour, not timings.
"""

import json

import numpy as np
import pytest

from skate_ros.cli import main
from skate_ros.config import ConfigError
from skate_ros.runner import run_skating, RunOptions


def last_window_speed(record, window_s: float) -> float:
    """Return the torso's mean forward speed [m/s] over the record's last ``window_s``."""
    t, x = record.array('time_s'), record.array('x_m')
    k = int(np.searchsorted(t, t[-1] - window_s))
    return float((x[-1] - x[k]) / (t[-1] - t[k]))


def test_speed_0_4_is_held_over_the_last_10_s():
    """Asked for 0.4 m/s, a 30 s run from rest holds 0.36-0.44 m/s over its last 10 s."""
    summary, record = run_skating(RunOptions(duration_s=30.0, seed=1, target_speed_mps=0.4))
    assert not summary['fell']
    assert summary['target_speed_mps'] == 0.4
    assert 0.36 <= last_window_speed(record, 10.0) <= 0.44
    assert summary['speed_error_mps'] < 0.1
    # The lifted return stays: it does not hold the speed by shuffling.
    assert summary['air_fraction'] >= 0.1


def test_above_the_target_it_glides():
    """Asked for 0.2 m/s, it does not run away: a 20 s run stays well below the default's."""
    slow, rec_slow = run_skating(RunOptions(duration_s=20.0, seed=2, target_speed_mps=0.2))
    assert not slow['fell']
    assert last_window_speed(rec_slow, 5.0) < 0.3


@pytest.mark.parametrize('speed', ['-0.1', 'nan', '5'])
def test_a_bad_speed_is_refused_naming_the_parameter(speed, capsys):
    """``skate run --speed`` out of gait.target_speed_mps's range exits 2 and names it."""
    assert main(['run', '--duration', '1', '--speed', speed]) == 2
    assert 'target_speed_mps' in capsys.readouterr().err


def test_the_speed_loop_parameters_are_checked():
    """A run asked for a speed out of range is refused with a ConfigError."""
    with pytest.raises(ConfigError, match='target_speed_mps'):
        run_skating(RunOptions(duration_s=1.0, target_speed_mps=-1.0))


def test_summary_reports_the_target(capsys):
    """The JSON summary carries the target and the steady-state error."""
    assert main(['run', '--duration', '3', '--speed', '0.3', '--json']) == 0
    s = json.loads(capsys.readouterr().out)
    assert s['target_speed_mps'] == 0.3
    assert s['speed_error_mps'] is not None and s['speed_error_mps'] >= 0.0


def test_asked_to_stop_it_glides_to_a_stop_standing():
    """At 0.5 m/s, asked for 0, it is below 0.05 m/s within 6 s and has not fallen."""
    from skate_ros.gait.params import with_changes
    from skate_ros.runner import SkateRun
    run = SkateRun(RunOptions(duration_s=22.0, seed=2, target_speed_mps=0.5))
    try:
        run.start()
        world, gait = run.world, run.gait
        while run.tick() and world.time_s < 14.0:
            pass
        assert world.torso_state().linear_velocity[0] > 0.35       # it was skating
        gait.params = with_changes(gait.params, 'test', target_speed_mps=0.0)
        while run.tick() and world.time_s < 20.0:
            pass
        assert run.fell_at is None
        assert abs(world.torso_state().linear_velocity[0]) < 0.05
        feet = world.foot_states()
        assert feet['left'].contacts > 0 and feet['right'].contacts > 0   # both skates down
    finally:
        run.close()
