"""
``skate tune`` for real: a tiny study of pybullet runs, its record and resume, bad input.

The study starts from a deliberately bad configuration, pushes 5 mm wide (one of its two
seeds falls), and searches the push width alone: 2 generations of 4 candidates, 2 seeds,
3 s runs (a 1 s start ramp, so a 3 s run skates), on 2 worker processes.
"""

import csv
import json
from pathlib import Path

import pytest
from skate_ros.app.cli import main
from skate_ros.gait.params import BALANCE_RANGES, GAIT_RANGES
from skate_ros.robot.config import ConfigError, load_yaml
from skate_ros.robot.resources import default_config_path
import yaml

PNG_MAGIC = b'\x89PNG\r\n\x1a\n'
BAD_PUSH_WIDTH_M = 0.005
BUDGET = ['--param', 'gait.push_width_m', '--population', '4', '--seeds', '2',
          '--duration', '3', '--workers', '2', '--seed', '1', '--sigma', '0.3']


@pytest.fixture(scope='module')
def bad_start(tmp_path_factory) -> Path:
    """Return a configuration that pushes 5 mm wide and starts within 1 s."""
    raw = load_yaml(default_config_path())
    raw['gait'].update(push_width_m=BAD_PUSH_WIDTH_M, start_ramp_s=1.0, crouch_time_s=0.5)
    path = tmp_path_factory.mktemp('config') / 'bad_start.yaml'
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    return path


@pytest.fixture(scope='module')
def study(tmp_path_factory, bad_start) -> Path:
    """Return the folder of the tiny 2-generation study, run once for the module."""
    out = tmp_path_factory.mktemp('study') / 'a'
    assert main(['tune', '--config', str(bad_start), *BUDGET, '--generations', '2',
                 '--out', str(out), '--json']) == 0
    return out


def _rows(path: Path) -> list:
    """Return the runs of an evaluations.csv, sorted, without their wall time."""
    with open(path, newline='') as f:
        rows = [{k: v for k, v in r.items() if k != 'wall_s'} for r in csv.DictReader(f)]
    return sorted(rows, key=lambda r: (int(r['generation']), int(r['candidate']),
                                       int(r['seed'])))


def test_a_tiny_study_improves_on_a_bad_start(study):
    """The best candidate pushes wider than 5 mm, skates faster and scores better."""
    result = json.loads((study / 'result.json').read_text())
    assert result['runs'] == (1 + 2 * 4) * 2
    best, start = result['best'], result['start']
    assert start['values'] == {'gait.push_width_m': BAD_PUSH_WIDTH_M}
    assert best['objective'] > start['objective']
    assert best['sustained_speed_mps'] > start['sustained_speed_mps'] + 0.02
    assert best['values']['gait.push_width_m'] > 2 * BAD_PUSH_WIDTH_M
    rows = _rows(study / 'evaluations.csv')
    assert len(rows) == result['runs']
    assert {'gait.push_width_m', 'sustained_speed_mps', 'fell', 'objective'} <= set(rows[0])
    assert (study / 'convergence.png').read_bytes()[:8] == PNG_MAGIC


def test_best_yaml_is_a_config_skate_run_takes(study, capsys):
    """``skate run --config best.yaml`` skates the best push width, further than the start."""
    best = yaml.safe_load((study / 'best.yaml').read_text())
    result = json.loads((study / 'result.json').read_text())
    assert best['gait']['push_width_m'] == result['best']['values']['gait.push_width_m']
    capsys.readouterr()
    assert main(['run', '--config', str(study / 'best.yaml'), '--duration', '3',
                 '--seed', '1', '--json']) == 0
    summary = json.loads(capsys.readouterr().out)
    start = next(r for r in _rows(study / 'evaluations.csv')
                 if r['generation'] == '0' and r['seed'] == '1')
    assert summary['distance_m'] > float(start['distance_m']) + 0.05


def test_resume_runs_what_a_stop_lost_and_the_same_seed_gives_the_same_study(
        study, tmp_path):
    """
    A study stopped after 5 runs, resumed, takes those 5 and runs the rest to the same study.

    The runs made again (new worker processes, the search replayed from its seed) equal
    the first study's value for value.
    """
    out = tmp_path / 'b'
    out.mkdir()
    for name in ('study.json', 'evaluations.csv'):
        (out / name).write_bytes((study / name).read_bytes())
    # Cut the record as a stop would: 5 runs kept, the 6th half written.
    path = out / 'evaluations.csv'
    lines = path.read_text().splitlines()
    path.write_text('\n'.join(lines[:6] + [lines[6][:25]]))
    assert main(['tune', '--out', str(out), '--resume', '--workers', '2', '--json']) == 0
    assert _rows(path) == _rows(study / 'evaluations.csv')
    result = json.loads((out / 'result.json').read_text())
    assert (result['runs_reused'], result['runs_evaluated']) == (5, 13)
    assert (out / 'best.yaml').read_text().splitlines()[1:] == \
        (study / 'best.yaml').read_text().splitlines()[1:]


def test_resume_keeps_the_studys_settings(study, capsys):
    """A resumed study refuses a changed setting, naming it; a new one refuses the folder."""
    assert main(['tune', '--out', str(study), '--resume', '--seeds', '3']) == 2
    assert '--seeds' in capsys.readouterr().err
    assert main(['tune', '--out', str(study), *BUDGET]) == 2
    assert '--resume' in capsys.readouterr().err


@pytest.mark.parametrize('argv, named', [
    (['--param', 'gait.no_such_thing'], 'gait.no_such_thing'),
    (['--param', 'gait.control_rate_hz'], 'gait.control_rate_hz'),
    (['--param', 'fall.tilt_rad'], 'fall.tilt_rad'),
    (['--param', 'gait.push_width_m=0.05:0.05'], 'gait.push_width_m'),
    (['--param', 'gait.push_width_m=0.0:0.5'], 'gait.push_width_m'),
    (['--generations', '0'], '--generations'),
    (['--population', '0'], '--population'),
    (['--seeds', '0'], '--seeds'),
    (['--duration', '0'], '--duration'),
])
def test_bad_input_exits_2_naming_it(tmp_path, capsys, argv, named):
    """An unknown parameter, an empty window or a zero budget: exit 2, named, no study."""
    assert main(['tune', '--out', str(tmp_path / 'x'), '--generations', '1', *argv]) == 2
    err = capsys.readouterr().err
    assert named in err
    assert not (tmp_path / 'x').exists()


def test_a_fixed_range_is_an_empty_range(tmp_path, capsys, monkeypatch):
    """A parameter whose declared range is one value is refused as an empty range."""
    monkeypatch.setitem(GAIT_RANGES, 'lift_height_m', (0.02, 0.02, False, False, 'fixed'))
    assert main(['tune', '--out', str(tmp_path / 'x'), '--generations', '1',
                 '--param', 'gait.lift_height_m']) == 2
    err = capsys.readouterr().err
    assert 'gait.lift_height_m' in err and 'empty range' in err


def test_ray_address_without_ray_is_refused(tmp_path, capsys):
    """Without the 'cluster' extra, --ray-address says how to install it, before any run."""
    try:
        import ray  # noqa: F401
        pytest.skip('ray is installed')
    except ImportError:
        pass
    assert main(['tune', '--out', str(tmp_path / 'x'), '--generations', '1',
                 '--ray-address', 'auto']) == 2
    assert "'cluster' extra" in capsys.readouterr().err
    assert not (tmp_path / 'x').exists()


def test_the_default_search_lies_inside_the_declared_ranges():
    """Every default parameter is known and searchable, its window inside its range."""
    from skate_ros.tune.space import build_space, DEFAULT_WINDOWS, known_parameters
    raw = load_yaml(default_config_path())
    space = build_space(None, raw)
    assert len(space.names) >= 14
    assert space.names == [n for n in DEFAULT_WINDOWS if n in known_parameters()]
    for d in space.dims:
        section, field = d.name.split('.')
        low, high, low_open, high_open, _ = GAIT_RANGES[field] if section == 'gait' else \
            BALANCE_RANGES[field]
        assert low <= d.low < d.high <= high, d.name
        for u in (0.0, 0.5, 1.0):
            v = d.value(u)
            assert (low < v if low_open else low <= v) and (v < high if high_open else v <= high)
        assert d.low <= raw[section][field] <= d.high, d.name


def test_open_ends_of_a_range_are_kept_off():
    """A window on an open end of its declared range never reaches that end."""
    from skate_ros.tune.space import build_space
    raw = load_yaml(default_config_path())
    (d,) = build_space(['gait.ground_fraction=0:1'], raw).dims
    assert 0.0 < d.value(0.0) < 0.01 and 0.99 < d.value(1.0) < 1.0
    assert d.value(-3.0) == d.value(0.0) and d.value(0.5) == 0.5


def test_a_start_the_gait_refuses_is_refused(tmp_path, capsys):
    """A starting configuration whose D is beyond the leg's reach: exit 2, named, no study."""
    raw = load_yaml(default_config_path())
    raw['gait']['push_width_m'] = 0.15
    path = tmp_path / 'too_wide.yaml'
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    assert main(['tune', '--config', str(path), '--out', str(tmp_path / 'x'),
                 '--generations', '1']) == 2
    assert 'gait.push_width_m' in capsys.readouterr().err
    assert not (tmp_path / 'x').exists()


def test_a_study_across_randomised_worlds_scores_its_quantile(tmp_path):
    """
    With --randomize each seed draws its world; --quantile 0 scores a candidate by its worst.

    A study of one generation, two 1 s runs a candidate: the rows are the runs in their drawn
    worlds (the same summary as ``skate run --randomize nominal --seed K``), and the
    objective is the lower of the two scores.
    """
    from skate_ros.run.runner import run_skating, RunOptions
    from skate_ros.tune.evaluate import make_pool
    from skate_ros.tune.study import Study, StudySettings
    settings = StudySettings(config=str(default_config_path()),
                             params=('gait.push_width_m',), generations=1, population=2,
                             seeds=2, duration_s=1.0, randomize='nominal', quantile=0.0)
    study = Study(settings, tmp_path / 'study', log=lambda text: None)
    pool = make_pool(1)
    try:
        study.run(pool)
    finally:
        pool.close()
        study.close()
    first = study.candidates[0]
    scores = [row['objective'] for row in first.rows]
    assert first.objective == pytest.approx(min(scores))
    alone, _ = run_skating(RunOptions(duration_s=1.0, seed=1, randomize='nominal'))
    assert first.rows[0]['distance_m'] == pytest.approx(alone['distance_m'], abs=1e-12)


def test_a_band_the_configuration_lacks_is_refused(tmp_path):
    from skate_ros.tune.study import Study, StudySettings
    settings = StudySettings(config=str(default_config_path()), params=(), generations=1,
                             population=2, seeds=1, duration_s=1.0, randomize='rough')
    with pytest.raises(ConfigError, match="randomize has no band 'rough'"):
        Study(settings, tmp_path / 'study', log=lambda text: None)
