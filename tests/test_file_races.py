"""No output is clobbered at the moment of writing: a file that appears after the check (by
another process, or a second torvib writing the same new file) is kept without --force, and
the command that lost the race exits 2 naming the file.

The races are real: a file created between the check and the write by a hook put into the
command (in-process), and two torvib processes held at a barrier after their checks, then
let go together (subprocesses; the barrier is a line each writes on stdout and a line the
test writes to each stdin, so nothing depends on sleeping or on one machine's timing).
"""

from __future__ import annotations

import json
import os
import select
import subprocess
import sys
import time

import pytest

from torvib.cli import _files, main
from torvib.model._reading._safe_io import write_atomic

from .conftest import MILL

TIMEOUT = 120.0
"""Bound of each subprocess step [s]: far above the ~2 s a run takes on a loaded machine."""


@pytest.fixture
def model(tmp_path):
    path = tmp_path / "mine.yaml"
    path.write_bytes(MILL.read_bytes())
    return path


def error_lines(err: str) -> list[str]:
    lines = err.strip().splitlines()
    assert "Traceback" not in err, err
    return [line for line in lines if line.startswith("torvib: error:")]


def leftovers(folder) -> list[str]:
    """Temporary files left in ``folder`` (their names start with a dot)."""
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


def someone_writes_after_the_check(monkeypatch, target, text: str) -> None:
    """Let the command check its outputs, then create ``target`` as another process would."""
    real = _files.check_outputs

    def check_then_write(args):
        real(args)
        assert not target.exists()  # the check saw no file: the race is between check and write
        target.write_text(text)

    monkeypatch.setattr(_files, "check_outputs", check_then_write)


@pytest.mark.parametrize(("argv", "name", "flag"), [
    (["check", "{m}", "--json", "{t}"], "out.json", "--json"),
    (["draw", "{m}", "-o", "{t}"], "out.svg", "-o/--output"),
    (["transient", "{m}", "--duration", "0.05", "--history", "{t}"], "out.csv", "--history"),
    (["tune", "{m}", "--vary", "pencoflex.stiffness=1MN*m/rad:5MN*m/rad", "--quiet", "-o",
      "{t}"], "out.yaml", "-o/--output"),
])
def test_a_file_created_after_the_check_is_kept(model, tmp_path, capsys, monkeypatch, argv,
                                                name, flag):
    target = tmp_path / name
    someone_writes_after_the_check(monkeypatch, target, "someone else's file\n")
    assert main([a.format(m=model, t=target) for a in argv]) == 2
    [line] = error_lines(capsys.readouterr().err)
    assert f"{flag} {target}:" in line and "add --force to replace it" in line, line
    assert target.read_text() == "someone else's file\n"
    assert leftovers(tmp_path) == []


def test_with_force_a_file_created_after_the_check_is_replaced(model, tmp_path, monkeypatch):
    target = tmp_path / "out.json"
    someone_writes_after_the_check(monkeypatch, target, "someone else's file\n")
    assert main(["check", str(model), "--json", str(target), "--force"]) == 0
    assert json.loads(target.read_text())["model"].startswith("Cement mill")
    assert leftovers(tmp_path) == []


def test_a_symlink_created_after_the_check_is_not_followed_or_replaced(model, tmp_path,
                                                                       monkeypatch, capsys):
    victim = tmp_path / "victim.txt"
    victim.write_text("precious")
    target = tmp_path / "out.json"
    real = _files.check_outputs

    def check_then_link(args):
        real(args)
        target.symlink_to(victim)

    monkeypatch.setattr(_files, "check_outputs", check_then_link)
    assert main(["check", str(model), "--json", str(target)]) == 2
    assert "add --force" in error_lines(capsys.readouterr().err)[0]
    assert target.is_symlink() and victim.read_text() == "precious"


def fake_report(monkeypatch, appears=None):
    """``torvib report`` without its work: an HTML text of its own and a PDF "printer" that
    writes where it is told; ``appears`` is made by someone else while the report is built."""
    from types import SimpleNamespace

    def html_report(*args, **kwargs):
        if appears is not None:
            appears.write_text("someone else's PDF")
        return SimpleNamespace(html="<html></html>", sections=(), figures=(),
                               build_seconds=0.0, notes=())

    def print_pdf(html, pdf):
        pdf.write_bytes(b"%PDF-1.4 printed")

    monkeypatch.setattr("torvib.report.html_report", html_report)
    monkeypatch.setattr("torvib.report.print_pdf", print_pdf)


def test_a_pdf_created_during_the_report_is_kept(model, tmp_path, capsys, monkeypatch):
    pdf = tmp_path / "report.pdf"
    fake_report(monkeypatch, appears=pdf)
    assert main(["report", str(model), "-o", str(tmp_path / "report.html"), "--pdf"]) == 2
    [line] = error_lines(capsys.readouterr().err)
    assert f"--pdf {pdf}:" in line and "add --force to replace it" in line, line
    assert pdf.read_text() == "someone else's PDF"
    assert leftovers(tmp_path) == []


def test_a_pdf_with_force_replaces_the_old_one(model, tmp_path, monkeypatch):
    pdf = tmp_path / "report.pdf"
    pdf.write_text("the old PDF")
    fake_report(monkeypatch)
    assert main(["report", str(model), "-o", str(tmp_path / "report.html"), "--pdf",
                 "--force"]) == 0
    assert pdf.read_bytes() == b"%PDF-1.4 printed"
    assert leftovers(tmp_path) == []


def test_write_atomic_without_replace_never_replaces(tmp_path):
    target = tmp_path / "result.txt"
    write_atomic(target, "first", replace=False)
    assert target.read_text() == "first"
    with pytest.raises(FileExistsError) as caught:
        write_atomic(target, "second", replace=False)
    assert caught.value.filename == str(target)
    assert target.read_text() == "first"
    write_atomic(target, "third")  # the library's default replaces, as it always did
    assert target.read_text() == "third"
    assert leftovers(tmp_path) == []


def test_write_atomic_without_hard_links_still_refuses(tmp_path, monkeypatch):
    """A file system without hard links (vfat, some FUSE mounts): the name is claimed with
    O_EXCL instead, with the same outcome."""
    import torvib.model._reading._safe_io as safe_io

    def no_links(src, dst, **kwargs):
        raise PermissionError(1, "Operation not permitted")

    monkeypatch.setattr(safe_io.os, "link", no_links)
    target = tmp_path / "result.txt"
    write_atomic(target, "first", replace=False)
    assert target.read_text() == "first"
    with pytest.raises(FileExistsError):
        write_atomic(target, "second", replace=False)
    assert target.read_text() == "first"
    assert leftovers(tmp_path) == []


RACER = """
import importlib, sys
files = importlib.import_module("torvib.cli._files")
checked = files.check_outputs

def check_then_wait(args):  # the barrier: checked, then wait for the test's word
    checked(args)
    print("checked", flush=True)
    sys.stdin.readline()

files.check_outputs = check_then_wait
from torvib.cli import main
sys.exit(main(sys.argv[1:]))
"""


def wait_for(process: subprocess.Popen, marker: bytes, deadline: float) -> bytes:
    """Read the process's stdout until ``marker`` (bounded by ``deadline``); return it all."""
    seen = b""
    fd = process.stdout.fileno()
    while marker not in seen:
        remaining = deadline - time.monotonic()
        assert remaining > 0, f"no {marker!r} in time; stdout so far: {seen!r}"
        ready, _, _ = select.select([fd], [], [], remaining)
        if ready:
            chunk = os.read(fd, 4096)
            assert chunk, f"the process ended before {marker!r}: {process.wait()}"
            seen += chunk
    return seen


def test_two_processes_writing_one_new_file_one_wins(model, tmp_path):
    target = tmp_path / "out.json"
    argv = [sys.executable, "-c", RACER, "check", str(model), "--json", str(target)]
    racers = [subprocess.Popen(argv, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, cwd=tmp_path) for _ in range(2)]
    try:
        deadline = time.monotonic() + TIMEOUT
        for racer in racers:  # both have checked: neither saw a file
            wait_for(racer, b"checked\n", deadline)
        assert not target.exists()
        for racer in racers:  # go
            racer.stdin.write(b"go\n")
            racer.stdin.flush()
        done = [racer.communicate(timeout=TIMEOUT) for racer in racers]
    finally:
        for racer in racers:
            if racer.poll() is None:
                racer.kill()
                racer.wait()
    statuses = sorted(racer.returncode for racer in racers)
    assert statuses == [0, 2], [err.decode() for _, err in done]
    loser = next(err.decode() for racer, (_, err) in zip(racers, done, strict=True)
                 if racer.returncode == 2)
    [line] = error_lines(loser)
    assert f"--json {target}:" in line and "add --force to replace it" in line, line
    assert json.loads(target.read_text())["model"].startswith("Cement mill")  # whole
    assert leftovers(tmp_path) == []
