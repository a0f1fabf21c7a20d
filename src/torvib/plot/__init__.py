"""Figures from results, one module per analysis.

matplotlib is imported inside each function (importing torvib never imports it); nothing is
computed here beyond layout, and no function calls ``show()``: each returns its figure.
"""

from .modes import mode_shapes
from .resonance import campbell_diagram, frequency_chart
from .sensitivity import sensitivity_bars
from .transient import transient_history

__all__ = ["campbell_diagram", "frequency_chart", "mode_shapes", "sensitivity_bars",
           "transient_history"]
