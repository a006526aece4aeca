"""The simulator/controller lockstep (skate_ros.ros_io.lockstep): plain Python, no ROS."""

import pytest

from skate_ros.ros_io.lockstep import ENGAGE_AFTER, Lockstep, PeriodGate, SampleSync

DT = 0.005      # sample period [s]


def answered_run(lock: Lockstep, samples: int, t0: float = 0.0) -> float:
    """Publish ``samples`` samples, each answered before the next; return the next stamp."""
    t = t0
    for _ in range(samples):
        lock.published(t, wall=t)
        assert lock.answer(t) is False
        assert lock.may_step(wall=t + 0.001)
        t += DT
    return t


def test_waits_for_the_answer_once_a_controller_answers_in_a_row():
    lock = Lockstep(timeout_s=0.25)
    t = answered_run(lock, ENGAGE_AFTER)
    assert lock.engaged
    lock.published(t, wall=10.0)
    assert not lock.may_step(wall=10.01), 'engaged: must wait for the answer to its sample'
    assert lock.answer(t - DT) is False, 'an answer to an older sample does not count'
    assert not lock.may_step(wall=10.02)
    assert lock.answer(t) is True, 'the answer came after the step was due: step at once'
    assert lock.may_step(wall=10.03), 'answered: may step'
    assert lock.timeouts == 0


def test_a_controller_slower_than_the_samples_engages_it_and_then_keeps_up():
    """Each answer one sample late at first: that is the controller lockstep is for."""
    lock = Lockstep(timeout_s=0.25)
    t = 0.0
    for k in range(ENGAGE_AFTER):
        lock.published(t, wall=t)
        if k:
            assert lock.answer(t - DT) is False, 'a late answer to the sample before'
        assert lock.may_step(wall=t + 0.004), 'not engaged yet: the sim steps on'
        t += DT
    assert not lock.engaged
    lock.published(t, wall=t)
    assert lock.answer(t - DT) is False, 'late, but the samples before are all answered'
    assert lock.engaged
    assert not lock.may_step(wall=t + 0.004), 'engaged: wait for the answer to this one'
    assert lock.answer(t) is True and lock.may_step(wall=t + 0.01)


def test_a_controller_that_does_not_answer_every_sample_never_slows_the_sim():
    lock = Lockstep(timeout_s=0.25)
    t = 0.0
    for k in range(200):         # a controller at 1/4 of the sample rate
        lock.published(t, wall=t)
        if k % 4 == 0:
            lock.answer(t)
        assert lock.may_step(wall=t + 0.004), f'sample {k} held up'
        t += DT
    assert not lock.engaged


def test_a_silent_controller_stalls_the_sim_one_timeout_at_most():
    lock = Lockstep(timeout_s=0.25)
    t = answered_run(lock, ENGAGE_AFTER + 2)
    lock.published(t, wall=100.0)
    assert not lock.may_step(wall=100.2)
    assert lock.may_step(wall=100.26), 'past the timeout: step on without the answer'
    assert lock.timeouts == 1 and not lock.engaged
    lock.published(t + DT, wall=100.27)
    assert lock.may_step(wall=100.271), 'disengaged: no more waiting'
    answered_run(lock, ENGAGE_AFTER, t0=t + 2 * DT)
    assert lock.engaged, 'a controller answering in a row again engages it again'


def test_disabled_never_waits():
    lock = Lockstep(enabled=False)
    t = answered_run(lock, 10)
    lock.published(t, wall=0.0)
    assert lock.may_step(wall=0.0) and not lock.engaged


def test_bad_timeout_is_refused():
    with pytest.raises(ValueError, match='timeout'):
        Lockstep(timeout_s=0.0)


def test_sample_sync_needs_every_source_at_one_stamp():
    sync = SampleSync(('imu', 'joints', 'left', 'right'), min_period_s=DT)
    assert sync.update('imu', 0.0) is None
    assert sync.update('joints', 0.0) is None
    assert sync.update('left', 0.0) is None
    assert sync.update('right', 0.0) is True, 'complete: compute'
    assert sync.update('right', 0.0) is None, 'a sample sent again is handled once'
    # The next sample arrives in another order, one source lagging behind.
    assert sync.update('left', DT) is None
    assert sync.update('imu', DT) is None
    assert sync.update('right', DT) is None
    assert sync.update('joints', DT) is True


def test_sample_sync_keeps_to_its_period_and_answers_the_samples_between():
    sync = SampleSync(('joints',), min_period_s=0.005)
    what = [sync.update('joints', k * 0.002) for k in range(8)]    # samples at 500 Hz
    assert what == [True, False, False, True, False, False, True, False]


def test_sample_sync_refuses_an_unknown_source():
    sync = SampleSync(('imu',), min_period_s=DT)
    with pytest.raises(KeyError, match='odom'):
        sync.update('odom', 0.0)


def test_period_gate_takes_a_sample_at_most_once_a_period():
    gate = PeriodGate(0.005)
    stamps = [k * 0.002 for k in range(11)]        # samples every 2 ms
    assert [t for t in stamps if gate.due(t)] == pytest.approx([0.0, 0.006, 0.012, 0.018])
    assert not gate.due(stamps[9]), 'the same sample again (a paused simulator)'


def test_period_gate_takes_every_sample_of_its_own_period():
    gate = PeriodGate(0.005)
    assert all(gate.due(k * 0.005) for k in range(100)), 'rounding must not skip one'
    assert gate.skipped == 0


def test_period_gate_counts_the_periods_that_brought_no_sample():
    gate = PeriodGate(0.005)
    for t in (0.0, 0.005, 0.020, 0.025, 0.036):     # 0.010, 0.015 and 0.030 missing
        assert gate.due(t)
    assert gate.skipped == 3


def test_period_gate_starts_again_on_an_earlier_stamp():
    gate = PeriodGate(0.005)
    assert gate.due(10.0) and not gate.due(10.001)
    assert gate.due(0.0), 'a restarted simulator: its first sample is taken'
    assert not gate.due(0.004) and gate.due(0.005)
    with pytest.raises(ValueError):
        PeriodGate(0.0)
