"""The HTML report: one self-contained file built from Jinja2 templates.

:func:`html_report` takes a model (or its file), runs the stages (modal analysis, speeds,
resonance check, sensitivities of the violating modes, tuning where the model has a
``tuning`` section, forced response, transients), draws the figures as inline SVG and
renders the templates beside this module. Each section is a function of a shared
:class:`~._context.Context` that returns the section's data, or None where it does not
apply (:mod:`._sections`, :mod:`._stage_sections`); :data:`SECTIONS` lists them in report
order, so that a new stage plugs in as one more function and one template.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..model._types import Model
from ._context import Context
from ._sections import (
    drawing_section,
    frequencies_section,
    interference_section,
    margins_section,
    mass_elastic_section,
    mode_shapes_section,
    speeds_section,
)
from ._stage_sections import (
    forced_section,
    sensitivities_section,
    transient_section,
    tuning_section,
)

TEMPLATES = Path(__file__).parent / "templates"


@dataclass(frozen=True)
class Report:
    """A rendered report.

    Attributes
    ----------
    html : str
        The whole self-contained HTML document.
    title : str
        The model's name.
    source : str or None
        The model file, where the report was built from one; ``sha256`` its digest.
    version : str
        torvib's version; ``date`` the build time (UTC, ISO 8601).
    sections : tuple of (str, str)
        (id, title) of every section included, in order.
    figures : tuple of str
        The caption of every figure.
    notes : tuple of str
        What the report left out and why (e.g. a section whose stage is not available).
    build_seconds : float
        Wall time of the build [s].
    """

    html: str
    title: str
    source: str | None
    sha256: str | None
    version: str
    date: str
    sections: tuple[tuple[str, str], ...]
    figures: tuple[str, ...]
    notes: tuple[str, ...]
    build_seconds: float


SECTIONS = [drawing_section, mass_elastic_section, speeds_section, frequencies_section,
            mode_shapes_section, interference_section, margins_section,
            sensitivities_section, tuning_section, forced_section, transient_section]
"""Section builders in report order: each takes the :class:`Context`, returns a
:class:`Section` or None where it does not apply."""


def _version() -> str:
    """torvib's version, as ``torvib.__version__`` gives it (the top package is not
    imported here: it imports this package, an import circle)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("torvib")
    except PackageNotFoundError:  # running from a source tree that was never installed
        return "0+unknown"


def _environment():
    import jinja2

    return jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATES)),
                              autoescape=jinja2.select_autoescape(["html", "j2"]),
                              undefined=jinja2.StrictUndefined, trim_blocks=True,
                              lstrip_blocks=True)


def _render(**page: Any) -> str:
    """The report's page (``templates/report.html.j2``) with its inline CSS."""
    css = (TEMPLATES / "report.css").read_text(encoding="utf-8")
    return _environment().get_template("report.html.j2").render(css=css, **page)


def _read(path: str | Path) -> tuple[Model, dict, str]:
    """(model, the file's data as read, SHA-256 of the file) of a model file."""
    import hashlib

    from ..model._load import from_data
    from ..model._reading._files import read

    data = read(path)  # a missing or unreadable file: ModelError
    sha = hashlib.sha256(Path(path).read_bytes()).hexdigest()
    return from_data(data, source=str(path)), data, sha


def html_report(model: Model | str | Path, *, max_mode_shapes: int | None = None,
                referred: bool = True, top: int = 5, date: str | None = None) -> Report:
    """Build the self-contained HTML report of a model.

    The report holds the train's drawing, the mass-elastic data, speeds and mesh
    frequencies, natural frequencies with energy shares, mode shapes, the interference and
    Campbell diagrams and the separation margins, and, where they apply, the
    sensitivities of the violating modes, the tuning, the forced response and the
    transients. Figures are inline SVG, the CSS inline: the file loads nothing.

    Parameters
    ----------
    model : torvib.Model or str or pathlib.Path
        The model, or the path of its file (the report then names the file, its SHA-256
        and shows the mass-elastic data in the file's own units).
    max_mode_shapes : int, optional
        Draw at most this many mode shapes [-] (default: every checked mode, else every
        flexible mode).
    referred : bool
        Mode-shape angles referred to the driver's speed (else raw angles).
    top : int
        Sensitivities listed per violating mode [-].
    date : str, optional
        The build date to print (default now, UTC, ISO 8601).

    Returns
    -------
    Report
        ``html`` the whole document; ``title`` the model's name; ``source`` and ``sha256``
        the model file and its digest (None for a model built in Python); ``version``
        torvib's; ``date`` the build date; ``sections`` (id, title) of every section
        included, in order; ``figures`` every figure's caption; ``notes`` what the report
        left out and why; ``build_seconds`` the wall time of the build [s].

    Raises
    ------
    ModelError
        The model file is missing or invalid.

    Examples
    --------
    >>> model = torvib.loads('''
    ... name: two inertias
    ... disks: {motor: {inertia: 2 kg*m^2}, load: {inertia: 3 kg*m^2}}
    ... springs: {coupling: {between: [motor, load], stiffness: 1 MN*m/rad}}
    ... operation: {driver: motor, speed: 1500 rpm}
    ... ''')
    >>> report = torvib.html_report(model, max_mode_shapes=1,
    ...                             date="2026-01-01T00:00:00+00:00")
    >>> [section for section, _ in report.sections]
    ['drawing', 'mass-elastic', 'speeds', 'frequencies', 'mode-shapes', 'interference',
     'margins']
    >>> len(report.figures), report.html.startswith("<!DOCTYPE html>")
    (4, True)

    Write it with ``pathlib.Path("report.html").write_text(report.html)``.
    """
    from datetime import UTC, datetime

    start = time.perf_counter()
    source = sha = data = None
    if isinstance(model, str | Path):
        source = str(model)
        model, data, sha = _read(model)
    ctx = Context(model, data, max_mode_shapes=max_mode_shapes, referred=referred, top=top)
    sections = [s for s in (build(ctx) for build in SECTIONS) if s is not None]
    stamp = date or datetime.now(UTC).replace(microsecond=0).isoformat()
    version = _version()
    html = _render(title=model.name, source=source, sha256=sha, version=version, date=stamp,
                   sections=sections, notes=ctx.notes, figures=ctx.figures)
    return Report(html=html, title=model.name, source=source, sha256=sha, version=version,
                  date=stamp, sections=tuple((s.id, s.title) for s in sections),
                  figures=tuple(f["caption"] for f in ctx.figures), notes=tuple(ctx.notes),
                  build_seconds=time.perf_counter() - start)
