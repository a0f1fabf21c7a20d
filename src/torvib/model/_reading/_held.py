"""Sections of work that a stop signal does not cut in two: the edges of a file's write.

The command line turns Ctrl-C, SIGTERM and SIGHUP into exceptions raised wherever the main
thread is (:mod:`torvib.cli._signals`). One raised between the creation of a temporary file
and the ``try`` that removes it, or inside that ``finally`` before its ``unlink``, would leave
the temporary file behind. Inside :func:`held` the handler hands its exception to
:func:`defer` instead, and the section raises it at its end; :func:`let_through` reopens a
held section for work that may take long (writing the file's body), so that a stop waits
only for steps of microseconds (create, rename, remove).

Only the main thread holds: Python runs signal handlers there alone, and an exception kept
for a section of another thread would end that thread, not the command.
"""

from __future__ import annotations

import contextlib
import threading
from collections.abc import Iterator


class _State:
    depth = 0
    """Held sections open in the main thread."""
    pending: BaseException | None = None
    """The first stop that arrived inside them, raised when the last one ends."""


_STATE = _State()


def _in_main_thread() -> bool:
    return threading.current_thread() is threading.main_thread()


@contextlib.contextmanager
def held() -> Iterator[None]:
    """A section that a stop signal does not cut: its exception is raised at the end."""
    if not _in_main_thread():
        yield
        return
    _STATE.depth += 1
    try:
        yield
    finally:
        _STATE.depth -= 1
        if _STATE.depth == 0:
            _raise_pending()


@contextlib.contextmanager
def let_through() -> Iterator[None]:
    """Inside a held section, a part that a stop may cut (a stop kept so far is raised now)."""
    if not _in_main_thread():
        yield
        return
    depth, _STATE.depth = _STATE.depth, 0
    try:
        _raise_pending()
        yield
    finally:
        _STATE.depth = depth


def defer(stop: BaseException) -> bool:
    """Keep ``stop`` for the end of the held section now running; False where none runs."""
    if _STATE.depth == 0 or not _in_main_thread():
        return False
    if _STATE.pending is None:
        _STATE.pending = stop
    return True


def _raise_pending() -> None:
    stop, _STATE.pending = _STATE.pending, None
    if stop is not None:
        raise stop
