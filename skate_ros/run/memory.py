"""The memory this machine has free for a run, as the kernel reports it."""

import os
from typing import Optional


def available_bytes(meminfo: str = '/proc/meminfo') -> Optional[int]:
    """
    Return the memory [bytes] that can be had without swapping, or None if unknown.

    Linux's ``MemAvailable`` (free memory and the caches it can drop), else the free
    physical pages of ``os.sysconf``.
    """
    try:
        with open(meminfo) as f:
            for line in f:
                if line.startswith('MemAvailable:'):
                    return int(line.split()[1]) * 1024      # given in kB
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf('SC_AVPHYS_PAGES') * os.sysconf('SC_PAGE_SIZE')
    except (AttributeError, ValueError, OSError):
        return None


def format_bytes(n: float) -> str:
    """Return ``n`` bytes as text in binary units ('340 MiB', '85.9 TiB')."""
    units = ('B', 'KiB', 'MiB', 'GiB', 'TiB', 'PiB', 'EiB')
    k = 0
    while abs(n) >= 1024 and k < len(units) - 1:
        n /= 1024.0
        k += 1
    return f'{n:.0f} {units[k]}' if k == 0 or abs(n) >= 100 else f'{n:.1f} {units[k]}'
