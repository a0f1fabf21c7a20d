"""Shared plotting helpers."""

from __future__ import annotations

from typing import Any


def pyplot() -> Any:
    """matplotlib.pyplot, imported on first use only."""
    import matplotlib.pyplot as plt

    return plt
