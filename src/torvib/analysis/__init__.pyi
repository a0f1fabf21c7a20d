"""Type stub of :mod:`torvib.analysis`: the names its ``__init__.py`` loads on first use
(lazy_loader.attach_stub reads the imports below; type checkers read them all)."""

from ._bands import FrequencyBands, fixed_bands, frequency_bands
from ._campbell import Crossing, crossings
from ._conditioning import Conditioning
from ._damped import DampedModes, damped_modes
from ._excitations import ExcitationLine, Excitations, excitations
from ._margins import passes, separation_margin
from ._modal import Modes, modal
from ._modal_damping import ModalDamping, modal_damping
from ._pairing import mac, pair_modes, paired_mac
from ._resonance import check, resonance
from ._resonance_result import LeftOut, ModeCheck, Resonance

__all__ = [
    "Conditioning",
    "Crossing",
    "DampedModes",
    "ExcitationLine",
    "Excitations",
    "FrequencyBands",
    "LeftOut",
    "ModalDamping",
    "ModeCheck",
    "Modes",
    "Resonance",
    "check",
    "crossings",
    "damped_modes",
    "excitations",
    "fixed_bands",
    "frequency_bands",
    "mac",
    "modal",
    "modal_damping",
    "pair_modes",
    "paired_mac",
    "passes",
    "resonance",
    "separation_margin",
]
