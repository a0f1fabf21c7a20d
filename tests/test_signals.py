"""SIGTERM and SIGHUP are handled as Ctrl-C (SIGINT) is: the temporary file of a write in
progress is removed, the target keeps its old content (or stays absent), one line on stderr,
exit status 128 + the signal's number (130, 143, 129).

Each run is a subprocess stopped at a known point: a hook put into it writes a marker on
stdout and blocks (on its stdin) or sends the signal to itself; the test waits for the
marker, never for a time.
"""

from __future__ import annotations

import signal
import subprocess
import sys
import time

import pytest

from .conftest import MILL
from .test_file_races import TIMEOUT, leftovers, wait_for

STOPS = [(signal.SIGINT, 130, "torvib: interrupted\n"),
         (signal.SIGTERM, 143, "torvib: terminated (SIGTERM)\n"),
         (signal.SIGHUP, 129, "torvib: terminated (SIGHUP)\n")]

STALL_IN_THE_HISTORY = """
import csv, sys
real = csv.writer

class Stalling:  # the history's writer: after its second row, say so and wait
    def __init__(self, stream, **options):
        self.writer, self.rows = real(stream, **options), 0

    def writerow(self, row):
        self.writer.writerow(row)
        self.rows += 1
        if self.rows == 2:
            print("writing the history", flush=True)
            sys.stdin.readline()

csv.writer = Stalling
from torvib.cli import main
sys.exit(main(sys.argv[1:]))
"""


@pytest.fixture
def model(tmp_path):
    path = tmp_path / "mine.yaml"
    path.write_bytes(MILL.read_bytes())
    return path


def stopped(code: str, argv: list[str], stop: signal.Signals, cwd) -> subprocess.Popen:
    """Run ``code`` with ``argv``, wait for its marker, send ``stop``; return it ended."""
    process = subprocess.Popen([sys.executable, "-c", code, *argv], stdin=subprocess.PIPE,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=cwd)
    try:
        wait_for(process, b"writing the history\n", time.monotonic() + TIMEOUT)
        process.send_signal(stop)
        _, err = process.communicate(timeout=TIMEOUT)
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
    process.stderr_text = err.decode()  # type: ignore[attr-defined]
    return process


@pytest.mark.parametrize(("stop", "status", "message"), STOPS,
                         ids=[s.name for s, _, _ in STOPS])
def test_a_signal_while_the_history_is_written_leaves_no_temporary(model, tmp_path, stop,
                                                                    status, message):
    target = tmp_path / "history.csv"
    process = stopped(STALL_IN_THE_HISTORY, ["transient", str(model), "--duration", "0.05",
                                             "--history", str(target)], stop, tmp_path)
    assert process.returncode == status, process.stderr_text
    assert process.stderr_text.endswith(message), process.stderr_text
    assert "Traceback" not in process.stderr_text
    assert not target.exists()
    assert leftovers(tmp_path) == []


def test_a_replaced_file_keeps_its_old_content_when_stopped(model, tmp_path):
    target = tmp_path / "history.csv"
    target.write_text("the old history\n")
    process = stopped(STALL_IN_THE_HISTORY, ["transient", str(model), "--duration", "0.05",
                                             "--history", str(target), "--force"],
                      signal.SIGTERM, tmp_path)
    assert process.returncode == 143, process.stderr_text
    assert target.read_text() == "the old history\n"
    assert leftovers(tmp_path) == []


# A signal at the edges of a write: right after the temporary file is made, and right before
# it is removed. Each hook sends the signal to its own process, so it arrives exactly there.
SIGNAL_AT = """
import os, signal, sys, tempfile
where = sys.argv.pop(1)
made, unlink = tempfile.mkstemp, os.unlink

def mkstemp(*args, **kwargs):  # the temporary file exists: a signal now
    result = made(*args, **kwargs)
    if where == "made":
        os.kill(os.getpid(), signal.SIGTERM)
    return result

def remove(path, *args, **kwargs):  # the temporary file is about to go: a signal now
    if where == "removed" and str(path).endswith(".tmp"):
        os.kill(os.getpid(), signal.SIGTERM)
    return unlink(path, *args, **kwargs)

tempfile.mkstemp, os.unlink = mkstemp, remove
from torvib.cli import main
sys.exit(main(sys.argv[1:]))
"""


@pytest.mark.parametrize("where", ["made", "removed"])
def test_a_signal_at_the_edges_of_a_write_leaves_no_temporary(model, tmp_path, where):
    target = tmp_path / "out.json"
    process = subprocess.run([sys.executable, "-c", SIGNAL_AT, where, "check", str(model),
                              "--json", str(target)], capture_output=True, text=True,
                             cwd=tmp_path, timeout=TIMEOUT, check=False)
    assert process.returncode == 143, process.stderr
    assert process.stderr.endswith("torvib: terminated (SIGTERM)\n"), process.stderr
    assert leftovers(tmp_path) == []
    if target.exists():  # the signal came after the file was whole: it is the whole file
        assert target.read_text().rstrip().endswith("}")


IGNORED = """
import os, signal, sys, tempfile
signal.signal(signal.SIGHUP, signal.SIG_IGN)  # as `nohup` starts a command
made = tempfile.mkstemp

def mkstemp(*args, **kwargs):  # a SIGHUP while the file is written
    result = made(*args, **kwargs)
    os.kill(os.getpid(), signal.SIGHUP)
    return result

tempfile.mkstemp = mkstemp
from torvib.cli import main
sys.exit(main(sys.argv[1:]))
"""


def test_an_ignored_signal_stays_ignored(model, tmp_path):
    """``nohup torvib ...``: SIGHUP is ignored when torvib starts, and stays ignored."""
    target = tmp_path / "out.json"
    process = subprocess.run([sys.executable, "-c", IGNORED, "check", str(model), "--json",
                              str(target)], capture_output=True, text=True, cwd=tmp_path,
                             timeout=TIMEOUT, check=False)
    assert process.returncode == 0, process.stderr
    assert target.read_text().rstrip().endswith("}")
    assert leftovers(tmp_path) == []


def test_the_handlers_are_restored_after_main(model, capsys):
    from torvib.cli import main

    before = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)}
    assert main(["check", str(model)]) == 0
    assert {s: signal.getsignal(s) for s in before} == before


def test_a_stop_inside_a_held_section_is_raised_at_its_end():
    from torvib.model._reading._held import defer, held, let_through

    steps = []
    with pytest.raises(KeyboardInterrupt), held():
        assert defer(KeyboardInterrupt())  # the handler's exception, kept
        steps.append("after the stop")  # the section goes on to its end
        with held():  # a nested section does not raise it: the outer one does
            pass
        steps.append("after the nested section")
    assert steps == ["after the stop", "after the nested section"]
    assert not defer(KeyboardInterrupt())  # no section runs: the handler raises at once
    with pytest.raises(KeyboardInterrupt), held():
        defer(KeyboardInterrupt())
        with let_through():  # a part a stop may cut: a kept stop is raised on entry
            steps.append("never")
    assert "never" not in steps


def test_a_held_section_of_another_thread_keeps_no_stop():
    """Signal handlers run in the main thread only: a worker's write does not hold them."""
    import threading

    from torvib.model._reading._held import defer, held

    seen = []

    def worker():
        with held():
            seen.append(defer(KeyboardInterrupt()))

    thread = threading.Thread(target=worker)
    thread.start()
    thread.join()
    assert seen == [False]
