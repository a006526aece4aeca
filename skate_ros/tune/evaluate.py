"""
One evaluation of ``skate tune``: a seeded skating run of a changed configuration.

Each run is in-process (:func:`skate_ros.run.runner.run_skating`) on a robot loaded from the
changed configuration, written as a YAML file and read back through
:func:`skate_ros.robot.description.load_robot`, so a candidate is checked exactly as ``skate run
--config`` checks ``best.yaml``. A configuration the gait refuses (a D out of the leg's
reach, ``capture_min_m`` beyond ``stance_width_m``) is an evaluation too: it is recorded with
its error and no run. Runs go to a pool: this process (one worker), local worker processes,
or a Ray cluster (:class:`RayPool`, the optional ``cluster`` extra).
"""

from concurrent.futures import as_completed, Future, ProcessPoolExecutor
from dataclasses import dataclass
import multiprocessing
import os
from pathlib import Path
import sys
import tempfile
import time
from typing import Any, Dict, Iterable, Iterator, List, Optional, Tuple

from skate_ros.gait.kinematics import UnreachableError
from skate_ros.robot.config import ConfigError
from skate_ros.robot.description import Robot
from skate_ros.robot.resources import urdf_path
import yaml

#: What an evaluation reports from the run's summary (``None`` where it has no such key).
SUMMARY_KEYS = ('sustained_speed_mps', 'mean_speed_mps', 'distance_m', 'fell', 'fell_at_s',
                'max_tilt_deg', 'air_fraction', 'cost_of_transport', 'sim_time_s')
#: ... and beside them: the run's wall time [s] and the error of a refused configuration.
METRIC_KEYS = SUMMARY_KEYS + ('wall_s', 'error')


@dataclass(frozen=True)
class RunTask:
    """One run to make: candidate ``candidate`` of ``generation``, skated with ``seed``."""

    generation: int
    candidate: int
    seed: int               # the run's seed (its initial perturbation, skate run --seed)
    duration_s: float       # simulated time [s]
    config: Dict[str, Any]  # the whole configuration mapping, with the candidate's values
    randomize: Optional[str] = None   # a randomize: band: the seed draws the run's world

    @property
    def key(self) -> Tuple[int, int, int]:
        """Return ``(generation, candidate, seed)``."""
        return self.generation, self.candidate, self.seed


def portable_urdf(robot: Robot) -> str:
    """
    Return the ``robot.urdf`` value that finds ``robot``'s URDF from any folder.

    The configuration's own value where it names a file of the package's ``urdf/``
    folder (so a configuration stays portable), else the URDF's absolute path.
    """
    name = robot.config.urdf
    if not Path(name).is_absolute() and urdf_path(name).resolve() == robot.urdf_path.resolve():
        return name
    return str(robot.urdf_path.resolve())


def evaluate(task: RunTask) -> Dict[str, Any]:
    """
    Skate ``task`` once and return its metrics (:data:`METRIC_KEYS`).

    A configuration the loader or the gait refuses gives ``error`` (its message) and no
    run: speeds 0, ``fell`` False, ``sim_time_s`` 0.
    """
    from skate_ros.robot.description import load_robot
    from skate_ros.run.runner import run_skating, RunOptions
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix='skate_tune_') as folder:
        path = Path(folder) / f'g{task.generation}c{task.candidate}.yaml'
        path.write_text(yaml.safe_dump(task.config, sort_keys=False))
        try:
            robot = load_robot(path)
            summary, _ = run_skating(RunOptions(duration_s=task.duration_s, seed=task.seed,
                                                randomize=task.randomize), robot)
        except (ConfigError, UnreachableError) as err:
            out: Dict[str, Any] = dict.fromkeys(METRIC_KEYS)
            out.update(sustained_speed_mps=0.0, mean_speed_mps=0.0, distance_m=0.0,
                       fell=False, sim_time_s=0.0, error=f'{type(err).__name__}: {err}')
            out['wall_s'] = time.perf_counter() - start
            return out
    out = {k: summary.get(k) for k in SUMMARY_KEYS}
    out['fell'] = bool(out['fell'])
    out['wall_s'] = time.perf_counter() - start
    out['error'] = None
    return out


def _quiet_stdout() -> None:
    """Send a worker's stdout to stderr: pybullet prints its build time on import."""
    try:
        os.dup2(sys.stderr.fileno(), sys.stdout.fileno())
    except (OSError, ValueError):  # no file descriptors (captured streams)
        pass


class LocalPool:
    """Runs tasks in this process (``workers`` 1) or on ``workers`` local processes."""

    def __init__(self, workers: int) -> None:
        """Start ``workers`` worker processes (none for 1)."""
        self.workers = workers
        self._executor: Optional[ProcessPoolExecutor] = None
        if workers > 1:
            context = multiprocessing.get_context('spawn')
            self._executor = ProcessPoolExecutor(max_workers=workers, mp_context=context,
                                                 initializer=_quiet_stdout)

    def run(self, tasks: Iterable[RunTask]) -> Iterator[Tuple[RunTask, Dict[str, Any]]]:
        """Yield ``(task, metrics)`` for each of ``tasks`` as it finishes."""
        tasks = list(tasks)
        if self._executor is None:
            for task in tasks:
                yield task, evaluate(task)
            return
        futures: Dict[Future, RunTask] = {self._executor.submit(evaluate, t): t for t in tasks}
        try:
            for future in as_completed(futures):
                yield futures[future], future.result()
        finally:
            for future in futures:
                future.cancel()

    def close(self) -> None:
        """Stop the worker processes."""
        if self._executor is not None:
            self._executor.shutdown(wait=True, cancel_futures=True)
            self._executor = None


def import_ray():
    """
    Return the ``ray`` module.

    :raises ConfigError: when Ray is not installed (the optional ``cluster`` extra).
    """
    try:
        import ray
    except ImportError:
        raise ConfigError("--ray-address needs Ray, the optional 'cluster' extra: "
                          "pip install -c constraints.txt -e '.[cluster]'") from None
    return ray


class RayPool:
    """Runs tasks as Ray remote functions on the cluster at ``address`` (one CPU each)."""

    def __init__(self, address: str) -> None:
        """
        Connect to the Ray cluster at ``address`` (``auto``, ``HOST:PORT``, ``local``).

        :raises ConfigError: when Ray is not installed (``pip install 'skate_ros[cluster]'``)
            or the cluster cannot be reached.
        """
        ray = import_ray()
        self._ray = ray
        try:
            ray.init(address=None if address == 'local' else address,
                     ignore_reinit_error=True, log_to_driver=False)
        except (ConnectionError, RuntimeError, ValueError) as err:
            raise ConfigError(f'--ray-address {address}: cannot reach the cluster ({err})'
                              ) from err
        self._remote = ray.remote(num_cpus=1)(evaluate)

    def run(self, tasks: Iterable[RunTask]) -> Iterator[Tuple[RunTask, Dict[str, Any]]]:
        """Yield ``(task, metrics)`` for each of ``tasks`` as it finishes on the cluster."""
        ray = self._ray
        pending: Dict[Any, RunTask] = {self._remote.remote(t): t for t in tasks}
        try:
            while pending:
                ready, _ = ray.wait(list(pending), num_returns=1)
                for ref in ready:
                    yield pending.pop(ref), ray.get(ref)
        finally:
            for ref in pending:
                ray.cancel(ref)

    def close(self) -> None:
        """Leave the cluster."""
        self._ray.shutdown()


def make_pool(workers: int, ray_address: Optional[str] = None):
    """Return a :class:`RayPool` for ``ray_address``, else a :class:`LocalPool`."""
    return RayPool(ray_address) if ray_address else LocalPool(workers)


def metric_names() -> List[str]:
    """Return the metric columns of ``evaluations.csv``, in order."""
    return list(METRIC_KEYS)
