"""The HTML report: one self-contained file built from Jinja2 templates.

:func:`html_report` takes a model (or its file), runs the stages (modal analysis, speeds,
resonance check, sensitivities of the violating modes, tuning where the model has a
``tuning`` section), draws the figures as inline SVG and renders the templates beside this
module. Each section is a function of a shared :class:`Context` that returns the section's
data, or None where it does not apply; :data:`SECTIONS` lists them in report order, so that
a new stage (forced response, transients) plugs in as one more function and one template.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..model._types import Model
from . import _tables as tables

if TYPE_CHECKING:
    from ..analysis import Modes, Resonance
    from ..fe import Kinematics, System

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


@dataclass(frozen=True)
class Section:
    """One section's title, template (in ``templates/sections``) and data."""

    id: str
    title: str
    template: str
    data: dict = field(default_factory=dict)


class Context:
    """Everything the sections share; each stage runs once, on first use."""

    def __init__(self, model: Model, data: dict | None, *, max_mode_shapes: int | None,
                 referred: bool, top: int) -> None:
        self.model = model
        self.data = data
        self.max_mode_shapes = max_mode_shapes
        self.referred = referred
        self.top = top
        self.figures: list[dict] = []
        self.notes: list[str] = []

    def figure(self, fig: Any, caption: str) -> dict:
        """An inline SVG of a figure (closed afterwards), numbered in report order."""
        from ..plot._common import close, svg_text

        number = len(self.figures) + 1
        item = {"id": f"figure-{number}", "number": number, "caption": caption,
                "svg": svg_text(fig, salt=f"torvib-figure-{number}")}
        close(fig)
        self.figures.append(item)
        return item

    @cached_property
    def system(self) -> System:
        from ..fe._assembly import assemble

        return assemble(self.model)

    @cached_property
    def resonance(self) -> Resonance | None:
        from ..analysis._resonance import resonance

        if self.model.operation is None:
            return None
        return resonance(self.model)

    @cached_property
    def modes(self) -> Modes:
        from ..analysis._modal import modal

        return self.resonance.modes if self.resonance is not None else modal(self.system)

    @cached_property
    def speeds(self) -> Kinematics | None:
        from ..fe._kinematics import kinematics

        return None if self.model.operation is None else kinematics(self.system)


# ------------------------------------------------------------------------------ sections


def drawing_section(ctx: Context) -> Section:
    from ._drawing import train_drawing

    fig = ctx.figure(train_drawing(ctx.system), "The train: shafts to scale, disks, "
                     "couplings, gear meshes and the frame.")
    return Section("drawing", "The train", "drawing.html.j2", {"figure": fig})


def mass_elastic_section(ctx: Context) -> Section:
    rows = tables.mass_elastic(ctx.system, ctx.speeds, ctx.data)
    driver = ctx.model.operation.driver if ctx.model.operation else None
    return Section("mass-elastic", "Mass-elastic data", "mass_elastic.html.j2",
                   {"rows": rows, "driver": driver, "from_file": ctx.data is not None})


def speeds_section(ctx: Context) -> Section | None:
    if ctx.speeds is None or ctx.resonance is None:
        ctx.notes.append("no 'operation' section: no speeds, excitations or margins")
        return None
    exc = ctx.resonance.excitations
    bodies, meshes = tables.speeds_table(ctx.system, ctx.speeds, exc)
    return Section("speeds", "Speeds and mesh frequencies", "speeds.html.j2",
                   {"bodies": bodies, "meshes": meshes, "driver": exc.driver,
                    "range": exc.speed_range_rpm, "fixed": exc.fixed_speed})


def _shape_numbers(ctx: Context, *, capped: bool = True) -> list[int]:
    """The modes to show: every checked mode (else every flexible mode), at most
    ``max_mode_shapes`` where ``capped``."""
    modes = ctx.modes
    if ctx.resonance is not None and ctx.resonance.checks:
        numbers = [c.mode for c in ctx.resonance.checks]
    else:
        numbers = [i + 1 for i in range(len(modes.eigenvalues)) if not modes.rigid[i]]
        numbers = numbers or [int(n) for n in modes.numbers]
    if capped and ctx.max_mode_shapes is not None:
        numbers = numbers[:ctx.max_mode_shapes]
    return numbers


def frequencies_section(ctx: Context) -> Section:
    modes = ctx.modes
    numbers = list(range(1, len(modes.eigenvalues) + 1))
    shown = _shape_numbers(ctx, capped=False)  # up to the last checked mode
    last = max(shown) if shown else len(numbers)
    rows = tables.natural_frequencies(modes, [n for n in numbers if n <= last])
    return Section("frequencies", "Natural frequencies and energy shares",
                   "frequencies.html.j2", {"rows": rows, "total": len(numbers),
                                           "solver": modes.solver,
                                           "n_dof": ctx.system.n_dof})


def mode_shapes_section(ctx: Context) -> Section:
    from ..plot.modes import PER_PAGE, mode_shape_pages

    numbers = _shape_numbers(ctx)
    speeds = ctx.speeds if ctx.referred else None
    pages = mode_shape_pages(ctx.modes, numbers=numbers, speeds=speeds, per_page=PER_PAGE)
    chunks = [numbers[k:k + PER_PAGE] for k in range(0, len(numbers), PER_PAGE)]
    figures = [ctx.figure(fig, f"Mode shapes, page {k + 1} of {len(pages)}: modes "
                          f"{', '.join(map(str, chunks[k]))}.")
               for k, fig in enumerate(pages)]
    return Section("mode-shapes", "Mode shapes", "mode_shapes.html.j2",
                   {"figures": figures, "numbers": numbers, "referred": speeds is not None,
                    "driver": ctx.model.operation.driver if ctx.model.operation else None})


def interference_section(ctx: Context) -> Section | None:
    from ..plot import campbell_diagram, frequency_chart

    if ctx.resonance is None:
        return None
    r = ctx.resonance
    chart = ctx.figure(frequency_chart(r), "Interference chart: eigenfrequencies against "
                       "the excitations and their margin bands.")
    campbell = ctx.figure(campbell_diagram(r), "Campbell diagram: the excitations over the "
                          "driver's speed and the natural frequencies.")
    return Section("interference", "Interference and Campbell diagrams",
                   "interference.html.j2", {"figures": [chart, campbell]})


def margins_section(ctx: Context) -> Section | None:
    if ctx.resonance is None:
        return None
    r = ctx.resonance
    left_out = [{"mode": x.mode, "frequency": f"{x.frequency_hz:.3f}", "reason": x.reason}
                for x in r.left_out]
    return Section("margins", "Separation margins", "margins.html.j2",
                   {"rows": tables.margin_rows(r), "margin": r.separation_margin,
                    "definition": r.definition, "left_out": left_out, "ok": r.ok,
                    "complete": r.complete, "violations": [c.mode for c in r.violations],
                    "cutoff": r.max_frequency_hz})


def sensitivities_section(ctx: Context) -> Section | None:
    from ..plot.sensitivity import sensitivity_pages
    from ..sensitivities._analytic import sensitivity

    if ctx.resonance is None or not ctx.resonance.violations:
        return None
    numbers = [c.mode for c in ctx.resonance.violations]
    result = sensitivity(ctx.modes, numbers=numbers)
    modes = []
    for n in numbers:
        row = result.row(n)
        order = result.ranked(n, top=ctx.top)
        modes.append({"mode": n, "frequency": f"{result.frequencies_hz[row]:.3f}",
                      "rows": [{"name": result.names[j],
                                "value": tables.cell(float(result.relative[row, j]),
                                                     f"{result.relative[row, j]:+.4f}")}
                               for j in order]})
    figures = [ctx.figure(fig, f"Relative sensitivities of the violating modes, page {k + 1}.")
               for k, fig in enumerate(sensitivity_pages(result, numbers=numbers,
                                                         top=ctx.top))]
    return Section("sensitivities", "Sensitivities of the violating modes",
                   "sensitivities.html.j2", {"modes": modes, "figures": figures,
                                             "count": len(result.parameters)})


def tuning_section(ctx: Context) -> Section | None:
    from ..plot import tuning_chart
    from ..tuning._tune import tune

    if not ctx.model.tuning.vary or ctx.resonance is None:
        return None
    result = tune(ctx.model)
    changes = [{"path": c.path, "unit": c.unit, "initial": tables.cell(c.initial),
                "tuned": tables.cell(c.tuned, f"{c.tuned:.6g}"),
                "relative": f"{100 * c.relative:+.1f} %", "bound": c.at_bound or ""}
               for c in result.changes]
    pairs = []
    for c in result.before.checks:
        a = result.after_of(c.mode)
        pairs.append({"mode": c.mode, "before": f"{c.frequency_hz:.3f}",
                      "before_margin": "inside" if c.margin == 0 else f"{100 * c.margin:+.1f} %",
                      "after": "-" if a is None else f"{a.frequency_hz:.3f}",
                      "after_margin": "above the cut-off" if a is None else
                      ("inside" if a.margin == 0 else f"{100 * a.margin:+.1f} %"),
                      "ok": a is None or a.ok, "target": c.mode in result.targets})
    fig = ctx.figure(tuning_chart(result), "Tuning: each mode before (star) and after "
                     "(circle, paired by shape).")
    return Section("tuning", "Tuning", "tuning.html.j2",
                   {"feasible": result.feasible, "changes": changes, "pairs": pairs,
                    "targets": list(result.targets), "figure": fig,
                    "uncleared": [{"mode": u.mode, "reason": u.reason}
                                  for u in result.uncleared],
                    "new_violations": list(result.new_violations)})


def forced_section(ctx: Context) -> Section | None:
    """Forced response and its checks, where the model has ``loads`` (:func:`torvib.response`):
    the largest vibratory torque, stress and mesh force of every element with its limit."""
    if not getattr(ctx.model, "loads", None):
        return None
    try:
        from ..forced import response
    except ImportError:  # a torvib without the forced-response stage
        ctx.notes.append("the model has 'loads', but this torvib has no forced-response "
                         "stage: the forced-response section is left out")
        return None
    result = response(ctx.model)
    rows = []
    order = sorted(result.elements, key=lambda e: -(e.utilisation or 0.0))
    for e in order:
        stress = e.max_stress_amplitude
        rows.append({
            "name": e.name, "kind": e.kind,
            "torque": tables.cell(e.max_torque_amplitude, f"{e.max_torque_amplitude:.4g}"),
            "speed": tables.cell(e.speed_at_max_rpm, f"{e.speed_at_max_rpm:.0f}"),
            "peak": tables.cell(e.max_torque_peak),
            "static": tables.cell(e.static_torque),
            "stress": tables.cell(None if stress is None else stress / 1e6,
                                  None if stress is None else f"{stress / 1e6:.3g}"),
            "limit": tables.cell(e.limit, None if e.limit is None else
                                 f"{e.limit / 1e6:.3g} MPa" if e.kind == "shaft section"
                                 else f"{e.limit:.4g} N m"),
            "utilisation": tables.cell(e.utilisation, None if e.utilisation is None
                                       else f"{100 * e.utilisation:.0f} %")})
    checks = [{"element": c.element, "criterion": c.criterion,
               "value": tables.cell(c.value), "limit": tables.cell(c.limit), "ok": c.ok,
               "speed": f"{c.speed_rpm:.0f}"} for c in result.checks]
    from ..plot.forced import response_plot

    figures = [ctx.figure(response_plot(result), "Forced response: the elements closest to "
                          "their limits over the driver's speed, and the contributions to the "
                          "worst one.")]
    return Section("forced", "Forced response and checks", "forced.html.j2",
                   {"rows": rows, "checks": checks, "passed": result.passed,
                    "damping": result.damping, "undamped": result.undamped,
                    "solver": result.solver, "figures": figures,
                    "speeds": (float(result.speeds_rpm[0]), float(result.speeds_rpm[-1]))})


def transient_section(ctx: Context) -> Section | None:
    """Transients, where the model has a ``transient`` section (:func:`torvib.transient`): for
    the section itself and each of its ``cases``, the peak torque of every element with its
    time and driver speed, reversals, fatigue and the limit checks, and the run's figure."""
    spec = getattr(ctx.model, "transient", None)
    if spec is None:
        return None
    from ..plot.transient import transient_history
    from ..transients import transient

    runs = []
    for case in (None, *spec.cases):
        result = transient(ctx.model, case=case)
        title = "the section's run" if case is None else f"case '{case}'"
        order = sorted(result.elements, key=lambda e: -max(abs(e.max_torque),
                                                              abs(e.min_torque)))
        rows = [{
            "name": e.name, "kind": e.kind,
            "max": tables.cell(e.max_torque, f"{e.max_torque / 1e3:.4g}"),
            "t_max": tables.cell(e.time_of_max_s, f"{e.time_of_max_s:.3f}"),
            "n_max": tables.cell(e.speed_at_max_rpm, f"{e.speed_at_max_rpm:.0f}"),
            "min": tables.cell(e.min_torque, f"{e.min_torque / 1e3:.4g}"),
            "reversals": tables.cell(float(e.reversals), f"{e.reversals}"),
            "stress": tables.cell(None if e.max_stress is None else e.max_stress / 1e6,
                                  None if e.max_stress is None else f"{e.max_stress / 1e6:.3g}"),
            "damage": tables.cell(e.damage_per_event, None if e.damage_per_event is None
                                  else f"{e.damage_per_event:.2g}"),
            "events": tables.cell(e.allowable_events, None if e.allowable_events is None
                                  else f"{e.allowable_events:.2g}"),
        } for e in order]
        checks = [{"element": c.element, "criterion": c.criterion,
                   "value": tables.cell(c.value), "limit": tables.cell(c.limit), "ok": c.ok}
                  for c in result.checks]
        figure = ctx.figure(transient_history(result),
                            f"Transient, {title}: the driver's speed, and the torques of the "
                            f"most loaded elements against time and against speed.")
        runs.append({"title": title, "case": case or "", "rows": rows, "checks": checks,
                     "passed": all(c.ok for c in result.checks),
                     "final_time": f"{result.final_time_s:.3f}",
                     "stopped_by": result.stopped_by, "method": result.method,
                     "damping": result.damping, "figures": [figure]})
    return Section("transient", "Transients", "transient.html.j2", {"runs": runs})


SECTIONS = [drawing_section, mass_elastic_section, speeds_section, frequencies_section,
            mode_shapes_section, interference_section, margins_section,
            sensitivities_section, tuning_section, forced_section, transient_section]
"""Section builders in report order: each takes the :class:`Context`, returns a
:class:`Section` or None where it does not apply."""


def _environment():
    import jinja2

    return jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATES)),
                              autoescape=jinja2.select_autoescape(["html", "j2"]),
                              undefined=jinja2.StrictUndefined, trim_blocks=True,
                              lstrip_blocks=True)


def html_report(model: Model | str | Path, *, max_mode_shapes: int | None = None,
           referred: bool = True, top: int = 5, date: str | None = None) -> Report:
    """Build the HTML report of a model.

    Parameters
    ----------
    model
        The model, or the path of its file (the report then names the file, its SHA-256
        and shows the mass-elastic data in the file's own units).
    max_mode_shapes
        Draw at most this many mode shapes (default: every checked mode, else every
        flexible mode).
    referred
        Mode-shape angles referred to the driver's speed (else raw).
    top
        Sensitivities listed per violating mode.
    date
        The build date to print (default now, UTC).

    Returns
    -------
    Report
    """
    import hashlib
    from datetime import UTC, datetime

    from .. import __version__
    from ..model._load import from_data
    from ..model._reading._files import read

    start = time.perf_counter()
    source = sha = None
    data = None
    if isinstance(model, str | Path):
        source = str(model)
        data = read(model)  # a missing or unreadable file: ModelError
        sha = hashlib.sha256(Path(model).read_bytes()).hexdigest()
        model = from_data(data, source=source)
    ctx = Context(model, data, max_mode_shapes=max_mode_shapes, referred=referred, top=top)
    sections = [s for s in (build(ctx) for build in SECTIONS) if s is not None]
    stamp = date or datetime.now(UTC).replace(microsecond=0).isoformat()
    env = _environment()
    css = (TEMPLATES / "report.css").read_text(encoding="utf-8")
    html = env.get_template("report.html.j2").render(
        title=model.name, source=source, sha256=sha, version=__version__, date=stamp,
        sections=sections, css=css, notes=ctx.notes, figures=ctx.figures)
    return Report(html=html, title=model.name, source=source, sha256=sha,
                  version=__version__, date=stamp,
                  sections=tuple((s.id, s.title) for s in sections),
                  figures=tuple(f["caption"] for f in ctx.figures), notes=tuple(ctx.notes),
                  build_seconds=time.perf_counter() - start)
