"""
Lint as ament_lint (jazzy) does, without ROS: flake8 and the pep257 "ament" convention.

``test_flake8`` runs flake8 with the ``[flake8]`` section of ``setup.cfg``, a copy of
ament_flake8's configuration. ``test_pep257`` runs pydocstyle as ament_pep257 does by
default: every check except ament's ignore list (so D213, a multi-line docstring's
summary on its second line, is checked). On a ROS 2 machine ``test_flake8.py`` and
``test_pep257.py`` run ament's own linters as well.
"""

from pathlib import Path
import subprocess
import sys

import pytest

ROOT = Path(__file__).resolve().parent.parent
#: What is linted: the Python of the package, its tests, benchmarks and launch files.
TARGETS = [p for p in ('setup.py', 'skate_ros', 'test', 'bench', 'launch')
           if (ROOT / p).exists()]
#: ament_pep257's default ("ament" convention) ignore list, jazzy: ament_pep257/main.py.
AMENT_PEP257_IGNORE = ('D100', 'D101', 'D102', 'D103', 'D104', 'D105', 'D106', 'D107',
                       'D203', 'D212', 'D404')
#: The flake8 plugins ament_flake8's rules come from (ament_flake8's package.xml).
FLAKE8_PLUGINS = ('flake8-builtins', 'flake8-comprehensions', 'flake8-docstrings',
                  'flake8_import_order', 'flake8-quotes')


def _run(*argv: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, '-m', *argv], cwd=str(ROOT), capture_output=True,
                          text=True, timeout=300, check=False)


def test_flake8():
    pytest.importorskip('flake8', reason="flake8 is in the 'test' extra: "
                        "pip install -c constraints.txt -e '.[test]'")
    version = _run('flake8', '--version').stdout
    missing = [p for p in FLAKE8_PLUGINS if p not in version]
    assert not missing, f'flake8 plugins missing (they carry ament rules): {missing}'
    proc = _run('flake8', '--config', 'setup.cfg', *TARGETS)
    assert proc.returncode == 0, (
        f'flake8 found problems in {", ".join(TARGETS)}:\n{proc.stdout}{proc.stderr}')


def test_pep257():
    pytest.importorskip('pydocstyle', reason="pydocstyle is in the 'test' extra: "
                        "pip install -c constraints.txt -e '.[test]'")
    proc = _run('pydocstyle', '--ignore', ','.join(AMENT_PEP257_IGNORE),
                '--match', r'.*\.py', '--match-dir', r'[^\._].*', *TARGETS)
    assert proc.returncode == 0, (
        f'pydocstyle (ament convention) found problems:\n{proc.stdout}{proc.stderr}')
