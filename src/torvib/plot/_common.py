"""Shared plotting helpers."""

from __future__ import annotations


def pyplot():
    """matplotlib.pyplot, imported on first use only."""
    import matplotlib.pyplot as plt

    return plt
