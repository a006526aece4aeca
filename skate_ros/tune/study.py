"""
A ``skate tune`` study: CMA-ES over the search space, its record on disk and its result.

The search maximises the objective of a candidate: over the seeds 1..K, the mean (or,
with ``quantile``, that quantile: 0 the worst) of each run's score (:func:`run_score`):
its ``sustained_speed_mps`` (the torso's mean speed over its last 5 s, or the whole run if
shorter), less a fall penalty if it fell (the whole ``fall_penalty`` [m/s] for a fall at
the start, half of it for one at the end, so that the search can tell a gait that lasts
longer from one that falls at once), less ``cot_weight`` times its ``cost_of_transport``
(where the run's summary has it). A configuration the gait refuses scores as a fall at
the start. With ``randomize`` (a band of the configuration's ``randomize:`` section) each
seed draws its run's world, so the search asks for a gait that holds across worlds, not
one fitted to the nominal one. CMA-ES (the ``cma`` package) runs in the normalised
coordinates of :class:`~skate_ros.tune.space.SearchSpace`, bounded to [0, 1], from the
configuration's own values, with its own seeded random numbers (``seed``): the same
settings give the same study. Generation 0 is the starting configuration itself.

Files in the study's folder: ``study.json`` (the settings), ``evaluations.csv`` (one row
per run, written as it finishes), ``best.yaml`` (the best configuration so far, a full
config that ``skate run --config`` takes), ``convergence.png`` and ``result.json``. A
study resumes by replaying the search: the candidates CMA-ES asks for again are the same,
so each run found in ``evaluations.csv`` is taken from there instead of being run again.
"""

import copy
import csv
from dataclasses import asdict, dataclass, fields, replace
import hashlib
import json
import math
from pathlib import Path
import sys
import time
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from skate_ros.robot.config import ConfigError
from skate_ros.run.arguments import check_seed, prepare_out_dir
from skate_ros.tune.evaluate import METRIC_KEYS, portable_urdf, RunTask
from skate_ros.tune.space import build_space, SearchSpace
import yaml

STUDY_JSON = 'study.json'
EVALUATIONS_CSV = 'evaluations.csv'
BEST_YAML = 'best.yaml'
CONVERGENCE_PNG = 'convergence.png'
RESULT_JSON = 'result.json'
#: A cost of transport above this counts as this (a run that barely moves divides by ~0).
COT_CAP = 10.0

#: The command-line flag of each setting (errors name the flag).
FLAGS = {'params': '--param', 'duration_s': '--duration'}

Progress = Callable[[int, int, int, Optional[float]], None]


@dataclass(frozen=True)
class StudySettings:
    """What defines a study; every field but ``generations`` must match to resume it."""

    config: str                  # the configuration the search starts from (path)
    params: Tuple[str, ...]      # the --param values; () for the default search
    generations: int             # CMA-ES generations after the start (generation 0)
    population: int              # candidates per generation
    seeds: int                   # runs per candidate, seeds 1..seeds
    duration_s: float            # simulated time of each run [s]
    seed: int = 0                # CMA-ES's random numbers
    sigma: float = 0.1           # initial step, share of each parameter's window
    fall_penalty: float = 1.0    # [m/s] taken off a run that fell
    cot_weight: float = 0.0      # [m/s] per unit of cost of transport
    randomize: Optional[str] = None   # a randomize: band: each seed draws its run's world
    quantile: Optional[float] = None  # the objective: this quantile of the runs (None: mean)

    def check(self) -> None:
        """Raise :class:`ConfigError` naming the first setting out of range."""
        for flag, value, low in (('--generations', self.generations, 1),
                                 ('--population', self.population, 2),
                                 ('--seeds', self.seeds, 1)):
            if value < low:
                what = 'at least 2 (CMA-ES)' if low == 2 else '> 0'
                raise ConfigError(f'{flag} must be {what}, got {value}: a zero budget')
        if not (math.isfinite(self.duration_s) and self.duration_s > 0):
            raise ConfigError(f'--duration must be > 0 s, got {self.duration_s:g}: a zero '
                              'budget')
        if not (math.isfinite(self.sigma) and 0 < self.sigma <= 1):
            raise ConfigError(f'--sigma must be in (0, 1], got {self.sigma:g}')
        for flag, value in (('--fall-penalty', self.fall_penalty),
                            ('--cot-weight', self.cot_weight)):
            if not (math.isfinite(value) and value >= 0):
                raise ConfigError(f'{flag} must be >= 0, got {value:g}')
        q = self.quantile
        if q is not None and not (math.isfinite(q) and 0.0 <= q <= 1.0):
            raise ConfigError(f'--quantile must be in [0, 1], got {q:g}')
        check_seed(self.seed)


def default_population(dimensions: int) -> int:
    """Return CMA-ES's default population for ``dimensions`` parameters, 4 + ⌊3 ln n⌋."""
    return 4 + int(3 * math.log(max(dimensions, 1)))


def resume_settings(out: Path, given: Mapping[str, Any]) -> StudySettings:
    """
    Return the settings of the study in ``out``, with ``generations`` as ``given``.

    :param given: settings from the command line; ``None`` where not given. Any other
        setting given must equal the study's.
    :raises ConfigError: when ``out`` holds no study, or a given setting differs.
    """
    path = Path(out) / STUDY_JSON
    try:
        stored = json.loads(path.read_text())['settings']
        stored['params'] = tuple(stored['params'])
        settings = StudySettings(**stored)
    except (OSError, ValueError, KeyError, TypeError) as err:
        raise ConfigError(f'{path}: no study to resume ({err})') from None
    changes = {}
    for f in fields(StudySettings):
        value = given.get(f.name)
        if value is None:
            continue
        if f.name == 'params':
            value = tuple(value)
        if f.name == 'config':
            same = Path(value).resolve() == Path(settings.config).resolve()
        else:
            same = value == getattr(settings, f.name)
        if f.name == 'generations':
            changes['generations'] = value
        elif not same:
            flag = FLAGS.get(f.name, '--' + f.name.replace('_', '-'))
            raise ConfigError(f'{flag}: the study in {out} has {getattr(settings, f.name)!r}, '
                              f'not {value!r} (a resumed study keeps its settings)')
    return replace(settings, **changes)


def run_score(metrics: Mapping[str, Any], duration_s: float, fall_penalty: float,
              cot_weight: float) -> float:
    """
    Return one run's score [m/s]: sustained speed, less the fall penalty and the CoT term.

    A run of ``duration_s`` [s] that fell at t loses ``fall_penalty · (1 − t / (2 ·
    duration_s))``: all of it at the start, half at the end.

    :raises ConfigError: when ``cot_weight`` > 0 and the run's summary has no
        ``cost_of_transport``.
    """
    if metrics.get('error'):
        return -fall_penalty
    score = float(metrics['sustained_speed_mps'])
    if metrics['fell']:
        fell_at = metrics.get('fell_at_s')
        lasted = min(max(float(fell_at) / duration_s, 0.0), 1.0) if fell_at is not None else 0.0
        score -= fall_penalty * (1.0 - 0.5 * lasted)
    if cot_weight > 0:
        cot = metrics.get('cost_of_transport')
        if cot is None:
            raise ConfigError('--cot-weight: the run summary has no cost_of_transport')
        cot = float(cot)
        score -= cot_weight * (COT_CAP if not math.isfinite(cot) else min(cot, COT_CAP))
    return score


def _cell(value: Any) -> str:
    if value is None:
        return ''
    if isinstance(value, bool):
        return '1' if value else '0'
    if isinstance(value, float):
        return repr(value)
    return str(value)


def _parse_row(row: Mapping[str, str], names: Sequence[str]) -> Dict[str, Any]:
    out: Dict[str, Any] = {k: int(row[k]) for k in ('generation', 'candidate', 'seed')}
    for name in names:
        out[name] = float(row[name])
    for key in METRIC_KEYS:
        text = row[key]
        if key == 'error':
            out[key] = text or None
        elif key == 'fell':
            out[key] = text == '1'
        else:
            out[key] = float(text) if text != '' else None
    out['objective'] = float(row['objective'])
    return out


def _sha256(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


@dataclass
class Candidate:
    """One candidate of a generation: its values [SI], its runs' rows, its objective."""

    generation: int
    index: int
    values: Dict[str, float]
    rows: List[Dict[str, Any]]
    objective: float


class Study:
    """A CMA-ES study of the gait and balance parameters, kept in the folder ``out``."""

    def __init__(self, settings: StudySettings, out: Path, resume: bool = False,
                 log: Callable[[str], None] = lambda text: print(text, file=sys.stderr)
                 ) -> None:
        """
        Check ``settings``, build the search space and prepare ``out``.

        :raises ConfigError: for a bad setting or parameter, a starting configuration that
            does not load or that the gait refuses, a folder that already holds a study
            (without ``resume``), or a study to resume whose settings or configuration
            differ.
        """
        from skate_ros.gait.skating import DShapeGait
        from skate_ros.robot.description import load_robot
        settings.check()
        self.settings = settings
        self.out = Path(out)
        self.log = log
        robot = load_robot(settings.config)
        DShapeGait(robot)  # the start must be a gait: its parameters and its D's reach
        if settings.randomize is not None:
            from skate_ros.sim.randomize import draw
            draw(robot, settings.randomize, 1)  # refuse a band the configuration lacks
        self.base = copy.deepcopy(robot.config.raw)
        self.base['robot']['urdf'] = portable_urdf(robot)
        self.space: SearchSpace = build_space(settings.params, self.base)
        self.run_seeds = list(range(1, settings.seeds + 1))
        self.columns = (['generation', 'candidate', 'seed'] + self.space.names
                        + list(METRIC_KEYS) + ['objective'])
        self.done: Dict[Tuple[int, int, int], Dict[str, Any]] = {}
        self.candidates: List[Candidate] = []
        self.reused = 0
        self.evaluated = 0
        self.stop_reason: Optional[str] = None
        self._prepare(resume, _sha256(Path(settings.config)))

    # -- the folder -----------------------------------------------------------------------
    def _prepare(self, resume: bool, config_sha: str) -> None:
        csv_path = self.out / EVALUATIONS_CSV
        study_path = self.out / STUDY_JSON
        if resume and study_path.exists():
            stored = json.loads(study_path.read_text())
            if stored.get('config_sha256') != config_sha:
                raise ConfigError(f'--config {self.settings.config}: the file changed since '
                                  f'the study in {self.out} began; it cannot be resumed')
            self._read_evaluations(csv_path)
        elif csv_path.exists() or study_path.exists():
            raise ConfigError(
                f'--out {self.out}: it holds a study already; continue it with --resume, '
                'or choose another folder' if not resume else
                f'--resume: {self.out} has {EVALUATIONS_CSV} but no {STUDY_JSON}')
        prepare_out_dir(self.out)
        study = {'settings': asdict(self.settings), 'config_sha256': config_sha,
                 'space': self.space.describe(), 'run_seeds': self.run_seeds}
        study['settings']['params'] = list(self.settings.params)
        study_path.write_text(json.dumps(study, indent=2) + '\n')
        with open(csv_path, 'w', newline='') as f:
            writer = csv.DictWriter(f, self.columns)
            writer.writeheader()
            for row in self.done.values():
                writer.writerow({k: _cell(row[k]) for k in self.columns})
        self._csv = open(csv_path, 'a', newline='')
        self._writer = csv.DictWriter(self._csv, self.columns)

    def _read_evaluations(self, path: Path) -> None:
        """Read the finished runs of ``path``; a row cut short by a stop is dropped."""
        try:
            with open(path, newline='') as f:
                reader = csv.DictReader(f)
                if reader.fieldnames != self.columns:
                    raise ConfigError(f'{path}: its columns are not those of this study')
                for row in reader:
                    try:
                        parsed = _parse_row(row, self.space.names)
                    except (TypeError, ValueError, KeyError):
                        self.log(f'skate tune: {path}: dropped an incomplete row')
                        continue
                    self.done[(parsed['generation'], parsed['candidate'],
                               parsed['seed'])] = parsed
        except OSError:
            pass

    def close(self) -> None:
        """Close ``evaluations.csv``."""
        if not self._csv.closed:
            self._csv.close()

    # -- the search -----------------------------------------------------------------------
    def run(self, pool, progress: Optional[Progress] = None) -> Dict[str, Any]:
        """
        Run (or resume) the study on ``pool`` and return its result (``result.json``).

        :param pool: a :class:`~skate_ros.tune.evaluate.LocalPool` or ``RayPool``.
        :param progress: called after each run with (runs done, runs in the study,
            generation, best objective so far [m/s] or None).
        """
        import cma
        s = self.settings
        rng = np.random.default_rng(s.seed)
        x0 = self.space.start(self.base)
        es = cma.CMAEvolutionStrategy(x0, s.sigma, {
            'bounds': [0.0, 1.0], 'popsize': s.population, 'seed': np.nan,
            'randn': lambda *shape: rng.standard_normal(shape), 'verbose': -9,
            'tolfun': 0.0, 'tolfunhist': 0.0, 'tolflatfitness': 10 ** 9,
            # cma 4.6 fails ('not yet initialized') capping the step of a 1-D search at
            # its default third of the bounds; the whole window is a cap it never meets.
            'maxstd_boundrange': 1.0 if len(x0) == 1 else 1.0 / 3.0})
        self._total = (1 + s.generations * s.population) * s.seeds
        self._progress = progress
        self._generation(0, [self.space.values(x0)], pool)
        for g in range(1, s.generations + 1):
            points = es.ask()
            objectives = self._generation(g, [self.space.values(x) for x in points], pool)
            es.tell(points, [-o for o in objectives])
            stop = es.stop()
            if stop and g < s.generations:
                self.stop_reason = ', '.join(f'{k}={v}' for k, v in stop.items())
                self.log(f'skate tune: CMA-ES stopped after generation {g} ({self.stop_reason})')
                break
        return self._finish()

    def _generation(self, g: int, points: List[Dict[str, float]], pool) -> List[float]:
        """Evaluate the candidates ``points`` of generation ``g``; return their objectives."""
        s = self.settings
        scores: Dict[Tuple[int, int], Tuple[float, Dict[str, Any]]] = {}
        tasks = []
        for c, values in enumerate(points):
            config = self.space.apply(self.base, values)
            for seed in self.run_seeds:
                row = self.done.get((g, c, seed))
                if row is not None:
                    if any(row[n] != v for n, v in values.items()):
                        raise ConfigError(
                            f'{self.out / EVALUATIONS_CSV}: generation {g} candidate {c} '
                            'has other parameter values than this study asks for; it was '
                            'not written by this study')
                    self.reused += 1
                    scores[(c, seed)] = (row['objective'], row)
                    self._tick(g)
                    continue
                tasks.append(RunTask(g, c, seed, s.duration_s, config, s.randomize))
        for task, metrics in pool.run(tasks):
            score = run_score(metrics, s.duration_s, s.fall_penalty, s.cot_weight)
            row = {'generation': g, 'candidate': task.candidate, 'seed': task.seed,
                   **points[task.candidate], **metrics, 'objective': score}
            self._writer.writerow({k: _cell(row[k]) for k in self.columns})
            self._csv.flush()
            self.done[task.key] = row
            self.evaluated += 1
            scores[(task.candidate, task.seed)] = (score, row)
            self._tick(g)
        objectives = []
        for c, values in enumerate(points):
            runs = [scores[(c, seed)] for seed in self.run_seeds]
            scored = [r[0] for r in runs]
            objective = float(np.mean(scored) if s.quantile is None
                              else np.quantile(scored, s.quantile))
            objectives.append(objective)
            self.candidates.append(Candidate(g, c, values, [r[1] for r in runs], objective))
        best = self.best()
        self.log(f'skate tune: generation {g}/{s.generations}: best {max(objectives):.4f}, '
                 f'median {float(np.median(objectives)):.4f} m/s; best so far '
                 f'{best.objective:.4f} (generation {best.generation}, candidate '
                 f'{best.index})')
        self._write_best()
        self._plot()
        return objectives

    def _tick(self, g: int) -> None:
        if self._progress:
            done = self.reused + self.evaluated
            best = self.best().objective if self.candidates else None
            self._progress(done, self._total, g, best)

    # -- results --------------------------------------------------------------------------
    def best(self) -> Candidate:
        """Return the best candidate so far (the earliest of equals)."""
        return max(self.candidates, key=lambda c: (c.objective, -c.generation, -c.index))

    def objectives(self) -> Dict[int, List[float]]:
        """Return generation -> its candidates' objectives [m/s]."""
        out: Dict[int, List[float]] = {}
        for c in self.candidates:
            out.setdefault(c.generation, []).append(c.objective)
        return out

    def _write_best(self) -> Path:
        best, start = self.best(), self.candidates[0]
        s = self.settings
        lines = [
            f'# skate tune: the best of {len(self.candidates)} candidates of the study in '
            f'{self.out}',
            f'# (generation {best.generation}, candidate {best.index}): objective '
            f'{best.objective:.4f} m/s over seeds 1-{s.seeds}, {s.duration_s:g} s runs; '
            f'the start had {start.objective:.4f}.',
            f'# Started from {s.config}. Searched (window):']
        for d in self.space.dims:
            lines.append(f'#   {d.name} [{d.low:g}, {d.high:g}]: '
                         f'{start.values[d.name]:g} -> {best.values[d.name]:g}')
        config = self.space.apply(self.base, best.values)
        path = self.out / BEST_YAML
        tmp = path.with_suffix('.yaml.tmp')
        tmp.write_text('\n'.join(lines) + '\n' + yaml.safe_dump(config, sort_keys=False))
        tmp.replace(path)
        return path

    def _plot(self) -> Path:
        from skate_ros.tune.plot import plot_convergence
        s = self.settings
        return plot_convergence(
            self.objectives(), self.out / CONVERGENCE_PNG,
            f'skate tune: {len(self.space.dims)} parameter(s), population {s.population}, '
            f'{s.seeds} seeds x {s.duration_s:g} s')

    def _finish(self) -> Dict[str, Any]:
        best, start = self.best(), self.candidates[0]
        walls = [r['wall_s'] for r in self.done.values()
                 if not r['error'] and r['wall_s'] is not None]

        def runs(c: Candidate) -> Dict[str, Any]:
            return {'objective': c.objective, 'generation': c.generation,
                    'candidate': c.index, 'values': c.values,
                    'sustained_speed_mps': float(np.mean([r['sustained_speed_mps']
                                                          for r in c.rows])),
                    'falls': int(sum(bool(r['fell']) for r in c.rows)),
                    'errors': [r['error'] for r in c.rows if r['error']]}
        result = {
            'best': runs(best), 'start': runs(start),
            'candidates': len(self.candidates), 'runs': len(self.done),
            'runs_evaluated': self.evaluated, 'runs_reused': self.reused,
            'wall_s_per_run': float(np.mean(walls)) if walls else None,
            'stopped': self.stop_reason,
            'files': [str(self.out / n) for n in (EVALUATIONS_CSV, BEST_YAML,
                                                  CONVERGENCE_PNG, STUDY_JSON, RESULT_JSON)],
        }
        (self.out / RESULT_JSON).write_text(json.dumps(result, indent=2) + '\n')
        return result


def run_study(settings: StudySettings, out: Path, workers: int = 1,
              ray_address: Optional[str] = None, resume: bool = False,
              progress: Optional[Progress] = None) -> Dict[str, Any]:
    """
    Run (or resume, ``resume``) a study in ``out`` and return its result.

    :param workers: local worker processes (1: this process); ignored with ``ray_address``.
    :param ray_address: evaluate on this Ray cluster (``auto``, ``HOST:PORT``, ``local``).
    :raises ConfigError: for a bad setting, parameter or folder (see :class:`Study`).
    """
    from skate_ros.tune.evaluate import import_ray, make_pool
    if workers < 1:
        raise ConfigError(f'--workers must be >= 1, got {workers}')
    if ray_address:
        import_ray()
    study = Study(settings, out, resume)
    start = time.perf_counter()
    pool = make_pool(workers, ray_address)
    try:
        result = study.run(pool, progress)
    finally:
        pool.close()
        study.close()
    result['wall_s'] = time.perf_counter() - start
    return result
