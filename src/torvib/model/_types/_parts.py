"""The train's parts: materials, shaft sections and shafts, disks, springs, dampers, gears
and gear meshes (SI floats; nothing here computes)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from .._frozen import FrozenDict, freeze_fields
from ._transient import Fatigue

GROUND = "ground"


@dataclass(frozen=True)
class Material:
    """Shaft material: shear modulus G [Pa] and density rho [kg/m^3].

    ``loss_factor`` eta: hysteretic damping, shaft elements get k (1 + i eta)
    (dynamics.md section 1);
    ``allowable_shear_stress`` [Pa]: the vibratory shear stress amplitude limit of shafts of
    this material in continuous operation (the forced response; None: no check).
    ``allowable_transient_shear_stress`` [Pa]: the peak shear stress its shafts may carry in
    a rare transient event (a start-up, a short circuit; None: no check).
    ``fatigue``: its S-N curve in shear for the transient fatigue check (None: no check).
    """

    shear_modulus: float
    density: float
    loss_factor: float = 0.0
    allowable_shear_stress: float | None = None
    fatigue: Fatigue | None = None
    allowable_transient_shear_stress: float | None = None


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

    Damping (dynamics.md section 1): ``loss_factor`` eta or ``relative_damping`` psi (coupling
    catalogues, eta = psi / (2 pi)), not both: hysteretic, k (1 + i eta); ``damping``
    [N m s/rad]: a viscous damper in parallel. ``rated_vibratory_torque`` [N m] is the
    continuous vibratory torque rating T_KW (None: no check); ``rated_torque`` [N m] the peak
    torque the part may carry in a transient (None: no check).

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
    rated_torque: float | None = None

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
