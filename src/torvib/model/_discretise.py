"""Finer shaft discretisations of a model, with its node references carried along.

A shaft node is written ``shaft.k`` in the model's own numbering; refining a section into more
elements adds nodes inside it, so every such reference (disks' ``at``, springs, gears, the
driver, orders) and every station is renumbered to the same physical node. Node references
by station or by rigid body are unchanged.
"""

from __future__ import annotations

import dataclasses
import math
from typing import overload

from ..errors import ModelError
from ._nodes import Nodes
from ._types import Model, Shaft, TorqueLoad


def _node_map(shaft: Shaft, factors: tuple[int, ...]) -> list[int]:
    """New node number of each old node k = 0..N of a shaft."""
    out = [0]
    new = 0
    for section, factor in zip(shaft.sections, factors, strict=True):
        for _ in range(section.elements):
            new += factor
            out.append(new)
    return out


def refine(model: Model, factors: dict[str, tuple[int, ...]]) -> Model:
    """A copy of ``model`` with section i of shaft s in ``factors[s][i]`` times as many
    elements; shafts not named keep theirs. References to shaft nodes follow."""
    maps = {name: _node_map(shaft, factors[name]) for name, shaft in model.shafts.items()
            if name in factors}

    @overload
    def ref(text: str) -> str: ...
    @overload
    def ref(text: None) -> None: ...
    def ref(text: str | None) -> str | None:
        if text is None:
            return None
        shaft, _, node = text.rpartition(".")
        if shaft in maps and node.isdigit() and int(node) < len(maps[shaft]):
            return f"{shaft}.{maps[shaft][int(node)]}"
        return text

    shafts = {}
    for name, shaft in model.shafts.items():
        if name not in maps:
            shafts[name] = shaft
            continue
        sections = tuple(dataclasses.replace(s, elements=s.elements * f)
                         for s, f in zip(shaft.sections, factors[name], strict=True))
        stations = {k: maps[name][v] if 0 <= v < len(maps[name]) else v
                    for k, v in shaft.stations.items()}
        shafts[name] = dataclasses.replace(shaft, sections=sections, stations=stations)
    disks = {n: d if d.at is None else dataclasses.replace(d, at=tuple(ref(r) for r in d.at))
             for n, d in model.disks.items()}
    springs = {n: dataclasses.replace(s, between=(ref(s.between[0]), ref(s.between[1])))
               for n, s in model.springs.items()}
    meshes = {n: dataclasses.replace(m, pinion=dataclasses.replace(m.pinion, at=ref(m.pinion.at)),
                                     wheel=dataclasses.replace(m.wheel, at=ref(m.wheel.at)))
              for n, m in model.gear_meshes.items()}
    operation = model.operation
    if operation is not None:
        operation = dataclasses.replace(
            operation, driver=ref(operation.driver),
            absorbed={ref(k): v for k, v in operation.absorbed.items()})
    orders = {n: dataclasses.replace(o, of=ref(o.of)) for n, o in model.resonance.orders.items()}
    dampers = {n: dataclasses.replace(d, between=(ref(d.between[0]), ref(d.between[1])))
               for n, d in model.dampers.items()}
    loads = {n: dataclasses.replace(x, at=ref(x.at)) if isinstance(x, TorqueLoad) else x
             for n, x in model.loads.items()}
    return dataclasses.replace(
        model, shafts=shafts, disks=disks, springs=springs, gear_meshes=meshes,
        operation=operation, resonance=dataclasses.replace(model.resonance, orders=orders),
        dampers=dampers, loads=loads)


def doubled(model: Model) -> Model:
    """Every shaft element halved (the re-solve of the convergence estimate)."""
    return refine(model, {name: (2,) * len(s.sections) for name, s in model.shafts.items()})


def speed_ratios(model: Model, nodes: Nodes) -> tuple[list[float], dict[str, float]]:
    """|speed / driver speed| of every DOF (NaN where the driver does not turn it) and of
    every mesh gear (``"mesh.pinion"``), from the teeth alone (theory.md section 4)."""
    from ._connectivity import _ref, rigid_bodies

    union, _ = rigid_bodies(model, nodes)
    ratio: dict[int, float] = {}
    driver = _ref(nodes, model.operation.driver) if model.operation is not None else None
    if driver is not None:
        ratio[union.find(driver)] = 1.0
    links = []
    for mesh in model.gear_meshes.values():
        p = None if mesh.pinion.ground else _ref(nodes, mesh.pinion.at)
        w = None if mesh.wheel.ground else _ref(nodes, mesh.wheel.at)
        if p is not None and w is not None:
            links.append((union.find(p), union.find(w), mesh.pinion.teeth / mesh.wheel.teeth))
    changed = True
    while changed:  # a few passes over the meshes (trains are short)
        changed = False
        for p, w, across in links:
            if p in ratio and w not in ratio:
                ratio[w], changed = ratio[p] * across, True
            elif w in ratio and p not in ratio:
                ratio[p], changed = ratio[w] / across, True
    dof = [ratio.get(union.find(i), math.nan) for i in range(nodes.n_dof)]
    gears: dict[str, float] = {}
    for name, mesh in model.gear_meshes.items():
        across = mesh.pinion.teeth / mesh.wheel.teeth
        p = None if mesh.pinion.ground else _ref(nodes, mesh.pinion.at)
        w = None if mesh.wheel.ground else _ref(nodes, mesh.wheel.at)
        r_p = dof[p] if p is not None else (dof[w] / across if w is not None else math.nan)
        gears[f"{name}.pinion"] = r_p
        gears[f"{name}.wheel"] = r_p * across
    return dof, gears


def cutoff_hz(model: Model, nodes: Nodes) -> float:
    """The analysis cut-off [Hz]: ``resonance.max_frequency``, else (1 + m) times the highest
    excitation at the top speed (as :func:`torvib.resonance` takes it).

    Raises
    ------
    ModelError
        Neither a ``max_frequency`` nor an ``operation`` to find the excitations from.
    """
    spec = model.resonance
    if spec.max_frequency_hz is not None:
        return spec.max_frequency_hz
    if model.operation is None:
        raise ModelError("'elements: auto' and 'discretisation' choose the elements for the "
                         "modes up to the analysis cut-off: give 'resonance.max_frequency' "
                         "or an 'operation' (driver and speed)", path="discretisation")
    n = model.operation.nominal_rpm
    dof, gears = speed_ratios(model, nodes)
    driven = [r for r in dof if math.isfinite(r)]
    top = [max(spec.running_orders, default=0.0) * max(driven, default=0.0) * n / 60.0]
    for name, mesh in model.gear_meshes.items():
        r = gears[f"{name}.pinion"]
        if math.isfinite(r):
            top.append(spec.mesh_harmonics * mesh.pinion.teeth * r * n / 60.0)
    for order in spec.orders.values():
        ratio = gears.get(order.of)
        if ratio is None:
            ratio = dof[nodes.resolve(order.of, path="resonance.orders")]
        if math.isfinite(ratio):
            top.append(order.order * ratio * n / 60.0)
    top += [e.frequency_hz * e.harmonics for e in spec.frequencies.values()]
    return (1.0 + spec.separation_margin) * max(top)


DEFAULT_MAX_FREQUENCY_ERROR = 0.001
"""The tolerance of ``elements: auto`` where no ``discretisation.max_frequency_error`` is
given: 0.1 % relative frequency error at the analysis cut-off."""

MAX_AUTO_ELEMENTS = 2000
"""The most elements ``elements: auto`` gives one section."""


def auto_elements(model: Model, nodes: Nodes) -> Model:
    """Resolve ``elements: auto`` and ``discretisation.max_frequency_error``.

    The two-node consistent-mass element has omega_h / omega = 1 + (kappa h)^2 / 24 for a
    torsional wave of wavenumber kappa = omega / c, c = sqrt(G / rho). Elements no longer than
    h_max = (c / omega_cut) sqrt(24 e) keep that error below e for every mode up to the
    cut-off omega_cut, in every section. An ``auto`` section gets ceil(L / h_max) elements; with
    a ``discretisation`` section, every other section is divided by the smallest whole factor
    that does the same (its node numbers stay valid). A model with neither is returned as is.
    """
    autos = [(n, i) for n, s in model.shafts.items() for i, x in enumerate(s.sections)
             if x.auto]
    if not autos and model.max_frequency_error is None:
        return model
    tolerance = model.max_frequency_error or DEFAULT_MAX_FREQUENCY_ERROR
    omega = 2.0 * math.pi * cutoff_hz(model, nodes)
    factors = {}
    for name, shaft in model.shafts.items():
        material = model.materials[shaft.material]
        h_max = math.sqrt(material.shear_modulus / material.density) / omega * math.sqrt(
            24.0 * tolerance)
        row = []
        for i, section in enumerate(shaft.sections):
            needed = max(1, math.ceil(section.length / h_max - 1e-9))
            if needed > MAX_AUTO_ELEMENTS:
                raise ModelError(f"meeting a frequency error of {100 * tolerance:g} % up to "
                                 f"{omega / (2 * math.pi):.4g} Hz needs {needed} elements in "
                                 f"this section (at most {MAX_AUTO_ELEMENTS}): allow a larger "
                                 f"error or a lower 'resonance.max_frequency'",
                                 path=f"shafts.{name}.sections.{i}.elements")
            row.append(max(1, math.ceil(needed / section.elements)))
        factors[name] = tuple(row)
    refined = refine(model, factors)
    shafts = {name: dataclasses.replace(shaft, sections=tuple(
        dataclasses.replace(s, auto=False) for s in shaft.sections))
        for name, shaft in refined.shafts.items()}
    return dataclasses.replace(refined, shafts=shafts)
