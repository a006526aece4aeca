"""
The convergence plot of a ``skate tune`` study (matplotlib, Agg: headless).

Per generation the best and the median objective of its candidates, and the best so far;
generation 0 is the configuration the study started from.
"""

from pathlib import Path
from typing import Dict, List, Union

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402
import numpy as np  # noqa: E402


def plot_convergence(objectives: Dict[int, List[float]], path: Union[str, Path],
                     title: str = 'skate tune') -> Path:
    """
    Write the convergence plot of ``objectives`` to ``path`` (PNG) and return the path.

    :param objectives: generation -> its candidates' objectives [m/s, higher is better].
    """
    gens = sorted(objectives)
    best = np.array([max(objectives[g]) for g in gens])
    median = np.array([float(np.median(objectives[g])) for g in gens])
    fig, ax = plt.subplots(figsize=(7.0, 4.0))
    ax.plot(gens, best, 'o-', color='#08519c', label='best of the generation')
    ax.plot(gens, median, 's--', color='#6baed6', label='median of the generation')
    ax.plot(gens, np.maximum.accumulate(best), '-', color='#a50f15', lw=2.0, alpha=0.6,
            label='best so far')
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel('generation (0: the starting configuration)')
    ax.set_ylabel('objective [m/s]')
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(loc='lower right', fontsize=8)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
