"""
What ``skate tune`` searches: gait and balance parameters, each over a window of its range.

A parameter is named by its section and field, ``gait.push_width_m``. Its declared range is
the one declared with it in :mod:`skate_ros.gait.params` (``GAIT_RANGES``,
``BALANCE_RANGES``, generated from the declarations);
the search covers that range or a window inside it (``NAME=LOW:HIGH`` on the command line,
else :data:`DEFAULT_WINDOWS`). The search runs in normalised coordinates: 0 is the
window's low end, 1 its high end. An open end of the declared range (``(0, 1)``) is kept
off by :data:`OPEN_MARGIN` of the window, and every value is rounded to six significant
digits, so that what is evaluated is what ``best.yaml`` says.
"""

import copy
from dataclasses import dataclass
import math
import sys
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from skate_ros.gait.params import BALANCE_RANGES, GAIT_RANGES
from skate_ros.robot.config import ConfigError

#: The searchable sections and their declared ranges (low, high, low_open, high_open, text).
SECTIONS: Dict[str, Mapping[str, Tuple[float, float, bool, bool, str]]] = {
    'gait': GAIT_RANGES, 'balance': BALANCE_RANGES}

#: Fields never searched: the control rate (physics steps per tick must stay whole). The
#: fall rule the objective is judged by is a section of its own (``fall``), not searched.
NOT_SEARCHABLE = frozenset({'gait.control_rate_hz'})

#: The default search (``skate tune`` without ``--param``) and the window of each, inside
#: its declared range, where a working gait of this 0.25 m leg lies [SI units, rad]: the
#: D's size and timing, the crouch, the splay, the CoM plan and the lift-off's balance. A
#: window is widened to take in the configuration's own value. Not searched by default:
#: the start (``start_ramp_s``, ``crouch_time_s``: a short study
#: would learn to skip it), the lift and stance width, the filters and the other gains
#: (``--param`` adds any of them). A name this version of the gait does not have is left out.
DEFAULT_WINDOWS: Dict[str, Tuple[float, float]] = {
    'gait.stroke_period_s': (0.5, 1.0),
    'gait.ground_fraction': (0.65, 0.9),
    'gait.push_width_m': (0.03, 0.09),
    'gait.push_length_m': (0.0, 0.05),
    'gait.hip_height_m': (0.16, 0.21),
    'gait.splay_max_rad': (0.4, 1.0),
    'gait.push_splay_rad': (0.08, 0.3),
    'gait.effort_min_scale': (0.25, 0.7),
    'gait.speed_margin_mps': (0.1, 0.6),
    'gait.com_inside_m': (0.0, 0.05),
    'balance.single_support_roll_gain': (0.0, 1.0),
    'balance.capture_gain': (0.5, 1.5),
    'balance.capture_min_m': (0.0, 0.04),
    'gait.target_speed_mps': (0.3, 1.5),
}

#: How far inside an open end of a declared range the search stays, share of the window.
OPEN_MARGIN = 1e-3


def known_parameters() -> List[str]:
    """Return every searchable parameter name, ``section.field``, in declaration order."""
    return [f'{s}.{f}' for s, ranges in SECTIONS.items() for f in ranges
            if f'{s}.{f}' not in NOT_SEARCHABLE]


def _round(value: float) -> float:
    return float(f'{value:.6g}')


@dataclass(frozen=True)
class Dimension:
    """One searched parameter: its name and the window [low, high] it is searched over."""

    name: str          # 'gait.push_width_m'
    low: float         # window [SI units]
    high: float
    low_open: bool     # the window's low end is an open end of the declared range
    high_open: bool

    @property
    def section(self) -> str:
        """Return the configuration section, ``gait`` or ``balance``."""
        return self.name.split('.', 1)[0]

    @property
    def field(self) -> str:
        """Return the field name inside the section."""
        return self.name.split('.', 1)[1]

    def value(self, unit: float) -> float:
        """Return the value [SI] at the normalised coordinate ``unit`` (clipped to [0, 1])."""
        span = self.high - self.low
        lo = self.low + (OPEN_MARGIN * span if self.low_open else 0.0)
        hi = self.high - (OPEN_MARGIN * span if self.high_open else 0.0)
        v = _round(self.low + min(max(float(unit), 0.0), 1.0) * span)
        return min(max(v, lo), hi)

    def unit(self, value: float) -> float:
        """Return the normalised coordinate of ``value`` [SI], clipped to [0, 1]."""
        return min(max((float(value) - self.low) / (self.high - self.low), 0.0), 1.0)


@dataclass(frozen=True)
class SearchSpace:
    """The searched parameters; a point is a vector of normalised coordinates in [0, 1]."""

    dims: Tuple[Dimension, ...]

    @property
    def names(self) -> List[str]:
        """Return the parameter names, in search order."""
        return [d.name for d in self.dims]

    def values(self, x: Sequence[float]) -> Dict[str, float]:
        """Return ``{name: value}`` [SI] of the normalised point ``x``."""
        return {d.name: d.value(u) for d, u in zip(self.dims, x)}

    def start(self, raw: Mapping[str, Any]) -> np.ndarray:
        """Return the normalised point of the configuration ``raw``'s own values."""
        return np.array([d.unit(raw[d.section][d.field]) for d in self.dims])

    def apply(self, raw: Mapping[str, Any], values: Mapping[str, float]) -> Dict[str, Any]:
        """Return a deep copy of the configuration mapping ``raw`` with ``values`` set."""
        out = copy.deepcopy(dict(raw))
        for name, v in values.items():
            section, field = name.split('.', 1)
            out[section][field] = float(v)
        return out

    def describe(self) -> List[Dict[str, Any]]:
        """Return the windows as JSON-ready dicts (``study.json``)."""
        return [{'name': d.name, 'low': d.low, 'high': d.high} for d in self.dims]


def parse_param(spec: str) -> Tuple[str, Optional[Tuple[float, float]]]:
    """
    Split a ``--param`` value, ``NAME`` or ``NAME=LOW:HIGH``, into the name and the window.

    :raises ConfigError: naming ``spec`` when the window is not two numbers.
    """
    name, sep, window = spec.partition('=')
    name = name.strip()
    if not sep:
        return name, None
    low, colon, high = window.partition(':')
    try:
        if not colon:
            raise ValueError
        lo, hi = float(low), float(high)
    except ValueError:
        raise ConfigError(f'--param {spec}: the window must be LOW:HIGH, two numbers, '
                          f'got {window!r}') from None
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise ConfigError(f'--param {spec}: the window must be finite')
    return name, (lo, hi)


def _dimension(name: str, window: Optional[Tuple[float, float]], spec: str,
               raw: Mapping[str, Any]) -> Dimension:
    section, _, field = name.partition('.')
    ranges = SECTIONS.get(section, {})
    if field not in ranges or name in NOT_SEARCHABLE:
        why = 'not searched (it is not a gait shape)' if name in NOT_SEARCHABLE else \
            'unknown parameter'
        raise ConfigError(f'--param {name}: {why}; the parameters are '
                          f'{", ".join(known_parameters())}')
    low, high, low_open, high_open, _ = ranges[field]
    if not (math.isfinite(low) and math.isfinite(high)):
        raise ConfigError(f'--param {name}: its declared range [{low:g}, {high:g}] is '
                          'unbounded; give a window NAME=LOW:HIGH')
    if high <= low:
        raise ConfigError(f'--param {name}: empty range [{low:g}, {high:g}], nothing to search')
    current = float(raw[section][field])
    if window is None and name in DEFAULT_WINDOWS:
        lo, hi = DEFAULT_WINDOWS[name]
        lo, hi = min(lo, current), max(hi, current)
    elif window is None:
        lo, hi = low, high
    else:
        lo, hi = window
        if hi <= lo:
            raise ConfigError(f'--param {spec}: empty range [{lo:g}, {hi:g}], nothing to '
                              'search')
        if lo < low or hi > high:
            raise ConfigError(f'--param {spec}: the window [{lo:g}, {hi:g}] leaves the '
                              f'declared range [{low:g}, {high:g}]')
        if not lo <= current <= hi:
            print(f'skate tune: {name} starts at {lo if current < lo else hi:g}, the edge of '
                  f'its window (the configuration has {current:g})', file=sys.stderr)
    return Dimension(name=name, low=lo, high=hi, low_open=low_open and lo == low,
                     high_open=high_open and hi == high)


def build_space(specs: Optional[Sequence[str]], raw: Mapping[str, Any]) -> SearchSpace:
    """
    Return the search space of the ``--param`` values ``specs`` (default: DEFAULT_WINDOWS).

    :param raw: the configuration mapping the search starts from; a default window is
        widened to take in its value.
    :raises ConfigError: naming the parameter when it is unknown, not searchable, given
        twice, or its range or window is empty.
    """
    known = set(known_parameters())
    specs = list(specs) if specs else [n for n in DEFAULT_WINDOWS if n in known]
    dims, seen = [], set()
    for spec in specs:
        name, window = parse_param(spec)
        if name in seen:
            raise ConfigError(f'--param {name}: given twice')
        seen.add(name)
        dims.append(_dimension(name, window, spec, raw))
    return SearchSpace(tuple(dims))
