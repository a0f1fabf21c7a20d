"""Reading model files safely and writing any file atomically.

Reading: a model file is checked for its suffix, its kind (a regular file: no directory,
FIFO or device such as ``/dev/zero``) and its size before a byte is read, and is read with a
bound; binary and UTF-16 files are named as such. Writing: to a temporary file in the
target's folder, flushed to disk, then renamed over the target, so that a failed or
interrupted write never leaves a half-written file; or, where a file must not be replaced,
linked to the target's name, which fails where that name exists at the moment of writing.
"""

from __future__ import annotations

import contextlib
import errno
import os
import stat
from collections.abc import Callable
from pathlib import Path
from typing import IO, Any

from ...errors import ModelError
from ._held import held, let_through

Writer = str | Callable[[IO[Any]], object]
"""What :func:`write_atomic` writes: a text, or a function that writes to the stream given."""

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


def _mode_for(path: Path, *, replace: bool) -> int:
    """The permissions of the file written: a replaced file's own, else the umask's."""
    if replace and path.is_file():
        return path.stat().st_mode & 0o777
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def write_atomic(path: str | Path, write: Writer, *,
                 binary: bool = False, replace: bool = True) -> None:
    """Write a file by ``write(stream)`` (or a ``str``) to a temporary file, then place it.

    The temporary file sits in the target's folder (a rename within one file system is
    atomic) and is flushed to disk before it takes the target's name; an existing target
    keeps its permissions. A stop signal of the command line (Ctrl-C, SIGTERM) cuts the
    writing of the body but not the steps around it (:mod:`._held`): the temporary file is
    always removed or placed.

    Parameters
    ----------
    path : str or Path
        The file to write.
    write : str or callable
        The text to write, or a function that writes the content to the stream it is given.
    binary : bool, optional
        The stream takes bytes (a figure), not text (UTF-8).
    replace : bool, optional
        Replace a file of that name (the default). With False the name is taken only where
        no file has it at the moment of writing (a hard link, which fails where the name
        exists, even as a dangling symbolic link): a file that appeared since any earlier
        check is kept and FileExistsError raised.

    Raises
    ------
    FileExistsError
        ``replace=False`` and the name is taken (its ``filename`` is ``path``).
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
    with held():  # a stop waits until the temporary file is placed or removed
        try:
            mode = _mode_for(path, replace=replace)
            fd, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp",
                                             dir=folder)
        except OSError as exc:
            raise ModelError(f"cannot write '{path}': {exc.strerror}") from None
        try:
            with let_through():  # the body may take long: a stop cuts it
                _fill(fd, write, binary=binary)
            os.chmod(temporary, mode)
            _place(temporary, path, replace=replace)
        except FileExistsError:
            raise
        except OSError as exc:
            raise ModelError(f"cannot write '{path}': {exc.strerror or exc}") from None
        finally:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(temporary)


def _fill(fd: int, write: Callable[[IO[Any]], object], *, binary: bool) -> None:
    """The temporary file's content, flushed to the disk."""
    with (os.fdopen(fd, "wb") if binary else os.fdopen(fd, "w", encoding="utf-8")) as stream:
        write(stream)
        stream.flush()
        os.fsync(stream.fileno())


_NO_HARD_LINKS = {errno.EPERM, errno.ENOTSUP, errno.EOPNOTSUPP, errno.ENOSYS, errno.EMLINK}
"""Errors of ``link`` on a file system without hard links (vfat, some FUSE mounts)."""


def _place(temporary: str, path: Path, *, replace: bool) -> None:
    """Give the temporary file the target's name: over any file, or only where none is."""
    if replace:
        os.replace(temporary, path)
        return
    try:
        os.link(temporary, path)  # the temporary name is removed by the caller
    except FileExistsError:
        raise FileExistsError(errno.EEXIST, os.strerror(errno.EEXIST), str(path)) from None
    except OSError as exc:
        if exc.errno not in _NO_HARD_LINKS:
            raise
        _claim_and_replace(temporary, path)


def _claim_and_replace(temporary: str, path: Path) -> None:
    """Without hard links: take the name with O_EXCL (exactly one creator wins), then rename
    the temporary file over the empty file just made."""
    try:
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0),
                     0o600)
    except FileExistsError:
        raise FileExistsError(errno.EEXIST, os.strerror(errno.EEXIST), str(path)) from None
    os.close(fd)
    try:
        os.replace(temporary, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(path)  # the empty claim is ours
        raise
