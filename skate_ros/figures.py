"""
The paper's analytic figures 4 and 5, rebuilt from equation (17) as MODEL.md reads it.

Uses matplotlib's non-interactive Agg backend, so it runs headless.  Units are
SI and angles are in radians; the paper's Y (travel) is ROS x, so its ÿ is the
robot's acceleration along ROS x.
"""

from dataclasses import replace
import math
from pathlib import Path
from typing import Sequence, Tuple, Union

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from skate_ros.model import ModelConstants, paper_terms  # noqa: E402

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
    range α > π/2, outside MODEL.md's [0, π/2], is shaded.  Writes a PNG to
    ``path`` (parent folders created) and returns it as a Path.
    """
    alpha = np.linspace(0.0, math.pi, 721)
    fig, ax = plt.subplots(figsize=(10.5, 5.5))
    ax.axvspan(math.pi / 2, math.pi, color='0.93', zorder=0,
               label='α > π/2\n(outside the MODEL.md range)')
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
