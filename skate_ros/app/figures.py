"""
The paper's analytic figures 4 and 5, rebuilt from equation (17) as docs/equation17.md reads it.

Uses matplotlib's non-interactive Agg backend, so it runs headless.  Units are
SI and angles are in radians; the paper's Y (travel) is ROS x, so its ÿ is the
robot's acceleration along ROS x.
"""

from dataclasses import replace
import math
from pathlib import Path
from typing import Optional, Sequence, Tuple, Union

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from skate_ros.app.csvio import as_arrays, Columns  # noqa: E402
from skate_ros.eq17.compare import first_sample  # noqa: E402
from skate_ros.eq17.model import agreement  # noqa: E402
from skate_ros.eq17.model import ModelConstants, paper_terms  # noqa: E402

_CONVENTIONS = 'SI units, angles in rad; paper Y (travel) = ROS x'
_DPI = 100


def _a_maxima(mu_f: float) -> Tuple[float, ...]:
    """Return the α in [0, π] (rad) at which A = F_p·(sin α − μ_f·sin²α)/M_t peaks."""
    if mu_f <= 0.5:
        return (math.pi / 2,)
    alpha = math.asin(1.0 / (2.0 * mu_f))
    return (alpha, math.pi - alpha)


def _save(fig: plt.Figure, path: Union[str, Path]) -> Path:
    """Save ``fig`` as PNG at the module's dpi, close it and return the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, format='png', dpi=_DPI)
    plt.close(fig)
    return path


def fig4_a_over_alpha(
    consts: ModelConstants,
    path: Union[str, Path],
    mu_values: Sequence[float] = (0.1, 0.2, 0.3, 0.5, 0.7, 1.0),
    f_p: float = 30.0,
) -> Path:
    """
    Plot the paper's Fig. 4: term A of (17) over α in [0, π] for several μ_f.

    A = F_p·(sin α − μ_f·sin²α)/M_t (18), in m/s², with M_t from ``consts``
    and the pushing force ``f_p`` in N; ``consts.mu_f`` is replaced by each
    of ``mu_values``.  Each curve's maximum is marked: at α = π/2 for
    μ_f ≤ 0.5, and for μ_f > 0.5 at the two α where sin α = 1/(2μ_f).  The
    range α > π/2, outside the model's [0, π/2], is shaded.  Writes a PNG to
    ``path`` (parent folders created) and returns it as a Path.
    """
    alpha = np.linspace(0.0, math.pi, 721)
    fig, ax = plt.subplots(figsize=(10.5, 5.5))
    ax.axvspan(math.pi / 2, math.pi, color='0.93', zorder=0,
               label='α > π/2\n(outside the range of the model)')
    for mu_f in mu_values:
        c = replace(consts, mu_f=float(mu_f))
        a = paper_terms(c, f_p, alpha, math.pi / 2, 0.0).A
        (line,) = ax.plot(alpha, a, label=f'μ_f = {mu_f:g}')
        peaks = np.array(_a_maxima(float(mu_f)))
        peak_a = paper_terms(c, f_p, peaks, math.pi / 2, 0.0).A
        ax.plot(peaks, peak_a, 'o', color=line.get_color(), markersize=6)
        for x, y in zip(peaks, peak_a):
            ax.annotate(f'{math.degrees(x):.0f}°', (x, y), textcoords='offset points',
                        xytext=(0, 6), ha='center', fontsize=8, color=line.get_color())
    ax.axhline(0.0, color='0.5', linewidth=0.8)
    ax.set_xlim(0.0, math.pi)
    ax.set_xticks([0.0, math.pi / 4, math.pi / 2, 3 * math.pi / 4, math.pi])
    ax.set_xticklabels(['0', 'π/4', 'π/2', '3π/4', 'π'])
    ax.set_xlabel('α, angle between push force and pushing skate axis [rad]')
    ax.set_ylabel('A = F_p(sin α − μ_f sin²α)/M_t  [m/s²]')
    ax.set_title(
        f'Paper Fig. 4 (eq. 18): A over α, F_p = {f_p:g} N, M_t = {consts.mass_kg:g} kg\n'
        f'dots: maxima (α = π/2 for μ_f ≤ 0.5, else sin α = 1/(2μ_f)); {_CONVENTIONS}',
        fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc='upper left', bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    return _save(fig, path)


def fig5_y_ddot_over_theta_ddot(
    consts: ModelConstants,
    path: Union[str, Path],
    f_p_values: Sequence[float] = (10.0, 20.0, 30.0, 40.0),
    alpha: float = math.pi / 2,
    beta: float = math.pi / 2,
    theta_ddot_range: Tuple[float, float] = (-1000.0, 1000.0),
) -> Path:
    """
    Plot the paper's Fig. 5: ÿ of (17) over the wheels' θ̈ for several F_p.

    ÿ = A + B·θ̈ − C in m/s² (along ROS x), for each pushing force in
    ``f_p_values`` (N) at angles ``alpha``, ``beta`` (rad), over θ̈ in
    ``theta_ddot_range`` (rad/s²).  Each line is straight with slope
    B = n·I/(M_t·r) (m).  B is small for a small wheel, so a second panel
    shows the B·θ̈ term alone, which is the same for every F_p.  Writes a PNG
    to ``path`` (parent folders created) and returns it as a Path.
    """
    theta_ddot = np.linspace(theta_ddot_range[0], theta_ddot_range[1], 201)
    fig, (ax, ax_b) = plt.subplots(1, 2, figsize=(11.0, 5.0),
                                   gridspec_kw={'width_ratios': [3, 2]})
    b = None
    for f_p in f_p_values:
        terms = paper_terms(consts, f_p, alpha, beta, theta_ddot)
        ax.plot(theta_ddot, terms.y_ddot, label=f'F_p = {f_p:g} N')
        b = float(np.asarray(terms.B).flat[0])
    if b is None:
        b = float(paper_terms(consts, 0.0, alpha, beta, 0.0).B)
    ax.axhline(0.0, color='0.5', linewidth=0.8)
    ax.set_xlabel('θ̈, stationary skate wheel angular acceleration [rad/s²]')
    ax.set_ylabel('ÿ = A + Bθ̈ − C, acceleration along ROS x [m/s²]')
    ax.set_title(
        f'Paper Fig. 5 (eq. 17): ÿ over θ̈, α = {math.degrees(alpha):.0f}°, '
        f'β = {math.degrees(beta):.0f}°, μ_f = {consts.mu_f:g}\n'
        f'straight lines of slope B = {b:.3e} m; {_CONVENTIONS}',
        fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)

    ax_b.plot(theta_ddot, b * theta_ddot, color='k')
    ax_b.set_xlabel('θ̈ [rad/s²]')
    ax_b.set_ylabel('B·θ̈ [m/s²]')
    ax_b.set_title(
        f'The wheel term alone (eq. 19)\nB = n·I/(M_t·r), I = {consts.wheel_inertia_kgm2:g} '
        f'kg·m², r = {consts.wheel_radius_m:g} m', fontsize=10)
    ax_b.grid(True, alpha=0.3)
    fig.tight_layout()
    return _save(fig, path)


# Figures of a run (a RunRecord, or columns such as skate_ros.app.csvio.read_run_csv's).

def _run_columns(record: Columns, *names: str) -> dict:
    """
    Return a run's columns as float arrays, checking that ``names`` are among them.

    Raises ValueError naming the missing columns, or when the run has no samples.
    """
    cols = as_arrays(record)
    missing = [n for n in names if n not in cols]
    if missing:
        raise ValueError(f'the run record lacks the column(s) {", ".join(missing)}')
    if names and cols[names[0]].size == 0:
        raise ValueError('the run record has no samples')
    return cols


def _shade_air(ax: plt.Axes, time_s: np.ndarray, in_air: np.ndarray,
               label: str = 'a foot in the air') -> None:
    """Shade the spans of ``time_s`` [s] in which ``in_air`` is set (one legend entry)."""
    air = np.asarray(in_air, dtype=float) > 0.5
    if not air.any() or time_s.size < 2:
        return
    edges = np.flatnonzero(np.diff(np.r_[0, air.astype(int), 0]))
    dt = float(np.median(np.diff(time_s))) if time_s.size > 1 else 0.0
    for k, (i, j) in enumerate(zip(edges[::2], edges[1::2])):
        end = time_s[j] if j < time_s.size else time_s[-1] + dt
        ax.axvspan(time_s[i], end, color='tab:orange', alpha=0.15, linewidth=0,
                   label=label if k == 0 else None)


def _agreement_text(model: np.ndarray, measured: np.ndarray,
                    time_s: Optional[np.ndarray] = None) -> str:
    """
    Return 'RMSE … m/s², r = …' of a model's ÿ against the measured ÿ, per sample.

    With ``time_s`` [s], over the samples the run's summary compares
    (skate_ros.eq17.compare: from 5 s, or the second half of a shorter run), and says so.
    """
    since = ''
    if time_s is not None and len(time_s) > 1:
        k0 = first_sample(len(time_s), float(time_s[1] - time_s[0]))
        model, measured = model[k0:], measured[k0:]
        since = f' (from {time_s[k0]:.1f} s)'
    a = agreement(model, measured)
    rmse = 'n/a' if a['rmse_mps2'] is None else f'{a["rmse_mps2"]:.2f} m/s²'
    corr = 'n/a' if a['correlation'] is None else f'{a["correlation"]:+.2f}'
    return f'RMSE {rmse}, r = {corr}{since}'


def _faint_torso(ax: plt.Axes, t: np.ndarray, cols: dict, measured: np.ndarray) -> None:
    """
    Draw the torso's ÿ along travel faintly behind the CoM's, if the record has it.

    The y-range stays the CoM's (with a margin): the torso's swings, several times
    larger, are cut off rather than flattening the body's curve.
    """
    torso = cols.get('eq17_y_ddot_torso')
    if torso is None:
        return
    ax.plot(t, torso, color='0.6', linewidth=0.6, alpha=0.5, label="torso's ÿ (faint)")
    finite = measured[np.isfinite(measured)]
    if finite.size:
        lo, hi = np.percentile(finite, [0.5, 99.5])
        pad = 0.5 * (hi - lo) if hi > lo else 1.0
        ax.set_ylim(lo - pad, hi + pad)


def fig7_fig8_run(record: Columns, path: Union[str, Path]) -> Path:
    """
    Plot the paper's Fig. 7 and Fig. 8 from a run: body and wheel accelerations over time.

    Fig. 7: the robot's acceleration along the direction of travel (the paper's Y):
    the centre of mass's, ``eq17_y_ddot_measured`` [m/s²], as the monitor measures it
    (the change of the true CoM velocity over each tick), and faintly the torso's
    (``eq17_y_ddot_torso``, where the record has it). Fig. 8: a wheel's angular acceleration
    [rad/s²]: the monitor's θ̈ of the stationary skate (``eq17_theta_ddot``,
    low-passed) and the left front wheel's, the raw time derivative of
    ``left_front_wheel_vel``. The raw derivative's y-range is clipped to the 1st-99th
    percentile (its contact spikes are noted in the legend). ``record`` is a RunRecord
    or a mapping of columns. Writes a PNG to ``path`` and returns it as a Path.
    """
    cols = _run_columns(record, 'time_s', 'eq17_y_ddot_measured', 'eq17_theta_ddot',
                        'left_front_wheel_vel')
    t = cols['time_s']
    fig, (ax7, ax8) = plt.subplots(2, 1, figsize=(10.0, 6.0), sharex=True)
    if 'foot_in_air' in cols:
        _shade_air(ax7, t, cols['foot_in_air'])
        _shade_air(ax8, t, cols['foot_in_air'])
    acc = cols['eq17_y_ddot_measured']
    _faint_torso(ax7, t, cols, acc)
    ax7.plot(t, acc, color='k', linewidth=1.0, label='centre of mass ÿ along travel (measured)')
    ax7.axhline(0.0, color='0.5', linewidth=0.8)
    ax7.set_ylabel('ÿ [m/s²]')
    ax7.set_title("Fig. 7: the centre of mass's acceleration along travel (paper Y)",
                  fontsize=10)
    ax7.legend(fontsize=8, loc='upper right')
    ax7.grid(True, alpha=0.3)

    if t.size > 1 and np.all(np.diff(t) > 0):
        raw = np.gradient(cols['left_front_wheel_vel'], t)
    else:
        raw = np.full_like(t, np.nan)
    theta = cols['eq17_theta_ddot']
    finite = raw[np.isfinite(raw)]
    outside = 0
    if finite.size:
        lo, hi = np.percentile(finite, [1, 99])
        lo, hi = min(lo, np.nanmin(theta)), max(hi, np.nanmax(theta))
        pad = 0.05 * (hi - lo) if hi > lo else 1.0
        ax8.set_ylim(lo - pad, hi + pad)
        outside = int(np.sum((finite < lo - pad) | (finite > hi + pad)))
    note = f', {outside} spikes off scale' if outside else ''
    ax8.plot(t, raw, color='tab:blue', linewidth=0.6, alpha=0.6,
             label=f'left front wheel, d/dt of its rate (raw{note})')
    ax8.plot(t, theta, color='tab:red', linewidth=1.2,
             label='θ̈ of the stationary skate (monitor, low-passed)')
    ax8.axhline(0.0, color='0.5', linewidth=0.8)
    ax8.set_xlabel('time [s]')
    ax8.set_ylabel('θ̈ [rad/s²]')
    ax8.set_title('Fig. 8: wheel angular acceleration (forward roll positive)', fontsize=10)
    ax8.legend(fontsize=8, loc='upper right')
    ax8.grid(True, alpha=0.3)
    ax8.set_xlim(t[0], t[-1])
    fig.tight_layout()
    return _save(fig, path)


def overlay_model_vs_sim(record: Columns, path: Union[str, Path]) -> Path:
    """
    Overlay the models' ÿ on the simulation's measured ÿ over a run.

    Left: the paper's ÿ = A + B·θ̈ − C (``eq17_y_ddot_model``) and the measured
    ÿ, the centre of mass's acceleration along travel (``eq17_y_ddot_measured``), the
    torso's faintly behind it (``eq17_y_ddot_torso``, where the record has it); right:
    the physically consistent model's ÿ (``eq17_y_ddot_consistent``) against the same.
    All in m/s² along the direction of travel (the paper's Y); RMSE and correlation
    against the CoM's in each title (the paper's panel keeps its own scale). ``record`` is a
    RunRecord or a mapping of columns. Writes a PNG to ``path`` and returns it as a Path.
    """
    cols = _run_columns(record, 'time_s', 'eq17_y_ddot_model', 'eq17_y_ddot_consistent',
                        'eq17_y_ddot_measured')
    t = cols['time_s']
    measured = cols['eq17_y_ddot_measured']
    fig, axes = plt.subplots(1, 2, figsize=(11.0, 5.0), sharex=True)
    for ax, key, name, colour in (
            (axes[0], 'eq17_y_ddot_model', 'paper, eq. (17)', 'tab:red'),
            (axes[1], 'eq17_y_ddot_consistent', 'consistent model', 'tab:green')):
        model = cols[key]
        if key == 'eq17_y_ddot_consistent':
            _faint_torso(ax, t, cols, np.concatenate([measured, model]))
        ax.plot(t, measured, color='k', linewidth=0.9, label='centre of mass (measured)')
        ax.plot(t, model, color=colour, linewidth=1.3, label=name)
        ax.axhline(0.0, color='0.5', linewidth=0.8)
        ax.set_title(f'{name} vs the CoM\n{_agreement_text(model, measured, t)}',
                     fontsize=10)
        ax.set_xlabel('time [s]')
        ax.set_ylabel('ÿ along travel (odom x) [m/s²]')
        ax.legend(fontsize=8, loc='best')
        ax.grid(True, alpha=0.3)
        ax.set_xlim(t[0], t[-1])
    fig.tight_layout()
    return _save(fig, path)
