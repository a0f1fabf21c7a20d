"""Reading model files safely and writing any file atomically.

Reading: a model file is checked for its suffix, its kind (a regular file: no directory,
FIFO or device such as ``/dev/zero``) and its size before a byte is read, and is read with a
bound; binary and UTF-16 files are named as such. Writing: to a temporary file in the
target's folder, flushed to disk, then renamed over the target, so that a failed or
interrupted write never leaves a half-written file.
"""

from __future__ import annotations

import contextlib
import os
import stat
from collections.abc import Callable
from pathlib import Path
from typing import IO, Any

from ...errors import ModelError

MODEL_SUFFIXES = (".yaml", ".yml", ".toml", ".json")

MAX_FILE_BYTES = 256_000
"""Largest model file read [bytes]. The bundled examples are 2-4 kB; a drivetrain of fifty
shafts stays below 50 kB. Reading 256 kB of YAML takes about a second."""


def read_model_text(path: str | Path) -> str:
    """The text of a model file, after checks of suffix, kind and size.

    Raises
    ------
    ModelError
        Unknown suffix, missing file, not a regular file, too large, binary, UTF-16 or
        otherwise not UTF-8.
    """
    path = Path(path)
    source = str(path)
    suffix = path.suffix.lower()
    if suffix not in MODEL_SUFFIXES:
        raise ModelError(f"unknown model file type '{suffix}': use .yaml, .yml, .toml or .json",
                         source=source)
    try:
        info = os.stat(path)
    except OSError as exc:
        raise ModelError(f"cannot read the file: {exc.strerror}", source=source) from None
    _check_kind(info, source)
    try:
        # O_NONBLOCK: a FIFO swapped in after the check must not block the open.
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except OSError as exc:
        raise ModelError(f"cannot read the file: {exc.strerror}", source=source) from None
    try:
        _check_kind(os.fstat(fd), source)
        chunks, size = [], 0
        while size <= MAX_FILE_BYTES:
            chunk = os.read(fd, min(1 << 20, MAX_FILE_BYTES + 1 - size))
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
    except OSError as exc:
        raise ModelError(f"cannot read the file: {exc.strerror}", source=source) from None
    finally:
        os.close(fd)
    data = b"".join(chunks)
    if len(data) > MAX_FILE_BYTES:
        raise ModelError(_too_large(len(data)), source=source)
    return decode(data, source=source)


def _too_large(size: int) -> str:
    return (f"the file is larger than {MAX_FILE_BYTES // 1000} kB "
            f"({'at least ' if size > MAX_FILE_BYTES else ''}{size / 1e6:.3g} MB); a model "
            f"file is a few kB")


def _check_kind(info: os.stat_result, source: str) -> None:
    mode = info.st_mode
    if stat.S_ISDIR(mode):
        raise ModelError("is a directory, not a model file", source=source)
    if not stat.S_ISREG(mode):
        kind = ("a FIFO (named pipe)" if stat.S_ISFIFO(mode) else "a device" if
                stat.S_ISCHR(mode) or stat.S_ISBLK(mode) else "a socket" if
                stat.S_ISSOCK(mode) else "not a regular file")
        raise ModelError(f"is {kind}, not a regular model file", source=source)
    if info.st_size > MAX_FILE_BYTES:
        raise ModelError(_too_large(info.st_size), source=source)


def decode(data: bytes, *, source: str) -> str:
    """UTF-8 text (a UTF-8 byte-order mark is dropped); UTF-16 and binary are named."""
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise ModelError("the file is UTF-16 text; save it as UTF-8", source=source)
    if b"\x00" in data:
        raise ModelError("the file is binary (it holds NUL bytes), not a text model file",
                         source=source)
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data[:exc.start].count(b"\n") + 1
        raise ModelError(f"the file is not UTF-8 text (byte {exc.start + 1} cannot be read)",
                         source=source, line=line) from None
    return text


def _mode_for_new_file() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def write_atomic(path: str | Path, write: str | Callable[[IO[Any]], object], *,
                 binary: bool = False) -> None:
    """Write a file by ``write(stream)`` (or a ``str``) to a temporary file, then rename.

    The temporary file sits in the target's folder (a rename within one file system is
    atomic); an existing target keeps its permissions.

    Raises
    ------
    ModelError
        The folder or the disk refuses the write (nothing is left behind).
    """
    path = Path(path)
    if isinstance(write, str):
        text = write

        def write(stream):
            stream.write(text)

    import tempfile  # 6 ms with shutil and random: paid by a command that writes a file

    folder = path.parent if str(path.parent) else Path(".")
    try:
        mode = path.stat().st_mode & 0o777 if path.is_file() else _mode_for_new_file()
        fd, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=folder)
    except OSError as exc:
        raise ModelError(f"cannot write '{path}': {exc.strerror}") from None
    try:
        with (os.fdopen(fd, "wb") if binary else os.fdopen(fd, "w", encoding="utf-8")) as stream:
            write(stream)
            stream.flush()
            os.fsync(stream.fileno())
        os.chmod(temporary, mode)
        os.replace(temporary, path)
    except OSError as exc:
        raise ModelError(f"cannot write '{path}': {exc.strerror or exc}") from None
    finally:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(temporary)
