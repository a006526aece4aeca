"""The ``skate tune`` subcommand (see skate_ros.app.cli): its parser and what it runs."""

import argparse
import json
import os
from pathlib import Path
import sys
import time
from typing import Any, Dict, Optional

from skate_ros.robot.resources import default_config_path

#: Settings' defaults where the command line does not give them (a new study).
DEFAULTS = {'generations': 10, 'seeds': 3, 'duration_s': 20.0, 'seed': 0, 'sigma': 0.1,
            'fall_penalty': 1.0, 'cot_weight': 0.0}


def add_tune_parser(sub: argparse._SubParsersAction) -> None:
    """Register ``skate tune``."""
    p = sub.add_parser(
        'tune', help='search the gait and balance parameters for speed (CMA-ES)',
        description='Search the gait and balance parameters of a configuration for '
                    'sustained speed with CMA-ES, each within its declared range; write '
                    'every run to DIR/evaluations.csv as it finishes, the best '
                    'configuration to DIR/best.yaml (skate run --config takes it) and '
                    'DIR/convergence.png. See docs/tune.md.')
    p.add_argument('--config', metavar='PATH', default=None,
                   help="configuration to start from (default: the package's "
                        'config/skater.yaml)')
    p.add_argument('--param', metavar='NAME[=LOW:HIGH]', action='extend', nargs='+',
                   default=None,
                   help='a parameter to search, e.g. gait.push_width_m, optionally over a '
                        'window of its range (gait.push_width_m=0.02:0.1); repeatable '
                        '(default: the D, stroke, splay, CoM and balance gains, '
                        'docs/tune.md)')
    p.add_argument('--generations', type=int, default=None, metavar='N',
                   help=f'CMA-ES generations after the start (default {DEFAULTS["generations"]})')
    p.add_argument('--population', type=int, default=None, metavar='P',
                   help="candidates per generation (default CMA-ES's, 4 + 3 ln n)")
    p.add_argument('--seeds', type=int, default=None, metavar='K',
                   help=f'runs per candidate, seeds 1..K (default {DEFAULTS["seeds"]})')
    p.add_argument('--duration', type=float, default=None, metavar='S', dest='duration_s',
                   help=f'simulated seconds per run (default {DEFAULTS["duration_s"]:g})')
    p.add_argument('--workers', type=int, default=None, metavar='W',
                   help='local worker processes (default: the CPU count)')
    p.add_argument('--out', metavar='DIR', required=True, help='the study folder')
    p.add_argument('--seed', type=int, default=None,
                   help='seed of the CMA-ES search (default 0): the same seed, the same study')
    p.add_argument('--sigma', type=float, default=None,
                   help='initial step, share of each window (default 0.1)')
    p.add_argument('--fall-penalty', type=float, default=None, metavar='MPS',
                   help='taken off the score of a run that fell at the start, half of it for '
                        'a fall at the end [m/s] (default 1)')
    p.add_argument('--cot-weight', type=float, default=None, metavar='W',
                   help='taken off per unit of cost of transport [m/s] (default 0)')
    p.add_argument('--ray-address', metavar='ADDR', default=None,
                   help="evaluate on this Ray cluster ('auto', HOST:PORT, or 'local' for "
                        "one on this machine); needs the 'cluster' extra")
    p.add_argument('--resume', action='store_true',
                   help='continue the study in DIR (its settings; --generations may grow)')
    p.add_argument('--randomize', metavar='BAND', default=None,
                   help="each seed draws its run's world from the configuration's "
                        'randomize: band BAND (nominal, wide): tune across worlds')
    p.add_argument('--quantile', type=float, default=None, metavar='Q',
                   help="a candidate's objective: the Q quantile of its runs' scores "
                        '(0: the worst; default: their mean)')
    p.add_argument('--json', action='store_true', help='print the result as one JSON object')
    p.set_defaults(func=cmd_tune)


class _ProgressBar:
    """A plain-text progress bar on stderr: generation, runs done, best so far, time left."""

    def __init__(self, generations: int) -> None:
        self.generations = generations
        self.start = time.perf_counter()
        self.first: Optional[int] = None

    def __call__(self, done: int, total: int, generation: int, best: Optional[float]) -> None:
        if self.first is None:
            self.first = done - 1
        width = 30
        filled = int(round(width * done / max(total, 1)))
        ran = done - self.first
        left = ''
        if ran > 0 and done < total:
            rate = (time.perf_counter() - self.start) / ran
            left = f'  {rate * (total - done) / 60:.1f} min left'
        best_text = f'  best {best:.3f} m/s' if best is not None else ''
        text = (f'tuning g{generation}/{self.generations} '
                f'[{"#" * filled}{"." * (width - filled)}] {done}/{total} runs{best_text}{left}')
        sys.stderr.write('\r' + text.ljust(96))
        if done >= total:
            sys.stderr.write('\n')
        sys.stderr.flush()


def _settings(args: argparse.Namespace):
    from skate_ros.tune.space import DEFAULT_WINDOWS, known_parameters
    from skate_ros.tune.study import (default_population, resume_settings, STUDY_JSON,
                                      StudySettings)
    given: Dict[str, Any] = {
        'config': str(Path(args.config).resolve()) if args.config else None,
        'params': tuple(args.param) if args.param else None,
        'generations': args.generations, 'population': args.population,
        'seeds': args.seeds, 'duration_s': args.duration_s, 'seed': args.seed,
        'sigma': args.sigma, 'fall_penalty': args.fall_penalty,
        'cot_weight': args.cot_weight, 'randomize': args.randomize,
        'quantile': args.quantile}
    if args.resume and (Path(args.out) / STUDY_JSON).exists():
        return resume_settings(Path(args.out), given)
    values = {k: (DEFAULTS.get(k) if v is None else v) for k, v in given.items()}
    values['config'] = values['config'] or str(default_config_path())
    values['params'] = values['params'] or ()
    if values['population'] is None:
        values['population'] = default_population(
            len(values['params'] or [n for n in DEFAULT_WINDOWS if n in known_parameters()]))
    return StudySettings(**values)


def cmd_tune(args: argparse.Namespace) -> int:
    """Run ``skate tune``."""
    from skate_ros.tune.study import run_study
    settings = _settings(args)
    workers = args.workers if args.workers is not None else (os.cpu_count() or 1)
    progress = _ProgressBar(settings.generations) if sys.stderr.isatty() else None
    try:
        result = run_study(settings, Path(args.out), workers, args.ray_address, args.resume,
                           progress)
    except KeyboardInterrupt:
        print(f'\nskate tune: interrupted; every finished run is in {args.out}; continue '
              f'with: skate tune --out {args.out} --resume', file=sys.stderr)
        return 130
    if args.json:
        print(json.dumps(result))
    else:
        print(format_result(result))
    return 0


def format_result(r: Dict[str, Any]) -> str:
    """Return a study's result as text."""
    per_run = r['wall_s_per_run']
    lines = [f'skate tune: {r["candidates"]} candidates, {r["runs"]} runs ({r["runs_evaluated"]} '
             f'run now, {r["runs_reused"]} from the record), '
             f'{"n/a" if per_run is None else format(per_run, ".2f")} s per run, '
             f'{r["wall_s"] / 60:.1f} min']
    for label in ('start', 'best'):
        c = r[label]
        seeds = len(c['errors']) if c['errors'] else None
        lines.append(f'  {label:<6}  objective {c["objective"]:.4f} m/s (generation '
                     f'{c["generation"]}, candidate {c["candidate"]}): sustained '
                     f'{c["sustained_speed_mps"]:.3f} m/s, {c["falls"]} falls'
                     + (f', refused in {seeds} runs: {c["errors"][0]}' if seeds else ''))
    for name, value in r['best']['values'].items():
        lines.append(f'    {name:<34} {r["start"]["values"][name]:<10g} -> {value:g}')
    if r['stopped']:
        lines.append(f'  CMA-ES stopped early: {r["stopped"]}')
    lines += [f'  wrote   {f}' for f in r['files']]
    return '\n'.join(lines)
