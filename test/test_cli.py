"""Tests of the ``skate`` command: ``skate info`` in-process and as a subprocess."""

import json
import math
import os
from pathlib import Path
import re
import shutil
import subprocess
import sys

import pytest

from skate_ros.app.cli import main
from skate_ros.robot.description import load_robot

ROOT = Path(__file__).resolve().parent.parent
REQUIRED = ('total_mass_kg', 'leg_length_m', 'wheel_radius_m', 'wheel_inertia_kgm2', 'joints')
JOINT_KEYS = {'name', 'type', 'lower', 'upper', 'effort', 'velocity'}


def _strict_json(text: str) -> dict:
    """Parse ``text`` as strict JSON (no NaN or Infinity), one object."""
    def refuse(name):
        raise ValueError(f'not JSON: {name}')
    data = json.loads(text, parse_constant=refuse)
    assert isinstance(data, dict)
    return data


def _run(*argv: str) -> subprocess.CompletedProcess:
    """Run ``python3 -m skate_ros *argv`` on this source tree, outside it."""
    env = dict(os.environ)
    env['PYTHONPATH'] = os.pathsep.join(
        [str(ROOT)] + ([env['PYTHONPATH']] if env.get('PYTHONPATH') else []))
    return subprocess.run([sys.executable, '-m', 'skate_ros', *argv], capture_output=True,
                          text=True, env=env, cwd=str(Path.home()), timeout=120, check=False)


def _check_summary(data: dict) -> None:
    robot = load_robot()
    for key in REQUIRED:
        assert key in data, f'skate info --json lacks {key!r}'
    assert data == json.loads(json.dumps(robot.summary()))
    assert data['total_mass_kg'] == pytest.approx(robot.total_mass_kg)
    assert data['leg_length_m'] == pytest.approx(robot.leg_length_m)
    assert data['wheel_radius_m'] == pytest.approx(robot.wheel_radius_m)
    assert data['wheel_inertia_kgm2'] == pytest.approx(robot.wheel_inertia_kgm2)
    # A disc about its axle: I = m r^2 / 2.
    assert data['wheel_inertia_kgm2'] == pytest.approx(
        0.5 * robot.wheel_mass_kg * robot.wheel_radius_m ** 2, rel=1e-6)
    names = [j['name'] for j in data['joints']]
    assert names == [n for n in robot.joints if robot.joints[n].type != 'fixed']
    assert set(names) == set(robot.leg_joint_names) | set(robot.wheel_joint_names)
    for j in data['joints']:
        assert set(j) == JOINT_KEYS, j
        urdf = robot.joints[j['name']]
        assert j['type'] == urdf.type
        assert j['effort'] == pytest.approx(urdf.effort) and j['effort'] > 0
        assert j['velocity'] == pytest.approx(urdf.velocity) and j['velocity'] > 0
        if j['type'] == 'revolute':
            assert j['lower'] == pytest.approx(urdf.lower)
            assert j['upper'] == pytest.approx(urdf.upper)
            assert j['lower'] < j['upper']
        else:
            assert j['type'] == 'continuous'
            for bound in (j['lower'], j['upper']):
                assert bound is None or not math.isfinite(bound)
    assert sum(j['type'] == 'revolute' for j in data['joints']) == 12
    assert sum(j['type'] == 'continuous' for j in data['joints']) == 4


def _bad_config(tmp_path: Path) -> Path:
    """Write a copy of the default config whose μ_f is out of range."""
    text = (ROOT / 'config' / 'skater.yaml').read_text()
    bad, n = re.subn(r'(?m)^(  mu_f:\s*)[^\s#]+', r'\g<1>-1.0', text)   # world.mu_f
    assert n == 1
    path = tmp_path / 'bad_skater.yaml'
    path.write_text(bad)
    return path


def test_info_json_in_process(capsys):
    assert main(['info', '--json']) == 0
    out = capsys.readouterr().out
    assert out.count('\n') == 1, 'one JSON object on one line'
    _check_summary(_strict_json(out))


def test_info_json_subprocess():
    proc = _run('info', '--json')
    assert proc.returncode == 0, proc.stderr
    _check_summary(_strict_json(proc.stdout))


def test_info_text(capsys):
    assert main(['info']) == 0
    out = capsys.readouterr().out
    robot = load_robot()
    for label in ('total mass', 'leg length', 'wheel radius', 'wheel inertia', 'wheelbase',
                  'μ_f', 'C_rr', 'physics rate'):
        assert label in out
    assert f'{robot.total_mass_kg:.3f} kg' in out
    assert f'{robot.wheel_inertia_kgm2:.3e}' in out
    for name in robot.leg_joint_names + robot.wheel_joint_names:
        line = next(ln for ln in out.splitlines() if ln.split()[:1] == [name])
        j = robot.joints[name]
        if j.type == 'revolute':
            assert f'{j.lower:+.3f}' in line and f'{j.upper:+.3f}' in line


def test_info_other_config(tmp_path, capsys):
    path = tmp_path / 'copy.yaml'
    path.write_text((ROOT / 'config' / 'skater.yaml').read_text())
    assert main(['info', '--json', '--config', str(path)]) == 0
    assert _strict_json(capsys.readouterr().out)['config'] == str(path)


@pytest.mark.parametrize('kind', ['missing', 'malformed'])
def test_bad_config_in_process(kind, tmp_path, capsys):
    path = tmp_path / 'no_such.yaml' if kind == 'missing' else _bad_config(tmp_path)
    assert main(['info', '--config', str(path)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ''
    assert captured.err.startswith('skate: error: ')
    assert path.name in captured.err
    if kind == 'malformed':
        assert 'mu_f' in captured.err


def test_bad_config_subprocess(tmp_path):
    path = _bad_config(tmp_path)
    proc = _run('info', '--json', '--config', str(path))
    assert proc.returncode == 2
    assert proc.stdout == ''
    assert proc.stderr.startswith('skate: error: ')
    assert path.name in proc.stderr and 'mu_f' in proc.stderr
    assert 'Traceback' not in proc.stderr


def test_version_matches_package_xml_and_setup_py(capsys):
    xml = (ROOT / 'package.xml').read_text()
    version = re.search(r'<version>\s*([^<\s]+)\s*</version>', xml).group(1)
    setup_py = (ROOT / 'setup.py').read_text()
    assert re.search(r"version='([^']+)'", setup_py).group(1) == version
    with pytest.raises(SystemExit) as exit_info:
        main(['--version'])
    assert exit_info.value.code == 0
    assert capsys.readouterr().out.strip() == f'skate {version}'


def test_no_subcommand_is_a_usage_error(capsys):
    assert main([]) == 2
    assert 'usage: skate' in capsys.readouterr().err


def test_installed_script_on_path():
    """
    The ``skate`` console script is on PATH and runs.

    In CI (``CI=true``: ``.ci/run`` installs the package with the README's command) a
    missing script is the very regression setup.py's script placement prevents, so it
    fails there; elsewhere (a source tree never installed) the test is skipped.
    """
    if shutil.which('skate') is None:
        if os.environ.get('CI', '').lower() == 'true':
            pytest.fail('the skate script is not on PATH after the install (CI=true)')
        pytest.skip('the skate script is not on PATH (package not installed with pip here)')
    proc = subprocess.run(['skate', 'info', '--json'], capture_output=True, text=True,
                          timeout=120, check=False)
    assert proc.returncode == 0, proc.stderr
    assert _strict_json(proc.stdout)['joints']
