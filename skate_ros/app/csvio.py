"""
A run's record as CSV: one row per sample, one column per record column.

The header row holds the column names in the record's order. Integer columns (the gait
step, flags) are written as integers; every other value as ``repr(float(v))``, the
shortest text that reads back to the same double, so ``nan``, ``inf`` and ``-inf``
round-trip as well. Reading gives float arrays, one per column. Units are in the column
names (``_m``, ``_mps``, ``_n``, ...; see skate_ros.run.runner).
"""

import collections.abc
import csv
from numbers import Integral
from pathlib import Path
from typing import Dict, Iterable, Iterator, List, Mapping, Sequence, TYPE_CHECKING, Union

import numpy as np

if TYPE_CHECKING:  # pragma: no cover - typing only; runner imports pybullet
    from skate_ros.run.runner import RunRecord

#: What the plotting functions accept: a RunRecord, or columns such as read_run_csv's.
Columns = Union['RunRecord', Mapping[str, Sequence[float]]]


class _RecordColumns(collections.abc.Mapping):
    """A RunRecord's columns by name, each made (as floats) only when first asked for."""

    def __init__(self, record: 'RunRecord') -> None:
        self._record = record
        self._names = record.column_names
        self._made: Dict[str, np.ndarray] = {}

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in self._made:
            if name not in self._names:
                raise KeyError(name)
            self._made[name] = self._record.array(name)
        return self._made[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._names)

    def __len__(self) -> int:
        return len(self._names)


def as_arrays(record: Columns) -> Mapping[str, np.ndarray]:
    """
    Return a record's columns (a RunRecord's, or a mapping's) as float arrays, in order.

    A RunRecord's are made as they are read: a figure of a long run copies the columns it
    draws, not the record.
    """
    if hasattr(record, 'column_names') and hasattr(record, 'array'):
        return _RecordColumns(record)
    columns = getattr(record, 'columns', record)
    return {str(k): np.asarray(v, dtype=float) for k, v in columns.items()}


def _text(value) -> str:
    """Return one CSV cell: integers as integers, other numbers with repr precision."""
    if isinstance(value, (bool, np.bool_, Integral)):
        return str(int(value))
    return repr(float(value))


def write_run_csv(record: 'RunRecord', path: Union[str, Path]) -> Path:
    """
    Write every column of ``record.columns`` to a CSV file at ``path`` and return it.

    The header is the column names in order; a row per sample. A RunRecord is written
    block by block (:meth:`~skate_ros.run.runner.RunRecord.blocks`), without a copy of it.
    Parent folders are created. Raises ValueError when the columns differ in length.
    """
    path = Path(path)
    if hasattr(record, 'blocks') and hasattr(record, 'column_names'):
        names: List[str] = list(record.column_names)
        blocks: Iterable[Mapping[str, Sequence]] = record.blocks()
    else:
        columns = getattr(record, 'columns', record)
        names = list(columns)
        lengths = {len(columns[n]) for n in names}
        if len(lengths) > 1:
            sizes = ', '.join(f'{n}={len(columns[n])}' for n in names)
            raise ValueError(f'record columns differ in length: {sizes}')
        blocks = [columns]
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open('w', newline='') as f:
        writer = csv.writer(f)
        writer.writerow(names)
        for block in blocks:
            for row in zip(*(block[n] for n in names)):
                writer.writerow([_text(v) for v in row])
    return path


def read_run_csv(path: Union[str, Path]) -> Dict[str, np.ndarray]:
    """
    Read a CSV written by :func:`write_run_csv`: column name -> float array, in order.

    Raises ValueError on a file without a header, a duplicate column name, a row of the
    wrong width or a cell that is not a number.
    """
    path = Path(path)
    with path.open(newline='') as f:
        reader = csv.reader(f)
        try:
            names = next(reader)
        except StopIteration:
            raise ValueError(f'{path}: empty file, expected a header row') from None
        if len(set(names)) != len(names):
            raise ValueError(f'{path}: duplicate column names in the header')
        rows = []
        for line, row in enumerate(reader, start=2):
            if len(row) != len(names):
                raise ValueError(
                    f'{path}:{line}: {len(row)} values, expected {len(names)}')
            try:
                rows.append([float(v) for v in row])
            except ValueError as exc:
                raise ValueError(f'{path}:{line}: {exc}') from None
    data = np.array(rows, dtype=float).reshape(len(rows), len(names))
    return {name: data[:, i].copy() for i, name in enumerate(names)}
