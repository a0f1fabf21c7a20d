"""Figures from results, one module per figure family.

matplotlib is imported inside each function (importing torvib never imports it); nothing is
computed here beyond layout, and no function calls ``show()``: each returns its figure(s).
"""

from .campbell import campbell_diagram
from .forced import frf_plot, response_plot
from .modes import mode_shape_pages, mode_shapes
from .resonance import frequency_chart
from .sensitivity import sensitivity_bars, sensitivity_pages
from .transient import transient_history
from .tuning import tuning_chart

__all__ = ["campbell_diagram", "frequency_chart", "frf_plot", "mode_shape_pages", "mode_shapes",
           "response_plot", "sensitivity_bars", "sensitivity_pages", "transient_history",
           "tuning_chart"]
