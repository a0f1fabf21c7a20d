"""The drivetrain model: frozen dataclasses holding SI floats (speeds in rpm).

A model is a plain description, as written in a model file; nothing here computes. Nodes are
addressed by reference strings:

- ``"shaft.k"``: node k (0..N) of a shaft of N elements;
- ``"shaft.station"``: a named station of a shaft;
- ``"name"``: a rigid body, i.e. a disk given without ``at``;
- ``"ground"`` (springs only): the rigid frame.

Frozen means frozen: the mappings inside are :class:`~torvib.model._frozen.FrozenDict` and the
sequences tuples (plain dicts and lists given to a constructor are converted), so models
compare by value, are hashable and cannot be changed in place; a changed model is a new one
(:func:`torvib.with_values`, :func:`dataclasses.replace`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from ._frozen import FrozenDict, freeze_fields

GROUND = "ground"


@dataclass(frozen=True)
class Material:
    """Shaft material: shear modulus G [Pa] and density rho [kg/m^3].

    ``loss_factor`` eta: hysteretic damping, shaft elements get k (1 + i eta) (dynamics.md 1);
    ``allowable_shear_stress`` [Pa]: the vibratory shear stress amplitude limit of shafts of
    this material (None: no check).
    """

    shear_modulus: float
    density: float
    loss_factor: float = 0.0
    allowable_shear_stress: float | None = None


@dataclass(frozen=True)
class Section:
    """A prismatic shaft section of ``elements`` equal finite elements (lengths in m).

    ``stress_concentration`` is the factor SCF of its shear stress tau = SCF |T| (D/2) / Jp.
    """

    length: float
    outer_diameter: float
    inner_diameter: float = 0.0
    elements: int = 1
    stress_concentration: float = 1.0
    #: ``elements: auto``: the count is chosen on loading from the element's known error
    #: (node references count the section as ``elements`` elements, 1 by default).
    auto: bool = False


@dataclass(frozen=True)
class Shaft:
    """A shaft of consecutive sections of one material; nodes 0..N along its axis."""

    material: str
    sections: tuple[Section, ...]
    stations: dict[str, int] = field(default_factory=FrozenDict)

    def __post_init__(self) -> None:
        freeze_fields(self, "sections", "stations")

    @property
    def n_elements(self) -> int:
        return sum(s.elements for s in self.sections)


@dataclass(frozen=True)
class Disk:
    """A rigid inertia J [kg m^2].

    ``at`` is None for a rigid body with a node of its own, or a tuple of node references
    over which J is spread equally (theory.md section 3). ``damping`` [N m s/rad] is an
    absolute viscous damping to the frame (propellers, fans: c = dT/domega), spread like J.
    """

    inertia: float
    at: tuple[str, ...] | None = None
    damping: float = 0.0

    def __post_init__(self) -> None:
        freeze_fields(self, "at")


@dataclass(frozen=True)
class Spring:
    """A torsional spring k [N m/rad] between two nodes; the second may be ``"ground"``.

    Damping (dynamics.md 1): ``loss_factor`` eta or ``relative_damping`` psi (coupling
    catalogues, eta = psi / (2 pi)), not both: hysteretic, k (1 + i eta); ``damping``
    [N m s/rad]: a viscous damper in parallel. ``rated_vibratory_torque`` [N m] is the
    continuous vibratory torque rating T_KW (None: no check).

    ``rigid=True`` makes it a rigid joint (``stiffness`` None): the two nodes turn as one, by
    a constraint on the degrees of freedom rather than by a huge stiffness (the remedy for
    an ill-conditioned model with a near-rigid coupling or a near-massless node).
    """

    between: tuple[str, str]
    stiffness: float | None
    loss_factor: float | None = None
    relative_damping: float | None = None
    damping: float = 0.0
    rated_vibratory_torque: float | None = None
    rigid: bool = False

    @property
    def hysteretic_loss_factor(self) -> float:
        """eta: the loss factor, or psi / (2 pi), or 0."""
        if self.loss_factor is not None:
            return self.loss_factor
        if self.relative_damping is not None:
            return self.relative_damping / (2.0 * math.pi)
        return 0.0

    def __post_init__(self) -> None:
        freeze_fields(self, "between")


@dataclass(frozen=True)
class Damper:
    """A viscous damper c [N m s/rad] between two nodes; the second may be ``"ground"``."""

    between: tuple[str, str]
    coefficient: float

    def __post_init__(self) -> None:
        freeze_fields(self, "between")


@dataclass(frozen=True)
class Gear:
    """One gear of a mesh: its node (None where ``ground``), teeth, optional pitch radius [m]."""

    teeth: int
    at: str | None = None
    radius: float | None = None
    ground: bool = False
    #: ``inertia: auto``: the rim factor of a blank whose inertia follows from the geometry,
    #: J = rim pi rho b r^4 / 2 (None: the gear's inertia is a disk of the model, if any).
    rim: float | None = None
    #: The material whose density the blank has (default: the model's only material).
    material: str | None = None


@dataclass(frozen=True)
class GearMesh:
    """A gear mesh (theory.md section 4).

    Stiffness is ``mesh_stiffness`` [N/m] or ``stiffness_per_width`` [N/m^2] times
    ``face_width`` [m]; radii come from each gear's ``radius`` or from ``normal_module`` [m]
    as r = m_n z / (2 cos beta). Angles in rad.
    """

    pinion: Gear
    wheel: Gear
    kind: str = "external"
    normal_module: float | None = None
    pressure_angle: float = 0.3490658503988659  # 20 deg
    helix_angle: float = 0.0
    mesh_stiffness: float | None = None
    stiffness_per_width: float | None = None
    face_width: float | None = None
    loss_factor: float = 0.0


@dataclass(frozen=True)
class SpeedRange:
    """An operating speed range [rpm] for a variable-speed drive."""

    min: float
    max: float


@dataclass(frozen=True)
class Operation:
    """The operating point: the driver node and its speed [rpm] (or speed range).

    ``power`` [W] is transmitted by the driver (static torques in every element);
    ``absorbed`` maps the nodes where it leaves a free (ungrounded) train to their shares
    (fractions summing to 1).
    """

    driver: str
    speed_rpm: float | SpeedRange
    power: float | None = None
    absorbed: dict[str, float] = field(default_factory=FrozenDict)

    def __post_init__(self) -> None:
        freeze_fields(self, "absorbed")

    @property
    def nominal_rpm(self) -> float:
        """The speed itself, or the top of the range."""
        s = self.speed_rpm
        return s.max if isinstance(s, SpeedRange) else s


@dataclass(frozen=True)
class Excitation:
    """A fixed excitation frequency [Hz] given by the user, with its harmonics 1..n."""

    frequency_hz: float
    harmonics: int = 1


@dataclass(frozen=True)
class Order:
    """An excitation at ``order`` times the speed of a node (or of a ground gear)."""

    of: str
    order: float


@dataclass(frozen=True)
class ResonanceSpec:
    """Settings of the resonance check (the file's ``resonance`` section).

    ``separation_margin`` is a fraction (0.1 for 10 %); ``ranges`` maps a parameter path to
    its (low, high) bounds in SI units.
    """

    mesh_harmonics: int = 3
    separation_margin: float = 0.10
    running_orders: tuple[float, ...] = (1.0, 2.0)
    frequencies: dict[str, Excitation] = field(default_factory=FrozenDict)
    orders: dict[str, Order] = field(default_factory=FrozenDict)
    max_frequency_hz: float | None = None
    ranges: dict[str, tuple[float, float]] = field(default_factory=FrozenDict)

    def __post_init__(self) -> None:
        if not isinstance(self.ranges, FrozenDict):
            object.__setattr__(self, "ranges", FrozenDict(
                (k, tuple(v)) for k, v in self.ranges.items()))
        freeze_fields(self, "running_orders", "frequencies", "orders")


@dataclass(frozen=True)
class Variable:
    """A design parameter that tuning may change: bounds [SI], optional step, weight.

    ``step`` makes the parameter discrete (values on multiples of ``step``); ``weight``
    scales its relative change in the tuning objective.
    """

    low: float
    high: float
    step: float | None = None
    weight: float = 1.0


@dataclass(frozen=True)
class TuningSpec:
    """Settings of ``torvib tune`` (the file's ``tuning`` section).

    ``vary`` maps a full parameter path to its :class:`Variable`; ``modes`` are the 1-based
    modes that must clear the margin (None: every violating checked mode); ``margin`` is a
    fraction (None: the resonance section's).
    """

    vary: dict[str, Variable] = field(default_factory=FrozenDict)
    modes: tuple[int, ...] | None = None
    margin: float | None = None

    def __post_init__(self) -> None:
        freeze_fields(self, "vary", "modes")


@dataclass(frozen=True)
class Damping:
    """Global damping (the file's ``damping`` section).

    ``modal``: the damping ratio zeta of every flexible mode (None: no modal damping);
    ``modal_modes``: ratios of single modes by 1-based mode number (rigid-body modes
    counted), overriding ``modal``; ``rayleigh_mass`` a [1/s] and ``rayleigh_stiffness``
    b [s]: C += a M + b K.
    """

    modal: float | None = None
    modal_modes: dict[int, float] = field(default_factory=FrozenDict)
    rayleigh_mass: float = 0.0
    rayleigh_stiffness: float = 0.0

    def __post_init__(self) -> None:
        freeze_fields(self, "modal_modes")

    @property
    def has_modal(self) -> bool:
        return self.modal is not None or bool(self.modal_modes)

    def modal_ratio(self, mode: int) -> float:
        """zeta of 1-based mode ``mode`` (0 where no modal damping is given for it)."""
        return self.modal_modes.get(mode, self.modal if self.modal is not None else 0.0)


@dataclass(frozen=True)
class SpeedTorque:
    """A torque amplitude [N m] that may depend on speed [rpm], and its evaluation.

    Three forms: a constant ``value`` (``at_speed_rpm`` None); a power law
    T = value (|n| / at_speed_rpm)^exponent; a table ``speeds_rpm`` -> ``values``,
    interpolated linearly and held constant beyond its ends.
    """

    value: float | None = None
    at_speed_rpm: float | None = None
    exponent: float = 0.0
    speeds_rpm: tuple[float, ...] | None = None
    values: tuple[float, ...] | None = None

    @property
    def constant(self) -> bool:
        return self.speeds_rpm is None and (self.at_speed_rpm is None or self.exponent == 0)

    def at(self, speed_rpm: ArrayLike) -> np.ndarray:
        """T [N m] at a speed or an array of speeds [rpm] (the sign of n is ignored)."""
        n = np.abs(np.asarray(speed_rpm, dtype=float))
        if self.speeds_rpm is not None:
            assert self.values is not None  # a table has values (model/_parse.py, _validate.py)
            return np.asarray(np.interp(n, self.speeds_rpm, self.values))
        if self.at_speed_rpm is None or self.exponent == 0:
            return np.full_like(n, self.value)
        return self.value * (n / self.at_speed_rpm) ** self.exponent


@dataclass(frozen=True)
class TorqueLoad:
    """A harmonic torque at a node: amplitude ``torque`` (maybe speed-dependent, speeds of
    that node), at a fixed ``frequency_hz`` or at ``order`` times the node's speed; phase
    [rad]."""

    at: str
    torque: SpeedTorque
    frequency_hz: float | None = None
    order: float | None = None
    phase: float = 0.0


@dataclass(frozen=True)
class TransmissionError:
    """Transmission error amplitudes [m] of a mesh at its harmonics 1, 2, ...; phase [rad]
    (of every harmonic)."""

    mesh: str
    amplitudes: tuple[float, ...]
    phase: float = 0.0


@dataclass(frozen=True)
class Model:
    """A whole drivetrain. Element names are unique across all element kinds.

    Compares by value and is hashable; the mappings are read-only (module docstring).
    """

    name: str
    materials: dict[str, Material] = field(default_factory=FrozenDict)
    shafts: dict[str, Shaft] = field(default_factory=FrozenDict)
    disks: dict[str, Disk] = field(default_factory=FrozenDict)
    springs: dict[str, Spring] = field(default_factory=FrozenDict)
    gear_meshes: dict[str, GearMesh] = field(default_factory=FrozenDict)
    operation: Operation | None = None
    resonance: ResonanceSpec = field(default_factory=ResonanceSpec)
    tuning: TuningSpec = field(default_factory=TuningSpec)
    dampers: dict[str, Damper] = field(default_factory=FrozenDict)
    damping: Damping = field(default_factory=Damping)
    loads: dict[str, TorqueLoad | TransmissionError] = field(default_factory=FrozenDict)
    #: Where the model was read from (file and lines), for messages; None when built in
    #: Python. Not part of the model's value: equality, hash and copies ignore it.
    origin: object = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        freeze_fields(self, "materials", "shafts", "disks", "springs", "gear_meshes",
                      "dampers", "loads", "written_units", "parameter_groups", "gear_blanks")
    #: The unit each value was written in (key path -> unit such as ``"mm"``), for display
    #: only; the values themselves are SI.
    written_units: dict[str, str] = field(default_factory=FrozenDict, compare=False, repr=False)
    #: ``discretisation.max_frequency_error``: the relative frequency error allowed from the
    #: shaft elements (None: not given).
    max_frequency_error: float | None = None
    #: ``parameter_groups``: a group's name -> its members' full parameter paths; a group is
    #: one design variable (``parameter_groups.NAME``) that scales every member alike.
    parameter_groups: dict[str, tuple[str, ...]] = field(default_factory=FrozenDict)
    #: Disks that are gear blanks (``inertia: auto``): disk name -> (mesh, "pinion"/"wheel");
    #: their inertia follows the mesh's geometry whenever it changes.
    gear_blanks: dict[str, tuple[str, str]] = field(default_factory=FrozenDict)
