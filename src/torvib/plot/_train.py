"""The train along its power path: where each shaft and rigid body sits on one axis.

A layout helper shared by the mode-shape plot and the train drawing (no analysis here).
The parts of the train are its shafts (nodes at their axial positions) and its rigid bodies
(disks without ``at``, one node each); springs and gear meshes connect them. Starting at the
driver, the parts are visited depth first along the connections; each part is turned so
that the node it is entered at lies at its near end, and it starts where its parent ends.
Parts that branch from one parent (a power split) start at the same place: the branches
are stacked over one stretch of the axis.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..model._types import GROUND

if TYPE_CHECKING:
    from ..fe import System


@dataclass(frozen=True)
class Part:
    """A shaft or a rigid body placed on the power-path axis.

    ``dofs`` are its DOF indices and ``local`` their positions [m] along the part as
    modelled; ``x`` their positions on the axis (the part turned where ``flipped``);
    ``branch`` counts the branches (0: the path from the driver); ``via`` names the spring
    or mesh it was reached through (None for the first part and for unreached parts);
    ``parent`` the index of the part it was reached from.
    """

    name: str
    kind: str  # "shaft" or "body"
    dofs: np.ndarray
    local: np.ndarray
    x: np.ndarray
    flipped: bool
    branch: int
    via: str | None
    parent: int | None
    reached: bool


@dataclass(frozen=True)
class Link:
    """A spring or mesh between two DOFs (``b`` None where the other end is the frame)."""

    name: str
    kind: str  # "spring", "mesh", "internal mesh"
    a: int
    b: int | None


@dataclass(frozen=True)
class Train:
    """Parts in visiting order, their links, and the axis length [m]."""

    parts: tuple[Part, ...]
    links: tuple[Link, ...]
    length: float
    gap: float
    start: str

    def x_of(self) -> np.ndarray:
        """Axis position [m] of every DOF."""
        n = sum(len(p.dofs) for p in self.parts)
        out = np.zeros(n)
        for p in self.parts:
            out[p.dofs] = p.x
        return out

    def part_of(self) -> np.ndarray:
        """Index of the part of every DOF."""
        n = sum(len(p.dofs) for p in self.parts)
        out = np.zeros(n, dtype=int)
        for k, p in enumerate(self.parts):
            out[p.dofs] = k
        return out


def _parts(system):
    shafts = [(name, "shaft", np.arange(system.nodes.shaft_offsets[name],
                                        system.nodes.shaft_offsets[name] + len(pos)),
               np.asarray(pos, dtype=float)) for name, pos in system.positions.items()]
    bodies = [(label, "body", np.array([i]), np.zeros(1))
              for i, label in enumerate(system.dof_labels) if "." not in label]
    return shafts + bodies


def _links(system) -> list[Link]:
    model = system.model
    nodes = system.nodes
    links = []
    for name, spring in model.springs.items():
        ends = [None if ref == GROUND else nodes.resolve(ref, path=f"springs.{name}")
                for ref in spring.between]
        if ends[0] is None:
            ends = ends[::-1]
        if ends[0] is not None:
            links.append(Link(name, "spring", ends[0], ends[1]))
    for name, mesh in model.gear_meshes.items():
        p, w = system.layout.mesh_dofs[name]
        kind = "internal mesh" if mesh.kind == "internal" else "mesh"
        if p is None:
            p, w = w, None
        if p is not None:
            links.append(Link(name, kind, p, w))
    return links


def _start(system, part_of) -> int:
    op = system.model.operation
    if op is not None:
        try:
            return int(part_of[system.nodes.resolve(op.driver, path="operation.driver")])
        except Exception:  # an invalid driver is the kinematics' error to report
            return 0
    return 0


def _turned(raw_part, entry: int | None, x0: float) -> tuple[np.ndarray, bool]:
    """(axis positions, flipped) of a part that starts at ``x0``, a shaft turned so that the
    node it is entered at (``entry``) lies at its near end."""
    _, kind, dofs, local = raw_part
    length = float(local[-1])
    flipped = False
    if entry is not None and kind == "shaft":
        flipped = bool(local[list(dofs).index(entry)] > 0.5 * length)
    return x0 + (length - local if flipped else local), flipped


def _exits(links, part_of, k: int, dofs, x, placed) -> list[tuple[float, Link, int]]:
    """(axis position, link, DOF beyond) of the links from part ``k`` to parts not placed
    yet, in order along the part's axis."""
    out = []
    for link in links:
        for here, there in ((link.a, link.b), (link.b, link.a)):
            if here is None or there is None or part_of[here] != k:
                continue
            if part_of[there] in placed or part_of[there] == k:
                continue
            out.append((float(x[list(dofs).index(here)]), link, there))
    out.sort(key=lambda item: item[0])
    return out


def power_path(system: System) -> Train:
    """Lay the parts of a train out along its power path from the driver.

    Parameters
    ----------
    system : torvib.System

    Returns
    -------
    Train
        Every part with its axis positions [m]; parts the driver does not reach follow at
        the end, flagged ``reached=False``.
    """
    raw = _parts(system)
    part_of = np.zeros(system.n_dof, dtype=int)
    for k, (_, _, dofs, _) in enumerate(raw):
        part_of[dofs] = k
    links = _links(system)
    lengths = [float(local[-1]) for _, _, _, local in raw]
    gap = 0.04 * max(sum(lengths), 1e-3) if any(lengths) else 1.0
    placed: dict[int, Part] = {}
    order: list[int] = []
    branches = [0]

    def place(k: int, entry: int | None, x0: float, branch: int, via, parent, reached=True):
        """Place part k, then depth first its children, each after this part's end; the
        first child continues this branch, every further one starts a new branch."""
        name, kind, dofs, local = raw[k]
        x, flipped = _turned(raw[k], entry, x0)
        placed[k] = Part(name, kind, dofs, local, x, flipped, branch, via, parent, reached)
        order.append(k)
        end = float(np.max(x))
        first = True
        for _, link, there in _exits(links, part_of, k, dofs, x, placed):
            child = int(part_of[there])
            if child in placed:  # reached meanwhile through another branch
                continue
            if first:
                child_branch = branch
                first = False
            else:
                branches.append(len(branches))
                child_branch = branches[-1]
            place(child, there, end + gap, child_branch, link.name, k)

    start = _start(system, part_of)
    place(start, None, 0.0, 0, None, None)
    for k in range(len(raw)):
        if k not in placed:
            x0 = max(float(np.max(p.x)) for p in placed.values()) + 2 * gap
            branches.append(len(branches))
            place(k, None, x0, branches[-1], None, None, reached=False)
    position = {k: i for i, k in enumerate(order)}  # parents by visiting order

    def renumbered(part: Part) -> Part:
        parent = None if part.parent is None else position[part.parent]
        return Part(**{**part.__dict__, "parent": parent})

    parts = tuple(renumbered(placed[k]) for k in order)
    length = max(float(np.max(p.x)) for p in parts)
    return Train(parts=parts, links=tuple(links), length=length, gap=gap,
                 start=raw[start][0])


def referred(shape: np.ndarray, ratio: np.ndarray) -> np.ndarray:
    """Angles referred to the driver's speed: phi_ref = phi_i n_ref / n_i.

    The angle the driver would turn through for the node's angle: a rigid rotation of a
    geared train refers to one constant, and the strain energy of an element between two
    referred angles is that of the element referred by (n_i / n_ref)^2 (API 684). Nodes the
    driver does not turn (NaN ratio) keep their raw angle.
    """
    ratio = np.where(np.isfinite(ratio) & (ratio != 0), ratio, 1.0)
    return shape / ratio


def shape_nodes(train: Train, y: np.ndarray, *, meshes: bool = True) -> list[float]:
    """Axis positions [m] of the nodes (zero crossings) of a referred shape.

    Along a shaft: linear interpolation between neighbouring nodes of opposite sign; across a
    spring or mesh joining two parts: interpolated between its two nodes (meshes only where
    ``meshes``: raw angles change sign across an external mesh without a node). Values within
    0.1 % of the peak count as zero: a stretch that stays at zero has no node of its own, and
    a node is placed between the nearest values clearly off zero on either side.
    """
    x = train.x_of()
    tol = 1e-3 * (np.max(np.abs(y)) or 1.0)
    found = []
    for part in train.parts:
        values = y[part.dofs]
        pos = part.x
        last = None  # the last node clearly off zero: (index, value)
        for i, v in enumerate(values):
            if abs(v) <= tol:
                continue
            if last is not None and (last[1] > 0) != (v > 0):
                j, a = last
                found.append(float(pos[j] + (pos[i] - pos[j]) * a / (a - v)))
            last = (i, v)
    for link in train.links:
        if link.b is None or (not meshes and link.kind != "spring"):
            continue
        a, b = y[link.a], y[link.b]
        if (a > tol and b < -tol) or (a < -tol and b > tol):
            found.append(float(x[link.a] + (x[link.b] - x[link.a]) * a / (a - b)))
    return sorted(found)


def marks(train: Train, system: System) -> list[tuple[float, str, str]]:
    """(axis position [m], name, kind) of every station, disk, spring and mesh."""
    x = train.x_of()
    model = system.model
    nodes = system.nodes
    out = []
    for name, shaft in model.shafts.items():
        for station, k in shaft.stations.items():
            out.append((float(x[nodes.shaft_offsets[name] + k]), f"{name}.{station}",
                        "station"))
    for name, disk in model.disks.items():
        refs = [name] if disk.at is None else list(disk.at)
        dofs = [nodes.resolve(r, path=f"disks.{name}") for r in refs]
        out.append((float(np.mean(x[dofs])), name, "disk"))
    for link in train.links:
        if link.b is None:
            out.append((float(x[link.a]), link.name, link.kind))
        else:
            out.append((0.5 * float(x[link.a] + x[link.b]), link.name, link.kind))
    return sorted(out, key=lambda m: m[0])
