"""The report's sections on the model and how it vibrates: the drawing, the mass-elastic
data, speeds, natural frequencies, mode shapes, the interference and Campbell diagrams and
the separation margins.

Each builder takes the shared :class:`~._context.Context` and returns its
:class:`~._context.Section` (title, template, data), or None where it does not apply.
"""

from __future__ import annotations

from . import _tables as tables
from ._context import Context, Section


def drawing_section(ctx: Context) -> Section:
    from ._drawing import train_drawing

    fig = ctx.figure(train_drawing(ctx.system), "The train: shafts to scale, disks, "
                     "couplings, gear meshes and the frame.")
    return Section("drawing", "The train", "drawing.html.j2", {"figure": fig})


def mass_elastic_section(ctx: Context) -> Section:
    rows = tables.mass_elastic(ctx.system, ctx.speeds, ctx.data)
    return Section("mass-elastic", "Mass-elastic data", "mass_elastic.html.j2",
                   {"rows": rows, "driver": ctx.driver, "from_file": ctx.data is not None})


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
                    "driver": ctx.driver})


def interference_section(ctx: Context) -> Section | None:
    from ..plot.campbell import campbell_diagram
    from ..plot.resonance import frequency_chart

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
