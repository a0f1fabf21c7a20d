"""Transient figures: the driver's speed and the most loaded elements' torques, against time
and against the driver's speed."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ._common import pyplot

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from ..transients import Transient


def most_loaded(result: Transient, count: int = 4) -> list[tuple[int, list[str]]]:
    """The ``count`` elements of largest peak torque, each with the elements whose history
    is within 2 % of its own (symmetric branches, elements in series), as (index, [names])
    pairs."""
    peaks = np.array([e.peak_torque for e in result.elements])
    chosen: list[tuple[int, list[str]]] = []
    for i in np.argsort(peaks)[::-1]:
        history = result.element_torques[:, i]
        for j, names in chosen:
            other = result.element_torques[:, j]
            scale = max(np.max(np.abs(other)), 1e-300)
            if np.max(np.abs(history - other)) <= 0.02 * scale:
                names.append(result.elements[i].name)
                break
        else:
            if len(chosen) < count:
                chosen.append((int(i), [result.elements[i].name]))
    return chosen


def transient_history(result: Transient, *, count: int = 4) -> Figure:
    """Driver speed against time; the torques of the ``count`` most loaded elements against
    time and against the driver's speed (kN m, in the driving sense)."""
    plt = pyplot()
    fig, (ax_speed, ax_time, ax_rpm) = plt.subplots(
        3, 1, figsize=(9.5, 9.0), gridspec_kw={"height_ratios": [1.0, 1.6, 1.6]})
    t = result.times
    ax_speed.plot(t, result.driver_speed_rpm, color="k", lw=1.2, label="driver speed")
    reference = result.reference_rpm
    ax_speed.axhline(reference, color="0.5", ls="--", lw=0.9,
                     label=f"synchronous / rated speed {reference:g} rpm")
    if result.time_to_until_s is not None:
        ax_speed.axvline(result.time_to_until_s, color="C3", ls=":", lw=1.0,
                         label=f"'until' reached at {result.time_to_until_s:.3g} s")
    ax_speed.set_ylabel("driver speed [rpm]")
    ax_speed.set_xlabel("time [s]")
    ax_speed.legend(loc="lower right", fontsize=8, framealpha=0.9)
    ax_speed.grid(alpha=0.3)
    chosen = most_loaded(result, count)
    for k, (i, names) in enumerate(chosen):
        label = names[0]
        if len(names) > 1:
            others = ", ".join(names[1:3]) + (f" +{len(names) - 3}" if len(names) > 3 else "")
            label += f"\n  (within 2 %: {others})"
        e = result.elements[i]
        torque = result.element_torques[:, i] / 1e3
        color = f"C{k}"
        ax_time.plot(t, torque, color=color, lw=0.8, label=label)
        ax_time.plot([e.time_of_max_s], [e.max_torque / 1e3], "v", color=color, ms=6)
        ax_rpm.plot(result.driver_speed_rpm, torque, color=color, lw=0.8, label=label)
    ax_time.set_xlabel("time [s]")
    ax_time.set_ylabel("torque [kN*m]")
    ax_time.grid(alpha=0.3)
    ax_time.axhline(0.0, color="0.3", lw=0.6)
    ax_rpm.set_xlabel("driver speed [rpm]")
    ax_rpm.set_ylabel("torque [kN*m]")
    ax_rpm.grid(alpha=0.3)
    ax_rpm.axhline(0.0, color="0.3", lw=0.6)
    handles, labels = ax_time.get_legend_handles_labels()
    marker = ax_time.plot([], [], "v", color="0.3", ms=6, label="maximum")[0]
    ax_time.legend(handles + [marker], labels + ["maximum (refined)"], loc="upper left",
                   bbox_to_anchor=(1.01, 1.0), fontsize=8, borderaxespad=0.0)
    case = f", case {result.case}" if result.case else ""
    fig.suptitle(f"{result.model.name}{case}\ntransient to {result.final_time_s:.3g} s, "
                 f"stopped by {result.stopped_by}", fontsize=10)
    fig.tight_layout()
    return fig
