"""Checks of a model's values and references, for file and Python-built models alike."""

from __future__ import annotations

import math
from collections import OrderedDict
from collections.abc import Sequence
from typing import TYPE_CHECKING

from ..errors import ModelError
from ._geometry import gear_radii
from ._nodes import Nodes, layout_key, number_nodes
from ._reading._limits import (
    MAX_DOF,
    MAX_EXCITATION_LINES,
    MAX_HARMONICS,
    MAX_SECTION_ELEMENTS,
    short,
)
from ._types import GROUND, Model, SpeedRange, TorqueLoad, Variable

if TYPE_CHECKING:
    from ._parameters import Parameter

_RATIO_TOLERANCE = 0.01

MAX_STRESS_CONCENTRATION = 20.0
"""Largest stress concentration factor read. Shoulders, keyways and shrink fits in torsion
give 1.2 to 5 (Peterson); beyond 20 a value is a slip, and it would scale the stress past any
limit (an SCF of 1e300 gave stresses of 1e300 MPa)."""


def _positive_problem(value: object, what: str, *, allow_zero: bool = False) -> str | None:
    """What is wrong with a value that must be a positive (or non-negative) number."""
    if value is None:
        return None
    if (isinstance(value, bool) or not isinstance(value, int | float)
            or (isinstance(value, int) and abs(value) > 1e300) or not math.isfinite(value)):
        return f"{what} must be a finite number, got {short(value)}"
    if value < 0 or (value == 0 and not allow_zero):
        bound = "zero or more" if allow_zero else "positive"
        return f"{what} must be {bound}, got {value:g}"
    return None


def _positive(value: object, path: str, what: str, *, allow_zero: bool = False) -> None:
    problem = _positive_problem(value, what, allow_zero=allow_zero)
    if problem is not None:
        raise ModelError(problem, path=path)


MAX_LOSS_FACTOR = 2.0
"""Largest loss factor eta read (relative damping psi = 2 pi eta up to 4 pi). Steel has some
1e-4, elastomer couplings 0.1 to 0.2, the most lossy viscoelastic layers about 1; an eta of
1e14 made the transient equations so stiff that the run never ended."""


def _loss(value: float | None, path: str, *, relative: bool = False) -> None:
    """A loss factor eta (or, ``relative``, psi = 2 pi eta): zero or more, and physical."""
    what = "relative damping" if relative else "loss factor"
    _positive(value, path, what, allow_zero=True)
    most = 2 * math.pi * MAX_LOSS_FACTOR if relative else MAX_LOSS_FACTOR
    if value is not None and value > most:
        raise ModelError(f"a {what} lies in 0..{most:.3g} (eta up to {MAX_LOSS_FACTOR:g}, "
                         f"psi = 2 pi eta), got {value:g}", path=path)


def variable_problem(v: Variable) -> tuple[str, str] | None:
    """(field, what is wrong) for bounds, step or weight of a tuning variable; None if good.

    0 < low < high, a positive step with a multiple within the bounds, a positive weight.
    """
    for field, what in (("low", "low bound"), ("high", "high bound"), ("step", "step"),
                        ("weight", "weight")):
        problem = _positive_problem(getattr(v, field), what)
        if problem is not None:
            return field, problem
    if v.low >= v.high:
        return "low", f"low bound {v.low:g} must be below the high bound {v.high:g}"
    if v.step is not None and math.floor(v.high / v.step) * v.step < v.low - 1e-12 * v.high:
        return "step", f"no multiple of the step {v.step:g} lies within [{v.low:g}, {v.high:g}]"
    return None


def margin_problem(margin: object) -> str | None:
    """What is wrong with a separation margin (None for a fraction in [0, 1))."""
    if isinstance(margin, bool) or not isinstance(margin, int | float) or not 0 <= margin < 1:
        shown = f"{margin:g}" if isinstance(margin, int | float) else repr(margin)
        return (f"separation margin must lie in [0 %, 100 %), got {shown} (a plain number is a "
                f"fraction: write 0.1 or '10 %')")
    return None


def _margin(margin: object, path: str) -> None:
    problem = margin_problem(margin)
    if problem is not None:
        raise ModelError(problem, path=path)


def _names(model: Model) -> None:
    seen: dict[str, str] = {}
    for group in ("shafts", "disks", "springs", "gear_meshes", "dampers"):
        for name in getattr(model, group):
            path = f"{group}.{name}"
            if not name or "." in name or name == GROUND or name.isdigit():
                raise ModelError(
                    f"'{name}' cannot be a name: names are not empty, hold no '.', are not "
                    f"'ground' and not a number", path=path)
            if name in seen:
                raise ModelError(f"duplicate name '{name}': already used in {seen[name]}; "
                                 f"element names are unique across shafts, disks, springs, "
                                 f"gear meshes and dampers", path=path)
            seen[name] = path


def _shaft_layout(model: Model) -> None:
    for name, shaft in model.shafts.items():
        path = f"shafts.{name}"
        if shaft.material not in model.materials:
            known = ", ".join(model.materials) or "none defined"
            raise ModelError(f"unknown material '{shaft.material}' (materials: {known})",
                             path=f"{path}.material")
        if not shaft.sections:
            raise ModelError("a shaft needs at least one section", path=f"{path}.sections")
        for i, s in enumerate(shaft.sections):
            if isinstance(s.elements, bool) or not isinstance(s.elements, int) or s.elements < 1:
                raise ModelError(f"elements must be a whole number of 1 or more, got "
                                 f"{short(s.elements)}", path=f"{path}.sections.{i}.elements")
            if s.elements > MAX_SECTION_ELEMENTS:
                raise ModelError(f"elements must be at most {MAX_SECTION_ELEMENTS}, got "
                                 f"{short(s.elements)}", path=f"{path}.sections.{i}.elements")
        for station, k in shaft.stations.items():
            sp = f"{path}.stations.{station}"
            if station.isdigit() or "." in station or not station:
                raise ModelError(f"'{station}' cannot be a station name (not a number, no '.')",
                                 path=sp)
            if isinstance(k, bool) or not isinstance(k, int):
                raise ModelError(f"a station is a node number (a whole number), got {k!r}",
                                 path=sp)
            if not 0 <= k <= shaft.n_elements:
                raise ModelError(f"station node {k} does not exist: shaft '{name}' has nodes "
                                 f"0..{shaft.n_elements}", path=sp)


def _shaft_values(model: Model) -> None:
    for m_name, material in model.materials.items():
        _positive(material.shear_modulus, f"materials.{m_name}.shear_modulus", "shear modulus")
        _positive(material.density, f"materials.{m_name}.density", "density")
        _loss(material.loss_factor, f"materials.{m_name}.loss_factor")
        _positive(material.allowable_shear_stress,
                  f"materials.{m_name}.allowable_shear_stress", "allowable shear stress")
    for name, shaft in model.shafts.items():
        for i, s in enumerate(shaft.sections):
            sp = f"shafts.{name}.sections.{i}"
            _positive(s.length, f"{sp}.length", "length")
            _positive(s.outer_diameter, f"{sp}.outer_diameter", "outer diameter")
            _positive(s.inner_diameter, f"{sp}.inner_diameter", "inner diameter",
                      allow_zero=True)
            if s.inner_diameter >= s.outer_diameter:
                raise ModelError(
                    f"inner diameter {s.inner_diameter * 1e3:g} mm must be smaller than the "
                    f"outer diameter {s.outer_diameter * 1e3:g} mm", path=f"{sp}.inner_diameter")
            _positive(s.stress_concentration, f"{sp}.stress_concentration",
                      "stress concentration factor")
            if not 1 <= s.stress_concentration <= MAX_STRESS_CONCENTRATION:
                raise ModelError(f"a stress concentration factor lies in 1.."
                                 f"{MAX_STRESS_CONCENTRATION:g}, got "
                                 f"{s.stress_concentration:g}", path=f"{sp}.stress_concentration")


def _size(model: Model) -> None:
    """Degrees of freedom counted from the model, before the nodes are numbered."""
    n_dof = (sum(shaft.n_elements + 1 for shaft in model.shafts.values())
             + sum(1 for disk in model.disks.values() if disk.at is None))
    if n_dof > MAX_DOF:
        largest = max(model.shafts, key=lambda name: model.shafts[name].n_elements)
        raise ModelError(f"the model would have {n_dof} degrees of freedom; at most {MAX_DOF} "
                         f"are analysed (shaft '{largest}' alone has "
                         f"{model.shafts[largest].n_elements} elements)",
                         path=f"shafts.{largest}.sections")


def _excitation_count(model: Model) -> None:
    """Excitation lines counted (an upper bound) before any is built."""
    spec = model.resonance
    bodies = len(model.shafts) + sum(1 for d in model.disks.values() if d.at is None)
    count = (len(model.gear_meshes) * spec.mesh_harmonics
             + bodies * len(spec.running_orders) + len(spec.orders)
             + sum(exc.harmonics for exc in spec.frequencies.values()))
    if count > MAX_EXCITATION_LINES:
        raise ModelError(f"the resonance check would have up to {count} excitation lines; at "
                         f"most {MAX_EXCITATION_LINES} are checked (fewer harmonics or orders)",
                         path="resonance")


def _refs(nodes: Nodes, refs: Sequence[str], path: str, *,
          ground: bool = False) -> list[int | None]:
    out: list[int | None] = []
    for i, ref in enumerate(refs):
        p = f"{path}.{i}" if len(refs) > 1 else path
        if ground and ref == GROUND:
            out.append(None)
        else:
            out.append(nodes.resolve(ref, path=p))
    return out


def _discrete_layout(model: Model, nodes: Nodes) -> None:
    for name, disk in model.disks.items():
        if disk.at is not None:
            dofs = _refs(nodes, disk.at, f"disks.{name}.at")
            if len(set(dofs)) != len(dofs):
                raise ModelError("the same node is listed twice", path=f"disks.{name}.at")
    for group, what in (("springs", "spring"), ("dampers", "damper")):
        for name, element in getattr(model, group).items():
            path = f"{group}.{name}.between"
            a, b = _refs(nodes, element.between, path, ground=True)
            if a is None and b is None:
                raise ModelError(f"a {what} cannot join the ground to itself", path=path)
            if a == b:
                raise ModelError(f"a {what} joins two different nodes; both ends are "
                                 f"'{element.between[0]}' and '{element.between[1]}'",
                                 path=path)


def _discrete_values(model: Model) -> None:
    for name, disk in model.disks.items():
        _positive(disk.inertia, f"disks.{name}.inertia", "inertia (a node with no inertia "
                  "makes the mass matrix singular)")
        _positive(disk.damping, f"disks.{name}.damping", "damping", allow_zero=True)
    for name, spring in model.springs.items():
        path = f"springs.{name}"
        if not isinstance(spring.rigid, bool):
            raise ModelError(f"rigid must be true or false, got {short(spring.rigid)}",
                             path=f"{path}.rigid")
        if spring.rigid:
            if spring.stiffness is not None or spring.damping or spring.loss_factor \
                    or spring.relative_damping or spring.rated_vibratory_torque is not None:
                raise ModelError("a rigid joint has no stiffness and no damping", path=path)
            continue
        if spring.stiffness is None:
            raise ModelError("missing stiffness (or rigid=True)", path=path)
        _positive(spring.stiffness, f"{path}.stiffness", "stiffness")
        if spring.loss_factor is not None and spring.relative_damping is not None:
            raise ModelError("give either 'loss_factor' (eta) or 'relative_damping' (psi = "
                             "2 pi eta), not both", path=f"{path}.relative_damping")
        _loss(spring.loss_factor, f"{path}.loss_factor")
        _loss(spring.relative_damping, f"{path}.relative_damping", relative=True)
        _positive(spring.damping, f"{path}.damping", "damping", allow_zero=True)
        _positive(spring.rated_vibratory_torque, f"{path}.rated_vibratory_torque",
                  "rated vibratory torque")
    for name, damper in model.dampers.items():
        _positive(damper.coefficient, f"dampers.{name}.coefficient", "damping coefficient")


def _mesh_layout(model: Model, nodes: Nodes) -> None:
    for name, mesh in model.gear_meshes.items():
        path = f"gear_meshes.{name}"
        dofs = [None if gear.ground else nodes.resolve(gear.at, path=f"{path}.{role}.at")
                for role, gear in (("pinion", mesh.pinion), ("wheel", mesh.wheel))]
        if dofs[0] is None and dofs[1] is None:
            raise ModelError("pinion and wheel cannot both be on the ground", path=path)
        if dofs[0] is not None and dofs[0] == dofs[1]:
            raise ModelError(f"pinion and wheel are at the same node "
                             f"'{nodes.labels[dofs[0]]}'", path=f"{path}.wheel.at")


def _mesh_values(model: Model) -> None:
    for name, mesh in model.gear_meshes.items():
        path = f"gear_meshes.{name}"
        for role in ("pinion", "wheel"):
            gear = getattr(mesh, role)
            gp = f"{path}.{role}"
            if isinstance(gear.teeth, bool) or not isinstance(gear.teeth, int) or gear.teeth < 1:
                raise ModelError(f"teeth must be a whole number of 1 or more, got "
                                 f"{gear.teeth!r}", path=f"{gp}.teeth")
            _positive(gear.radius, f"{gp}.radius", "radius")
            if gear.radius is None and mesh.normal_module is None:
                raise ModelError("missing pitch radius: give 'radius' here or the mesh's "
                                 "'normal_module'", path=f"{gp}.radius")
        _positive(mesh.normal_module, f"{path}.normal_module", "normal module")
        if not 0 < mesh.pressure_angle < math.pi / 2:
            raise ModelError(f"pressure angle must lie between 0 and 90 deg, got "
                             f"{math.degrees(mesh.pressure_angle):g} deg (a plain number is in "
                             f"rad; write e.g. '20 deg')", path=f"{path}.pressure_angle")
        if not -math.pi / 2 < mesh.helix_angle < math.pi / 2:
            raise ModelError(f"helix angle must lie between -90 and 90 deg, got "
                             f"{math.degrees(mesh.helix_angle):g} deg (a plain number is in "
                             f"rad; write e.g. '10 deg')", path=f"{path}.helix_angle")
        _mesh_stiffness(mesh, path)
        _loss(mesh.loss_factor, f"{path}.loss_factor")
        if mesh.kind == "internal" and mesh.wheel.teeth <= mesh.pinion.teeth:
            raise ModelError(f"an internal mesh needs a ring wheel with more teeth than the "
                             f"pinion ({mesh.wheel.teeth} <= {mesh.pinion.teeth})",
                             path=f"{path}.wheel.teeth")
        _radius_ratio(mesh, path)


def _mesh_stiffness(mesh, path: str) -> None:
    per_width = mesh.stiffness_per_width is not None or mesh.face_width is not None
    if mesh.mesh_stiffness is not None and per_width:
        raise ModelError("give either 'mesh_stiffness' or 'stiffness_per_width' with "
                         "'face_width', not both", path=f"{path}.mesh_stiffness")
    if mesh.mesh_stiffness is None:
        for key in ("stiffness_per_width", "face_width"):
            if getattr(mesh, key) is None:
                raise ModelError(f"missing key '{key}' (or give 'mesh_stiffness' in N/m)",
                                 path=f"{path}.{key}")
    _positive(mesh.mesh_stiffness, f"{path}.mesh_stiffness", "mesh stiffness")
    _positive(mesh.stiffness_per_width, f"{path}.stiffness_per_width", "stiffness per width")
    _positive(mesh.face_width, f"{path}.face_width", "face width")


def _radius_ratio(mesh, path: str) -> None:
    r_p, r_w = gear_radii(mesh)
    teeth_ratio = mesh.pinion.teeth / mesh.wheel.teeth
    if abs(r_p / r_w / teeth_ratio - 1.0) > _RATIO_TOLERANCE:
        raise ModelError(f"pitch radii {r_p * 1e3:g} mm / {r_w * 1e3:g} mm do not match the "
                         f"teeth {mesh.pinion.teeth}/{mesh.wheel.teeth} (ratio "
                         f"{r_p / r_w:.4f} against {teeth_ratio:.4f})", path=f"{path}.wheel.radius")


def _operation_values(model: Model) -> None:
    op = model.operation
    if op is None:
        return
    if isinstance(op.speed_rpm, SpeedRange):
        _positive(op.speed_rpm.min, "operation.speed.min", "speed", allow_zero=True)
        _positive(op.speed_rpm.max, "operation.speed.max", "speed")
        if op.speed_rpm.min >= op.speed_rpm.max:
            raise ModelError(f"min {op.speed_rpm.min:g} rpm must be below max "
                             f"{op.speed_rpm.max:g} rpm", path="operation.speed.min")
    else:
        _positive(op.speed_rpm, "operation.speed", "speed")


def _references(model: Model, nodes: Nodes) -> None:
    """Node references outside the elements: the driver, the orders' speed sources."""
    if model.operation is not None:
        nodes.resolve(model.operation.driver, path="operation.driver")
    for name, order in model.resonance.orders.items():
        _speed_reference(model, nodes, order.of, f"resonance.orders.{name}.of")


def _resonance(model: Model) -> None:
    spec = model.resonance
    if (isinstance(spec.mesh_harmonics, bool) or not isinstance(spec.mesh_harmonics, int)
            or not 1 <= spec.mesh_harmonics <= MAX_HARMONICS):
        raise ModelError(f"mesh_harmonics must be a whole number from 1 to {MAX_HARMONICS}, "
                         f"got {short(spec.mesh_harmonics)}", path="resonance.mesh_harmonics")
    _margin(spec.separation_margin, "resonance.separation_margin")
    for i, running in enumerate(spec.running_orders):
        _positive(running, f"resonance.running_orders.{i}", "running order")
    for name, exc in spec.frequencies.items():
        path = f"resonance.frequencies.{name}"
        _positive(exc.frequency_hz, path, "frequency")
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
        _positive(order.order, f"{path}.order", "order")
    _positive(spec.max_frequency_hz, "resonance.max_frequency", "maximum frequency")
    _excitation_count(model)
    for name, (low, high) in spec.ranges.items():
        path = f"resonance.ranges.{name}"
        _positive(low, path, "range low bound")
        _positive(high, path, "range high bound")
        if low > high:
            raise ModelError(f"low bound {low:g} is above the high bound {high:g}", path=path)


def _speed_reference(model: Model, nodes: Nodes, ref: str, path: str) -> None:
    """A speed reference is a node or a gear of a mesh (``girth_a.wheel``)."""
    mesh, _, role = ref.rpartition(".")
    if mesh in model.gear_meshes and role in ("pinion", "wheel"):
        return
    nodes.resolve(ref, path=path)


def _tuning(model: Model) -> None:
    spec = model.tuning
    known = {p.path for p in _parameters(model)} if spec.vary else set()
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
        _margin(spec.margin, "tuning.margin")


def _parameters(model: Model) -> tuple[Parameter, ...]:
    from ._parameters import parameters

    return parameters(model)


def _layout_key(model: Model) -> tuple:
    """What the layout checks (:func:`_layout`) read: the layout, the material names, the
    driver and the orders' speed sources; nothing else."""
    return (layout_key(model), tuple(model.materials),
            model.operation.driver if model.operation else None,
            tuple((n, o.of) for n, o in model.resonance.orders.items()))


_LAYOUTS: OrderedDict = OrderedDict()
_LAYOUTS_SIZE = 16


def _layout(model: Model) -> Nodes:
    """Names, materials, stations and node references: what depends on the layout only."""
    _names(model)
    _shaft_layout(model)
    _size(model)
    nodes = number_nodes(model)
    if nodes.n_dof == 0:
        raise ModelError("the model has no degrees of freedom: add shafts or disks",
                         path="shafts")
    _discrete_layout(model, nodes)
    _mesh_layout(model, nodes)
    _references(model, nodes)
    return nodes


def _ratio(value: float, path: str) -> None:
    if not 0 <= value < 1:
        raise ModelError(f"a damping ratio lies in [0, 1) (0 % to below 100 %), got {value:g} "
                         f"(a plain number is a fraction: write 0.015 or '1.5 %')", path=path)


def _damping(model: Model) -> None:
    spec = model.damping
    if spec.modal is not None:
        _ratio(spec.modal, "damping.modal" if not spec.modal_modes
               else "damping.modal.default")
    for number, ratio in spec.modal_modes.items():
        _ratio(ratio, f"damping.modal.modes.{number}")
    _positive(spec.rayleigh_mass, "damping.rayleigh.mass", "Rayleigh mass factor",
              allow_zero=True)
    _positive(spec.rayleigh_stiffness, "damping.rayleigh.stiffness",
              "Rayleigh stiffness factor", allow_zero=True)


def _grounded(model: Model, nodes: Nodes, start: int) -> bool:
    """Whether the part of the train that holds DOF ``start`` is tied to the frame through
    springs or gear meshes (static torques then have a reaction)."""
    joined: dict[int, list[int]] = {}

    def join(a, b):
        joined.setdefault(a, []).append(b)
        joined.setdefault(b, []).append(a)

    for name, shaft in model.shafts.items():
        first = nodes.shaft_offsets[name]
        for k in range(shaft.n_elements):
            join(first + k, first + k + 1)
    ground = -1
    for spring in model.springs.values():
        a, b = (ground if r == GROUND else nodes.resolve(r, path="springs")
                for r in spring.between)
        join(a, b)
    for mesh in model.gear_meshes.values():
        p, w = (ground if g.ground else nodes.resolve(g.at, path="gear_meshes")
                for g in (mesh.pinion, mesh.wheel))
        join(p, w)
    seen, stack = {start}, [start]
    while stack:
        for there in joined.get(stack.pop(), ()):
            if there not in seen:
                seen.add(there)
                stack.append(there)
    return ground in seen


def _power(model: Model, nodes: Nodes) -> None:
    op = model.operation
    if op is None:
        return
    _positive(op.power, "operation.power", "power")
    if op.absorbed and op.power is None:
        raise ModelError("'absorbed' shares need the driver's 'power'", path="operation.absorbed")
    for ref, share in op.absorbed.items():
        path = f"operation.absorbed.{ref}"
        nodes.resolve(ref, path=path)
        if not 0 < share <= 1:
            raise ModelError(f"a share of the power lies in (0 %, 100 %], got {share:g}",
                             path=path)
    if op.absorbed and abs(sum(op.absorbed.values()) - 1.0) > 1e-6:
        raise ModelError(f"the absorbed shares sum to {100 * sum(op.absorbed.values()):.6g} %, "
                         f"not 100 %", path="operation.absorbed")
    if op.power is not None and not op.absorbed:
        driver = nodes.resolve(op.driver, path="operation.driver")
        if not _grounded(model, nodes, driver):
            raise ModelError("the driven train is free (not tied to the frame): say where the "
                             "power leaves it with 'absorbed: {NODE: SHARE, ...}'",
                             path="operation.power")


def _ground_gear(model: Model, ref: str) -> str | None:
    """The mesh whose ground gear ``ref`` names (``girth_a.wheel``), if any."""
    mesh, _, role = ref.rpartition(".")
    if mesh in model.gear_meshes and role in ("pinion", "wheel"):
        if getattr(model.gear_meshes[mesh], role).ground:
            return mesh
    return None


def _loads(model: Model, nodes: Nodes) -> None:
    for name, load in model.loads.items():
        path = f"loads.{name}"
        if isinstance(load, TorqueLoad):
            mesh = _ground_gear(model, load.at)
            if mesh is not None:
                raise ModelError(f"'{load.at}' is a gear on the ground (the frame): it has no "
                                 f"degree of freedom to load", path=f"{path}.at")
            nodes.resolve(load.at, path=f"{path}.at")
            _positive(load.frequency_hz, f"{path}.frequency", "frequency")
            _positive(load.order, f"{path}.order", "order")
            _torque(load.torque, f"{path}.torque")
            continue
        if load.mesh not in model.gear_meshes:
            mesh = _ground_gear(model, load.mesh)
            if mesh is not None:
                raise ModelError(f"'{load.mesh}' is the gear on the ground of mesh '{mesh}': a "
                                 f"transmission error belongs to a mesh; write 'mesh: {mesh}' "
                                 f"(it loads the pinion, the wheel on the frame has no degree "
                                 f"of freedom)", path=f"{path}.mesh")
            known = ", ".join(model.gear_meshes) or "none defined"
            raise ModelError(f"unknown gear mesh '{load.mesh}' (gear meshes: {known})",
                             path=f"{path}.mesh")
        for i, amplitude in enumerate(load.amplitudes):
            _positive(amplitude, f"{path}.transmission_error.{i}", "transmission error",
                      allow_zero=True)


def _torque(torque, path: str) -> None:
    if torque.speeds_rpm is not None:
        for i, (n, t) in enumerate(zip(torque.speeds_rpm, torque.values, strict=True)):
            _positive(n, f"{path}.speeds.{i}", "speed", allow_zero=True)
            _positive(t, f"{path}.values.{i}", "torque", allow_zero=True)
            if i and n <= torque.speeds_rpm[i - 1]:
                raise ModelError("the table's speeds must rise from one entry to the next",
                                 path=f"{path}.speeds.{i}")
        return
    where = f"{path}.value" if torque.at_speed_rpm is not None else path
    _positive(torque.value, where, "torque amplitude", allow_zero=True)
    _positive(torque.at_speed_rpm, f"{path}.at_speed", "reference speed")
    if not math.isfinite(torque.exponent):
        raise ModelError("the exponent must be a finite number", path=f"{path}.exponent")


def validate(model: Model) -> Nodes:
    """Check every value and reference of a model; return its node numbering.

    The checks of the layout (names, references) are remembered for the last few layouts,
    so that re-analysis of a model with new parameter values checks only the values.

    Raises
    ------
    ModelError
        The first problem found, with its key path.
    """
    key = _layout_key(model)
    nodes = _LAYOUTS.get(key)
    if nodes is None:
        nodes = _layout(model)
        _LAYOUTS[key] = nodes
        if len(_LAYOUTS) > _LAYOUTS_SIZE:
            _LAYOUTS.popitem(last=False)
    _shaft_values(model)
    _discrete_values(model)
    _mesh_values(model)
    _operation_values(model)
    _resonance(model)
    _tuning(model)
    _damping(model)
    _power(model, nodes)
    _loads(model, nodes)
    _transient(model, nodes)
    return nodes


def _transient(model: Model, nodes: Nodes) -> None:
    # the transient stage's checks load with the first model that has such a section
    for name, material in model.materials.items():
        if material.fatigue is not None:
            from ._transient import check_fatigue

            check_fatigue(material.fatigue, f"materials.{name}.fatigue")
    for name, spring in model.springs.items():
        _positive(spring.rated_torque, f"springs.{name}.rated_torque", "rated torque")
    if model.transient is not None:
        from ._transient import check_transient

        check_transient(model.transient, model, lambda ref, path: nodes.resolve(ref, path=path))
