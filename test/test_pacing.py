"""The sample and the standard topics at rates of their own, paced (skate_ros.ros_io.pacing)."""

import pytest
from skate_ros.ros_io.pacing import Outbox, Pacer, PublishPlan, steps_per


def test_steps_per_rounds_to_whole_physics_steps():
    assert steps_per(1000.0, 200.0) == 5
    assert steps_per(1000.0, 100.0) == 10
    assert steps_per(1000.0, 300.0) == 3        # 3.33 steps: the nearest whole number
    assert steps_per(1000.0, 2000.0) == 1       # never less than one step
    with pytest.raises(ValueError):
        steps_per(1000.0, 0.0)


def _instants(plan, chunks):
    """Return the physics steps at which samples and state fall due over ``chunks``."""
    steps, samples, states = 0, [], []
    for _ in range(chunks):
        steps += plan.chunk_steps
        sample, state = plan.advance()
        if sample:
            samples.append(steps)
        if state:
            states.append(steps)
    return samples, states


def test_the_default_rates_publish_the_state_with_every_other_sample():
    plan = PublishPlan(5, 10)           # 200 Hz samples, 100 Hz state, 1 kHz physics
    assert plan.chunk_steps == 5        # the timer at the sample rate, as before
    samples, states = _instants(plan, 8)
    assert samples == [5, 10, 15, 20, 25, 30, 35, 40]
    assert states == [10, 20, 30, 40]


def test_a_state_rate_above_the_sample_rate_gets_every_one_of_its_instants():
    plan = PublishPlan(5, 2)            # 200 Hz samples, 500 Hz state, 1 kHz physics
    assert plan.chunk_steps == 1
    samples, states = _instants(plan, 20)
    assert samples == [5, 10, 15, 20]
    assert states == list(range(2, 21, 2))


def test_a_restart_makes_now_a_sample_instant():
    plan = PublishPlan(5, 10)
    plan.advance()
    assert plan.at_sample
    plan.restart()
    assert plan.at_sample and plan.steps == 0
    plan = PublishPlan(5, 2)
    plan.advance()
    assert not plan.at_sample
    plan.restart()
    assert plan.at_sample
    assert _instants(plan, 10) == ([5, 10], [2, 4, 6, 8, 10])


def test_a_plan_refuses_a_period_that_is_not_whole_steps():
    for bad in ((0, 5), (5, 2.5), (-1, 1)):
        with pytest.raises(ValueError):
            PublishPlan(*bad)


def test_a_pacer_steps_on_its_deadlines_and_makes_up_a_late_one():
    pacer = Pacer(0.005)
    pacer.start(10.0)
    assert pacer.due(10.0)
    pacer.done()
    assert not pacer.due(10.004)        # the next one is at 10.005
    assert pacer.due(10.005)
    pacer.done()
    # Late by two and a half periods: the three chunks due are stepped at once ...
    stepped = 0
    while pacer.due(10.0225):
        pacer.done()
        stepped += 1
    assert stepped == 3
    # ... and the schedule is the one it started with: nothing lost.
    assert pacer.next == pytest.approx(10.025)
    assert pacer.given_up_s == 0.0


def test_a_pacer_gives_up_a_lag_beyond_its_limit():
    pacer = Pacer(0.005, max_lag_s=0.1)
    pacer.start(0.0)
    assert pacer.due(1.0)               # a second late: given up, not made up in a burst
    assert pacer.given_up_s == pytest.approx(1.0)
    pacer.done()
    assert not pacer.due(1.001)
    assert pacer.next == pytest.approx(1.005)


def test_a_pacer_with_a_lead_steps_that_far_ahead_and_keeps_the_deadlines():
    # Chunks of 1 ms, samples every 5: a chunk may be stepped up to 5 ms before its
    # deadline, and the deadline it is given is still its own.
    pacer = Pacer(0.001, lead_s=0.005)
    pacer.start(10.0)
    deadlines = []
    while pacer.due(10.0):
        deadlines.append(pacer.next)
        pacer.done()
    assert deadlines == pytest.approx([10.0, 10.001, 10.002, 10.003, 10.004, 10.005])
    assert not pacer.due(10.0)
    assert pacer.due(10.001) and pacer.next == pytest.approx(10.006)
    with pytest.raises(ValueError):
        Pacer(0.001, lead_s=-0.001)


def test_an_outbox_hands_out_what_is_due_in_order_and_holds_the_rest():
    box = Outbox()
    for k in range(4):
        box.hold(10.0 + 0.001 * k, f'chunk {k}')
    assert list(box.due(9.9)) == []
    assert list(box.due(10.0015)) == ['chunk 0', 'chunk 1']
    assert len(box) == 2
    assert list(box.due(float('inf'))) == ['chunk 2', 'chunk 3']
    assert len(box) == 0


def test_a_pacer_must_start_and_have_a_period():
    pacer = Pacer(0.001)
    with pytest.raises(RuntimeError):
        pacer.due(0.0)
    pacer.start(0.0)
    pacer.stop()
    assert pacer.next is None
    with pytest.raises(ValueError):
        Pacer(0.0)
    with pytest.raises(ValueError):
        Pacer(0.01, max_lag_s=0.001)
