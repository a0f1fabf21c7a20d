"""Checks of the analyses' sections: the resonance check's settings, tuning's variables and
the global damping."""

from __future__ import annotations

from ...errors import ModelError
from .._parameters import parameters
from .._reading._limits import MAX_EXCITATION_LINES, MAX_HARMONICS, short
from .._types import Model
from ._values import check_damping_ratio, check_margin, check_positive, variable_problem


def check_resonance(model: Model) -> None:
    """The resonance section: harmonics, margin, running orders, excitations, orders,
    cut-off, the count of excitation lines and the ranges."""
    spec = model.resonance
    if (isinstance(spec.mesh_harmonics, bool) or not isinstance(spec.mesh_harmonics, int)
            or not 1 <= spec.mesh_harmonics <= MAX_HARMONICS):
        raise ModelError(f"mesh_harmonics must be a whole number from 1 to {MAX_HARMONICS}, "
                         f"got {short(spec.mesh_harmonics)}", path="resonance.mesh_harmonics")
    check_margin(spec.separation_margin, "resonance.separation_margin")
    for i, running in enumerate(spec.running_orders):
        check_positive(running, f"resonance.running_orders.{i}", "running order")
    for name, exc in spec.frequencies.items():
        path = f"resonance.frequencies.{name}"
        check_positive(exc.frequency_hz, path, "frequency")
        if (isinstance(exc.harmonics, bool) or not isinstance(exc.harmonics, int)
                or not 1 <= exc.harmonics <= MAX_HARMONICS):
            raise ModelError(f"harmonics must be a whole number from 1 to {MAX_HARMONICS}",
                             path=f"{path}.harmonics")
    if len(set(spec.running_orders)) != len(spec.running_orders):
        raise ModelError(f"a running order is listed twice: {list(spec.running_orders)}",
                         path="resonance.running_orders")
    for name, order in spec.orders.items():
        path = f"resonance.orders.{name}"
        if name in spec.frequencies:
            raise ModelError(f"'{name}' names both a frequency and an order; each excitation "
                             f"needs a name of its own", path=path)
        check_positive(order.order, f"{path}.order", "order")
    if model.operation is not None and model.operation.line_frequency_hz is not None:
        for group in ("frequencies", "orders"):
            for name in ("line 1x", "line 2x"):
                if name in getattr(spec, group):
                    raise ModelError(f"'{name}' names an electrical line of "
                                     f"operation.line_frequency: give the excitation another "
                                     f"name", path=f"resonance.{group}.{name}")
    check_positive(spec.max_frequency_hz, "resonance.max_frequency", "maximum frequency")
    _excitation_count(model)
    for name, (low, high) in spec.ranges.items():
        path = f"resonance.ranges.{name}"
        check_positive(low, path, "range low bound")
        check_positive(high, path, "range high bound")
        if low > high:
            raise ModelError(f"low bound {low:g} is above the high bound {high:g}", path=path)


def _excitation_count(model: Model) -> None:
    """Excitation lines counted (an upper bound) before any is built."""
    spec = model.resonance
    bodies = len(model.shafts) + sum(1 for d in model.disks.values() if d.at is None)
    electrical = model.operation is not None and model.operation.line_frequency_hz is not None
    count = (len(model.gear_meshes) * spec.mesh_harmonics
             + bodies * len(spec.running_orders) + len(spec.orders)
             + sum(exc.harmonics for exc in spec.frequencies.values()) + 2 * electrical)
    if count > MAX_EXCITATION_LINES:
        raise ModelError(f"the resonance check would have up to {count} excitation lines; at "
                         f"most {MAX_EXCITATION_LINES} are checked (fewer harmonics or orders)",
                         path="resonance")


def check_tuning(model: Model) -> None:
    """The tuning section: each variable a parameter with good bounds, modes, margin."""
    spec = model.tuning
    known = {p.path for p in parameters(model)} if spec.vary else set()
    for path, v in spec.vary.items():
        where = f"tuning.vary.{path}"
        if path not in known:
            raise ModelError(f"'{path}' is not a design parameter of this model", path=where)
        problem = variable_problem(v)
        if problem is not None:
            raise ModelError(problem[1], path=f"{where}.{problem[0]}")
    if spec.modes is not None:
        for i, number in enumerate(spec.modes):
            if number < 1:
                raise ModelError(f"mode numbers start at 1, got {number}",
                                 path=f"tuning.modes.{i}")
    if spec.margin is not None:
        check_margin(spec.margin, "tuning.margin")


def check_damping(model: Model) -> None:
    """The damping section: modal ratios in [0, 1), Rayleigh factors zero or more."""
    spec = model.damping
    if spec.modal is not None:
        check_damping_ratio(spec.modal, "damping.modal" if not spec.modal_modes
                            else "damping.modal.default")
    for number, ratio in spec.modal_modes.items():
        check_damping_ratio(ratio, f"damping.modal.modes.{number}")
    check_positive(spec.rayleigh_mass, "damping.rayleigh.mass", "Rayleigh mass factor",
                   allow_zero=True)
    check_positive(spec.rayleigh_stiffness, "damping.rayleigh.stiffness",
                   "Rayleigh stiffness factor", allow_zero=True)
