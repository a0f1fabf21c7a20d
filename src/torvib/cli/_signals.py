"""The stop signals of the torvib command: SIGTERM and SIGHUP are handled as Ctrl-C is.

Python turns SIGINT (Ctrl-C) into KeyboardInterrupt; by default SIGTERM (``kill``, a batch
system's time limit) and SIGHUP (a closed terminal) end the process at once, and a file in
the middle of its write leaves its temporary file behind. While :func:`handled` runs, each of
the three raises an exception where the main thread is (:class:`Terminated` for SIGTERM and
SIGHUP), so that every ``finally`` runs and the temporary file is removed; inside the edges
of a write (:mod:`torvib.model._reading._held`) the exception waits for the edge's end.
The command then exits with 128 + the signal's number, as a shell reports a process a signal
ended: 130 (SIGINT), 143 (SIGTERM), 129 (SIGHUP).

A signal ignored when torvib starts (``nohup``, a background job of a script) stays ignored.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator

from ..model._reading._held import defer

STOPS = ("SIGINT", "SIGTERM", "SIGHUP")
"""The signals handled, by name (SIGHUP is not on every platform)."""


class Terminated(BaseException):  # noqa: N818 - named as KeyboardInterrupt is: what happened
    """SIGTERM or SIGHUP, raised as KeyboardInterrupt is for SIGINT (not an Exception: no
    ``except Exception`` of the work swallows it)."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum

    @property
    def name(self) -> str:
        """The signal's name, such as ``SIGTERM``."""
        return signal.Signals(self.signum).name

    @property
    def status(self) -> int:
        """The exit status: 128 + the signal's number."""
        return 128 + self.signum


def _stop(signum: int, frame: object) -> None:
    """The handler: the signal's exception, now or at the end of a held section."""
    stop = KeyboardInterrupt() if signum == signal.SIGINT else Terminated(signum)
    if not defer(stop):
        raise stop


@contextlib.contextmanager
def handled() -> Iterator[None]:
    """Within: SIGINT, SIGTERM and SIGHUP raise (see the module); the previous handlers come
    back at the end. Outside the main thread (where Python sets no handler) it does nothing."""
    previous = {}
    if threading.current_thread() is threading.main_thread():
        for name in STOPS:
            number = getattr(signal, name, None)
            if number is not None and signal.getsignal(number) not in (signal.SIG_IGN, None):
                previous[number] = signal.signal(number, _stop)
    try:
        yield
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler)
