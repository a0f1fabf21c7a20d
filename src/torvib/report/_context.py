"""What the report's sections share: the :class:`Context` (the model, its file's data, the
options, each stage run once on first use, the figures drawn so far and the notes) and the
:class:`Section` each section builder returns."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ..analysis import Modes, Resonance
    from ..fe import Kinematics, System
    from ..model._types import Model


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

    @property
    def driver(self) -> str | None:
        """The driver's name, None where the model has no operation."""
        return self.model.operation.driver if self.model.operation else None
