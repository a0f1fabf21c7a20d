"""Excitation frequencies of a drivetrain over its operating speeds (theory.md section 4).

Every excitation is a line ``f = fixed_hz + hz_per_rpm * n`` over the driver speed n [rpm]:

- the tooth-mesh frequency of every gear mesh and its harmonics, h z_p |n_p| / 60;
- running orders (default 1x and 2x) of every shaft and rigid body, o |n| / 60;
- orders of a node's or a gear's speed that the user names (``resonance.orders``);
- fixed frequencies the user lists (``resonance.frequencies``, e.g. a converter's
  switching frequency), with their harmonics; these do not move with the speed;
- the air-gap torques of a motor fed from the grid (``operation.line_frequency``), fixed
  too: ``line 1x`` (the torque of a short circuit or a switching event, oscillating at the
  line frequency while it decays) and ``line 2x`` (the pulsating torque of an unbalanced
  supply's negative-sequence currents).

At a fixed speed a line is one frequency; over a speed range [n_min, n_max] it covers the band
[f(n_min), f(n_max)]. Sources that turn at one speed give one line: bodies joined rigidly (a
shaft and the rigid bodies on it) and bodies at the same speed (the two output shafts of a
power split, named ``output_a/output_b``); meshes with the same mesh frequency (``stage_2a/
stage_2b mesh x1``). One line per physical frequency keeps the check and the chart readable;
the line's ``sources`` still name every mesh or body behind it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..errors import ArgumentError, ModelError
from ..fe._assembly import System
from ..fe._kinematics import Kinematics, kinematics
from ..model._frozen import freeze_fields
from ..model._origin import located
from ..model._records import Tabular

_SAME = 1e-9
"""Relative tolerance under which two speeds or mesh frequencies count as the same."""

@dataclass(frozen=True)
class ExcitationLine:
    """One excitation: ``f = fixed_hz + hz_per_rpm * n`` at driver speed n [rpm].

    Attributes
    ----------
    name : str
        Readable name: ``"stage_1 mesh x2"``, ``"intermediate 1x"``, ``"line x2"``.
    kind : str
        ``"mesh"``, ``"running"``, ``"order"`` (a user's order of a node's speed),
        ``"frequency"`` (a user's fixed frequency) or ``"electrical"`` (1x and 2x the line
        frequency of a motor fed from the grid).
    sources : tuple of str
        Meshes, bodies (shafts and rigid bodies) or the user's key behind the line.
    harmonic : float
        Harmonic number (mesh, fixed frequency) or order (running speed, user order).
    hz_per_rpm : float
        Slope [Hz/rpm] over the driver speed; 0 for a fixed frequency.
    fixed_hz : float
        Frequency [Hz] of a fixed excitation; 0 for one that moves with the speed.
    low_hz, high_hz : float
        Band [Hz] over the operating speed(s); equal at a fixed speed.
    """

    name: str
    kind: str
    sources: tuple[str, ...]
    harmonic: float
    hz_per_rpm: float
    fixed_hz: float
    low_hz: float
    high_hz: float

    def frequency_hz(self, driver_rpm: ArrayLike) -> np.ndarray:
        """Frequency [Hz] at a driver speed [rpm] (scalar or array)."""
        return self.fixed_hz + self.hz_per_rpm * np.asarray(driver_rpm, dtype=float)

    @property
    def moves_with_speed(self) -> bool:
        return self.hz_per_rpm > 0


@dataclass(frozen=True)
class Excitations(Tabular):
    """The excitation lines of a model over its operating speed(s).

    Attributes
    ----------
    lines : tuple of ExcitationLine
        In the order meshes, running orders, user orders, user frequencies, electrical
        lines.
    driver : str
        The driving node whose speed the lines are given against.
    speed_range_rpm : tuple of float
        (min, max) driver speed [rpm]; min == max at a fixed speed.
    """

    lines: tuple[ExcitationLine, ...]
    driver: str
    speed_range_rpm: tuple[float, float]

    def __post_init__(self) -> None:
        freeze_fields(self, "lines", "speed_range_rpm")

    def __len__(self) -> int:
        return len(self.lines)

    def __repr__(self) -> str:
        return self.short_repr()

    def summary(self) -> str:
        low, high = self.speed_range_rpm
        speed = f"{low:g} rpm" if low == high else f"{low:g}..{high:g} rpm"
        return f"{len(self.lines)} lines, driver {self.driver} at {speed}"

    def records(self) -> list[dict]:
        """One row an excitation line."""
        return [{"name": x.name, "kind": x.kind, "low_hz": x.low_hz, "high_hz": x.high_hz,
                 "hz_per_rpm": x.hz_per_rpm} for x in self.lines]

    def __iter__(self):
        return iter(self.lines)

    @property
    def fixed_speed(self) -> bool:
        """True for one operating speed, False for a speed range."""
        return self.speed_range_rpm[0] == self.speed_range_rpm[1]

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(line.name for line in self.lines)

    @property
    def low_hz(self) -> np.ndarray:
        """Lower band edges [Hz], one per line."""
        return np.array([line.low_hz for line in self.lines], dtype=float)

    @property
    def high_hz(self) -> np.ndarray:
        """Upper band edges [Hz], one per line (the frequency at a fixed speed)."""
        return np.array([line.high_hz for line in self.lines], dtype=float)

    def at(self, driver_rpm: float) -> np.ndarray:
        """Frequency [Hz] of every line at one driver speed [rpm]."""
        return np.array([float(line.frequency_hz(driver_rpm)) for line in self.lines])

    def line(self, name: str) -> ExcitationLine:
        """The line called ``name``."""
        for line in self.lines:
            if line.name == name:
                return line
        raise ArgumentError(f"no excitation line is called {name!r} (lines: "
                            f"{', '.join(self.names)})")


def _same(a: float, b: float) -> bool:
    return abs(a - b) <= _SAME * max(abs(a), abs(b))


def _groups(items: list[tuple[str, float]]) -> list[tuple[tuple[str, ...], float]]:
    """Group ``(name, value)`` pairs with equal values, keeping first-seen order."""
    groups: list[tuple[list[str], float]] = []
    for name, value in items:
        for names, shared in groups:
            if _same(value, shared):
                names.append(name)
                break
        else:
            groups.append(([name], value))
    return [(tuple(names), value) for names, value in groups]


def _order_text(order: float) -> str:
    return f"{order:g}x"


def _body_names(system: System) -> dict[int, str]:
    """A readable name for every rigidly joined body: its shafts, else its rigid bodies.

    The driver leads where it is a rigid body on a shaft (``motor/input``): an engineer
    calls that speed the motor speed as readily as the input-shaft speed.
    """
    model = system.model
    driver = model.operation.driver if model.operation is not None else None
    shafts: dict[int, list[str]] = {}
    rigid: dict[int, list[str]] = {}
    for name, first in system.nodes.shaft_offsets.items():
        shafts.setdefault(int(system.body[first]), []).append(name)
    for label, dof in system.nodes.index.items():
        if "." not in label:
            rigid.setdefault(int(system.body[dof]), []).append(label)
    names = {}
    for body in range(system.n_bodies):
        parts = list(shafts.get(body, []))
        bodies = rigid.get(body, [])
        if not parts:
            parts = bodies
        elif driver in bodies:
            parts = [driver, *parts]
        names[body] = "/".join(parts)
    return names


def _band(hz_per_rpm: float, fixed_hz: float, speeds: tuple[float, float]):
    return fixed_hz + hz_per_rpm * speeds[0], fixed_hz + hz_per_rpm * speeds[1]


def _speed_line(name, kind, sources, harmonic, hz_per_rpm, speeds) -> ExcitationLine:
    low, high = _band(hz_per_rpm, 0.0, speeds)
    return ExcitationLine(name=name, kind=kind, sources=tuple(sources),
                          harmonic=float(harmonic), hz_per_rpm=float(hz_per_rpm),
                          fixed_hz=0.0, low_hz=float(low), high_hz=float(high))


def _mesh_lines(kin: Kinematics, harmonics: int, speeds) -> list[ExcitationLine]:
    # Mesh frequency per driver rpm: z_p |n_p / n_driver| / 60.
    # A mesh the driver does not turn (NaN ratio) has no mesh frequency: no line (the
    # model's loading warned about the loose part).
    per_rpm = [(name, teeth * abs(kin.gear_ratio[f"{name}.pinion"]) / 60.0)
               for name, teeth in kin.mesh_teeth.items()
               if np.isfinite(kin.gear_ratio[f"{name}.pinion"])]
    lines = []
    for names, slope in _groups(per_rpm):
        for h in range(1, harmonics + 1):
            lines.append(_speed_line(f"{'/'.join(names)} mesh x{h}", "mesh", names, h,
                                     h * slope, speeds))
    return lines


def _running_lines(system: System, kin: Kinematics, orders, speeds) -> list[ExcitationLine]:
    names = _body_names(system)
    by_body: dict[int, float] = {}
    for dof, body in enumerate(system.body):
        by_body.setdefault(int(body), abs(float(kin.ratio[dof])))
    # A body the driver does not turn (NaN ratio) has no running speed to excite.
    driven = [(names[b], r) for b, r in by_body.items() if np.isfinite(r) and r > 0]
    lines = []
    for group, ratio in _groups(driven):
        for order in orders:
            lines.append(_speed_line(f"{'/'.join(group)} {_order_text(order)}", "running",
                                     group, order, order * ratio / 60.0, speeds))
    return lines


def _speed_ratio(system: System, kin: Kinematics, ref: str, path: str) -> float:
    """|speed of a node or of a mesh gear (``girth_a.wheel``) / driver speed|."""
    if ref in kin.gear_ratio:
        ratio = kin.gear_ratio[ref]
    else:
        ratio = kin.ratio[system.nodes.resolve(ref, path=path)]
    if not np.isfinite(ratio):
        raise ModelError(f"'{ref}' is not turned by the driver '{kin.driver}', so it has no "
                         f"speed to take an order of", path=path)
    return abs(float(ratio))


def _order_lines(system: System, kin: Kinematics, speeds) -> list[ExcitationLine]:
    lines = []
    for name, order in system.model.resonance.orders.items():
        ratio = _speed_ratio(system, kin, order.of, f"resonance.orders.{name}.of")
        lines.append(_speed_line(name, "order", (name,), order.order,
                                 order.order * ratio / 60.0, speeds))
    return lines


def _frequency_lines(system: System) -> list[ExcitationLine]:
    lines = []
    for name, exc in system.model.resonance.frequencies.items():
        for h in range(1, exc.harmonics + 1):
            label = f"{name} x{h}" if exc.harmonics > 1 else name
            f = h * exc.frequency_hz
            lines.append(ExcitationLine(name=label, kind="frequency", sources=(name,),
                                        harmonic=float(h), hz_per_rpm=0.0, fixed_hz=f,
                                        low_hz=f, high_hz=f))
    return lines


ELECTRICAL_HARMONICS = (1, 2)
"""Multiples of the line frequency that a motor fed from the grid excites: 1x and 2x."""


def _electrical_lines(system: System) -> list[ExcitationLine]:
    """``line 1x`` and ``line 2x`` of ``operation.line_frequency`` (none where it is not given)."""
    op = system.model.operation
    if op is None or op.line_frequency_hz is None:
        return []
    return [ExcitationLine(name=f"line {h}x", kind="electrical",
                           sources=("operation.line_frequency",), harmonic=float(h),
                           hz_per_rpm=0.0, fixed_hz=h * op.line_frequency_hz,
                           low_hz=h * op.line_frequency_hz, high_hz=h * op.line_frequency_hz)
            for h in ELECTRICAL_HARMONICS]


def _speeds(kin: Kinematics, speed_rpm, speed_range_rpm) -> tuple[float, float]:
    if speed_rpm is not None and speed_range_rpm is not None:
        raise ArgumentError("give speed_rpm or speed_range_rpm, not both")
    if speed_rpm is not None:
        if not speed_rpm > 0:
            raise ArgumentError(f"the speed must be positive, got {speed_rpm:g} rpm")
        return float(speed_rpm), float(speed_rpm)
    if speed_range_rpm is None:
        speed_range_rpm = kin.speed_range_rpm
    if speed_range_rpm is None:
        return kin.driver_rpm, kin.driver_rpm
    low, high = (float(s) for s in speed_range_rpm)
    if not 0 <= low < high:
        raise ArgumentError(f"a speed range needs 0 <= min < max, got {low:g}..{high:g} rpm")
    return low, high


@located
def excitations(system: System, *, speed_rpm: float | None = None,
                speed_range_rpm: tuple[float, float] | None = None) -> Excitations:
    """The excitation lines of a model at its operating speed or over its speed range.

    Parameters
    ----------
    system : System
        The assembled model; its ``operation`` and ``resonance`` sections say the driver, the
        speed, the mesh harmonics, running orders, user orders and fixed frequencies.
    speed_rpm : float, optional
        A fixed driver speed [rpm] instead of the model's.
    speed_range_rpm : tuple of float, optional
        A driver speed range (min, max) [rpm] instead of the model's.

    Returns
    -------
    Excitations
        Lines f = fixed_hz + hz_per_rpm n [Hz] over the driver speed n [rpm], each with its
        band [Hz] over the speeds, for: every mesh (merged where mesh frequencies are equal),
        harmonics 1..``mesh_harmonics``; every running order of every driven body (merged
        where bodies turn at one speed); every user order; every user frequency and its
        harmonics; 1x and 2x the line frequency (``line 1x``, ``line 2x``) where
        ``operation.line_frequency`` is given.

    Raises
    ------
    ModelError
        No ``operation`` section, a locked train, or an order of a node the driver does not
        turn.
    ArgumentError
        A speed that is not positive, a range with min >= max, or both a speed and a range.

    Examples
    --------
    >>> system = torvib.assemble(torvib.load("examples/mill-side-drive.yaml"))
    >>> lines = torvib.excitations(system)
    >>> print(lines.summary())
    17 lines, driver motor at 990 rpm
    >>> lines.names[:4]
    ('stage_1 mesh x1', 'stage_1 mesh x2', 'stage_1 mesh x3', 'stage_2a/stage_2b mesh x1')
    >>> line = lines.line("line 2x")     # the motor runs direct on line from 50 Hz
    >>> line.kind, line.fixed_hz, line.hz_per_rpm
    ('electrical', 100.0, 0.0)
    >>> line = torvib.excitations(system, speed_range_rpm=(600, 990)).line("stage_1 mesh x1")
    >>> line.hz_per_rpm, line.low_hz, line.high_hz      # z_p / 60 per rpm of the pinion
    (0.45, 270.0, 445.5)
    """
    kin = kinematics(system)
    speeds = _speeds(kin, speed_rpm, speed_range_rpm)
    spec = system.model.resonance
    lines = (*_mesh_lines(kin, spec.mesh_harmonics, speeds),
             *_running_lines(system, kin, spec.running_orders, speeds),
             *_order_lines(system, kin, speeds), *_frequency_lines(system),
             *_electrical_lines(system))
    return Excitations(lines=tuple(lines), driver=kin.driver, speed_range_rpm=speeds)
