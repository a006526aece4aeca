"""
The benchmarks' results file: ``bench/RESULTS.md``, one section per benchmark.

A benchmark ends with :func:`record`: its section name, its rows (one dict per measured
figure, the same keys in each) and the command that produced them. The section is
rewritten in place, or appended if it is new; every other section is kept byte for byte.
A section reads::

    <!-- results:gait -->
    ## gait

    Measured 2026-12-16 14:14 UTC on Linux x86_64, 2 CPUs (Intel Xeon), Python 3.11.7,
    pybullet 3.2.7, numpy 2.4.0, with:

        python3 bench/bench_gait.py --seeds 20

    | what | measured | goal |
    |---|---|---|
    | falls in 20 seeded 20 s runs (seeds 0-19) | 0 | 0 |
    <!-- /results:gait -->

The README's figures table is made from this file: ``python3 bench/results.py --readme``
rewrites it between :data:`README_BEGIN` and :data:`README_END`, from each section's key
rows (:func:`key_rows`), with a link to the section (``bench/RESULTS.md#gait``) and its
command. Run it after a benchmark has rewritten its section (test_bench_results checks
that the README's table is what it would write).
"""

import argparse
from datetime import datetime, timezone
from importlib.metadata import PackageNotFoundError, version
import os
from pathlib import Path
import platform
import re
import sys
from typing import Any, Dict, List, Optional, Sequence, Tuple

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # run from a checkout
# The page blocks' reader and writer are the ROS interface tables' (skate ros-interface).
from skate_ros.ros_io.interface import readme_block as page_block  # noqa: E402, I100
from skate_ros.ros_io.interface import with_tables as with_block  # noqa: E402

#: The file the benchmarks write, beside this module.
RESULTS_PATH = Path(__file__).resolve().parent / 'RESULTS.md'
#: The README whose figures table is made from it.
README_PATH = Path(__file__).resolve().parent.parent / 'README.md'
README_BEGIN = '<!-- figures:begin -->'
README_END = '<!-- figures:end -->'

HEADER = """# Benchmark results

Written by the benchmarks in `bench/` (through `bench/results.py`): each section is the
last run of one benchmark, with when and where it ran and the command that ran it. Run
the command again to rewrite its section; do not edit the sections by hand.
"""

_NAME = re.compile(r'^[a-z0-9][a-z0-9_-]*$')


def _begin(section: str) -> str:
    return f'<!-- results:{section} -->'


def _end(section: str) -> str:
    return f'<!-- /results:{section} -->'


def machine() -> str:
    """Return a one-line description of this machine and the versions that matter."""
    cpu = ''
    try:
        with open('/proc/cpuinfo', encoding='utf-8') as info:
            for line in info:
                if line.startswith('model name'):
                    cpu = ' (' + re.sub(r'\((R|TM)\)|\s+Processor|\s+CPU', '',
                                        line.split(':', 1)[1]).strip() + ')'
                    break
    except OSError:
        pass
    parts = [f'{platform.system()} {platform.machine()}, {os.cpu_count()} CPUs{cpu}',
             f'Python {platform.python_version()}']
    for package in ('pybullet', 'numpy'):
        try:
            parts.append(f'{package} {version(package)}')
        except PackageNotFoundError:
            pass
    return ', '.join(parts)


def cell(value: Any) -> str:
    """
    Return ``value`` as one Markdown table cell.

    Floats get four significant digits, booleans read yes/no, None reads '-'; a '|' is
    escaped and line breaks become spaces, so a cell never breaks the table.
    """
    if value is None:
        text = '-'
    elif isinstance(value, bool):
        text = 'yes' if value else 'no'
    elif isinstance(value, float):
        text = f'{value:.4g}'
    else:
        text = str(value)
    return ' '.join(text.split()).replace('|', '\\|')


def table(rows: Sequence[Dict[str, Any]]) -> str:
    """Return ``rows`` as a Markdown table; the columns are the first row's keys, in order."""
    if not rows:
        raise ValueError('a results table needs at least one row')
    columns = list(rows[0])
    for k, row in enumerate(rows):
        if list(row) != columns:
            raise ValueError(f'row {k} has the columns {list(row)}, not {columns}')
    lines = ['| ' + ' | '.join(cell(c) for c in columns) + ' |',
             '|' + '---|' * len(columns)]
    lines += ['| ' + ' | '.join(cell(row[c]) for c in columns) + ' |' for row in rows]
    return '\n'.join(lines)


def format_section(section: str, rows: Sequence[Dict[str, Any]], command: str,
                   when: datetime, where: str, note: str = '') -> str:
    """Return one section's text, from its begin marker to its end marker (no newline)."""
    if not _NAME.match(section):
        raise ValueError(f'section names are lower-case words, got {section!r}')
    if not command.strip() or '\n' in command:
        raise ValueError(f'command must be one line, got {command!r}')
    stamp = when.astimezone(timezone.utc).strftime('%Y-%m-%d %H:%M UTC')
    parts = [_begin(section), f'## {section}', '',
             f'Measured {stamp} on {where}, with:', '', f'    {command.strip()}', '',
             table(rows)]
    if note.strip():
        parts += ['', ' '.join(note.split())]
    parts.append(_end(section))
    return '\n'.join(parts)


def sections(text: str) -> Dict[str, str]:
    """Return each section of a results file's ``text``, by name, markers included."""
    found = {}
    for m in re.finditer(r'<!-- results:([a-z0-9_-]+) -->.*?<!-- /results:\1 -->', text,
                         re.S):
        found[m.group(1)] = m.group(0)
    return found


def record(section: str, rows: List[Dict[str, Any]], command: str,
           path: Optional[Path] = None, when: Optional[datetime] = None,
           where: Optional[str] = None, note: str = '') -> Path:
    """
    Write one benchmark's rows to its section of the results file; return the file's path.

    :param section: the section's name (lower case, digits, '-', '_'): one per benchmark.
    :param rows: the measured figures, one dict per row, the same keys in each.
    :param command: the one-line command that produced them.
    :param path: the results file (default ``bench/RESULTS.md``); created if missing.
    :param when: the time of the measurement (default now).
    :param where: the machine (default :func:`machine`).
    :param note: an optional paragraph under the table.
    """
    path = Path(path) if path is not None else RESULTS_PATH
    new = format_section(section, rows, command, when or datetime.now(timezone.utc),
                         where or machine(), note)
    text = path.read_text(encoding='utf-8') if path.exists() else HEADER
    old = sections(text).get(section)
    if old is not None:
        text = text.replace(old, new, 1)
    else:
        text = text.rstrip('\n') + '\n\n' + new + '\n'
    tmp = path.with_name(path.name + '.tmp')
    tmp.write_text(text, encoding='utf-8')
    os.replace(tmp, path)
    return path


def report(section: str, rows: List[Dict[str, Any]], argv: Sequence[str],
           write: bool = True) -> None:
    """
    Print a benchmark's rows (what: measured (goal)) and, unless ``write`` is False, record.

    :param argv: the benchmark's ``sys.argv``: its script and flags make the command.
    """
    for row in rows:
        print(f'{row["what"]}: {row["measured"]} (goal {row["goal"]})')
    if write:
        script = Path(argv[0]).name
        command = (f'python3 bench/{script} ' + ' '.join(argv[1:])).strip()
        print(f'wrote {record(section, rows, command)}')


# -- the README's figures table --------------------------------------------------------------
def _cells(line: str) -> List[str]:
    """Return a Markdown table row's cells, stripped, escaped '|' kept as they are."""
    return [c.strip() for c in re.split(r'(?<!\\)\|', line.strip()[1:-1])]


def parse_section(text: str) -> Tuple[str, List[Dict[str, str]]]:
    """
    Return one section's command and its table's rows (column name to cell text).

    :param text: the section, as :func:`sections` gives it.
    :raises ValueError: a section without a command or a table.
    """
    command = re.search(r'^    (\S.*)$', text, re.M)
    lines = [line for line in text.splitlines() if line.startswith('|')]
    if command is None or len(lines) < 3 or not lines[1].startswith('|---'):
        raise ValueError(f'not a results section: {text.splitlines()[:2]}')
    columns = _cells(lines[0])
    rows = [dict(zip(columns, _cells(line))) for line in lines[2:]]
    return command.group(1).strip(), rows


def key_rows(rows: Sequence[Dict[str, str]]) -> List[Tuple[str, str, str]]:
    """
    Return the rows the README shows, as (what, measured, goal): the first, and every goal.

    The first row is the section's headline; after it come the rows whose goal is not
    '-'. A table without the what/measured/goal columns (a comparison such as the attitude
    filters') shows its first row: its first cell as what, the others as measured.
    """
    shown = []
    for k, row in enumerate(rows):
        if {'what', 'measured'} <= set(row):
            what, measured, goal = row['what'], row['measured'], row.get('goal', '-')
        else:
            first, *others = list(row)
            what = f'{first}: {row[first]}'
            measured = '; '.join(f'{c}: {row[c]}' for c in others)
            goal = '-'
        if k == 0 or goal not in ('-', ''):
            shown.append((what, measured, goal or '-'))
    return shown


def readme_figures(text: str) -> str:
    """
    Return the README's figures table made from a results file's ``text``.

    One row per key row (:func:`key_rows`) of each section, the sections in name order, so
    the same file always gives the same bytes whatever order the benchmarks ran in.
    """
    lines = ['<!-- generated from bench/RESULTS.md by `python3 bench/results.py --readme`: '
             'run a benchmark, then that; do not edit this table -->',
             '| what | measured | goal | section: command |', '|---|---|---|---|']
    found = sections(text)
    if not found:
        raise ValueError('the results file has no sections')
    for name in sorted(found):
        command, rows = parse_section(found[name])
        for what, measured, goal in key_rows(rows):
            lines.append(f'| {what} | {measured} | {goal} | '
                         f'[{name}](bench/RESULTS.md#{name}): `{command}` |')
    return '\n'.join(lines) + '\n'


def readme_block(readme: str) -> str:
    """Return what ``readme`` holds between :data:`README_BEGIN` and :data:`README_END`."""
    return page_block(readme, README_BEGIN, README_END)


def update_readme(readme: Optional[Path] = None, results: Optional[Path] = None) -> Path:
    """Rewrite the README's figures table from the results file; return the README's path."""
    readme = Path(readme) if readme is not None else README_PATH
    results = Path(results) if results is not None else RESULTS_PATH
    text = readme.read_text(encoding='utf-8')
    figures = readme_figures(results.read_text(encoding='utf-8'))
    readme.write_text(with_block(text, figures, README_BEGIN, README_END), encoding='utf-8')
    return readme


def main(argv: Optional[Sequence[str]] = None) -> int:
    """``python3 bench/results.py --readme [README]``: rewrite the README's figures table."""
    ap = argparse.ArgumentParser(description="bench/RESULTS.md's tools: the README's figures")
    ap.add_argument('--readme', nargs='?', const=str(README_PATH), default=None,
                    metavar='README', help='rewrite the figures table of this README '
                    '(default the repository one) from bench/RESULTS.md')
    ap.add_argument('--results', default=str(RESULTS_PATH), metavar='FILE',
                    help='the results file (default bench/RESULTS.md)')
    args = ap.parse_args(argv)
    if args.readme is None:
        print(readme_figures(Path(args.results).read_text(encoding='utf-8')), end='')
        return 0
    try:
        print(f'wrote {update_readme(Path(args.readme), Path(args.results))}')
    except (OSError, ValueError) as err:
        print(f'results.py: error: {err}', file=sys.stderr)
        return 2
    return 0


if __name__ == '__main__':
    sys.exit(main())
