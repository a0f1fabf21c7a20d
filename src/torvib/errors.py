"""The error model of torvib.

- :class:`ModelError`: a problem in a model (file or Python-built), with the key path of the
  offending value (``shafts.input.sections.1.length``), the file and line where known;
- :class:`ArgumentError` (a :class:`ValueError`): a bad argument to a library call
  (``modal(system, solver="fast")``, a mode number that does not exist, a negative speed) or
  to the command line;
- :class:`ModelWarning`: a model that can be analysed but looks wrong.

The command line turns a ModelError or an ArgumentError into one line on stderr and exit
status 2; any other exception is a bug in torvib and keeps its traceback.
"""

from __future__ import annotations

from typing import Any, TypeVar

_L = TypeVar("_L", bound="_Located")


class _Located(Exception):
    """A message located in a model: key path, file and line (ModelError, ModelWarning)."""

    message: str
    path: str | None
    source: str | None
    line: int | None

    def __init__(
        self,
        message: str,
        *,
        path: str | None = None,
        source: str | None = None,
        line: int | None = None,
    ) -> None:
        self.message = message
        self.path = path
        self.source = source
        self.line = line
        super().__init__(str(self))

    def located(self: _L, *, source: str | None, line: int | None) -> _L:
        """The same error with the file and line filled in (where not already known)."""
        return type(self)(self.message, path=self.path, source=self.source or source,
                          line=self.line or line)

    def as_dict(self) -> dict[str, Any]:
        """JSON form: message, path, source, line (None where unknown)."""
        return {"message": self.message, "path": self.path, "source": self.source,
                "line": self.line}

    def __str__(self) -> str:
        where = []
        if self.source:
            where.append(self.source + (f":{self.line}" if self.line else ""))
        if self.path:
            where.append(f"key '{self.path}'")
        prefix = ", ".join(where)
        return f"{prefix}: {self.message}" if prefix else self.message


class ModelError(_Located, ValueError):
    """A model that cannot be built or analysed as given.

    Parameters
    ----------
    message
        What is wrong, in words a drivetrain engineer reads.
    path
        Key path of the offending value, dotted (``shafts.input.sections.1.length``).
    source
        File the model came from, if any.
    line
        1-based line of the value in ``source``, where the parser knows it.
    """


class ArgumentError(ValueError):
    """A bad argument to a library call or to the command line (not a problem of the model).

    A :class:`ValueError`, so ``except ValueError`` catches it too; the message names the
    argument and what was wrong.
    """


class ModelWarning(_Located, UserWarning):
    """A model that can be analysed but looks wrong (an implausible value, a loose part).

    Issued with :func:`warnings.warn`; the command line prints every one on stderr
    (``torvib: warning: ...``) and lists them under ``warnings`` in its JSON output
    (:meth:`as_dict`). Same fields as :class:`ModelError`.
    """
