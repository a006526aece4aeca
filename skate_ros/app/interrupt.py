"""
Stopping a run on Ctrl-C (SIGINT) or SIGTERM at its next tick, rather than losing it.

:class:`SignalStop` is a context manager: inside it the first SIGINT or SIGTERM only sets
a flag, which a run asks after each tick (``SkateRun.run(stop=...)``) and then ends there,
so what was simulated can still be summarised and written. A second signal raises
KeyboardInterrupt (it may abort the writing), as does the first once
:meth:`SignalStop.abort_on_signal` has said that the run is over. On leaving, the handlers
that were there before are put back: a program that uses the run as a library keeps its
own.
"""

import signal
import threading
from types import FrameType
from typing import Dict, Optional

#: The signals that stop a run: the terminal's Ctrl-C and a polite kill (systemd, docker).
SIGNALS = (signal.SIGINT, signal.SIGTERM)
#: The exit code of a command stopped by a signal, as shells report SIGINT (128 + 2).
EXIT_INTERRUPTED = 130


class SignalStop:
    """
    Within ``with``: SIGINT or SIGTERM asks the run to stop; a second one interrupts.

    Outside the main thread (where Python cannot install handlers) it installs none, and
    :meth:`requested` stays False.
    """

    def __init__(self) -> None:
        """Make the stop, not yet installed."""
        self.signum: Optional[int] = None
        self._abort = False
        self._previous: Dict[int, object] = {}

    def requested(self) -> bool:
        """Return True once a signal has asked the run to stop."""
        return self.signum is not None

    @property
    def name(self) -> Optional[str]:
        """Return the name of the signal that asked to stop ('SIGINT', ...), else None."""
        return None if self.signum is None else signal.Signals(self.signum).name

    def abort_on_signal(self) -> None:
        """From now on (the run is over: its outputs are being written) a signal interrupts."""
        self._abort = True

    def _handle(self, signum: int, frame: Optional[FrameType]) -> None:
        if self._abort or self.signum is not None:
            raise KeyboardInterrupt
        self.signum = signum

    def __enter__(self) -> 'SignalStop':
        """Install the handlers, keeping the ones they replace."""
        if threading.current_thread() is threading.main_thread():
            for sig in SIGNALS:
                self._previous[sig] = signal.signal(sig, self._handle)
        return self

    def __exit__(self, *exc) -> None:
        """Put back the handlers that were there before."""
        for sig, handler in self._previous.items():
            # None: a handler not set from Python; the default is the nearest to it.
            signal.signal(sig, signal.SIG_DFL if handler is None else handler)
        self._previous = {}
