"""The ``skate run``, ``skate model`` and ``skate figures`` subcommands (see skate_ros.app.cli)."""

import argparse
import json
import math
from pathlib import Path
import sys
from typing import List, Optional, Tuple

from skate_ros.drive.command import DEFAULT_LIMITS
from skate_ros.drive.course import COURSE_DURATION_S, STOP_TIME_S
from skate_ros.robot.config import ConfigError
from skate_ros.robot.description import load_robot, Robot
from skate_ros.run.arguments import check_duration, check_seed, prepare_out_dir

#: The largest ``--yaw-rate`` [rad/s]: gait_node's default max_yaw_rate_radps.
MAX_YAW_RATE_RADPS = DEFAULT_LIMITS.max_yaw_rate_radps


# -- skate run ------------------------------------------------------------------------------
def add_run_parser(sub: argparse._SubParsersAction) -> None:
    """Register ``skate run``."""
    p = sub.add_parser('run', help='skate: world + gait + monitor in one process, headless',
                       description='Run the six-step D-shape gait from rest on the '
                                   'free-floating skater and print a summary.')
    p.add_argument('--config', metavar='PATH', default=None, help='robot configuration YAML')
    p.add_argument('--duration', type=float, default=None, metavar='S',
                   help='simulated seconds (default 20; paper 5; course its length and '
                        f'{STOP_TIME_S:g} s to stop, {COURSE_DURATION_S:.1f})')
    p.add_argument('--speed', type=float, default=None, metavar='V',
                   help="forward speed the strokes hold [m/s] (default: the YAML's "
                        'gait.target_speed_mps)')
    p.add_argument('--yaw-rate', type=float, default=None, metavar='W',
                   help='yaw rate to turn at [rad/s], positive to the left (REP 103), at '
                        f'most {MAX_YAW_RATE_RADPS:g} either way (default 0: straight)')
    p.add_argument('--seed', type=int, default=0,
                   help="seed of the small initial perturbation (0: none), the sensors' "
                        'noise and biases and, with --randomize, the world')
    p.add_argument('--randomize', nargs='?', const='nominal', default=None, metavar='BAND',
                   help='draw the world (floor, payload, slope, sensor errors) from the '
                        "YAML's randomize band BAND with --seed (default band: nominal; "
                        'also: wide)')
    p.add_argument('--ideal-sensors', action='store_true',
                   help='sensors without noise, bias, mounting error or delay (default: '
                        "the YAML's realistic sensors: section)")
    p.add_argument('--gui', action='store_true', help='show the pybullet GUI')
    p.add_argument('--out', metavar='DIR', default=None,
                   help='write run.csv, summary.json, run.mcap and PNG plots here')
    p.add_argument('--no-plots', action='store_true',
                   help='with --out, write no PNG plots')
    p.add_argument('--no-mcap', action='store_true',
                   help='with --out, write no run.mcap (the run as a ROS 2 bag)')
    p.add_argument('--json', action='store_true', help='print the summary as one JSON object')
    p.add_argument('--scenario', default='default', metavar='NAME',
                   help="default; 'paper': 5 s, the six steps twice, 100 frames; 'course': "
                        'from rest to 0.5 m/s, 90° left, straight, 90° right, stop')
    p.set_defaults(func=cmd_run)


def _progress_bar(fraction: float) -> None:
    width = 30
    done = int(round(fraction * width))
    sys.stderr.write(f'\rskating [{"#" * done}{"." * (width - done)}] {fraction:4.0%}')
    if fraction >= 1.0:
        sys.stderr.write('\n')
    sys.stderr.flush()


def check_run_arguments(args: argparse.Namespace) -> float:
    """
    Check ``skate run``'s scenario, duration and targets; return the duration [s].

    :raises ConfigError: naming the flag: an unknown ``--scenario``, a ``--duration`` not
        finite and > 0, a ``--seed`` outside numpy's 0 to 2**32 - 1, a ``--yaw-rate`` that
        is not finite or beyond gait_node's declared max_yaw_rate_radps, or targets given
        with the course (it drives its own).
    """
    from skate_ros.run.runner import DEFAULT_DURATION_S, SCENARIOS
    if args.scenario not in SCENARIOS:
        raise ConfigError(f'--scenario must be one of {", ".join(SCENARIOS)}, got '
                          f'{args.scenario!r}')
    duration = check_duration(DEFAULT_DURATION_S[args.scenario] if args.duration is None
                              else args.duration)
    check_seed(args.seed)
    w = args.yaw_rate
    if w is not None and not (math.isfinite(w) and abs(w) <= MAX_YAW_RATE_RADPS):
        raise ConfigError(f'--yaw-rate must be finite and within ±{MAX_YAW_RATE_RADPS:g} '
                          f'rad/s (max_yaw_rate_radps), got {w:g}')
    if args.scenario == 'course' and (w is not None or args.speed is not None):
        raise ConfigError('--scenario course drives its own speed and yaw rate: leave out '
                          '--speed and --yaw-rate')
    return duration


def cmd_run(args: argparse.Namespace) -> int:
    """
    Run ``skate run``; return 0, or 130 when a signal stopped the run (its part written).

    Every argument is checked, and the ``--out`` folder made and written to, before the
    run starts. Inside the run, SIGINT (Ctrl-C) or SIGTERM ends it at the next tick; what
    was run is summarised (``interrupted``: true) and written as usual; a second signal
    aborts the writing (skate_ros.app.interrupt).
    """
    from skate_ros.app.interrupt import EXIT_INTERRUPTED, SignalStop
    from skate_ros.gait.params import gait_params, with_changes
    from skate_ros.run.runner import memory_problem, run_skating, RunOptions
    duration = check_run_arguments(args)
    robot = load_robot(args.config)
    if args.speed is not None:
        with_changes(gait_params(robot.config.raw), '--speed', target_speed_mps=args.speed)
    options = RunOptions(duration_s=duration, seed=args.seed, scenario=args.scenario,
                         gui=args.gui, stop_on_fall=args.scenario != 'paper',
                         target_speed_mps=args.speed, target_yaw_rate_radps=args.yaw_rate,
                         sensors='ideal' if args.ideal_sensors else 'realistic',
                         randomize=args.randomize)
    problem = memory_problem(options, robot)
    if problem is not None:
        raise ConfigError(f'--duration: {problem}')
    out = prepare_out_dir(args.out) if args.out else None
    progress = _progress_bar if (sys.stderr.isatty() and not args.json) else None
    with SignalStop() as stop:
        summary, record = run_skating(options, robot, progress, stop.requested)
        stop.abort_on_signal()                 # the run is over: a signal aborts the writing
        if summary['interrupted']:
            if progress:
                sys.stderr.write('\n')         # end the progress bar's line
            writing = f'; writing what was run to {out} (again to abort)' if out else ''
            print(f'skate: {stop.name}: the run stopped at {summary["sim_time_s"]:.2f} s of '
                  f'{duration:g} s{writing}', file=sys.stderr, flush=True)
        if out is not None:
            bal, gait = robot.config.raw.get('balance', {}), robot.config.raw.get('gait', {})
            band = (bal.get('capture_min_m'), gait.get('stance_width_m'))
            try:
                files = write_outputs(summary, record, out, plots=not args.no_plots,
                                      band=band if None not in band else None,
                                      mcap=None if args.no_mcap else robot)
            except KeyboardInterrupt:
                print(f'skate: writing aborted: {out} may lack files or hold a part of one',
                      file=sys.stderr)
                return EXIT_INTERRUPTED
            summary['files'] = [str(f) for f in files]
    if args.json:
        print(json.dumps(summary))
    else:
        print(format_summary(summary))
    return EXIT_INTERRUPTED if summary['interrupted'] else 0


def write_outputs(summary: dict, record, out: Path, plots: bool = True,
                  band: Optional[Tuple[float, float]] = None,
                  mcap: Optional[Robot] = None) -> List[Path]:
    """
    Write a run's ``run.csv``, ``summary.json`` and (unless ``plots`` is False) its PNGs.

    The CSV and the summary are written first, then run.mcap, the plots (the slowest) last.

    :param band: the capture-point band [m] for ``balance.png``.
    :param mcap: the robot the run ran: also write ``run.mcap`` (skate_ros.app.mcap_record);
        None: no run.mcap.
    :returns: the files written, summary.json last.
    """
    from skate_ros.app.csvio import write_run_csv
    out.mkdir(parents=True, exist_ok=True)
    files = [write_run_csv(record, out / 'run.csv')]
    (out / 'summary.json').write_text(json.dumps(summary, indent=2) + '\n')
    if mcap is not None:
        from skate_ros.app.mcap_record import run_sensors, write_run_mcap
        files.append(write_run_mcap(record, out / 'run.mcap', mcap, run_sensors(mcap, summary)))
    if plots:
        from skate_ros.app.plots import render, run_figure_jobs
        files += render(run_figure_jobs(record, out, band))
    return files + [out / 'summary.json']


def format_summary(s: dict) -> str:
    """Return a run's summary as text."""
    e = s['eq17']

    def num(v, fmt='.3f'):
        return 'n/a' if v is None else format(v, fmt)
    if s['target_speed_mps'] is None:
        speed_loop = ("  speed loop      the course's targets, steady-state error "
                      f'{num(s["speed_error_mps"])} m/s (mean |v - target|, 3 s after each '
                      'change)')
    else:
        speed_loop = (f'  speed loop      target {s["target_speed_mps"]:.2f} m/s, '
                      f'{s["target_yaw_rate_radps"]:+.2f} rad/s; steady-state error '
                      f'{num(s["speed_error_mps"])} m/s (mean |v - target| over the last 10 s)')
    from skate_ros.run.runner import SUSTAINED_WINDOW_S
    window = min(SUSTAINED_WINDOW_S, s['sim_time_s'])     # a shorter run: all of it
    lines = [
        f'skate run ({s["scenario"]}, seed {s["seed"]}): {s["sim_time_s"]:.2f} s simulated'
        + (', INTERRUPTED (a signal stopped it)' if s.get('interrupted') else ''),
        f'  distance        {s["distance_m"]:.3f} m along the start heading '
        f'(lateral {s["lateral_m"]:+.3f} m)',
        f'  mean speed      {s["mean_speed_mps"]:.3f} m/s   Froude {s["froude"]:.4f}   '
        f'last {window:.3g} s {num(s["sustained_speed_mps"])} m/s',
        speed_loop,
        f'  heading         {num(s["heading_change_deg"], "+.1f")} deg start to end   turn '
        f'radius {num(s["turn_radius_m"], ".2f")} m   stopped at '
        f'{num(s["stopped_at_s"], ".2f")} s (below 0.05 m/s from then on)',
        f'  pushes          F_p / N of the pushing skate {s["push_friction_use"]:.2f} '
        f'(median; the grip caps it at μ_f)',
        f'  cycles          {s["cycles"]}   air fraction {s["air_fraction"]:.3f}   '
        f'cost of transport {num(s.get("cost_of_transport"))}',
        f'  fell            {"yes, at %.2f s" % s["fell_at_s"] if s["fell"] else "no"}'
        f'   max tilt {s["max_tilt_deg"]:.1f} deg',
        f'  eq. (17)        against the CoM\'s acceleration from {e["from_s"]:.1f} s: '
        f'{e["samples"]} ticks, {e["strokes"]} strokes; r per tick / 0.1 s / stroke, '
        'stroke RMSE',
    ] + [
        f'    {label:<14}{num(e[k]["tick"]["correlation"])} / '
        f'{num(e[k]["mean_100ms"]["correlation"])} / {num(e[k]["stroke"]["correlation"])}'
        f'   {num(e[k]["stroke"]["rmse_mps2"])} m/s² (bias '
        f'{num(e[k]["stroke"]["bias_mps2"], "+.3f")})'
        for k, label in (('paper', 'paper'), ('consistent', 'consistent'),
                         ('contact', 'contact / M_t'), ('sensed', 'sensors only'),
                         ('torso', 'torso'))
    ] + [
        f'  speed of sim    {num(s["physics_steps_per_s"], ".0f")} physics steps/s, '
        f'real-time factor {num(s["real_time_factor"], ".2f")}',
    ]
    if s.get('end_error_m') is not None:
        lines.insert(5, f'  end point       {s["end_error_m"]:.2f} m from where the '
                        "course's targets put it")
    for f in s.get('files', []):
        lines.append(f'  wrote           {f}')
    return '\n'.join(lines)


# -- skate model ----------------------------------------------------------------------------
def add_model_parser(sub: argparse._SubParsersAction) -> None:
    """Register ``skate model``."""
    p = sub.add_parser('model', help="equation (17)'s terms for given inputs",
                       description="Compute the paper's A, B, C and ÿ (docs/equation17.md), the "
                                   'intermediate forces; constants default to the robot.')
    p.add_argument('--config', metavar='PATH', default=None, help='robot configuration YAML')
    for flag, unit in (('--fp', 'pushing force [N]'), ('--alpha-deg', 'α [deg]'),
                       ('--beta-deg', 'β [deg]'), ('--theta-ddot', 'θ̈ [rad/s²]')):
        p.add_argument(flag, type=float, default=None, help=unit)
    for flag, unit in (('--mass', 'M_t [kg]'), ('--mu', 'μ_f'), ('--crr', 'C_rr'),
                       ('--inertia', 'I [kg m²]'), ('--radius', 'r [m]'), ('--g', 'g [m/s²]')):
        p.add_argument(flag, type=float, default=None, help=f'override {unit}')
    p.add_argument('--json', action='store_true', help='print one JSON object')
    p.set_defaults(func=cmd_model)


def cmd_model(args: argparse.Namespace) -> int:
    """Run ``skate model``."""
    from skate_ros.eq17.model import ModelConstants, paper_terms
    from skate_ros.eq17.monitor import model_constants
    base = model_constants(load_robot(args.config))
    try:
        consts = ModelConstants(
            mass_kg=base.mass_kg if args.mass is None else args.mass,
            gravity_mps2=base.gravity_mps2 if args.g is None else args.g,
            mu_f=base.mu_f if args.mu is None else args.mu,
            c_rr=base.c_rr if args.crr is None else args.crr,
            wheel_inertia_kgm2=base.wheel_inertia_kgm2 if args.inertia is None else args.inertia,
            wheel_radius_m=base.wheel_radius_m if args.radius is None else args.radius)
    except ValueError as err:
        raise ConfigError(str(err)) from err
    inputs = {'fp': 0.0 if args.fp is None else args.fp,
              'alpha_deg': 90.0 if args.alpha_deg is None else args.alpha_deg,
              'beta_deg': 90.0 if args.beta_deg is None else args.beta_deg,
              'theta_ddot': 0.0 if args.theta_ddot is None else args.theta_ddot}
    for k, v in inputs.items():
        if not math.isfinite(v):
            raise ConfigError(f'--{k.replace("_", "-")} must be finite, got {v}')
    terms = paper_terms(consts, inputs['fp'], math.radians(inputs['alpha_deg']),
                        math.radians(inputs['beta_deg']), inputs['theta_ddot'])
    out = dict(terms.as_dict())
    out['inputs'] = inputs
    out['constants'] = {k: getattr(consts, k) for k in (
        'mass_kg', 'gravity_mps2', 'mu_f', 'c_rr', 'wheel_inertia_kgm2', 'wheel_radius_m')}
    if args.json:
        print(json.dumps(out))
    else:
        print('equation (17), as docs/equation17.md reads it: ÿ = A + B·θ̈ − C')
        for k in ('A', 'B', 'B_theta_ddot', 'C', 'y_ddot'):
            print(f'  {k:<13} {out[k]: .6g}')
        for k in ('N_s', 'F_r', 'F_fs', 'MO_t', 'N_p', 'F_fp'):
            print(f'  {k:<13} {out[k]: .6g} N')
    return 0


# -- skate figures --------------------------------------------------------------------------
def add_figures_parser(sub: argparse._SubParsersAction) -> None:
    """Register ``skate figures``."""
    p = sub.add_parser('figures', help="rebuild the paper's figures 4, 5, 7, 8 as PNG",
                       description="Rebuild the paper's Fig. 4 and 5 from the model and "
                                   'Fig. 7 and 8 (and the model-vs-simulation overlay) '
                                   'from a real 5 s paper-scenario run.')
    p.add_argument('--config', metavar='PATH', default=None, help='robot configuration YAML')
    p.add_argument('--out', metavar='DIR', required=True, help='folder for the PNGs')
    p.set_defaults(func=cmd_figures)


def cmd_figures(args: argparse.Namespace) -> int:
    """Run ``skate figures``."""
    from skate_ros.app.figures import (fig4_a_over_alpha, fig5_y_ddot_over_theta_ddot,
                                       fig7_fig8_run, overlay_model_vs_sim)
    from skate_ros.eq17.monitor import model_constants
    from skate_ros.run.runner import run_skating, RunOptions
    robot = load_robot(args.config)
    consts = model_constants(robot)
    out = prepare_out_dir(args.out)
    files = [fig4_a_over_alpha(consts, out / 'fig4_a_over_alpha.png'),
             fig5_y_ddot_over_theta_ddot(consts, out / 'fig5_y_ddot_over_theta_ddot.png')]
    _, record = run_skating(RunOptions(duration_s=5.0, scenario='paper', stop_on_fall=False),
                            robot)
    files += [fig7_fig8_run(record, out / 'fig7_fig8_run.png'),
              overlay_model_vs_sim(record, out / 'eq17_overlay.png')]
    for f in files:
        print(f)
    return 0
