"""Figures from results, one module per analysis.

matplotlib is imported inside each function (importing torvib never imports it); nothing is
computed here beyond layout, and no function calls ``show()``: each returns its figure.
"""

from .forced import frf_plot, response_plot
from .modes import mode_shapes
from .resonance import campbell_diagram, frequency_chart
from .sensitivity import sensitivity_bars

__all__ = ["campbell_diagram", "frequency_chart", "frf_plot", "mode_shapes", "response_plot",
           "sensitivity_bars"]
