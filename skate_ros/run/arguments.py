"""
Checks of the ``skate`` subcommands' values, each naming its flag and what is wrong.

Each raises :class:`~skate_ros.robot.config.ConfigError`, which ``skate`` prints as
``skate: error: <message>`` with exit code 2 (argparse's convention), before anything
is simulated.
"""

import math
from pathlib import Path
import tempfile
from typing import Optional, Union

from skate_ros.robot.config import ConfigError

#: The largest seed: numpy's seed range (``numpy.random.RandomState``) is 0 to 2**32 - 1.
SEED_MAX = 2 ** 32 - 1


def check_seed(seed: int, flag: str = '--seed') -> int:
    """Return ``seed`` if it is a whole number from 0 to :data:`SEED_MAX`."""
    if not 0 <= seed <= SEED_MAX:
        raise ConfigError(f'{flag} must be a whole number from 0 to {SEED_MAX} (2**32 - 1, '
                          f"numpy's seed range), got {seed}")
    return int(seed)


def check_duration(duration_s: float, flag: str = '--duration') -> float:
    """Return ``duration_s`` [s] if it is finite and > 0."""
    if not (math.isfinite(duration_s) and duration_s > 0):
        raise ConfigError(f'{flag} must be a finite number of seconds > 0, got {duration_s:g}')
    return float(duration_s)


def check_finite(value: Optional[float], flag: str, unit: str) -> Optional[float]:
    """Return ``value`` if it is None or finite (``unit``: its unit, for the message)."""
    if value is not None and not math.isfinite(value):
        raise ConfigError(f'{flag} must be a finite number [{unit}], got {value:g}')
    return value


def prepare_out_dir(path: Union[str, Path], flag: str = '--out') -> Path:
    """
    Make the output folder ``path`` (and its parents) and check that a file can be made in it.

    The check writes (and removes) a temporary file, so it holds for any user, root too,
    and on read-only or full file systems. Returns the folder.
    """
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise ConfigError(f'{flag} {path}: exists and is not a folder')
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise ConfigError(f'{flag} {path}: cannot make the folder '
                          f'({err.strerror or err})') from None
    try:
        with tempfile.TemporaryFile(dir=out):
            pass
    except OSError as err:
        raise ConfigError(f'{flag} {path}: cannot write in the folder '
                          f'({err.strerror or err})') from None
    return out
