"""Element references: which part of the model an element of the FE model stands for.

An element's name is its key path without the group (``input.sections.2``, ``motor``,
``pencoflex``, ``stage_1``); :class:`ElementRef` is that name read once, here, so that no
stage parses ``".sections."`` strings of its own.
"""

from __future__ import annotations

from dataclasses import dataclass

from ._types import Model, Section, Shaft

SECTIONS = ".sections."


@dataclass(frozen=True)
class ElementRef:
    """The model part behind an element name.

    Attributes
    ----------
    name : str
        The key of the shaft, disk, spring or mesh (``input``, ``motor``, ``stage_1``).
    section : int or None
        The section's index along the shaft, for a shaft section; None otherwise.
    """

    name: str
    section: int | None = None

    @classmethod
    def parse(cls, label: str) -> ElementRef:
        """The reference of an element name: ``input.sections.2`` -> ('input', 2)."""
        shaft, found, index = label.rpartition(SECTIONS)
        if found and index.isdigit():
            return cls(shaft, int(index))
        return cls(label)

    @property
    def label(self) -> str:
        """The element's name (the inverse of :meth:`parse`)."""
        return self.name if self.section is None else f"{self.name}{SECTIONS}{self.section}"

    def shaft(self, model: Model) -> Shaft | None:
        """The shaft of a section reference in ``model`` (None if there is none)."""
        return model.shafts.get(self.name) if self.section is not None else None

    def shaft_section(self, model: Model) -> Section | None:
        """The section of a section reference in ``model`` (None if there is none)."""
        shaft = self.shaft(model)
        if shaft is None or self.section is None or self.section >= len(shaft.sections):
            return None
        return shaft.sections[self.section]
