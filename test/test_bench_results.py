"""Tests of bench/results.py, the writer of bench/RESULTS.md, and of that file itself."""

from datetime import datetime, timezone
import importlib.util
from pathlib import Path
import re

import pytest

ROOT = Path(__file__).resolve().parent.parent
_spec = importlib.util.spec_from_file_location('bench_results', ROOT / 'bench' / 'results.py')
results = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(results)

WHEN = datetime(2026, 12, 16, 14, 14, tzinfo=timezone.utc)
ROWS = [{'what': 'falls in 20 runs', 'measured': 0, 'goal': 'no fall'},
        {'what': 'mean speed [m/s]', 'measured': 0.45361, 'goal': None}]


def test_record_creates_the_file_with_one_section(tmp_path):
    """A first record writes the header and a section: date, machine, command, table."""
    path = tmp_path / 'RESULTS.md'
    assert results.record('gait', ROWS, 'python3 bench/bench_gait.py --seeds 20', path,
                          WHEN, 'a test machine') == path
    text = path.read_text()
    assert text.startswith('# Benchmark results\n')
    assert list(results.sections(text)) == ['gait']
    lines = results.sections(text)['gait'].splitlines()
    assert lines == [
        '<!-- results:gait -->', '## gait', '',
        'Measured 2026-12-16 14:14 UTC on a test machine, with:', '',
        '    python3 bench/bench_gait.py --seeds 20', '',
        '| what | measured | goal |', '|---|---|---|',
        '| falls in 20 runs | 0 | no fall |', '| mean speed [m/s] | 0.4536 | - |',
        '<!-- /results:gait -->']


def test_record_rewrites_only_its_own_section(tmp_path):
    """Re-recording one section replaces it in place; the others stay byte for byte."""
    path = tmp_path / 'RESULTS.md'
    results.record('world', [{'what': 'ratio', 'measured': 0.928}], 'python3 a.py', path,
                   WHEN, 'm')
    results.record('gait', ROWS, 'python3 b.py', path, WHEN, 'm')
    results.record('ros', [{'what': 'rate [Hz]', 'measured': 196.0}], 'python3 c.py', path,
                   WHEN, 'm')
    before = results.sections(path.read_text())
    results.record('gait', [{'what': 'falls', 'measured': 3, 'goal': 0}], 'python3 b.py -x',
                   path, datetime(2027, 1, 2, 3, 4, tzinfo=timezone.utc), 'n',
                   note='A note\nunder it.')
    text = path.read_text()
    after = results.sections(text)
    assert list(after) == ['world', 'gait', 'ros']
    assert after['world'] == before['world'] and after['ros'] == before['ros']
    assert 'Measured 2027-01-02 03:04 UTC on n, with:' in after['gait']
    assert '    python3 b.py -x' in after['gait']
    assert '| falls | 3 | 0 |' in after['gait'] and 'mean speed' not in after['gait']
    assert after['gait'].splitlines()[-2] == 'A note under it.'
    assert text.count('## gait') == 1


@pytest.mark.parametrize('value, text', [
    (True, 'yes'), (False, 'no'), (None, '-'), (3, '3'), (0.123456, '0.1235'),
    (1234567.0, '1.235e+06'), ('a | b', 'a \\| b'), ('two\nlines', 'two lines')])
def test_cells(value, text):
    """Cells: four significant digits, yes/no, '-' for None, '|' escaped, one line."""
    assert results.cell(value) == text


def test_bad_input_is_refused(tmp_path):
    """A bad section name, a ragged or empty table, a multi-line command: ValueError."""
    path = tmp_path / 'RESULTS.md'
    with pytest.raises(ValueError, match='section'):
        results.record('Gait Runs', ROWS, 'python3 x.py', path, WHEN, 'm')
    with pytest.raises(ValueError, match='columns'):
        results.record('gait', [{'a': 1}, {'b': 2}], 'python3 x.py', path, WHEN, 'm')
    with pytest.raises(ValueError, match='row'):
        results.record('gait', [], 'python3 x.py', path, WHEN, 'm')
    with pytest.raises(ValueError, match='command'):
        results.record('gait', ROWS, 'python3 x.py\nrm -rf /', path, WHEN, 'm')
    assert not path.exists()


def test_machine_names_the_cpus_and_python():
    """The default machine line names the CPU count and the Python version."""
    text = results.machine()
    assert re.search(r'\d+ CPUs', text)
    assert 'Python 3.' in text


def test_the_repository_results_file_is_in_this_format():
    """bench/RESULTS.md: every section has a date, a machine and a bench/ command."""
    found = results.sections(results.RESULTS_PATH.read_text())
    assert found
    for name, text in found.items():
        stamp = r'^Measured \d{4}-\d\d-\d\d \d\d:\d\d UTC on .+, with:$'
        assert re.search(stamp, text, re.M), name
        assert re.search(r'^    python3 bench/\S+\.py', text, re.M), name
        assert re.search(r'^\|---', text, re.M), name


def test_key_rows_are_the_headline_and_every_row_with_a_goal(tmp_path):
    """The first row, then each row whose goal is not '-'; a table of its own kind: row 1."""
    path = tmp_path / 'RESULTS.md'
    results.record('gait', [{'what': 'top speed', 'measured': 1.04, 'goal': None},
                            {'what': 'falls', 'measured': 0, 'goal': 'no fall'},
                            {'what': 'cost', 'measured': 0.1, 'goal': None},
                            {'what': 'a | b', 'measured': 'x', 'goal': '>= 1'}],
                   'python3 bench/bench_gait.py', path, WHEN, 'm')
    results.record('attitude', [{'filter': 'one', 'rms': 0.07}, {'filter': 'two', 'rms': 1}],
                   'python3 bench/bench_attitude.py', path, WHEN, 'm')
    command, rows = results.parse_section(results.sections(path.read_text())['gait'])
    assert command == 'python3 bench/bench_gait.py'
    assert results.key_rows(rows) == [('top speed', '1.04', '-'), ('falls', '0', 'no fall'),
                                      ('a \\| b', 'x', '>= 1')]
    table = results.readme_figures(path.read_text()).splitlines()
    assert table[1:] == [
        '| what | measured | goal | section: command |', '|---|---|---|---|',
        '| filter: one | rms: 0.07 | - | [attitude](bench/RESULTS.md#attitude): '
        '`python3 bench/bench_attitude.py` |',
        '| top speed | 1.04 | - | [gait](bench/RESULTS.md#gait): `python3 bench/bench_gait.py` |',
        '| falls | 0 | no fall | [gait](bench/RESULTS.md#gait): `python3 bench/bench_gait.py` |',
        '| a \\| b | x | >= 1 | [gait](bench/RESULTS.md#gait): `python3 bench/bench_gait.py` |']


def test_the_readme_table_does_not_depend_on_the_order_the_benchmarks_ran_in(tmp_path):
    """Same sections, either order in the file: the same bytes."""
    one, two = tmp_path / 'one.md', tmp_path / 'two.md'
    for path, names in ((one, ('world', 'gait')), (two, ('gait', 'world'))):
        for name in names:
            results.record(name, ROWS, f'python3 bench/bench_{name}.py', path, WHEN, 'm')
    assert one.read_text() != two.read_text()
    assert results.readme_figures(one.read_text()) == results.readme_figures(two.read_text())


def test_readme_mode_rewrites_only_the_figures_block(tmp_path, capsys):
    """``results.py --readme README``: the block between the markers, nothing else."""
    path, readme = tmp_path / 'RESULTS.md', tmp_path / 'README.md'
    results.record('gait', ROWS, 'python3 bench/bench_gait.py', path, WHEN, 'm')
    readme.write_text(f'# x\n\n{results.README_BEGIN}\nold\n{results.README_END}\n\nafter\n')
    assert results.main(['--readme', str(readme), '--results', str(path)]) == 0
    text = readme.read_text()
    assert text.startswith('# x\n\n') and text.endswith('\n\nafter\n')
    assert results.readme_block(text) == results.readme_figures(path.read_text())
    assert results.main(['--readme', str(readme), '--results', str(path)]) == 0
    assert readme.read_text() == text
    readme.write_text('no block\n')
    assert results.main(['--readme', str(readme), '--results', str(path)]) == 2
    assert 'figures:begin' in capsys.readouterr().err


def test_the_readme_figures_table_is_today_s_results_file():
    """README.md's figures are what ``results.py --readme`` writes from bench/RESULTS.md."""
    text = results.RESULTS_PATH.read_text(encoding='utf-8')
    readme = results.README_PATH.read_text(encoding='utf-8')
    assert results.readme_block(readme) == results.readme_figures(text), (
        "README.md's figures table is not bench/RESULTS.md's: run "
        '`python3 bench/results.py --readme`')
    for name in results.sections(text):
        assert f'](bench/RESULTS.md#{name}):' in results.readme_block(readme), name
