"""
Benchmark: the memory a long ``skate run`` takes, from a real short run and an hour's data.

An hour's run takes some 20 minutes of a quiet core, too long for a shared machine, so the
hour is measured in two parts, each in its own process (peak RSS from getrusage):

- ``run``: a real ``skate run --duration S --out DIR`` (default 20 s): the process's
  fixed cost (pybullet, numpy, matplotlib) and its peak, the plots' workers apart;
- ``hour``: a real SkateRun for ``--hours`` (default 1) whose ticks are not simulated:
  its record gets the hour's rows (720,000 at 200 Hz, the real 59 columns) and its
  monitor as many samples, then it finishes as a run does (the monitor's terms added to
  the record, the summary) and ``skate run``'s writer writes its CSV, summary and (with
  ``--plots``) its eight figures. Its peak RSS, less its RSS before the rows, is what an
  hour adds; the record's own bytes and runner.memory_estimate_bytes are printed beside.

Usage::

    python3 bench/bench_memory.py [--duration 20] [--hours 1] [--plots] [--record]
"""

import argparse
from array import array
import json
from pathlib import Path
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # run from a checkout

MIB = 2.0 ** 20


def rss_bytes() -> float:
    """Return this process's resident memory now [bytes] (Linux /proc)."""
    with open('/proc/self/status') as f:
        for line in f:
            if line.startswith('VmRSS:'):
                return float(line.split()[1]) * 1024
    return float('nan')  # pragma: no cover - not Linux


def peak_bytes(who: int = resource.RUSAGE_SELF) -> float:
    """Return the peak resident memory of this process (or its largest child) [bytes]."""
    return resource.getrusage(who).ru_maxrss * 1024.0


def part_run(duration_s: float, plots: bool) -> dict:
    """Run ``skate run`` here for real; return its peak RSS and the plot workers'."""
    from skate_ros.app.cli import main
    with tempfile.TemporaryDirectory() as out:
        argv = ['run', '--duration', f'{duration_s:g}', '--out', out, '--json']
        code = main(argv + ([] if plots else ['--no-plots']))
    return {'code': code, 'peak_mib': peak_bytes() / MIB,
            'workers_peak_mib': peak_bytes(resource.RUSAGE_CHILDREN) / MIB}


def part_hour(hours: float, plots: bool) -> dict:
    """Fill a real SkateRun with ``hours`` of rows and samples, finish it and write it."""
    from skate_ros.app.commands import write_outputs
    from skate_ros.run.runner import memory_estimate_bytes, RunOptions, SkateRun
    options = RunOptions(duration_s=3600.0 * hours)
    run = SkateRun(options)
    run.start()
    n = run.n_ticks
    before = rss_bytes()
    t0 = time.perf_counter()
    row = np.linspace(0.0, 1.0, len(run.record.names))
    rec = run.record
    for k in range(n):
        r = rec.row()
        r[:] = row
        r[0] = k * run._tick_s            # time_s: the summary's windows need it
        r[1] = 1 + (k // 100) % 6          # step
    run._tick_rows = array('q', range(n))
    forces = {'left': (3.0, 1.0, 120.0), 'right': (2.0, -1.0, 110.0)}
    axes = {'left': (1.0, 0.1, 0.0), 'right': (1.0, -0.1, 0.0)}
    wheels = {'left': (25.0, 25.0), 'right': (24.0, 24.0)}
    observe = run.monitor.observe
    for k in range(n):
        observe(1 + (k // 100) % 6, forces, axes, wheels, (1.0, 0.01, 0.0), (1.0, 0.0, 0.0),
                0.0)
    filled = rss_bytes()
    summary = run.finish()
    finished = rss_bytes()
    run.close()
    record_mib = rec.nbytes / MIB
    with tempfile.TemporaryDirectory() as out:
        t1 = time.perf_counter()
        write_outputs(summary, rec, Path(out), plots=plots)
        write_s = time.perf_counter() - t1
    return {'ticks': n, 'before_mib': before / MIB, 'filled_mib': filled / MIB,
            'finished_mib': finished / MIB, 'peak_mib': peak_bytes() / MIB,
            'workers_peak_mib': peak_bytes(resource.RUSAGE_CHILDREN) / MIB,
            'record_mib': record_mib,
            'estimate_mib': memory_estimate_bytes(options, run.robot) / MIB,
            'fill_s': t1 - t0,
            'write_s': write_s}


def _child(part: str, args: argparse.Namespace) -> dict:
    cmd = [sys.executable, __file__, '--part', part, '--duration', str(args.duration),
           '--hours', str(args.hours)] + (['--plots'] if args.plots else [])
    done = subprocess.run(cmd, capture_output=True, text=True, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main() -> None:
    """Measure both parts in their own processes and print (and optionally record) them."""
    p = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    p.add_argument('--duration', type=float, default=20.0, help='the real run [s]')
    p.add_argument('--hours', type=float, default=1.0, help="the filled run's length [h]")
    p.add_argument('--plots', action='store_true', help='draw the figures too')
    p.add_argument('--record', action='store_true', help='write bench/RESULTS.md#memory')
    p.add_argument('--part', choices=('run', 'hour'), help=argparse.SUPPRESS)
    args = p.parse_args()
    if args.part == 'run':
        print(json.dumps(part_run(args.duration, args.plots)))
        return
    if args.part == 'hour':
        print(json.dumps(part_hour(args.hours, args.plots)))
        return
    real, hour = _child('run', args), _child('hour', args)
    grown = hour['peak_mib'] - hour['before_mib']
    total = real['peak_mib'] + grown
    print(f'real {args.duration:g} s run: peak RSS {real["peak_mib"]:.0f} MiB'
          f' (plot workers {real["workers_peak_mib"]:.0f} MiB)')
    print(f'{args.hours:g} h filled: {hour["ticks"]} ticks; RSS {hour["before_mib"]:.0f} MiB '
          f'before, {hour["filled_mib"]:.0f} filled, {hour["finished_mib"]:.0f} finished, peak '
          f'{hour["peak_mib"]:.0f} (plot workers {hour["workers_peak_mib"]:.0f}); the record '
          f'{hour["record_mib"]:.0f} MiB, the estimate {hour["estimate_mib"]:.0f} MiB; '
          f'writing {hour["write_s"]:.1f} s')
    print(f'{args.hours:g} h run, extrapolated: {real["peak_mib"]:.0f} + {grown:.0f} = '
          f'{total:.0f} MiB peak RSS')
    if args.record:
        from results import record
        rows = [{'what': f'peak RSS of a real {args.duration:g} s skate run [MiB]',
                 'measured': real['peak_mib'], 'goal': None},
                {'what': f'peak RSS added by {args.hours:g} h of rows and samples, finished '
                         'and written [MiB]', 'measured': grown, 'goal': None},
                {'what': f'a {args.hours:g} h run, extrapolated [MiB]', 'measured': total,
                 'goal': '< 1024'}]
        note = (f"The record alone: {hour['record_mib']:.0f} MiB for {hour['ticks']} rows; "
                f"runner.memory_estimate_bytes says {hour['estimate_mib']:.0f} MiB. Writing "
                f"the hour's CSV, summary{' and figures' if args.plots else ''} took "
                f"{hour['write_s']:.0f} s.")
        if args.plots:
            rows.append({'what': f'the largest plot worker of the {args.hours:g} h run, '
                                 'pages shared with the run counted [MiB]',
                         'measured': hour['workers_peak_mib'], 'goal': None})
        cmd = 'python3 bench/bench_memory.py' + (' --plots' if args.plots else '')
        print(record('memory', rows, cmd, note=note))


if __name__ == '__main__':
    main()
