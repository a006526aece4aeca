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

The README's figures table links to these sections (``bench/RESULTS.md#gait``).
"""

from datetime import datetime, timezone
from importlib.metadata import PackageNotFoundError, version
import os
from pathlib import Path
import platform
import re
from typing import Any, Dict, List, Optional, Sequence

#: The file the benchmarks write, beside this module.
RESULTS_PATH = Path(__file__).resolve().parent / 'RESULTS.md'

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
