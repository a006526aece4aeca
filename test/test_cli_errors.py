"""
``skate`` as a user meets it in a shell: bad arguments, unwritable folders, Ctrl-C.

Each command runs as its own process (``python3 -m skate_ros``, from this checkout), so
what is checked is what a terminal shows: the exit code, a ``skate: error:`` line naming
the argument, and never a Python traceback. A run stopped by SIGINT or SIGTERM exits with
130 and leaves what it ran readable in its ``--out`` folder.
"""

import json
import os
from pathlib import Path
import re
import select
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from skate_ros.app.csvio import read_run_csv, write_run_csv
from skate_ros.app.interrupt import SignalStop
from skate_ros.robot.description import load_robot
from skate_ros.run.runner import (BASE_COLUMNS, INTEGER_COLUMNS, memory_estimate_bytes,
                                  memory_problem, RunOptions, RunRecord)

ROOT = Path(__file__).resolve().parent.parent
#: A refused command must not have run a simulation: it answers well within this [s].
QUICK_S = 60.0


def skate(*argv: str, timeout: float = QUICK_S) -> subprocess.CompletedProcess:
    """Run ``python3 -m skate_ros ARGV`` from the checkout; return what it did."""
    return subprocess.run([sys.executable, '-m', 'skate_ros', *argv], cwd=ROOT,
                          capture_output=True, text=True, timeout=timeout)


def assert_refused(done: subprocess.CompletedProcess, *words: str) -> str:
    """Assert exit code 2 and a ``skate: error:`` line holding ``words``; return the line."""
    assert 'Traceback' not in done.stderr, done.stderr
    assert done.returncode == 2, (done.returncode, done.stderr)
    lines = [ln for ln in done.stderr.splitlines() if ln.startswith('skate: error: ')]
    assert len(lines) == 1, done.stderr
    for word in words:
        assert word in lines[0], (word, lines[0])
    return lines[0]


@pytest.fixture
def blocked(tmp_path) -> Path:
    """Return a path under a regular file: no user (root neither) can make it a folder."""
    (tmp_path / 'a_file').write_text('not a folder\n')
    return tmp_path / 'a_file' / 'out'


# -- bad arguments: exit 2, the flag named, before anything runs -----------------------------
BAD_RUN_ARGUMENTS = [
    (['--seed', '-1'], ['--seed', '-1', '2**32 - 1']),
    (['--seed', str(2 ** 32)], ['--seed', str(2 ** 32)]),
    (['--duration', 'nan'], ['--duration', 'nan']),
    (['--duration', 'inf'], ['--duration', 'inf']),
    (['--duration', '0'], ['--duration', '> 0']),
    (['--duration', '-5'], ['--duration', '-5']),
    (['--duration', '1e9'], ['--duration', 'memory', 'TiB']),
    (['--speed', 'nan'], ['--speed', 'finite']),
    (['--speed', '-0.5'], ['--speed', '[0, 3]']),
    (['--speed', 'inf'], ['--speed', 'finite']),
]


@pytest.mark.parametrize('argv, words', BAD_RUN_ARGUMENTS,
                         ids=[' '.join(argv) for argv, _ in BAD_RUN_ARGUMENTS])
def test_skate_run_refuses_a_bad_argument_naming_it(argv, words):
    assert_refused(skate('run', *argv), *words)


def test_skate_run_refuses_an_out_folder_it_cannot_make_before_running(blocked):
    """A 600 s run to a folder under a file is refused at once: nothing was simulated."""
    start = time.monotonic()
    line = assert_refused(skate('run', '--duration', '600', '--out', str(blocked)), '--out',
                          str(blocked), 'cannot make the folder')
    assert time.monotonic() - start < QUICK_S, line


def test_skate_run_refuses_an_out_that_is_a_file(tmp_path):
    (tmp_path / 'taken').write_text('x\n')
    assert_refused(skate('run', '--duration', '600', '--out', str(tmp_path / 'taken')),
                   '--out', 'is not a folder')


@pytest.mark.parametrize('argv, words', [
    (['eq17', '--seed', '-3'], ['--seed']),
    (['eq17', '--duration', 'nan'], ['--duration']),
    (['eq17', '--update', 'no/such/page.md'], ['--update', 'no/such/page.md']),
    (['eq17', '--update', 'README.md'], ['--update', 'block']),
])
def test_skate_eq17_refuses_a_bad_argument_before_its_run(argv, words):
    assert_refused(skate(*argv), *words)


def test_skate_eq17_and_figures_refuse_an_out_they_cannot_make(blocked):
    assert_refused(skate('eq17', '--out', str(blocked)), '--out', 'cannot make the folder')
    assert_refused(skate('figures', '--out', str(blocked)), '--out', 'cannot make')


def test_a_duration_the_machine_cannot_hold_is_refused_by_the_library_too():
    """The estimate against the memory available: an hour fits in 1 GiB, not in 100 MiB."""
    robot = load_robot()
    hour = RunOptions(duration_s=3600.0)
    need = memory_estimate_bytes(hour, robot)
    # 200 rows a second of 59 sampled columns, 45 of the standard topics (run.mcap) and 18
    # added at the end, and the monitor's 30 values.
    assert need == pytest.approx(8 * 720_001 * 122 + 8 * 720_000 * 30)
    assert need < 2 ** 30
    assert memory_problem(hour, robot, available=2 ** 30) is None
    problem = memory_problem(hour, robot, available=100 * 2 ** 20)
    assert 'a run of 3600 s' in problem and '100 MiB' in problem
    from skate_ros.run.runner import SkateRun
    with pytest.raises(ValueError, match='memory available'):
        SkateRun(RunOptions(duration_s=1e12), robot)


# -- the record grows in blocks -------------------------------------------------------------
def _filled(record: RunRecord, values: np.ndarray) -> RunRecord:
    for v in values:
        record.row()[:] = v
    return record


def test_a_record_grown_in_blocks_equals_one_preallocated():
    """
    Blocks of 7 rows give the columns (names, dtypes, values) of one block of all 1000.

    And the memory follows the rows: 10 rows take two blocks of 7, not room for 1000.
    """
    names = list(BASE_COLUMNS) + [f'j{k}_{q}' for k in range(16) for q in ('pos', 'vel')]
    rng = np.random.default_rng(5)
    values = rng.normal(size=(1000, len(names)))
    ints = [names.index(n) for n in INTEGER_COLUMNS]
    values[:, ints] = rng.integers(0, 7, size=(1000, len(ints)))
    whole = _filled(RunRecord(names, 1000, INTEGER_COLUMNS), values)
    grown = _filled(RunRecord(names, 7, INTEGER_COLUMNS), values)
    for rec in (whole, grown):
        rec.set_column('eq17_A', values[:, 0] * 2.0)
    a, b = whole.columns, grown.columns
    assert list(a) == list(b) == names + ['eq17_A'] == grown.column_names
    for name in a:
        assert a[name].dtype == b[name].dtype, name
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)
        np.testing.assert_array_equal(grown.array(name), whole.array(name), err_msg=name)
    assert b['step'].dtype == np.int64 and len(grown) == 1000
    # Block by block, the same columns again.
    for name in a:
        joined = np.concatenate([blk[name] for blk in grown.blocks()])
        np.testing.assert_array_equal(joined, a[name], err_msg=name)
    assert len(list(grown.blocks())) == 143        # 1000 rows in blocks of 7
    small = _filled(RunRecord(names, 7, INTEGER_COLUMNS), values[:10])
    assert small.nbytes == 2 * 7 * len(names) * 8


def test_a_record_written_in_blocks_reads_back_as_its_columns(tmp_path):
    names = ['time_s', 'step', 'x_m']
    rec = RunRecord(names, 3, ('step',))
    _filled(rec, [[0.1 * k, k % 6 + 1, k / 3.0] for k in range(11)])
    rec.set_column('extra', np.arange(11) * 0.5)
    back = read_run_csv(write_run_csv(rec, tmp_path / 'run.csv'))
    assert list(back) == names + ['extra']
    for name, col in rec.columns.items():
        np.testing.assert_array_equal(back[name], col.astype(float), err_msg=name)


# -- Ctrl-C and SIGTERM: the run stops, what it ran is written, exit 130 ---------------------
def _interrupted(out: Path, signum: int, *extra: str) -> tuple:
    """
    Start a 60 s ``skate run --out OUT``, signal it once 6 % (3.3 s) has run; its end.

    Its stderr is a terminal (a pty) so that it draws its progress bar, which says how far
    it got whatever the machine's load. Returns ``(exit code, stderr text, stdout text)``.
    """
    master, slave = os.openpty()
    stdout = out.parent / f'{out.name}.stdout'
    with stdout.open('w') as sink:
        proc = subprocess.Popen([sys.executable, '-m', 'skate_ros', 'run', '--duration', '60',
                                 '--out', str(out), *extra], cwd=ROOT, stdout=sink,
                                stderr=slave, stdin=subprocess.DEVNULL)
    os.close(slave)
    text, sent, deadline = '', False, time.monotonic() + 600.0
    try:
        while time.monotonic() < deadline:
            ready, _, _ = select.select([master], [], [], 1.0)
            if ready:
                try:
                    chunk = os.read(master, 4096)
                except OSError:           # the child closed its end: it has exited
                    chunk = b''
                if not chunk and proc.poll() is not None:
                    break
                text += chunk.decode(errors='replace')
            elif proc.poll() is not None:
                break
            shares = [int(p) for p in re.findall(r'(\d+)%', text)]
            if not sent and shares and max(shares) >= 6:    # rounded: 5.5 % at least
                proc.send_signal(signum)
                sent = True
        code = proc.wait(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
        os.close(master)
    assert sent, f'the run showed no progress to 6 %: {text[-400:]!r}'
    return code, text, stdout.read_text()


def _assert_run_kept(out: Path, stderr: str, name: str) -> dict:
    assert 'Traceback' not in stderr, stderr
    assert f'{name}: the run stopped at' in stderr, stderr
    summary = json.loads((out / 'summary.json').read_text())
    assert summary['interrupted'] is True
    assert 3.0 <= summary['sim_time_s'] < 60.0, summary['sim_time_s']
    columns = read_run_csv(out / 'run.csv')
    # One row a control tick (200 Hz) up to where it stopped, the last within a tick.
    t = columns['time_s']
    assert len(t) == pytest.approx(summary['sim_time_s'] * 200, abs=1)
    assert summary['sim_time_s'] - t[-1] <= 0.0051
    assert np.all(np.isfinite(columns['x_m']))
    return summary


def test_ctrl_c_stops_the_run_and_writes_what_ran(tmp_path, drawn_png):
    """SIGINT 3 s in: exit 130, its CSV, summary.json (interrupted) and plots written."""
    out = tmp_path / 'run'
    code, stderr, stdout = _interrupted(out, signal.SIGINT)
    assert code == 130, stderr
    summary = _assert_run_kept(out, stderr, 'SIGINT')
    assert 'INTERRUPTED' in stdout.splitlines()[0]
    assert f'{summary["sim_time_s"]:.2f} s simulated' in stdout
    for png in ('d_path.png', 'speed.png', 'eq17.png', 'path.png'):
        drawn_png(out / png)


def test_sigterm_stops_the_run_and_writes_what_ran(tmp_path):
    """SIGTERM (a polite kill) does as Ctrl-C: exit 130, CSV, summary and run.mcap written."""
    out = tmp_path / 'run'
    code, stderr, stdout = _interrupted(out, signal.SIGTERM, '--no-plots')
    assert code == 130, stderr
    summary = _assert_run_kept(out, stderr, 'SIGTERM')
    assert 'INTERRUPTED' in stdout.splitlines()[0]
    assert f'wrote           {out / "summary.json"}' in stdout
    assert sorted(p.name for p in out.iterdir()) == ['run.csv', 'run.mcap', 'summary.json']
    assert summary['distance_m'] > 0.0


def test_a_short_interrupted_run_summarises_and_writes_without_error(tmp_path, drawn_png):
    """
    Stopped 0.05 s in (still calibrating, no stroke yet), its summary and files hold.

    The last-5-s speed is over what ran; the plots are drawn from its ten rows.
    """
    from skate_ros.app.commands import format_summary, write_outputs
    from skate_ros.run.runner import run_skating
    calls = []

    def stop() -> bool:
        calls.append(1)
        return len(calls) >= 10
    summary, record = run_skating(RunOptions(duration_s=20.0), stop=stop)
    assert summary['interrupted'] is True and len(record) == 10
    assert summary['sim_time_s'] == pytest.approx(0.05)
    text = format_summary(summary)
    assert 'INTERRUPTED' in text and 'last 0.05 s' in text
    files = write_outputs(summary, record, tmp_path)
    assert json.loads((tmp_path / 'summary.json').read_text())['interrupted'] is True
    assert len(read_run_csv(tmp_path / 'run.csv')['time_s']) == 10
    assert len(files) >= 8


def test_the_signal_handlers_are_the_callers_again_after_the_run():
    """A SignalStop puts back the handlers it found; inside it a first SIGINT asks to stop."""
    seen = []

    def mine(signum, frame):
        seen.append(signum)
    term = signal.getsignal(signal.SIGTERM)
    before = signal.signal(signal.SIGINT, mine)
    try:
        with SignalStop() as stop:
            assert not stop.requested()
            os.kill(os.getpid(), signal.SIGINT)
            assert stop.requested() and stop.name == 'SIGINT'
            with pytest.raises(KeyboardInterrupt):    # a second one: abort
                os.kill(os.getpid(), signal.SIGTERM)
        assert signal.getsignal(signal.SIGINT) is mine and seen == []
        assert signal.getsignal(signal.SIGTERM) == term
        os.kill(os.getpid(), signal.SIGINT)
        assert seen == [signal.SIGINT]
    finally:
        signal.signal(signal.SIGINT, before)
