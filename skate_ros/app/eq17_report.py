"""
``skate eq17``: the figures of docs/equation17.md, written by a run, never typed by hand.

One seeded run at the default target (``skate run``'s), its ``eq17`` summary
(skate_ros.eq17.compare) made into Markdown tables: each model against the centre of mass's
acceleration per tick, over 0.1 s means and per stroke; the models against the
sensors-only estimate; the stroke table; and the consistent model's assumptions measured.
``--update PAGE`` rewrites the block between :data:`BEGIN` and :data:`END` of a page
(docs/equation17.md), so the page's numbers are the command's; ``--out DIR`` also draws the
run's eq17_overlay.png there. ``test/test_eq17_com.py`` runs the command the block names
and checks that the page's numbers equal its own, within rounding.
"""

import argparse
from pathlib import Path
import re
from typing import List, Optional

BEGIN = '<!-- eq17-figures:begin -->'
END = '<!-- eq17-figures:end -->'

#: The models of the tables, their names for a reader, and what they read.
ROWS = (
    ('paper', "the paper's ÿ, eq. (17)", 'F_p, α, β, θ̈ (sensors); travel (truth)'),
    ('consistent', 'the consistent model', 'F_t, N_s (sensors); travel (truth)'),
    ('contact', 'Σ contact forces / M_t (Newton)', 'F/T forces (sensor noise, true frame); '
     'travel (truth)'),
    ('sensed', 'sensors only', 'F/T forces turned by the IMU attitude and encoders; the '
     "attitude's heading"),
    ('torso', "the torso's ÿ", 'truth'),
)
ASSUMPTIONS = (
    ('push_folded', "the push's part along travel taken as F_p·cos(β − α) with the folded "
     'angles (the old model), not the signed F_t'),
    ('whole_weight', 'rolling resistance on the whole weight, C_rr·M_t·g, not on the '
     "stationary skate's load"),
    ('wheels_inertia', "the stationary skate's wheels' inertia, n·I/r² added to M_t"),
    ('stationary_skate', "the stationary skate's force along travel beyond −C_rr·N_s (the "
     'model: none; which skate pushes)'),
    ('other_skate', 'the returning skate touching the floor in steps 3 and 6 (the model: '
     'none)'),
    ('newton', 'the contact forces over M_t less the CoM ÿ (the force readings)'),
)


def command_line(duration_s: float, seed: int) -> str:
    """Return the command that writes the block for a run of ``duration_s`` [s], ``seed``."""
    return (f'skate eq17 --duration {duration_s:g} --seed {seed} '
            '--update docs/equation17.md --out docs')


def _num(value: Optional[float], fmt: str = '.3f') -> str:
    return '-' if value is None else format(value, fmt)


def _agreement_cells(a: dict) -> List[str]:
    return [_num(a['rmse_mps2']), _num(a['bias_mps2'], '+.3f'), _num(a['correlation'], '+.3f')]


#: Issue 23's goals on the default run: (what, model, way, key, 'min' or 'max', goal).
GOALS = (
    ('the consistent model against the CoM, r per tick', 'consistent', 'tick', 'correlation',
     'min', 0.6),
    ('the consistent model against the CoM, r over 0.1 s means', 'consistent', 'mean_100ms',
     'correlation', 'min', 0.85),
    ("the consistent model's per-stroke means, RMSE [m/s²]", 'consistent', 'stroke',
     'rmse_mps2', 'max', 0.05),
    ('the sensors-only estimate against the CoM, r over 0.1 s means', 'sensed', 'mean_100ms',
     'correlation', 'min', 0.9),
    ('Σ contact forces / M_t against the CoM, r per tick (realistic F/T noise)', 'contact',
     'tick', 'correlation', 'min', 0.98),
)


def _goal_rows(eq17: dict) -> List[str]:
    rows = ['| goal | measured | wanted | met |', '|---|---|---|---|']
    for what, model, way, key, kind, goal in GOALS:
        value = eq17[model][way][key]
        met = value is not None and (value >= goal if kind == 'min' else value <= goal)
        wanted = f'≥ {goal:g}' if kind == 'min' else f'≤ {goal:g}'
        rows.append(f'| {what} | {_num(value)} | {wanted} | {"yes" if met else "**no**"} |')
    return rows


def markdown(eq17: dict, duration_s: float, seed: int) -> str:
    """
    Return the block of docs/equation17.md for a run's ``eq17`` summary (its lines).

    :param eq17: ``skate run --json``'s ``eq17`` (skate_ros.eq17.compare.compare).
    :param duration_s: the run's duration [s]; ``seed``: its seed (named in the block).
    """
    cmd = command_line(duration_s, seed)
    lines = [BEGIN, f'<!-- written by `{cmd}`: run it again, do not edit -->', '',
             f'Written by `{cmd}`: a {duration_s:g} s run at the default target, seed {seed}, '
             f"realistic sensors; compared from {eq17['from_s']:.1f} s on, "
             f"{eq17['samples']} ticks (200 Hz) and {eq17['strokes']} strokes. "
             "RMSE and bias (model − measured) in m/s², r is Pearson's.", '',
             "**Against the centre of mass's acceleration along travel (ground truth)**", '',
             '| ÿ | reads | per tick RMSE | bias | r | 0.1 s means RMSE | bias | r | '
             'per stroke RMSE | bias | r |',
             '|---|---|---|---|---|---|---|---|---|---|---|']
    for key, name, reads in ROWS:
        e = eq17[key]
        cells = [name, reads] + [c for way in ('tick', 'mean_100ms', 'stroke')
                                 for c in _agreement_cells(e[way])]
        lines.append('| ' + ' | '.join(cells) + ' |')
    lines += ['', '**Goals** (issue 23)', ''] + _goal_rows(eq17)
    lines += ['', '**Against the sensors-only estimate** (what the robot itself could check)',
              '', '| ÿ | per tick RMSE | bias | r | 0.1 s means RMSE | bias | r | '
              'per stroke RMSE | bias | r |', '|---|---|---|---|---|---|---|---|---|---|']
    for key, name, _ in ROWS:
        if key in eq17['against_sensed']:
            e = eq17['against_sensed'][key]
            cells = [name] + [c for way in ('tick', 'mean_100ms', 'stroke')
                              for c in _agreement_cells(e[way])]
            lines.append('| ' + ' | '.join(cells) + ' |')
    lines += ['', "**The consistent model's assumptions, measured** (each one's mean over the "
              'strokes, m/s²; the first three are what the model would change by, the last '
              'three what it leaves out)', '', '| assumption | size [m/s²] |', '|---|---|']
    for key, text in ASSUMPTIONS:
        lines.append(f'| {text} | {_num(eq17["assumptions"][key], "+.4f")} |')
    lines += ['', '**Per stroke**: the mean ÿ over each stroke [m/s²]', '',
              '| start [s] | skate | CoM (measured) | consistent | paper | contact / M_t | '
              'sensors only | torso |', '|---|---|---|---|---|---|---|---|']
    for row in eq17['stroke_table']:
        lines.append(f"| {row['start_s']:.3f} | {row['side']} | {row['measured']:+.3f} | "
                     f"{row['consistent']:+.3f} | {row['paper']:+.2f} | {row['contact']:+.3f} | "
                     f"{row['sensed']:+.3f} | {row['torso']:+.3f} |")
    lines.append(END)
    return '\n'.join(lines) + '\n'


def block(page: str) -> str:
    """Return the block of ``page`` from :data:`BEGIN` to :data:`END` and its newline."""
    try:
        start = page.index(BEGIN)
        end = page.index(END, start) + len(END)
    except ValueError:
        raise ValueError(f'the page has no {BEGIN} ... {END} block') from None
    return page[start:end] + '\n'


def block_command(page: str) -> tuple:
    """Return (duration [s], seed) of the command the page's block names."""
    m = re.search(r'skate eq17 --duration (\S+) --seed (\d+)', block(page))
    if m is None:
        raise ValueError('the block names no `skate eq17 --duration D --seed S` command')
    return float(m.group(1)), int(m.group(2))


def numbers(text: str) -> List[str]:
    """Return every number in ``text`` as written (sign, digits, decimals)."""
    return re.findall(r'[-+−]?\d+(?:\.\d+)?', text)


def run_eq17(duration_s: float, seed: int, out: Optional[Path] = None) -> dict:
    """Run the default scenario for ``duration_s`` [s] with ``seed``; return its ``eq17``."""
    from skate_ros.run.runner import run_skating, RunOptions
    summary, record = run_skating(RunOptions(duration_s=duration_s, seed=seed))
    if out is not None:
        from skate_ros.app.figures import overlay_model_vs_sim
        out.mkdir(parents=True, exist_ok=True)
        overlay_model_vs_sim(record, out / 'eq17_overlay.png')
    return summary['eq17']


def add_eq17_parser(sub: argparse._SubParsersAction) -> None:
    """Register ``skate eq17`` (see skate_ros.app.cli)."""
    p = sub.add_parser('eq17', help="docs/equation17.md's figures from a run",
                       description="Run the default scenario and print equation (17)'s "
                                   "comparison with the centre of mass's acceleration as "
                                   'Markdown tables (the block of docs/equation17.md).')
    p.add_argument('--duration', type=float, default=20.0, metavar='S',
                   help='simulated seconds (default 20)')
    p.add_argument('--seed', type=int, default=0, help="the run's seed (default 0)")
    p.add_argument('--update', metavar='PAGE', default=None,
                   help=f'rewrite the block between {BEGIN} and {END} in this page')
    p.add_argument('--out', metavar='DIR', default=None,
                   help="also draw the run's eq17_overlay.png in this folder")
    p.set_defaults(func=_cmd_eq17)


def _cmd_eq17(args: argparse.Namespace) -> int:
    from skate_ros.robot.config import ConfigError
    from skate_ros.run.arguments import check_duration, check_seed, prepare_out_dir
    check_duration(args.duration)
    check_seed(args.seed)
    if args.update:     # the page and its block, before the run
        path = Path(args.update)
        try:
            block(path.read_text(encoding='utf-8'))
        except (OSError, UnicodeDecodeError, ValueError) as err:
            raise ConfigError(f'--update {path}: {getattr(err, "strerror", None) or err}'
                              ) from None
    out = prepare_out_dir(args.out) if args.out else None
    text = markdown(run_eq17(args.duration, args.seed, out), args.duration, args.seed)
    if args.update:
        page = path.read_text(encoding='utf-8')
        path.write_text(page.replace(block(page), text, 1), encoding='utf-8')
    else:
        print(text, end='')
    return 0
