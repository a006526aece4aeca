"""
The gait's and the balance loop's parameters, read from ``config/skater.yaml``.

Each parameter is declared once, here: its range, unit, group and one sentence of meaning
sit in the field's metadata (:func:`knob`). ``GAIT_RANGES`` and ``BALANCE_RANGES`` (the
checks, gait_node's ROS parameters, ``skate tune``'s search space and the nodes' parameter table)
and :func:`describe` (docs/parameters.md, the YAML's comments) are generated from it.

Lengths in m, times in s, angles in rad, rates in Hz. Each field is checked against its
range when read; a bad value is refused with a :class:`~skate_ros.robot.config.ConfigError`
naming ``gait.<field>`` or ``balance.<field>``.

Where the gait's behaviour changes with the speed it follows a law with a physical
meaning, not a schedule between breakpoints (the laws are in :mod:`skate_ros.gait.laws`).
The run's fall rule is not the controller's: it is in the ``fall`` section
(:class:`FallParams`).
"""

from dataclasses import dataclass, field, fields, replace
import math
from typing import Any, Dict, List, Mapping, Tuple

from skate_ros.robot.config import ConfigError, number


def knob(low: float, high: float, unit: str, group: str, text: str,
         low_open: bool = False, high_open: bool = False) -> Any:
    """Declare a parameter: its range [low, high] (ends open or not), unit, group, meaning."""
    return field(metadata={'range': (low, high, low_open, high_open), 'unit': unit,
                           'group': group, 'text': text})


@dataclass(frozen=True)
class GaitParams:
    """The six-step D-shape gait's parameters, by concern."""

    # -- loop ---------------------------------------------------------------------------
    control_rate_hz: float = knob(10.0, 2000.0, 'Hz', 'loop',
                                  'gait and balance loop rate; physics_rate_hz / this is '
                                  'whole')
    # -- stroke: the D and its timing -----------------------------------------------------
    stroke_period_s: float = knob(0.0, 10.0, 's', 'stroke',
                                  'the longest stroke (three steps of one leg; a cycle is '
                                  'two): targets below the design speed use it',
                                  low_open=True)
    ground_fraction: float = knob(0.0, 1.0, '-', 'stroke',
                                  'share of a stroke the pushing skate is on the floor',
                                  low_open=True, high_open=True)
    push_width_m: float = knob(0.0, 0.15, 'm', 'stroke',
                               'how far the pushing skate is pushed out sideways (full D)')
    push_length_m: float = knob(0.0, 0.1, 'm', 'stroke',
                                'how far back, relative to the hip, it travels in the push')
    lift_height_m: float = knob(0.0, 0.08, 'm', 'stroke',
                                'most wheel clearance at the top of the air return (less '
                                'where the joints cannot lift so high in the air time)')
    hip_height_m: float = knob(0.05, 0.3, 'm', 'stroke',
                               'hip joints above the floor while skating (the crouch)')
    stance_width_m: float = knob(0.05, 0.3, 'm', 'stroke',
                                 "distance between the two skates' lines when together")
    start_ramp_s: float = knob(0.0, 30.0, 's', 'stroke',
                               'the D grows from nothing to full size over this from rest')
    crouch_time_s: float = knob(0.0, 30.0, 's', 'stroke',
                                'time to crouch from the standing pose to hip_height_m')
    # -- push: how the D drives the skater ------------------------------------------------
    push_splay_rad: float = knob(0.0, 1.2, 'rad', 'push',
                                 "design toe-out: each stroke's period and least D are set so "
                                 'the mean outward push speed is tan(this) times the target '
                                 'speed', low_open=True)
    splay_max_rad: float = knob(0.0, 1.2, 'rad', 'push',
                                'largest toe-out of the pushing skate (at low speed)')
    speed_margin_mps: float = knob(0.0, 5.0, 'm/s', 'push',
                                   'speed the push aims above the measured at full effort; '
                                   'the stroke is timed for the speed it aims at')
    com_inside_m: float = knob(-0.1, 0.1, 'm', 'push',
                               "CoM inside the stance skate's line when the other lifts")
    # -- speed loop -----------------------------------------------------------------------
    target_speed_mps: float = knob(0.0, 3.0, 'm/s', 'speed loop',
                                   'forward speed the strokes hold (above it the skater '
                                   'glides)')
    speed_effort_gain: float = knob(0.0, 100.0, 's/m', 'speed loop',
                                    "the strokes' effort (0..1) per m/s of speed error where "
                                    'the effort sizes the whole D; divided by the lever '
                                    'share where it does not')
    speed_effort_integral: float = knob(0.0, 100.0, '1/m', 'speed loop',
                                        "the effort's integral per m/s of speed error per s, "
                                        'times the lever share')
    effort_min_scale: float = knob(0.0, 1.0, '-', 'speed loop',
                                   "a stroke's least D at the least effort above 0, share of "
                                   'full size (more where the design toe-out needs it)')

    @property
    def cycle_period_s(self) -> float:
        """Return the period of the full six-step cycle (two strokes) [s]."""
        return 2.0 * self.stroke_period_s


@dataclass(frozen=True)
class BalanceParams:
    """The balance loop's gains, by concern."""

    # -- tilt -----------------------------------------------------------------------------
    tilt_gain: float = knob(0.0, 2.0, '-', 'tilt',
                            'share of the torso tilt the legs take out in double support')
    single_support_roll_gain: float = knob(-2.0, 4.0, '-', 'tilt',
                                           'roll fed back in single support, the foot moved '
                                           'under the lean')
    # -- landing and steering -------------------------------------------------------------
    capture_gain: float = knob(0.0, 3.0, '-', 'landing',
                               'landing offset of a returning skate per capture-point offset')
    heading_gain: float = knob(0.0, 20.0, '1/s', 'landing',
                               'rate the torso is turned back over its skate')
    steer_limit_rad: float = knob(0.0, 0.8, 'rad', 'landing',
                                  'largest steering angle of the stationary skate')
    lean_steer_gain: float = knob(0.0, 5.0, 'rad s/m', 'landing',
                                  'stationary-skate steering per lateral CoM speed at rest, '
                                  'growing as (1 + v / sqrt(g L)) with the forward speed v')
    # -- lift-off and push gates ----------------------------------------------------------
    capture_min_m: float = knob(-0.2, 0.2, 'm', 'lift-off',
                                "lift off only with the CoM's capture point this far inside "
                                "the stationary skate's line (and at most a stance width "
                                'inside it, where the returning skate lands)')
    max_wait_s: float = knob(0.0, 2.0, 's', 'lift-off', 'longest a lift-off waits for that')
    push_hold_share: float = knob(0.0, 1.0, '-', 'lift-off',
                                  'in mid-push the push waits while the stationary skate '
                                  'carries less than this share of the load (0: never)')
    push_hold_max_s: float = knob(0.0, 2.0, 's', 'lift-off',
                                  'longest a push waits for that, a stroke')
    # -- turn -----------------------------------------------------------------------------
    turn_lead_limit_rad: float = knob(0.0, 1.0, 'rad', 'turn',
                                      'most the commanded heading leads the measured one')
    turn_lead_s: float = knob(0.0, 5.0, 's', 'turn',
                              'a landing skate is set down along the heading this far ahead '
                              'at the asked rate (at least; see turn_lead_m)')
    turn_lead_m: float = knob(0.0, 5.0, 'm', 'turn',
                              '... or as far ahead as the skater takes to roll this far at '
                              'the target speed, if later; the torso then turns back over '
                              'its skate faster by the same factor')
    turn_heading_gain: float = knob(0.0, 20.0, '1/s', 'turn',
                                    'rate the torso is turned back over its skate while '
                                    'turning')
    turn_landing_limit_rad: float = knob(0.0, 1.2, 'rad', 'turn',
                                         'most a landing skate is set down turned from the '
                                         'torso')
    turn_outer_shove_mps: float = knob(0.0, 2.0, 'm/s', 'turn',
                                       "most sideways speed v sin(landing turn) the turn's "
                                       'outer skate is set down with (0: no such limit)')
    turn_push_align_gain: float = knob(0.0, 50.0, '1/s', 'turn',
                                       'rate the pushing skate is turned to the stationary '
                                       'one while turning (0: it holds its heading)')


@dataclass(frozen=True)
class FallParams:
    """The rule a run is judged by (not the controller's): when it counts as fallen."""

    tilt_rad: float = knob(0.0, math.pi, 'rad', 'fall',
                           'a run has fallen beyond this torso tilt', low_open=True)
    height_m: float = knob(0.0, 1.0, 'm', 'fall',
                           '... or with the torso origin below this height')


def _ranges(cls: type) -> Dict[str, Tuple[float, float, bool, bool, str]]:
    """Return ``{field: (low, high, low_open, high_open, 'meaning [unit]')}`` of ``cls``."""
    out = {}
    for f in fields(cls):
        m = f.metadata
        unit = '' if m['unit'] == '-' else f' [{m["unit"]}]'
        out[f.name] = (*m['range'], f'{m["text"]}{unit}')
    return out


# field: (low, high, low_open, high_open, description), generated from the declarations.
GAIT_RANGES: Dict[str, Tuple[float, float, bool, bool, str]] = _ranges(GaitParams)
BALANCE_RANGES: Dict[str, Tuple[float, float, bool, bool, str]] = _ranges(BalanceParams)
FALL_RANGES: Dict[str, Tuple[float, float, bool, bool, str]] = _ranges(FallParams)
SECTION_CLASSES = {'gait': GaitParams, 'balance': BalanceParams, 'fall': FallParams}


def describe(section: str) -> List[Dict[str, Any]]:
    """Return each parameter of ``section`` as a dict: name, group, unit, range, meaning."""
    out = []
    for f in fields(SECTION_CLASSES[section]):
        m = f.metadata
        low, high, lo_open, hi_open = m['range']
        out.append({'name': f.name, 'group': m['group'], 'unit': m['unit'], 'low': low,
                    'high': high, 'low_open': lo_open, 'high_open': hi_open,
                    'text': m['text']})
    return out


def range_text(low: float, high: float, low_open: bool, high_open: bool) -> str:
    """Return a range as ``[0, 1)``."""
    return f'{"(" if low_open else "["}{low:g}, {high:g}{")" if high_open else "]"}'


def _read(cls: type, values: Mapping[str, Any], where: str):
    ranges = _ranges(cls)
    unknown = sorted(set(values) - set(ranges))
    if unknown:
        source, _, section = where.rpartition(': ')
        names = ', '.join(f'{section}.{n}' for n in unknown)
        raise ConfigError(f'{source}: unknown parameter(s) {names} (the parameters: '
                          'docs/parameters.md)')
    kwargs = {}
    for name, (low, high, lo_open, hi_open, _) in ranges.items():
        kwargs[name] = number(values, name, where, low, high, lo_open, hi_open)
    return cls(**kwargs)


def _section(raw: Mapping[str, Any], name: str, source: str) -> Mapping[str, Any]:
    section = raw.get(name)
    if not isinstance(section, dict):
        raise ConfigError(f'{source}: section "{name}" is missing or not a mapping')
    return section


def gait_params(raw: Mapping[str, Any], source: str = 'skater.yaml') -> GaitParams:
    """Return the validated ``gait`` section of a configuration mapping."""
    return _read(GaitParams, _section(raw, 'gait', source), f'{source}: gait')


def balance_params(raw: Mapping[str, Any], source: str = 'skater.yaml') -> BalanceParams:
    """Return the validated ``balance`` section of a configuration mapping."""
    return _read(BalanceParams, _section(raw, 'balance', source), f'{source}: balance')


def fall_params(raw: Mapping[str, Any], source: str = 'skater.yaml') -> FallParams:
    """Return the validated ``fall`` section of a configuration mapping (the fall rule)."""
    return _read(FallParams, _section(raw, 'fall', source), f'{source}: fall')


def with_changes(params: Any, source: str = 'override', **changes: float) -> Any:
    """Return a copy of ``params`` with ``changes``, each checked against its range."""
    section = {v: k for k, v in SECTION_CLASSES.items()}[type(params)]
    merged = {f.name: getattr(params, f.name) for f in fields(params)}
    merged.update(changes)
    checked = _read(type(params), merged, f'{source}: {section}')
    return replace(params, **{f.name: getattr(checked, f.name) for f in fields(params)})


def yaml_comment(section: str, name: str) -> str:
    """Return the comment ``config/skater.yaml`` gives a parameter: unit, range, meaning."""
    d = next(d for d in describe(section) if d['name'] == name)
    return (f"[{d['unit']}] {range_text(d['low'], d['high'], d['low_open'], d['high_open'])}"
            f": {d['text']}")


def markdown() -> str:
    """Return the table of every parameter by section and group (docs/parameters.md)."""
    lines = ['<!-- generated from skate_ros/gait/params.py by '
             '`python3 -m skate_ros.gait.params --update docs/parameters.md`: edit that -->']
    for section in SECTION_CLASSES:
        lines += ['', f'### `{section}:`', '', '| group | parameter | unit | range | meaning |',
                  '|---|---|---|---|---|']
        for d in describe(section):
            rng = range_text(d['low'], d['high'], d['low_open'], d['high_open'])
            lines.append(f"| {d['group']} | `{section}.{d['name']}` | {d['unit']} | {rng} | "
                         f"{d['text']} |")
    return '\n'.join(lines) + '\n'


BEGIN = '<!-- parameters:begin -->'
END = '<!-- parameters:end -->'


def with_table(doc: str, table: str) -> str:
    """Return ``doc`` with the block between :data:`BEGIN` and :data:`END` set to ``table``."""
    head, rest = doc.split(BEGIN + '\n', 1)
    _, tail = rest.split(END, 1)
    return head + BEGIN + '\n' + table + END + tail


if __name__ == '__main__':
    import argparse
    from pathlib import Path
    ap = argparse.ArgumentParser(description='print or rewrite the parameter table')
    ap.add_argument('--update', metavar='DOC', default=None,
                    help=f'rewrite the table between {BEGIN} and {END} in this file')
    args = ap.parse_args()
    if args.update:
        path = Path(args.update)
        path.write_text(with_table(path.read_text(encoding='utf-8'), markdown()),
                        encoding='utf-8')
    else:
        print(markdown(), end='')
