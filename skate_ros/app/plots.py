"""
Plots of one skating run: the pushing foot's D, the speed, the gait step, equation (17), path.

matplotlib with the non-interactive Agg backend, so it runs headless. Every function
takes a RunRecord or a mapping of columns (such as skate_ros.app.csvio.read_run_csv gives),
named as skate_ros.run.runner writes them. Frames: the D is the pushing ankle relative to its
hip in the torso frame ``base_link`` (x forward, y left, z up); travel is odom x (REP 103),
the paper's Y.
"""

import multiprocessing
import os
from pathlib import Path
import signal
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import matplotlib
matplotlib.use('Agg')
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from skate_ros.app.csvio import Columns  # noqa: E402
from skate_ros.app.figures import (_agreement_text, _run_columns, _save, _shade_air,  # noqa: E402
                                   fig7_fig8_run, overlay_model_vs_sim)
from skate_ros.drive.schedule import expected_path, Pose  # noqa: E402
from skate_ros.drive.track import torso_heading  # noqa: E402

D_PATH_PNG = 'd_path.png'
SPEED_PNG = 'speed.png'
GAIT_STEP_PNG = 'gait_step.png'
EQ17_PNG = 'eq17.png'
BALANCE_PNG = 'balance.png'
PATH_PNG = 'path.png'

#: The six steps (docs/gait.md): the right skate pushes in 1-3, the left in 4-6.
STEP_NAMES = {1: 'R pushed out', 2: 'R pushing', 3: 'R air return',
              4: 'L pushed out', 5: 'L pushing', 6: 'L air return'}
#: Step colours: blues for the right skate, reds for the left; pale while in the air.
STEP_COLOURS = {1: '#08519c', 2: '#4292c6', 3: '#9ecae1',
                4: '#a50f15', 5: '#ef3b2c', 6: '#fcae91'}
AIR_COLOURS = {False: '#253494', True: '#fd8d3c'}
_MM = 1000.0


def stroke_starts(step: np.ndarray, pushing_right: np.ndarray) -> np.ndarray:
    """Return the sample indices at which a stroke (steps 1-3 or 4-6) starts, from 0."""
    step = np.asarray(step, dtype=float)
    side = np.asarray(pushing_right, dtype=float)
    if step.size == 0:
        return np.zeros(0, dtype=int)
    new = (np.diff(side) != 0) | (np.diff(step) < 0)
    return np.r_[0, np.flatnonzero(new) + 1].astype(int)


def _strokes(cols: Dict[str, np.ndarray]) -> List[slice]:
    """Return one slice per stroke of the run."""
    starts = stroke_starts(cols['step'], cols['pushing_right'])
    ends = np.r_[starts[1:], cols['step'].size]
    return [slice(int(a), int(b)) for a, b in zip(starts, ends) if b - a >= 2]


def _outward(cols: Dict[str, np.ndarray]) -> np.ndarray:
    """Return the pushing ankle's outward offset from its hip [m] (base_link y, right flipped)."""
    sign = np.where(cols['pushing_right'] > 0.5, -1.0, 1.0)
    return sign * cols['push_ankle_y_m']


def _mean_stroke(cols: Dict[str, np.ndarray], u: np.ndarray, v: np.ndarray,
                 strokes: Sequence[slice], right: bool) -> np.ndarray:
    """Return the mean path (n×2) of one foot's complete strokes over time in the stroke."""
    t = cols['time_s']
    full = [s for s in strokes
            if s.start > 0 and s.stop < t.size
            and (cols['pushing_right'][s.start] > 0.5) == right]
    if not full:
        return np.zeros((0, 2))
    length = min(t[s.stop - 1] - t[s.start] for s in full)
    grid = np.linspace(0.0, length, 60)
    paths = [np.column_stack([np.interp(grid, t[s] - t[s.start], u[s]),
                              np.interp(grid, t[s] - t[s.start], v[s])]) for s in full]
    return np.mean(paths, axis=0)


def _stroke_lines(ax: plt.Axes, cols: Dict[str, np.ndarray], u: np.ndarray, v: np.ndarray,
                  strokes: Sequence[slice], colour_by: str) -> None:
    """
    Draw every stroke as a line, each segment coloured by its step or by air/ground.

    The segment from a sample to the next takes the next one's colour; consecutive
    segments of one colour are drawn as one polyline (a long run has hundreds of
    thousands of segments, and matplotlib keeps a Path for each line it is given).
    """
    segments, colours = [], []
    for s in strokes:
        pts = np.column_stack([u[s], v[s]])
        if colour_by == 'air':
            keys = [AIR_COLOURS[bool(a > 0.5)] for a in cols['foot_in_air'][s][1:]]
        else:
            keys = [STEP_COLOURS.get(int(k), 'k') for k in cols['step'][s][1:]]
        first = 0       # segment j joins pts[j] and pts[j + 1]
        for j in range(1, len(keys) + 1):
            if j == len(keys) or keys[j] != keys[first]:
                segments.append(pts[first:j + 1])
                colours.append(keys[first])
                first = j
    ax.add_collection(LineCollection(segments, colors=colours, linewidths=1.0, alpha=0.55))
    ax.plot([u[s.start] for s in strokes], [v[s.start] for s in strokes], 'o', color='k',
            markersize=3, alpha=0.5, zorder=3)
    for right, colour in ((True, '#08306b'), (False, '#67000d')):
        mean = _mean_stroke(cols, u, v, strokes, right)
        if len(mean) < 2:
            continue
        ax.plot(mean[:, 0], mean[:, 1], color=colour, linewidth=2.4, zorder=4)
        for i in range(5, len(mean) - 1, 10):
            ax.annotate('', xy=mean[i + 1], xytext=mean[i], zorder=5,
                        arrowprops={'arrowstyle': '-|>', 'color': colour, 'lw': 2.0,
                                    'mutation_scale': 20})
    ax.autoscale_view()


def plot_d_path(record: Columns, path: Union[str, Path], colour_by: str = 'step') -> Path:
    """
    Plot the pushing ankle's path relative to its hip: the D, seen from above and aside.

    From ``push_ankle_{x,y,z}_m`` (base_link axes, origin at the pushing leg's hip).
    Top view: x (forward +, backward −) over the outward offset (base_link y, negated
    when ``pushing_right`` so that both skates' D share one 'outward' axis). Side view:
    height z over x. Each stroke is a thin line coloured by its gait step
    (``colour_by='step'``) or by ``foot_in_air`` (``colour_by='air'``); black dots mark
    where strokes start, and each foot's mean stroke is drawn thick with arrows in the
    direction of motion. Axes in mm, not to scale. Writes a PNG, returns its Path.
    """
    if colour_by not in ('step', 'air'):
        raise ValueError(f"colour_by must be 'step' or 'air', got {colour_by!r}")
    cols = _run_columns(record, 'time_s', 'step', 'pushing_right', 'foot_in_air',
                        'push_ankle_x_m', 'push_ankle_y_m', 'push_ankle_z_m')
    out = _outward(cols) * _MM
    x = cols['push_ankle_x_m'] * _MM
    z = cols['push_ankle_z_m'] * _MM
    strokes = _strokes(cols)
    fig, (top, side) = plt.subplots(1, 2, figsize=(10.0, 6.0))
    _stroke_lines(top, cols, out, x, strokes, colour_by)
    top.set_xlabel('outward from hip [mm]  (base_link y; right foot: −y)')
    top.set_ylabel('x: forward (+) / backward (−) of hip [mm]  (base_link)')
    top.set_title('Top view', fontsize=10)
    _stroke_lines(side, cols, x, z, strokes, colour_by)
    side.set_xlabel('x: forward (+) / backward (−) of hip [mm]  (base_link)')
    side.set_ylabel('z: height relative to hip [mm]  (base_link)')
    side.set_title('Side view', fontsize=10)
    for ax in (top, side):
        ax.grid(True, alpha=0.3)
    if colour_by == 'air':
        handles = [Line2D([], [], color=AIR_COLOURS[False], label='both feet down'),
                   Line2D([], [], color=AIR_COLOURS[True], label='a foot in the air')]
    else:
        handles = [Line2D([], [], color=c, label=f'{k} {STEP_NAMES[k]}')
                   for k, c in STEP_COLOURS.items()]
    handles += [Line2D([], [], color='#08306b', linewidth=2.4, label='mean R stroke'),
                Line2D([], [], color='#67000d', linewidth=2.4, label='mean L stroke'),
                Line2D([], [], color='k', marker='o', linestyle='', markersize=3,
                       label='stroke start')]
    fig.legend(handles=handles, loc='lower center', ncol=5, fontsize=8, frameon=False)
    fig.suptitle(f'Pushing ankle path (D), {len(strokes)} strokes', fontsize=11)
    fig.tight_layout(rect=(0.0, 0.08, 1.0, 1.0))
    return _save(fig, path)


def plot_speed(record: Columns, path: Union[str, Path]) -> Path:
    """
    Plot the torso's forward speed over time, the wheel odometry's, and the mean speed.

    ``vx_mps`` is the torso's velocity along odom x (ground truth), ``odom_speed_mps``
    the speed the wheel encoders report; the mean speed is the torso's displacement
    along x over the elapsed time, as ``skate run`` reports it. All in m/s; spans with
    a foot in the air are shaded. Writes a PNG to ``path`` and returns its Path.
    """
    cols = _run_columns(record, 'time_s', 'vx_mps', 'odom_speed_mps', 'x_m')
    t = cols['time_s']
    fig, ax = plt.subplots(figsize=(10.0, 6.0))
    if 'foot_in_air' in cols:
        _shade_air(ax, t, cols['foot_in_air'])
    ax.plot(t, cols['odom_speed_mps'], color='tab:green', linewidth=0.8, alpha=0.8,
            label='wheel odometry speed')
    ax.plot(t, cols['vx_mps'], color='k', linewidth=1.3, label='torso vx (odom x)')
    elapsed = t[-1] - t[0]
    if elapsed > 0:
        mean = (cols['x_m'][-1] - cols['x_m'][0]) / elapsed
        ax.axhline(mean, color='tab:red', linestyle='--', linewidth=1.3,
                   label=f'mean speed {mean:.3f} m/s (Δx/Δt)')
    ax.axhline(0.0, color='0.5', linewidth=0.8)
    ax.set_xlim(t[0], t[-1])
    ax.set_xlabel('time [s]')
    ax.set_ylabel('speed along travel [m/s]')
    ax.set_title('Forward speed', fontsize=11)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=9, loc='upper left')
    fig.tight_layout()
    return _save(fig, path)


def plot_gait_step(record: Columns, path: Union[str, Path]) -> Path:
    """
    Plot the gait step (1-6) over time, shading where a foot is in the air.

    Upper panel: the step as a step plot (right skate pushes in 1-3, left in 4-6).
    Lower panel: each skate's normal contact force [N] (``left_fz_n``, ``right_fz_n``),
    which shows the load moving between the skates. ``foot_in_air`` (a foot without
    contact and all its wheels > 1 mm up) is shaded in both. Writes a PNG, returns it.
    """
    cols = _run_columns(record, 'time_s', 'step', 'foot_in_air')
    t = cols['time_s']
    forces = 'left_fz_n' in cols and 'right_fz_n' in cols
    fig, axes = plt.subplots(2 if forces else 1, 1, figsize=(10.0, 6.0), sharex=True,
                             squeeze=False,
                             gridspec_kw={'height_ratios': [3, 2] if forces else [1]})
    ax = axes[0, 0]
    _shade_air(ax, t, cols['foot_in_air'])
    ax.step(t, cols['step'], where='post', color='k', linewidth=1.2, label='gait step')
    ax.set_yticks(list(STEP_NAMES))
    ax.set_yticklabels([f'{k} {n}' for k, n in STEP_NAMES.items()], fontsize=8)
    ax.set_ylim(0.5, 6.5)
    ax.set_title('Gait step', fontsize=11, loc='left')
    ax.grid(True, axis='x', alpha=0.3)
    ax.legend(fontsize=8, loc='lower right', bbox_to_anchor=(1.0, 1.0), ncol=2,
              frameon=False)
    if forces:
        axf = axes[1, 0]
        _shade_air(axf, t, cols['foot_in_air'])
        axf.plot(t, cols['right_fz_n'], color=STEP_COLOURS[1], linewidth=0.9,
                 label='right skate')
        axf.plot(t, cols['left_fz_n'], color=STEP_COLOURS[5], linewidth=0.9,
                 label='left skate')
        axf.set_ylabel('normal force [N]')
        axf.grid(True, alpha=0.3)
        axf.legend(fontsize=8, loc='upper right', ncol=2, framealpha=0.9)
    axes[-1, 0].set_xlabel('time [s]')
    axes[-1, 0].set_xlim(t[0], t[-1])
    fig.tight_layout()
    return _save(fig, path)


def plot_eq17(record: Columns, path: Union[str, Path]) -> Path:
    """
    Plot the equation-(17) monitor over a run: the models' ÿ against the measured ÿ.

    Top: the paper's ÿ (``eq17_y_ddot_model``), the consistent model's
    (``eq17_y_ddot_consistent``) and the measured ÿ, the centre of mass's acceleration
    along travel (``eq17_y_ddot_measured``), over time [m/s²], the torso's faintly
    (``eq17_y_ddot_torso``, where the record has it). Bottom left: each model against the
    measured ÿ with the line y = x, RMSE and correlation in the title. Bottom right: the
    estimated inputs F_p [N] and α, β [deg] (NaN, so gaps, while nothing pushes).
    Writes a PNG to ``path`` and returns its Path.
    """
    cols = _run_columns(record, 'time_s', 'eq17_y_ddot_model', 'eq17_y_ddot_consistent',
                        'eq17_y_ddot_measured', 'eq17_F_p', 'eq17_alpha', 'eq17_beta')
    t = cols['time_s']
    measured = cols['eq17_y_ddot_measured']
    paper = cols['eq17_y_ddot_model']
    consistent = cols['eq17_y_ddot_consistent']
    fig = plt.figure(figsize=(10.0, 6.5))
    grid = fig.add_gridspec(2, 2, height_ratios=[1, 1.1])
    ax = fig.add_subplot(grid[0, :])
    if 'eq17_y_ddot_torso' in cols:
        ax.plot(t, cols['eq17_y_ddot_torso'], color='0.6', linewidth=0.6, alpha=0.5,
                label="torso's ÿ (faint)")
    ax.plot(t, measured, color='k', linewidth=0.9, label='centre of mass (measured)')
    ax.plot(t, paper, color='tab:red', linewidth=1.2, label='paper, eq. (17)')
    ax.plot(t, consistent, color='tab:green', linewidth=1.2, label='consistent model')
    ax.axhline(0.0, color='0.5', linewidth=0.8)
    ax.set_xlim(t[0], t[-1])
    ax.set_xlabel('time [s]')
    ax.set_ylabel('ÿ along travel [m/s²]')
    ax.set_title('Equation (17): ÿ over the run', fontsize=11)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc='center right', ncol=3, framealpha=0.9)

    sc = fig.add_subplot(grid[1, 0])
    for model, colour, name in ((paper, 'tab:red', 'paper'),
                                (consistent, 'tab:green', 'consistent')):
        keep = np.isfinite(model) & np.isfinite(measured)
        sc.scatter(measured[keep], model[keep], s=5, alpha=0.35, color=colour,
                   edgecolors='none', label=name)
    finite = np.concatenate([a[np.isfinite(a)] for a in (measured, paper, consistent)])
    lo, hi = (float(finite.min()), float(finite.max())) if finite.size else (-1.0, 1.0)
    sc.plot([lo, hi], [lo, hi], color='0.3', linestyle='--', linewidth=1.0, label='y = x')
    sc.set_xlabel('measured ÿ [m/s²]')
    sc.set_ylabel('model ÿ [m/s²]')
    sc.set_title(f'paper: {_agreement_text(paper, measured, t)}\n'
                 f'consistent: {_agreement_text(consistent, measured, t)}', fontsize=9)
    sc.grid(True, alpha=0.3)
    sc.legend(fontsize=8, loc='center right', markerscale=2.5)

    ax_f = fig.add_subplot(grid[1, 1], sharex=ax)
    ax_f.plot(t, cols['eq17_F_p'], color='k', linewidth=1.0, label='F_p [N]')
    ax_f.set_xlabel('time [s]')
    ax_f.set_ylabel('F_p, push force [N]')
    ax_a = ax_f.twinx()
    ax_a.plot(t, np.degrees(cols['eq17_alpha']), color='tab:purple', linewidth=0.9,
              label='α [deg]')
    ax_a.plot(t, np.degrees(cols['eq17_beta']), color='tab:cyan', linewidth=0.9,
              label='β [deg]')
    # Head room above both curves for the legend (α, β lie in [0, 90]°).
    f_max = np.nanmax(cols['eq17_F_p']) if np.isfinite(cols['eq17_F_p']).any() else 0.0
    ax_f.set_ylim(-0.05 * max(f_max, 1.0), 1.3 * max(f_max, 1.0))
    ax_a.set_ylim(-5.0, 120.0)
    ax_a.set_yticks([0, 30, 60, 90])
    ax_a.set_ylabel('α, β [deg]')
    ax_f.set_title('Estimated inputs (α, β: none while nothing pushes)', fontsize=9)
    ax_f.grid(True, alpha=0.3)
    lines = ax_f.get_lines() + ax_a.get_lines()
    ax_a.legend(lines, [ln.get_label() for ln in lines], fontsize=8, loc='upper center',
                ncol=3, framealpha=1.0)
    fig.tight_layout()
    return _save(fig, path)


def plot_balance(record: Columns, path: Union[str, Path],
                 band_m: Optional[Tuple[float, float]] = None) -> Path:
    """
    Draw how the balance loop works over a run: capture point, roll, loads, lift-offs.

    Top: the centre of mass's capture point inside the stationary skate's line (positive
    toward the pushing skate), with the band ``band_m`` [m] (balance.capture_min_m to
    gait.stance_width_m) in which a lift-off may start; spans where
    the gait holds a lift-off for balance are marked, air returns shaded. Middle: the
    IMU's roll. Bottom: the two skates' normal forces (the wheels share the load).
    """
    cols = _run_columns(record, 'time_s', 'capture_inside_m', 'holding', 'roll_deg',
                        'left_fz_n', 'right_fz_n', 'foot_in_air')
    t = cols['time_s']
    fig, axes = plt.subplots(3, 1, figsize=(10, 7), sharex=True)
    ax = axes[0]
    ax.plot(t, cols['capture_inside_m'] * _MM, color='#253494', lw=1.2,
            label='capture point inside the stance line')
    if band_m is not None:
        ax.axhspan(band_m[0] * _MM, band_m[1] * _MM, color='#a1d99b', alpha=0.3,
                   label='lift-off allowed')
    hold = cols['holding'] > 0.5
    if hold.any():
        ax.plot(t[hold], cols['capture_inside_m'][hold] * _MM, 'o', ms=3, color='#de2d26',
                label='lift-off held')
    ax.axhline(0, color='k', lw=0.6)
    ax.set_ylabel('capture point [mm]')
    ax.set_ylim(-100, 150)
    ax.legend(loc='upper right', fontsize=8)
    ax.set_title('Balance: lift-off waits for the capture point to be inside the stance line')
    axes[1].plot(t, cols['roll_deg'], color='#636363', lw=1.0)
    axes[1].set_ylabel('torso roll [deg]')
    axes[2].plot(t, cols['left_fz_n'], color='#a50f15', lw=0.8, label='left skate')
    axes[2].plot(t, cols['right_fz_n'], color='#08519c', lw=0.8, label='right skate')
    axes[2].set_ylabel('normal force [N]')
    axes[2].set_xlabel('time [s]')
    axes[2].legend(loc='upper right', fontsize=8)
    for a in axes:
        _shade_air(a, t, cols['foot_in_air'])
        a.grid(alpha=0.3)
    return _save(fig, path)


def draw_path(ax: plt.Axes, record: Columns) -> Optional[np.ndarray]:
    """
    Draw the torso's track seen from above on ``ax``, with where the targets put it.

    x and y [m] in odom (REP 103/105: x forward along the start heading, y to its left),
    equal axes. The track is ``x_m``, ``y_m``; the dashed path is the unicycle that the
    targets in force at each sample (``target_speed_mps``, ``target_yaw_rate_radps``)
    command from the first sample's pose, changing speed and turn at once (see
    skate_ros.drive.schedule). Circles mark where a target changes (on both), stars the ends.

    :returns: that path (n×3: x, y [m], heading [rad]), or None without the target
        columns (then only the track is drawn).
    """
    cols = _run_columns(record, 'time_s', 'x_m', 'y_m', 'qx', 'qy', 'qz', 'qw')
    t, x, y = cols['time_s'], cols['x_m'], cols['y_m']
    heading = torso_heading(cols['qx'], cols['qy'], cols['qz'], cols['qw'])
    ax.plot(x, y, color='tab:blue', linewidth=2.0, label='torso track (ground truth)')
    ax.plot(x[-1], y[-1], '*', color='tab:blue', markersize=14, label='end')
    plan = None
    if 'target_speed_mps' in cols and 'target_yaw_rate_radps' in cols:
        v, w = cols['target_speed_mps'], cols['target_yaw_rate_radps']
        plan = expected_path(t, v, w, Pose(float(x[0]), float(y[0]), float(heading[0])))
        ax.plot(plan[:, 0], plan[:, 1], color='tab:orange', linestyle='--', linewidth=1.8,
                label='where the targets put it')
        ax.plot(plan[-1, 0], plan[-1, 1], '*', color='tab:orange', markersize=14,
                markerfacecolor='none', markeredgewidth=1.5, label="the targets' end")
        change = np.flatnonzero((np.diff(v) != 0) | (np.diff(w) != 0)) + 1
        if change.size:
            ax.plot(plan[change, 0], plan[change, 1], 'o', color='tab:orange',
                    markerfacecolor='none', markersize=8, markeredgewidth=1.5)
            ax.plot(x[change], y[change], 'o', color='tab:blue', markersize=6,
                    label='target changes')
            for k in change:
                ax.annotate(f'{t[k]:.1f} s', (x[k], y[k]), textcoords='offset points',
                            xytext=(6, -12), fontsize=8, color='tab:blue')
    ax.plot(x[0], y[0], 's', color='k', markersize=6, label='start')
    ax.set_aspect('equal', adjustable='datalim')
    ax.set_xlabel('x: forward along the start heading [m]  (odom)')
    ax.set_ylabel('y: left of the start heading [m]  (odom)')
    ax.set_title(f'Path seen from above, {t[-1] - t[0]:.1f} s: heading changed '
                 f'{np.degrees(heading[-1] - heading[0]):+.0f}°', fontsize=11)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc='best')
    return plan


def plot_path(record: Columns, path: Union[str, Path]) -> Path:
    """Plot the track seen from above (:func:`draw_path`); write a PNG and return its Path."""
    fig, ax = plt.subplots(figsize=(8.0, 7.0))
    draw_path(ax, record)
    fig.tight_layout()
    return _save(fig, path)


def plot_run(record: Columns, out_dir: Union[str, Path],
             band_m: Optional[Tuple[float, float]] = None) -> List[Path]:
    """
    Write a run's PNG plots into ``out_dir`` (created) and return their paths.

    ``d_path.png`` (the pushing foot's D, top and side view), ``speed.png`` (forward
    speed), ``gait_step.png`` (step 1-6 and the air phases) and ``eq17.png`` (the
    equation-(17) monitor) and ``balance.png`` (the balance loop, with the lift-off band
    ``band_m``) and ``path.png`` (the track seen from above, with the targets' path); see
    :func:`plot_d_path`, :func:`plot_speed`, :func:`plot_gait_step`, :func:`plot_eq17`,
    :func:`plot_balance` and :func:`plot_path`.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    return [plot_d_path(record, out / D_PATH_PNG), plot_speed(record, out / SPEED_PNG),
            plot_gait_step(record, out / GAIT_STEP_PNG), plot_eq17(record, out / EQ17_PNG),
            plot_balance(record, out / BALANCE_PNG, band_m), plot_path(record, out / PATH_PNG)]


#: One figure to draw: the function and its arguments (the record, the path, ...).
Job = Tuple[Callable[..., Path], Tuple[Any, ...]]
_JOBS: List[Job] = []     # the jobs a forked worker inherits, by index


def run_figure_jobs(record: Columns, out_dir: Union[str, Path],
                    band_m: Optional[Tuple[float, float]] = None) -> List[Job]:
    """
    Return every figure ``skate run --out`` writes into ``out_dir``, as jobs for :func:`render`.

    The six of :func:`plot_run` and the paper's run figures (``fig7_fig8_run.png``, the
    torso's and wheels' accelerations, and ``eq17_overlay.png``, the models' ÿ over the
    simulation's), in an order that shares them out evenly between two workers.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    return [(plot_d_path, (record, out / D_PATH_PNG)), (plot_eq17, (record, out / EQ17_PNG)),
            (fig7_fig8_run, (record, out / 'fig7_fig8_run.png')),
            (overlay_model_vs_sim, (record, out / 'eq17_overlay.png')),
            (plot_balance, (record, out / BALANCE_PNG, band_m)),
            (plot_gait_step, (record, out / GAIT_STEP_PNG)),
            (plot_speed, (record, out / SPEED_PNG)), (plot_path, (record, out / PATH_PNG))]


def _worker_signals() -> None:
    """In a drawing worker: Ctrl-C is the parent's to handle, SIGTERM ends the worker."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _draw(index: int) -> Path:
    fn, args = _JOBS[index]
    return fn(*args)


def render(jobs: Sequence[Job], workers: Optional[int] = None) -> List[Path]:
    """
    Draw ``jobs`` and return their paths, in their order.

    Matplotlib draws on one core; where the platform forks (Linux), the figures are shared
    out to ``workers`` forked processes (default: up to two, as the cores allow), which
    inherit the record instead of being sent it. Elsewhere, or with one worker, they are
    drawn here one after the other.
    """
    workers = min(2, os.cpu_count() or 1) if workers is None else workers
    if workers < 2 or len(jobs) < 2 or 'fork' not in multiprocessing.get_all_start_methods():
        return [fn(*args) for fn, args in jobs]
    _JOBS[:] = jobs
    try:
        with multiprocessing.get_context('fork').Pool(min(workers, len(jobs)),
                                                      initializer=_worker_signals) as pool:
            return pool.map(_draw, range(len(jobs)), chunksize=1)
    finally:
        _JOBS.clear()
