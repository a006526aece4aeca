"""
Equation (17)'s models against the body they model: the centre of mass's acceleration.

Plain numpy. :func:`compare` takes a monitor's history (skate_ros.eq17.monitor) and reports
each model's ÿ against the measured one, the true centre of mass's acceleration along
travel (and against the sensors-only estimate), three ways:

* **per tick**: every control sample;
* **over 0.1 s means**: the samples in consecutive 0.1 s blocks, averaged;
* **per stroke**: the mean over each stroke (steps 1-3, the right skate's, or 4-6, the
  left's), which is what a propulsion model claims to predict.

Each comparison is RMSE, bias (model − measured) and Pearson's r
(:func:`skate_ros.eq17.model.agreement`). The run's start (the standing calibration and the
start ramp) is left out: the comparison begins at :data:`SKIP_S`, or halfway through a
shorter run. All accelerations in m/s², along the direction of travel.
"""

import math
from typing import Dict, List, Mapping, Optional

import numpy as np

from skate_ros.eq17.model import agreement, ModelConstants

#: The comparison leaves out the run's first seconds [s]: the calibration's standing
#: (0.7 s) and the start ramp (2 s) of the default gait, and the speed's rise after them.
SKIP_S = 5.0
#: The window of the block means [s].
BLOCK_S = 0.1
#: The models' series in a monitor's history, by the name the comparison gives them.
MODELS = {'paper': 'y_ddot_model', 'consistent': 'y_ddot_consistent',
          'contact': 'y_ddot_contact', 'sensed': 'y_ddot_sensed', 'torso': 'y_ddot_torso'}
#: The models also compared with the sensed estimate (what a robot could check itself).
AGAINST_SENSED = ('paper', 'consistent')


def first_sample(n: int, dt: float) -> int:
    """Return the index of the first compared sample of ``n`` samples ``dt`` [s] apart."""
    return int(round(min(SKIP_S, 0.5 * n * dt) / dt))


def block_means(values: np.ndarray, size: int) -> np.ndarray:
    """Return the means of consecutive blocks of ``size`` samples (a partial last one dropped)."""
    values = np.asarray(values, dtype=float)
    n = len(values) // size * size
    return values[:n].reshape(-1, size).mean(axis=1) if n else np.zeros(0)


def strokes(steps: np.ndarray, start: int = 0) -> List[tuple]:
    """
    Return the complete strokes in ``steps`` from index ``start``: (first, end, side).

    A stroke begins where the gait enters step 1 (the right skate's stroke, steps 1-3) or
    step 4 (the left's, 4-6) and ends where the next begins (``end`` exclusive); the
    last, unfinished one is left out, and so is one that began before ``start``.
    """
    steps = np.asarray(steps, dtype=int)
    half = np.where(steps <= 3, 0, 1)
    begins = [k for k in range(1, len(steps))
              if half[k] != half[k - 1] and steps[k] in (1, 4) and k >= start]
    return [(a, b, 'right' if steps[a] == 1 else 'left') for a, b in zip(begins, begins[1:])]


def _three_ways(model: np.ndarray, measured: np.ndarray, size: int,
                spans: List[tuple]) -> Dict[str, dict]:
    per_stroke = [(np.mean(model[a:b]), np.mean(measured[a:b])) for a, b, _ in spans]
    m, y = (np.array(v) for v in zip(*per_stroke)) if per_stroke else (np.zeros(0),) * 2
    return {'tick': agreement(model, measured),
            'mean_100ms': agreement(block_means(model, size), block_means(measured, size)),
            'stroke': agreement(m, y)}


def compare(history: Mapping[str, np.ndarray], steps: np.ndarray, dt: float,
            consts: ModelConstants) -> dict:
    """
    Return each model against the CoM's acceleration, the stroke table and what costs what.

    :param history: a monitor's history (skate_ros.eq17.monitor.Eq17Monitor.history).
    :param steps: the gait step of each sample.
    :param dt: the samples' period [s].
    :param consts: the model's constants (M_t, g, C_rr, the wheels).

    Returns ``from_s`` (the first compared sample's time [s]), ``samples``, ``strokes``
    (how many), per model (``paper``, ``consistent``, ``contact``: the contact forces over
    M_t, Newton's check; ``sensed``: the sensors-only estimate; ``torso``: the torso's
    acceleration) its ``tick``, ``mean_100ms`` and ``stroke`` agreement with the CoM's
    ÿ; ``against_sensed``, the paper's and the consistent model's against the sensed
    estimate; ``stroke_table``, one row per stroke (start [s], side, each series' mean);
    and ``assumptions``, the consistent model's assumptions measured (mean per stroke).
    """
    steps = np.asarray(steps, dtype=int)
    n = len(steps)
    k0 = first_sample(n, dt) if n else 0
    size = max(1, int(round(BLOCK_S / dt)))
    series = {name: np.asarray(history[key], dtype=float)[k0:] for name, key in MODELS.items()}
    measured = np.asarray(history['y_ddot_measured'], dtype=float)[k0:]
    spans = [(a - k0, b - k0, side) for a, b, side in strokes(steps, k0)]
    out: dict = {'measured': 'the centre of mass (ground truth)', 'from_s': k0 * dt,
                 'samples': int(len(measured)), 'strokes': len(spans)}
    for name, values in series.items():
        out[name] = _three_ways(values, measured, size, spans)
    out['against_sensed'] = {name: _three_ways(series[name], series['sensed'], size, spans)
                             for name in AGAINST_SENSED}
    table = []
    for a, b, side in spans:
        row = {'start_s': (a + k0) * dt, 'side': side,
               'measured': float(np.mean(measured[a:b]))}
        row.update({name: float(np.mean(v[a:b])) for name, v in series.items()})
        table.append(row)
    out['stroke_table'] = table
    out['assumptions'] = _assumptions(history, k0, spans, consts)
    return out


def _assumptions(history: Mapping[str, np.ndarray], k0: int, spans: List[tuple],
                 consts: ModelConstants) -> Dict[str, Optional[float]]:
    """
    Return, per assumption of the consistent model, its measured size [m/s²].

    Each is the mean over the compared strokes of its per-stroke mean: ``push_folded``,
    what the paper's folded angles add to the push's part along travel (F_p·cos(β − α)
    less the signed F_t, over the effective mass); ``whole_weight``, what charging the
    rolling resistance on the whole weight would add (−C_rr·(M_t·g − N_s) over it);
    ``wheels_inertia``, what the stationary skate's wheels take off (the model against
    the same forces over M_t alone); ``stationary_skate``, the stationary skate's force
    along travel beyond −C_rr·N_s, over M_t, which the model leaves out; ``other_skate``,
    the force along travel of the skate that neither pushes nor stands (the returning
    skate touching the floor), over M_t, also left out; ``newton``, the contact forces
    over M_t less the CoM's acceleration (the force readings' error).
    """
    if not spans:
        return dict.fromkeys(('push_folded', 'whole_weight', 'wheels_inertia',
                              'stationary_skate', 'other_skate', 'newton'))
    h = {k: np.asarray(v, dtype=float)[k0:] for k, v in history.items()}
    m, g, crr = consts.mass_kg, consts.gravity_mps2, consts.c_rr
    m_eff = m + consts.wheels_per_skate * consts.wheel_inertia_kgm2 / consts.wheel_radius_m ** 2
    alpha = np.where(np.isnan(h['alpha']), 0.0, h['alpha'])
    beta = np.where(np.isnan(h['beta']), math.pi / 2, h['beta'])
    f_t, n_s, f_s = h['F_p_travel'], h['N_s'], h['F_stationary_travel']
    terms = {
        'push_folded': (h['F_p'] * np.cos(beta - alpha) - f_t) / m_eff,
        'whole_weight': -crr * (m * g - n_s) / m_eff,
        'wheels_inertia': h['y_ddot_consistent'] - (f_t - crr * n_s) / m,
        'stationary_skate': (f_s + crr * n_s) / m,
        'other_skate': h['y_ddot_contact'] - (f_t + f_s) / m,
        'newton': h['y_ddot_contact'] - h['y_ddot_measured'],
    }
    return {k: float(np.mean([np.mean(v[a:b]) for a, b, _ in spans])) for k, v in terms.items()}
