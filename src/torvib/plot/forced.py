"""Forced-response figures: vibratory torque (or stress over limit) against speed with the
crossings marked, the contributions at the worst speed, and the FRF (Bode magnitude)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..model._refs import ElementRef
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


def _frf_elements(result, top: int | None) -> list[int]:
    """The element curves of the FRF plot: the ``top`` largest peaks where given; else each
    spring and mesh, then each shaft by its section with the largest peak (so that the
    largest torque is never left out)."""
    peaks = result.torque_per_unit_torque.max(axis=1, initial=0.0)
    if top is not None:
        return [int(i) for i in np.argsort(-peaks)[:top]]
    kinds = result.element_kinds
    chosen = [i for i, k in enumerate(kinds) if k in ("spring", "gear mesh")]
    best: dict[str, int] = {}
    for i, name in enumerate(result.element_names):
        if kinds[i] == "shaft section":
            shaft = ElementRef.parse(name).name
            if shaft not in best or peaks[i] > peaks[best[shaft]]:
                best[shaft] = i
    return chosen + list(best.values())


def _curve(ax, f, y, peak, i: int, label: str) -> None:
    """One curve, its peak (None: not known) marked; every other one dashed, so that curves
    that coincide (the two branches of a symmetric train) both show, and no two of the
    first 40 alike (10 colours, then the styles shift)."""
    dashes = ("-", "--", "-.", ":")[(i + i // 10) % 2 + 2 * (i // 20 % 2)]
    style = {"color": f"C{i % 10}", "ls": dashes, "lw": 1.2}
    ax.loglog(f, y, label=label, **style)
    if peak is not None and np.isfinite(peak.value) and peak.value > 0:
        ax.plot([peak.frequency_hz], [peak.value], "o", ms=3, color=style["color"])


def _natural_lines(ax, result) -> None:
    """Dotted lines at the natural frequencies added to the sweep, with their mode numbers."""
    f = result.frequencies_hz
    last = -np.inf
    for n, x in zip(result.natural_modes, result.natural_frequencies_hz, strict=True):
        ax.axvline(x, color="0.6", lw=0.6, ls=":")
        if np.log10(x) - last > 0.02 * np.log10(f[-1] / f[0]):  # labels too close: left out
            ax.text(x, 1.005, str(n), fontsize=6, ha="center", va="bottom", color="0.35",
                    transform=ax.get_xaxis_transform())
            last = np.log10(x)


def frf_plot(result: Any, *, top: int | None = None) -> Any:
    """Bode magnitude against frequency (log scales): the receptance of the named nodes (the
    driver, each disk, the loaded node) and the torque per unit torque of each spring, mesh
    and shaft (the ``top`` largest elements where given), refined peaks marked, the natural
    frequencies added to a sweep dotted with their mode numbers."""
    plt = pyplot()
    fig, (left, right) = plt.subplots(1, 2, figsize=(12.5, 5.2))
    f = result.frequencies_hz
    for i, peak in enumerate(result.node_peaks):
        label = result.named_nodes[peak.name]
        _curve(left, f, np.abs(result.receptance[result.labels.index(label)]), peak, i,
               peak.name if label == peak.name else f"{peak.name} ({label})")
    left.set_ylabel("receptance |x / T| [rad/(N*m)]")
    left.set_title(f"receptance, unit torque at {result.input}", fontsize=9, pad=12)
    for k, i in enumerate(_frf_elements(result, top)):
        peak = result.element_peaks[i] if result.element_peaks else None
        _curve(right, f, result.torque_per_unit_torque[i], peak, k, result.element_names[i])
    right.set_ylabel("element torque / input torque [-]")
    right.set_title("element torques per unit torque" + ("" if top is None else
                                                         f" ({top} largest)"), fontsize=9,
                    pad=12)
    for ax in (left, right):
        ax.set_xlabel("frequency [Hz]")
        ax.set_xlim(f[0], f[-1])
        ax.grid(True, which="both", lw=0.3, alpha=0.5)
        _natural_lines(ax, result)
        ax.plot([], [], "o", ms=3, color="0.3", label="peak" + (" (refined)" if result.refined
                                                                else ""))
        if len(result.natural_modes):
            ax.plot([], [], color="0.6", lw=0.6, ls=":", label="natural frequency (mode)")
        ax.legend(fontsize=7, frameon=False, loc="upper left", bbox_to_anchor=(0.0, -0.12),
                  ncol=3)
    fig.tight_layout()
    return fig
