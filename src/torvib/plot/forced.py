"""Forced-response figures: vibratory torque (or stress over limit) against speed with the
crossings marked, the contributions at the worst speed, and the FRF (Bode magnitude)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ._common import pyplot


def _closest(result, top: int) -> list:
    """The elements that come closest to their limits, then the largest torques."""
    return sorted(result.elements, key=lambda e: (-(e.utilisation or -1.0),
                                                  -e.max_torque_amplitude))[:top]


def _sweep(ax, result, chosen, relative: bool) -> None:
    speeds = result.speeds_rpm
    for i, e in enumerate(chosen):
        y = e.relative() if relative else e.torque_amplitude / 1e3
        peak = e.utilisation if relative else e.max_torque_amplitude / 1e3
        ax.plot(speeds, y, color=f"C{i % 10}", lw=1.4, label=e.name)
        ax.plot([e.speed_at_max_rpm], [peak], "o", color=f"C{i % 10}", ms=4)
    ax.plot([], [], "o", color="0.3", ms=4, label="refined maximum")
    low, high = speeds[0], speeds[-1]
    ax.set_xlim(low, high)
    ax.set_xlabel("driver speed [rpm]")
    shown = [c for c in result.crossings if low <= c.speed_rpm <= high]
    for c in shown:
        ax.axvline(c.speed_rpm, color="0.6", lw=0.6, ls=":")
    if shown:
        ax.plot([], [], color="0.6", lw=0.6, ls=":", label="crossing: excitation / damped mode")
        last = -np.inf
        for c in shown:
            if c.speed_rpm - last < 0.022 * (high - low):
                continue   # labels too close to read: the line stays, the label is left out
            ax.text(c.speed_rpm, 1.01, f"{c.excitation} / {c.mode}", rotation=90, fontsize=6,
                    va="bottom", ha="center", color="0.35", transform=ax.get_xaxis_transform())
            last = c.speed_rpm


def _bars(ax, chosen, relative: bool, speed: float) -> None:
    y = np.arange(len(chosen))[::-1]
    values = [(e.utilisation if relative else e.max_torque_amplitude / 1e3) for e in chosen]
    ax.barh(y, values, color=[f"C{i % 10}" for i in range(len(chosen))])
    ax.set_yticks(y, [e.name for e in chosen], fontsize=7)
    ax.set_xlabel(("vibratory stress or torque / limit" if relative else
                   "vibratory torque amplitude [kN*m]") + f" at {speed:g} rpm")


def response_plot(result: Any, *, top: int = 6) -> Any:
    """Two panels: the ``top`` elements closest to their limits (stress or torque over the
    limit where every one has a limit, else torque in kN*m) against the driver speed, with
    the crossings of excitations with damped natural frequencies marked (bars at a single
    speed); and the contributions to the worst element at its worst speed."""
    plt = pyplot()
    chosen = _closest(result, top)
    fig, (ax, bars) = plt.subplots(1, 2, figsize=(12.5, 5.0),
                                   gridspec_kw={"width_ratios": [1.6, 1]})
    relative = all(e.limit is not None for e in chosen)
    if len(result.speeds_rpm) > 1:
        _sweep(ax, result, chosen, relative)
        ax.set_ylabel("vibratory stress or torque / limit" if relative else
                      "vibratory torque amplitude [kN*m]")
        ax.set_ylim(bottom=0)
        if relative:
            ax.axhline(1.0, color="#d62728", lw=1.0, ls="--", label="limit")
            ax.set_ylim(0, max(1.1, ax.get_ylim()[1]))
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(0.0, -0.13), ncol=3,
                  frameon=False)
    else:
        _bars(ax, chosen, relative, float(result.speeds_rpm[0]))
        if relative:
            ax.axvline(1.0, color="#d62728", lw=1.0, ls="--", label="limit")
            ax.legend(fontsize=7, frameon=False, loc="lower right")
    fig.suptitle(f"{result.model}: the elements closest to their limits (shafts: shear stress "
                 f"/ allowable; springs: torque / rated; meshes: torque / static)", fontsize=9)
    worst = chosen[0]
    parts = worst.contributions[:8]
    labels = [f"{c.load} x{c.harmonic}\n{c.frequency_hz:.4g} Hz" for c in parts]
    ypos = np.arange(len(parts))[::-1]
    bars.barh(ypos, [c.torque_amplitude / 1e3 for c in parts], color="C0")
    bars.set_yticks(ypos, labels, fontsize=7)
    bars.set_xlabel("torque amplitude [kN*m]")
    bars.set_title(f"contributions to {worst.name} at {worst.speed_at_max_rpm:.1f} rpm\n"
                   f"(sum of amplitudes {worst.max_torque_amplitude / 1e3:.3g} kN*m)",
                   fontsize=8)
    fig.tight_layout()
    return fig


def frf_plot(result: Any, *, top: int = 6) -> Any:
    """Bode magnitude: every node's receptance and the torque per unit torque of the ``top``
    elements with the largest peaks, against frequency (log scales)."""
    plt = pyplot()
    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 4.6))
    f = result.frequencies_hz
    magnitude = np.abs(result.receptance)
    order = np.argsort(-magnitude.max(axis=1))[:top]
    for i in order:
        left.loglog(f, magnitude[i], lw=1.2, label=result.labels[i])
    left.set_xlabel("frequency [Hz]")
    left.set_ylabel("receptance |x / T| [rad/(N*m)]")
    left.set_title(f"receptance, unit torque at {result.input} ({top} largest)", fontsize=9)
    left.legend(fontsize=7, frameon=False)
    torque = result.torque_per_unit_torque
    order = np.argsort(-torque.max(axis=1))[:top]
    for i in order:
        right.loglog(f, torque[i], lw=1.2, label=result.element_names[i])
    right.set_xlabel("frequency [Hz]")
    right.set_ylabel("element torque / input torque [-]")
    right.set_title("element torques per unit torque", fontsize=9)
    right.legend(fontsize=7, frameon=False)
    for ax in (left, right):
        ax.grid(True, which="both", lw=0.3, alpha=0.5)
    fig.tight_layout()
    return fig
