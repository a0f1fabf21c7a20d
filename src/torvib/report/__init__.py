"""Reports: the drawing of the train and the self-contained HTML report.

Nothing heavy at import time: matplotlib and Jinja2 are imported inside the functions that
use them.
"""

from ._context import Context, Section
from ._drawing import train_drawing
from ._pdf import find_chromium, print_pdf
from ._report import SECTIONS, Report, html_report

__all__ = ["SECTIONS", "Context", "Report", "Section", "find_chromium", "html_report",
           "print_pdf", "train_drawing"]
