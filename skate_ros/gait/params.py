"""
The gait's and the balance loop's parameters, read from ``config/skater.yaml``.

Lengths in m, times in s, angles in rad, rates in Hz. Each field is checked against its
range when read; a bad value is refused with a :class:`~skate_ros.config.ConfigError`
naming ``gait.<field>`` or ``balance.<field>``.
"""

from dataclasses import dataclass, fields, replace
import math
from typing import Any, Dict, Mapping, Tuple

from skate_ros.config import ConfigError, number

# field: (low, high, low_open, high_open, description)
GAIT_RANGES: Dict[str, Tuple[float, float, bool, bool, str]] = {
    'control_rate_hz': (10.0, 2000.0, False, False, 'gait and balance loop rate [Hz]'),
    'stroke_period_s': (0.0, 10.0, True, False, 'one stroke (three steps of one leg) [s]'),
    'ground_fraction': (0.0, 1.0, True, True, 'share of a stroke on the floor (0, 1)'),
    'push_width_m': (0.0, 0.15, False, False, 'sideways reach of the push [m]'),
    'push_length_m': (0.0, 0.1, False, False, 'backward travel in the push [m]'),
    'lift_height_m': (0.0, 0.08, False, False, 'wheel clearance in the air return [m]'),
    'hip_height_m': (0.05, 0.3, False, False, 'hip joints above the floor [m]'),
    'stance_width_m': (0.05, 0.3, False, False, "distance between the skates' lines [m]"),
    'splay_max_rad': (0.0, 1.2, False, False, 'toe-out of the pushing skate from rest'),
    'splay_min_rad': (0.0, 1.2, False, False,
                      'least toe-out of the pushing skate once the push moves'),
    'speed_margin_mps': (0.0, 5.0, False, False, 'speed the push aims above the measured'),
    'speed_margin_fast_mps': (0.0, 5.0, False, False,
                              'speed_margin_mps from a measured speed of margin_fast_at_mps '
                              '(a smoothstep from margin_fast_from_mps) [m/s]'),
    'margin_fast_from_mps': (0.0, 5.0, False, False,
                             'up to this measured speed the push aims speed_margin_mps '
                             'ahead [m/s]'),
    'margin_fast_at_mps': (0.0, 5.0, False, False,
                           'from this measured speed the push aims speed_margin_fast_mps '
                           'ahead [m/s]'),
    'com_inside_m': (-0.1, 0.1, False, False, 'CoM inside the stance line at lift-off'),
    'com_shift_fraction': (0.0, 1.0, True, False,
                           'share of the push over which the CoM crosses to the stance skate'),
    'start_ramp_s': (0.0, 30.0, False, False, 'time to grow from standing to full strokes'),
    'crouch_time_s': (0.0, 30.0, False, False, 'time to crouch from standing to hip_height_m'),
    'push_scale_at_rest': (0.0, 1.0, True, False, "a stroke's D at rest, share of full size"),
    'push_full_speed_mps': (0.0, 5.0, False, False, 'speed from which a stroke is full size'),
    'target_speed_mps': (0.0, 3.0, False, False,
                         'forward speed the strokes hold [m/s] (above it the skater glides)'),
    'speed_effort_gain': (0.0, 100.0, False, False,
                          "the strokes' effort (0..1) per m/s of speed error [s/m]"),
    'speed_band_mps': (0.0, 2.0, True, False,
                       "speed error at which the effort's integral changes fastest [m/s]"),
    'speed_effort_rate': (0.0, 10.0, False, False,
                          "fastest change of the effort's integral (0..1) [1/s]"),
    'speed_effort_gain_fast': (0.0, 100.0, False, False,
                               'speed_effort_gain at targets from effort_full_target_mps '
                               '(a smoothstep from effort_min_target_mps) [s/m]'),
    'speed_effort_rate_fast': (0.0, 10.0, False, False,
                               'speed_effort_rate at targets from effort_full_target_mps '
                               '(a smoothstep from effort_min_target_mps) [1/s]'),
    'speed_filter_hz': (0.0, 100.0, True, False,
                        'low-pass on the speed the loop feeds back and the splay follows [Hz]'),
    'effort_min_scale': (0.0, 1.0, False, False,
                         "a stroke's D at the least effort above 0, share of full size"),
    'effort_min_target_mps': (0.0, 5.0, False, False,
                              'up to this target speed the least D is effort_min_scale [m/s]'),
    'effort_full_target_mps': (0.0, 5.0, False, False,
                               'from this target speed the least D is full size [m/s]'),
    'effort_step_max': (0.0, 1.0, False, False,
                        "most a stroke's effort differs from the last's at fast targets "
                        '(1: no limit)'),
    'stroke_period_fast_s': (0.0, 10.0, False, False,
                             'one stroke at targets from stroke_fast_target_mps [s]; 0: off'),
    'stroke_fast_from_mps': (0.0, 5.0, False, False,
                             'up to this target speed a stroke lasts stroke_period_s [m/s]'),
    'stroke_fast_target_mps': (0.0, 5.0, False, False,
                               'from this target speed a stroke lasts stroke_period_fast_s '
                               '[m/s]'),
}
BALANCE_RANGES: Dict[str, Tuple[float, float, bool, bool, str]] = {
    'tilt_gain': (0.0, 2.0, False, False, 'share of the torso tilt the legs take out'),
    'single_support_roll_gain': (-2.0, 4.0, False, False,
                                 'roll fed back in single support, foot under the lean'),
    'tilt_filter_hz': (0.0, 500.0, True, False, 'low-pass on the measured tilt [Hz]'),
    'load_share_gain': (0.0, 1.0, False, False, 'leg-length rate per load-share error'),
    'load_share_limit_m': (0.0, 0.03, False, False, 'largest leg-length difference [m]'),
    'capture_gain': (0.0, 3.0, False, False, 'landing offset per capture-point offset'),
    'heading_gain': (0.0, 20.0, False, False, 'rate the torso turns back over a skate'),
    'turn_heading_gain': (0.0, 20.0, False, False,
                          'rate the torso turns back over a skate while turning [1/s]'),
    'turn_lead_limit_rad': (0.0, 1.0, False, False,
                            'most the commanded heading leads the measured [rad]'),
    'turn_lead_s': (0.0, 5.0, False, False,
                    'a landing skate is set this far ahead along the asked rate [s]'),
    'turn_slow_boost': (1.0, 5.0, False, False,
                        'factor on turn_lead_s and turn_heading_gain at slow targets'),
    'turn_slow_full_mps': (0.0, 5.0, False, False,
                           'up to this target speed the factor is turn_slow_boost [m/s]'),
    'turn_slow_from_mps': (0.0, 5.0, False, False,
                           'from this target speed the factor is 1 (a smoothstep '
                           'between) [m/s]'),
    'turn_landing_limit_rad': (0.0, 1.2, False, False,
                               'most a landing skate is set down turned from the torso [rad]'),
    'turn_outer_share': (0.0, 1.0, False, False,
                         "share of that lead the turn's outer skate lands with"),
    'turn_outer_shove_mps': (0.0, 2.0, False, False,
                             "most sideways speed v·sin(landing turn) the turn's outer skate "
                             'is set down with [m/s] (0: no such limit)'),
    'turn_push_align_gain': (0.0, 50.0, False, False,
                             'rate the pushing skate is turned to the stationary one while '
                             'turning [1/s] (0: it holds its heading)'),
    'turn_effort_min': (0.0, 1.0, False, False,
                        'least effort (0..1) of a stroke while turning: a glide makes no '
                        'landings, and the landings turn the skater'),
    'steer_limit_rad': (0.0, 0.8, False, False, 'largest steering of the stance skate'),
    'lean_steer_gain': (0.0, 5.0, False, False, 'stance steering per lateral CoM speed'),
    'lean_steer_speed_gain': (0.0, 5.0, False, False,
                              'added stance steering gain per m/s of forward speed'),
    'capture_min_m': (-0.2, 0.2, False, False, 'lift off once the capture point is this far '
                      'inside the stance line [m]'),
    'capture_max_m': (-0.2, 0.3, False, False, '... and at most this far inside [m]'),
    'max_wait_s': (0.0, 2.0, False, False, 'longest hold of a lift-off for balance [s]'),
    'push_hold_share': (0.0, 1.0, False, False, 'the push waits while the stationary skate '
                        'carries less than this share of the load (0: never)'),
    'push_hold_max_s': (0.0, 2.0, False, False, 'longest a push waits for that, a stroke [s]'),
    'push_hold_from_mps': (0.0, 5.0, False, False, 'a push waits so only for target speeds '
                           'from this [m/s]'),
    'fallen_tilt_rad': (0.0, math.pi, True, False, 'tilt beyond which a run has fallen'),
    'fallen_height_m': (0.0, 1.0, False, False, 'torso height below which it has fallen'),
}


@dataclass(frozen=True)
class GaitParams:
    """The six-step D-shape gait's parameters (see ``config/skater.yaml`` for each)."""

    control_rate_hz: float
    stroke_period_s: float
    ground_fraction: float
    push_width_m: float
    push_length_m: float
    lift_height_m: float
    hip_height_m: float
    stance_width_m: float
    splay_max_rad: float
    splay_min_rad: float
    speed_margin_mps: float
    speed_margin_fast_mps: float
    margin_fast_from_mps: float
    margin_fast_at_mps: float
    com_inside_m: float
    com_shift_fraction: float
    start_ramp_s: float
    crouch_time_s: float
    push_scale_at_rest: float
    push_full_speed_mps: float
    target_speed_mps: float
    speed_effort_gain: float
    speed_band_mps: float
    speed_effort_rate: float
    speed_effort_gain_fast: float
    speed_effort_rate_fast: float
    speed_filter_hz: float
    effort_min_scale: float
    effort_min_target_mps: float
    effort_full_target_mps: float
    effort_step_max: float
    stroke_period_fast_s: float
    stroke_fast_from_mps: float
    stroke_fast_target_mps: float

    @property
    def cycle_period_s(self) -> float:
        """Return the period of the full six-step cycle (two strokes) [s]."""
        return 2.0 * self.stroke_period_s


@dataclass(frozen=True)
class BalanceParams:
    """The balance loop's gains and the fall criteria (see ``config/skater.yaml``)."""

    tilt_gain: float
    single_support_roll_gain: float
    tilt_filter_hz: float
    load_share_gain: float
    load_share_limit_m: float
    capture_gain: float
    heading_gain: float
    turn_heading_gain: float
    turn_lead_limit_rad: float
    turn_lead_s: float
    turn_slow_boost: float
    turn_slow_full_mps: float
    turn_slow_from_mps: float
    turn_landing_limit_rad: float
    turn_outer_share: float
    turn_outer_shove_mps: float
    turn_push_align_gain: float
    turn_effort_min: float
    steer_limit_rad: float
    lean_steer_gain: float
    lean_steer_speed_gain: float
    capture_min_m: float
    capture_max_m: float
    max_wait_s: float
    push_hold_share: float
    push_hold_max_s: float
    push_hold_from_mps: float
    fallen_tilt_rad: float
    fallen_height_m: float


def _read(cls: type, ranges: Mapping[str, tuple], values: Mapping[str, Any], where: str):
    known = {f.name for f in fields(cls)}
    unknown = sorted(set(values) - known)
    if unknown:
        raise ConfigError(f'{where}: unknown parameter(s) {unknown}')
    kwargs = {}
    for name in known:
        low, high, lo_open, hi_open, _ = ranges[name]
        kwargs[name] = number(values, name, where, low, high, lo_open, hi_open)
    return cls(**kwargs)


def _check_order(params: Any, low: str, high: str, source: str, section: str) -> None:
    """Refuse ``params`` whose field ``low`` exceeds its field ``high``, naming both."""
    lo, hi = getattr(params, low), getattr(params, high)
    if lo > hi:
        raise ConfigError(f'{source}: {section}.{low} ({lo:g}) must not exceed '
                          f'{section}.{high} ({hi:g})')


def gait_params(raw: Mapping[str, Any], source: str = 'skater.yaml') -> GaitParams:
    """Return the validated ``gait`` section of a configuration mapping."""
    section = raw.get('gait')
    if not isinstance(section, dict):
        raise ConfigError(f'{source}: section "gait" is missing or not a mapping')
    params = _read(GaitParams, GAIT_RANGES, section, f'{source}: gait')
    for low, high in (('splay_min_rad', 'splay_max_rad'),
                      ('effort_min_target_mps', 'effort_full_target_mps'),
                      ('margin_fast_from_mps', 'margin_fast_at_mps'),
                      ('stroke_fast_from_mps', 'stroke_fast_target_mps')):
        _check_order(params, low, high, source, 'gait')
    return params


def balance_params(raw: Mapping[str, Any], source: str = 'skater.yaml') -> BalanceParams:
    """Return the validated ``balance`` section of a configuration mapping."""
    section = raw.get('balance')
    if not isinstance(section, dict):
        raise ConfigError(f'{source}: section "balance" is missing or not a mapping')
    params = _read(BalanceParams, BALANCE_RANGES, section, f'{source}: balance')
    _check_order(params, 'turn_slow_full_mps', 'turn_slow_from_mps', source, 'balance')
    return params


def with_changes(params: Any, source: str = 'override', **changes: float) -> Any:
    """Return a copy of ``params`` with ``changes``, each checked against its range."""
    ranges = GAIT_RANGES if isinstance(params, GaitParams) else BALANCE_RANGES
    section = 'gait' if isinstance(params, GaitParams) else 'balance'
    merged = {f.name: getattr(params, f.name) for f in fields(params)}
    merged.update(changes)
    checked = _read(type(params), ranges, merged, f'{source}: {section}')
    return replace(params, **{f.name: getattr(checked, f.name) for f in fields(params)})
