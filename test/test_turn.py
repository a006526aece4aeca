"""Turning: a yaw-rate target turns the skater the way it asks, and nothing winds up."""

import math

import pytest

from skate_ros.gait.attitude import START_S
from skate_ros.gait.skating import DShapeGait
from skate_ros.robot.description import load_robot
from skate_ros.run.runner import run_skating, RunOptions, SkateRun
from skate_ros.run.turn_trial import turn_trial

#: A turn at 0.4 m/s must reach 90 deg within this share of the time the rate implies: a
#: floor. Issue 11's goal is +-15 %, which about half of bench_turn's 0.4 m/s turns meet;
#: which seeds do shifts with the state at the turn (bench/RESULTS.md, turn).
TURN_TIME_FLOOR = 0.5


@pytest.fixture(scope='module')
def robot():
    return load_robot()


@pytest.mark.parametrize('rate, seed', [(0.3, 1001), (-0.3, 1002)])
def test_a_yaw_rate_turns_the_skater_that_way_without_a_fall(rate, seed):
    # From rest at the default speed, asked for 0.3 rad/s from the start: the turn is
    # taken in once the strokes are full-size (from start_ramp_s, 2 s); it must turn at
    # least 45° that way in 14 s of skating (after the IMU's calibration, standing), and
    # not fall.
    summary, _ = run_skating(RunOptions(duration_s=14.0 + START_S, seed=seed,
                                        target_yaw_rate_radps=rate))
    assert not summary['fell'], summary['fell_at_s']
    assert math.copysign(1.0, rate) * summary['heading_change_deg'] >= 45.0, summary
    # It went round a curve toward that side, not on the spot.
    assert math.copysign(1.0, rate) * summary['lateral_m'] >= 1.0, summary['lateral_m']


def test_without_a_yaw_rate_the_heading_holds():
    summary, _ = run_skating(RunOptions(duration_s=12.0, seed=1001, target_speed_mps=0.4))
    assert not summary['fell']
    assert abs(summary['heading_change_deg']) <= 20.0, summary['heading_change_deg']


def test_the_commanded_heading_does_not_wind_up_ahead_of_a_skater_that_does_not_turn(
        robot, standing_inputs):
    # The IMU says the skater never turns: the commanded heading stops turn_lead_limit_rad
    # ahead, and the landing skates are never asked to point more than
    # turn_landing_limit_rad round, however long it goes on.
    gait = DShapeGait(robot)
    gait.target_yaw_rate_radps = 0.5
    imu, joints, forces = standing_inputs
    b = gait.balance
    bound = min(b.turn_lead_limit_rad + 0.5 * b.turn_lead_s, b.turn_landing_limit_rad)
    landing = []
    for k in range(int(30.0 / gait.dt)):
        cmd = gait.command(k * gait.dt, imu, joints, forces, 0.4)
        landing.append(gait.steering.land_rel)
    assert max(landing) == pytest.approx(bound, abs=1e-3)
    assert cmd.heading_rad == pytest.approx(b.turn_lead_limit_rad, abs=1e-3)


def _steer(gait, time_s, imu_yaw):
    """Steer ``gait`` as its command does, at the IMU heading ``imu_yaw`` [rad]."""
    return gait.steering.steer(time_s, imu_yaw, gait.target_yaw_rate_radps or 0.0,
                               gait.speed_loop.speed_mps, gait._target_mps())


def _landings(gait, standing_inputs, speed_mps):
    """
    Run ``gait`` 12 s on the standing inputs at odometry speed ``speed_mps``.

    Returns each skate's (turn relative to the torso, lead asked) as it is set down
    (late in its air phase): ``(left, right)``.
    """
    imu, joints, forces = standing_inputs
    landed = {}
    for k in range(int(12.0 / gait.dt)):
        ph = gait.command(k * gait.dt, imu, joints, forces, speed_mps).phase
        if ph.in_air and ph.air_phase > 0.75:
            landed[ph.pushing] = (gait.steering.rel_yaw[ph.pushing], gait.steering.land_rel)
    return landed['left'], landed['right']


def test_without_the_shove_limit_both_skates_land_along_the_lead(robot, standing_inputs):
    # Turning left, the right skate is the outer one; with its sideways shove not limited
    # (turn_outer_shove_mps 0) it is set down along the lead, as the left one is.
    from skate_ros.gait.params import with_changes
    gait = DShapeGait(robot, balance=with_changes(
        DShapeGait(robot).balance, 'test', turn_outer_shove_mps=0.0))
    gait.target_yaw_rate_radps = 0.3
    (left, lead_l), (right, lead_r) = _landings(gait, standing_inputs, 0.4)
    assert left == pytest.approx(lead_l)
    assert right == pytest.approx(lead_r)
    assert left > 0.0 and right > 0.0


def test_a_turn_that_ends_is_completed_and_the_new_heading_held():
    # Asked for 0.3 rad/s from 8 s to 11 s (0.9 rad, 52°): the skater turns slower than
    # that, then catches up with the heading it was asked for and holds it. Times of the
    # gait's clock (its strokes start after the IMU's calibration, standing).
    run = SkateRun(RunOptions(duration_s=20.0 + START_S, seed=1001))
    try:
        run.start()
        times, headings = [], []
        while True:
            t = run.world.time_s - START_S
            run.gait.target_yaw_rate_radps = 0.3 if 8.0 <= t < 11.0 else 0.0
            if not run.tick():
                break
            times.append(t)
            headings.append(math.degrees(run.world.torso_state().yaw_rad))
        assert run.fell_at is None
        at_ask = headings[next(k for k, t in enumerate(times) if t >= 8.0)]
        turned = headings[-1] - at_ask
        assert 52.0 - 15.0 <= turned <= 52.0 + 15.0, turned
        # Held: the mean heading (the torso sways some 10° in a stroke pair) drifts by
        # less than 5° from 16-18 s to 18-20 s.
        mean = [sum(h) / len(h) for h in (
            [h for t, h in zip(times, headings) if lo <= t < lo + 2.0] for lo in (16.0, 18.0))]
        assert abs(mean[1] - mean[0]) < 5.0, mean
    finally:
        run.close()


def test_a_turn_lasts_until_the_heading_is_within_a_fixed_margin(robot):
    # With landings allowed 0.55 rad round, a turn ended once a landing was within half
    # that (0.275 rad, 16°) of the heading, and a 52° turn stopped 17° short; it ends
    # within TURN_DONE_RAD (0.1 rad) whatever the limit.
    from skate_ros.gait.params import with_changes
    from skate_ros.gait.steering import TURN_DONE_RAD
    gait = DShapeGait(robot, balance=with_changes(
        DShapeGait(robot).balance, 'test', turn_landing_limit_rad=0.55))
    gait.target_yaw_rate_radps = 0.3
    _steer(gait, 10.0, 0.0)
    assert gait.steering.turning
    gait.target_yaw_rate_radps = None
    gait.steering.heading = 0.2     # the skater 0.2 rad short of the heading asked for
    assert _steer(gait, 10.005, 0.0) == pytest.approx(0.2)
    assert gait.steering.turning
    _steer(gait, 10.01, 0.2 - 0.5 * TURN_DONE_RAD)
    assert not gait.steering.turning


def test_a_slower_target_turns_with_a_longer_lead_and_no_step(robot):
    # The landing lead is the longer of turn_lead_s and the time to roll turn_lead_m at
    # the target speed (laws.turn_factor): the same at 1.0 m/s and 0.6 m/s, longer at
    # 0.4 m/s and slower, continuously; the torso's turn back over its skate is faster by
    # the same factor.
    from skate_ros.gait.laws import turn_factor
    from skate_ros.gait.params import with_changes
    gait = DShapeGait(robot, balance=with_changes(
        DShapeGait(robot).balance, 'test', turn_landing_limit_rad=1.2))
    b = gait.balance
    corner = b.turn_lead_m / b.turn_lead_s
    assert 0.45 <= corner <= 0.6
    for target in (1.0, 0.6, corner, 0.5, 0.4, 0.3):
        gait.reset()
        gait.target_speed_mps = target
        gait.speed_loop.speed_mps = 1.0        # rolling: the rate is not limited
        factor = turn_factor(b, target)
        assert factor == pytest.approx(max(1.0, b.turn_lead_m / (target * b.turn_lead_s)))
        gait.target_yaw_rate_radps = 0.3
        _steer(gait, 10.0, 0.0)
        gait.steering.heading = 0.0          # the commanded heading where the skater is
        land = _steer(gait, 10.0, 0.0) - 0.3 * gait.dt
        assert land == pytest.approx(0.3 * b.turn_lead_s * factor, abs=1e-9)
    assert turn_factor(b, 0.4) == pytest.approx(b.turn_lead_m / (0.4 * b.turn_lead_s))
    factors = [turn_factor(b, 0.2 + 0.01 * k) for k in range(90)]
    assert max(abs(a - c) for a, c in zip(factors, factors[1:])) < 0.2


def test_the_commanded_heading_turns_no_tighter_than_the_lead_length(robot):
    # Rolling at v, the commanded heading turns at most at v / turn_lead_m: a tighter turn
    # would ask a landing lead of more than a radian. At rest it does not turn at all.
    gait = DShapeGait(robot)
    b = gait.balance
    for speed, asked in ((0.2, 0.5), (0.2, -0.5), (0.6, 0.3), (0.0, 0.3)):
        gait.reset()
        gait.speed_loop.speed_mps = speed
        gait.target_yaw_rate_radps = asked
        _steer(gait, 10.0, 0.0)
        before = gait.steering.heading
        _steer(gait, 10.0 + gait.dt, 0.0)
        rate = (gait.steering.heading - before) / gait.dt
        most = speed / b.turn_lead_m
        assert rate == pytest.approx(math.copysign(min(abs(asked), most), asked), abs=1e-9)


def test_the_outer_skate_lands_within_its_sideways_shove(robot, standing_inputs):
    # With turn_outer_shove_mps set, the outer skate (the right one, turning left) is set
    # down turned by at most asin(shove / v) at the odometry's speed v: at 0.6 m/s and
    # 0.06 m/s, 0.1 rad, less than the lead; the inner one keeps its lead.
    from skate_ros.gait.params import with_changes
    gait = DShapeGait(robot, balance=with_changes(
        DShapeGait(robot).balance, 'test', turn_outer_shove_mps=0.06))
    gait.target_yaw_rate_radps = 0.3
    gait.target_speed_mps = 0.8     # above the speed it senses: it strokes
    (left, lead_l), (right, lead_r) = _landings(gait, standing_inputs, 0.6)
    assert left == pytest.approx(lead_l)
    assert lead_r > math.asin(0.1) + 0.01
    assert right == pytest.approx(math.asin(0.1))


@pytest.mark.parametrize('gain, most', [(4.0, 0.1), (0.0, None)])
def test_turning_the_pushing_skate_is_turned_toward_the_stationary_one(
        robot, standing_inputs, gain, most):
    """
    Turning, by mid-push the two skates on the floor point within 0.1 rad of each other.

    Apart from the splay, that is: each landing skate is set down turned round, and the
    pushing skate, held along the heading it had, pointed up to 0.27 rad further out
    than its splay (a plough; turn_push_align_gain 0). Turned toward the stationary
    skate at 4 /s, at most 0.05 rad.
    """
    from skate_ros.gait.params import with_changes
    gait = DShapeGait(robot, balance=with_changes(
        DShapeGait(robot).balance, 'test', turn_push_align_gain=gain))
    gait.target_yaw_rate_radps = 0.3
    imu, joints, forces = standing_inputs
    apart = []
    for k in range(int(12.0 / gait.dt)):
        ph = gait.command(k * gait.dt, imu, joints, forces, 0.5).phase
        if k * gait.dt > 6.0 and not ph.in_air and 0.45 < ph.ground_phase < 0.55:
            rel = gait.steering.rel_yaw
            apart.append(abs(rel[ph.pushing] - rel[ph.stationary]))
    if most is not None:
        assert max(apart) < most, max(apart)
    else:
        assert max(apart) > 0.2, max(apart)     # the plough this rule takes out


@pytest.mark.parametrize('rate', [0.3, 0.0])
def test_turning_the_skater_keeps_stroking_above_its_target(robot, standing_inputs, rate):
    """
    Above its target speed the skater glides, but not while it turns.

    The landings turn it, and a glide makes none: a turn asked at the moment the speed
    loop let the skater glide waited up to 1.5 s (bench_turn seeds 2, 6 and 16 at 0.4 m/s
    took 7.2-7.4 s for 90°). While turning, a stroke is at least the least D.
    """
    gait = DShapeGait(robot)
    gait.target_speed_mps = 0.4
    gait.target_yaw_rate_radps = rate
    imu, joints, forces = standing_inputs
    scales = []
    for k in range(int(10.0 / gait.dt)):
        gait.command(k * gait.dt, imu, joints, forces, 0.6)   # 0.2 m/s above the target
        if k * gait.dt > 6.0:
            scales.append(gait._scale)
    if rate:
        assert min(scales) >= gait._stroke_least - 1e-9 > 0.4, min(scales)
    else:
        assert max(scales) == 0.0


#: Seed 1's turn stalls since the lift keeps within the joints' reach (laws.highest_lift_m):
#: 72 deg in 7.9 s. The 0.4 m/s turns stall in about 1 of 12 seeds with either lift, and
#: which seed moves with any change (docs/notes.md, gait: the lift within the joints' reach).
STALLS = pytest.mark.xfail(strict=True, reason=(
    'issue 26: at 0.4 m/s a turn slows the skater and the heading turns at the inner '
    "skate's landings alone; seed 1's stalls at 72 deg in 7.9 s"))


@pytest.mark.parametrize('seed, turn_at', [pytest.param(1, 10.14, marks=STALLS), (13, 10.42),
                                           (1001, 10.0)])
def test_asked_for_0_3_rad_s_at_0_4_m_s_it_turns_90_degrees_near_the_time_the_rate_implies(
        seed, turn_at):
    """
    At 0.4 m/s, asked for 0.3 rad/s, the skater turns 90 deg with no fall, near the time.

    Three of bench_turn's runs (turning right, asked at ``turn_at``; 1001 held out): 90 deg
    within TURN_TIME_FLOOR of (pi/2) / 0.3 = 5.24 s. With the landings of before (limit
    0.27 rad, no lead) seed 1 took 9.5-10.8 s. The times are the gait's (the strokes start
    after the IMU's calibration, standing): the same points of the stroke as the bench's.
    """
    turn_at += START_S
    implied = math.pi / 2 / 0.3
    trial = turn_trial(seed, 0.4, -0.3, turn_at, turn_at + (1 + TURN_TIME_FLOOR) * implied)
    fell_at, t90 = trial.fell_at, trial.t90
    assert fell_at is None, fell_at
    assert t90 is not None and abs(t90 - implied) <= TURN_TIME_FLOOR * implied, t90


def test_turning_at_0_6_m_s_the_outer_skate_does_not_throw_the_skater_over():
    # Seed 0 turning left at 0.6 m/s (bench_turn's run): with the same landings but the
    # outer skate's not limited by its sideways shove (turn_outer_shove_mps 0), it fell
    # at 11.45 s, 1.45 s into the turn.
    trial = turn_trial(0, 0.6, 0.3, 10.0 + START_S, 17.0 + START_S)
    fell_at, t90 = trial.fell_at, trial.t90
    assert fell_at is None, fell_at
    assert t90 is not None and t90 <= 6.5, t90


def test_a_turn_asked_while_the_skater_glides_is_not_lost(robot, standing_inputs):
    # Faster than its target (odometry 0.6 m/s, target 0.2), the speed loop lets the
    # skater glide: no strokes. A yaw rate asked then still turns the commanded heading at
    # that rate (it had stood still, and a 90° turn begun gliding ended 10° short). The
    # IMU never turns here; 2 s at 0.3 rad/s stay within turn_lead_limit_rad.
    gait = DShapeGait(robot)
    gait.target_speed_mps = 0.2
    imu, joints, forces = standing_inputs
    settle = 2.0 * gait.params.start_ramp_s + 1.0   # the rate is taken in fully by then
    t = 0.0
    for k in range(int((settle + 2.0) / gait.dt)):
        t = k * gait.dt
        gait.target_yaw_rate_radps = 0.3 if t >= settle else 0.0
        cmd = gait.command(t, imu, joints, forces, 0.6)
    assert gait.speed_loop.effort == 0.0            # it glides
    assert cmd.heading_rad == pytest.approx(0.3 * (t - settle + gait.dt), abs=0.01)
