"""The drivetrain model: frozen dataclasses holding SI floats (speeds in rpm).

A model is a plain description, as written in a model file; nothing here computes. Nodes are
addressed by reference strings:

- ``"shaft.k"``: node k (0..N) of a shaft of N elements;
- ``"shaft.station"``: a named station of a shaft;
- ``"name"``: a rigid body, i.e. a disk given without ``at``;
- ``"ground"`` (springs only): the rigid frame.
"""

from __future__ import annotations

from dataclasses import dataclass, field

GROUND = "ground"


@dataclass(frozen=True)
class Material:
    """Shaft material: shear modulus G [Pa] and density rho [kg/m^3]."""

    shear_modulus: float
    density: float


@dataclass(frozen=True)
class Section:
    """A prismatic shaft section of ``elements`` equal finite elements (lengths in m)."""

    length: float
    outer_diameter: float
    inner_diameter: float = 0.0
    elements: int = 1


@dataclass(frozen=True)
class Shaft:
    """A shaft of consecutive sections of one material; nodes 0..N along its axis."""

    material: str
    sections: tuple[Section, ...]
    stations: dict[str, int] = field(default_factory=dict)

    @property
    def n_elements(self) -> int:
        return sum(s.elements for s in self.sections)


@dataclass(frozen=True)
class Disk:
    """A rigid inertia J [kg m^2].

    ``at`` is None for a rigid body with a node of its own, or a tuple of node references
    over which J is spread equally (theory.md section 3).
    """

    inertia: float
    at: tuple[str, ...] | None = None


@dataclass(frozen=True)
class Spring:
    """A torsional spring k [N m/rad] between two nodes; the second may be ``"ground"``.

    ``rigid=True`` makes it a rigid joint (``stiffness`` None): the two nodes turn as one, by
    a constraint on the degrees of freedom rather than by a huge stiffness (the remedy for
    an ill-conditioned model with a near-rigid coupling or a near-massless node).
    """

    between: tuple[str, str]
    stiffness: float | None
    rigid: bool = False


@dataclass(frozen=True)
class Gear:
    """One gear of a mesh: its node (None where ``ground``), teeth, optional pitch radius [m]."""

    teeth: int
    at: str | None = None
    radius: float | None = None
    ground: bool = False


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


@dataclass(frozen=True)
class SpeedRange:
    """An operating speed range [rpm] for a variable-speed drive."""

    min: float
    max: float


@dataclass(frozen=True)
class Operation:
    """The operating point: the driver node and its speed [rpm] (or speed range)."""

    driver: str
    speed_rpm: float | SpeedRange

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
    frequencies: dict[str, Excitation] = field(default_factory=dict)
    orders: dict[str, Order] = field(default_factory=dict)
    max_frequency_hz: float | None = None
    ranges: dict[str, tuple[float, float]] = field(default_factory=dict)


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

    vary: dict[str, Variable] = field(default_factory=dict)
    modes: tuple[int, ...] | None = None
    margin: float | None = None


@dataclass(frozen=True)
class Model:
    """A whole drivetrain. Element names are unique across all element kinds."""

    name: str
    materials: dict[str, Material] = field(default_factory=dict)
    shafts: dict[str, Shaft] = field(default_factory=dict)
    disks: dict[str, Disk] = field(default_factory=dict)
    springs: dict[str, Spring] = field(default_factory=dict)
    gear_meshes: dict[str, GearMesh] = field(default_factory=dict)
    operation: Operation | None = None
    resonance: ResonanceSpec = field(default_factory=ResonanceSpec)
    tuning: TuningSpec = field(default_factory=TuningSpec)
    #: Where the model was read from (file and lines), for messages; None when built in
    #: Python. Not part of the model's value: equality and copies ignore it.
    origin: object = field(default=None, repr=False, compare=False)
