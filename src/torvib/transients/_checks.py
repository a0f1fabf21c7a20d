"""Checks of a transient run: each element against the limits of the model, and the run
itself (its energy balance, a synchronous motor past pull-in).

- a spring's peak torque against its ``rated_torque``; a shaft section's largest stress
  against its material's ``allowable_transient_shear_stress`` (the peak of a rare event;
  the continuous ``allowable_shear_stress`` is no limit of it: where a material gives only
  that one, a warning says the stresses went unchecked); the allowable number of events
  against ``transient.events_required``;
- the energy balance: the work of the torques (plus, in a running start, the initial
  energy) equals the kinetic and strain energy at the end plus the dissipated energy (of
  the integrated modes); an error beyond 0.1 % warns that the integration is not accurate.
"""

from __future__ import annotations

import warnings

import numpy as np

from ..errors import ModelWarning
from ..model._origin import warn
from ..model._refs import ElementRef
from ..model._types import Model, TransientSpec
from ._outputs import Sampled
from ._result import ElementPeak, Transient, TransientCheck
from ._sources import Sources

BALANCE_LIMIT = 1e-3
"""The relative energy balance error beyond which a run warns."""


def limit_checks(model: Model, peak: ElementPeak, spec: TransientSpec) -> list[TransientCheck]:
    """The checks of one element against the limits the model gives it."""
    out = []
    if peak.kind == "spring":
        spring = model.springs.get(peak.name)
        if spring is not None and spring.rated_torque is not None:
            out.append(TransientCheck(peak.name, "rated_torque", peak.peak_torque,
                                      spring.rated_torque,
                                      peak.peak_torque <= spring.rated_torque))
    if peak.kind == "shaft section" and peak.max_stress is not None:
        shaft = ElementRef.parse(peak.name).shaft(model)
        assert shaft is not None  # a stress is found for shaft sections only
        # the peak of a rare event, against the peak limit: the continuous vibratory
        # amplitude limit (allowable_shear_stress) is no measure of it (stress_limits)
        limit = model.materials[shaft.material].allowable_transient_shear_stress
        if limit is not None:
            out.append(TransientCheck(peak.name, "allowable_transient_shear_stress",
                                      peak.max_stress, limit, peak.max_stress <= limit))
    if spec.events_required is not None and peak.damage_per_event is not None:
        allowed = peak.allowable_events if peak.allowable_events is not None else float("inf")
        out.append(TransientCheck(peak.name, "events_required", allowed,
                                  spec.events_required, allowed >= spec.events_required))
    return out


def energy_balance(run: Sampled, z0: np.ndarray, values: np.ndarray, *,
                   running: bool) -> dict[str, float]:
    """Work in, kinetic, strain and dissipated energy at the end [J] and the relative
    balance error, from the states of a run that started from ``z0`` (eigenvalues
    ``values``; ``running``: a running start, whose initial energy counts as work in)."""
    r = len(values)
    q, v, states = run.q, run.v, run.states
    kinetic = 0.5 * float(v[-1] @ v[-1])
    strain = 0.5 * float(np.sum(values * q[-1] ** 2))  # the drift lies in rigid modes
    work, dissipated = float(states[-1, 2 * r]), float(states[-1, 2 * r + 1])
    if running:
        work += (0.5 * float(z0[r:2 * r] @ z0[r:2 * r])
                 + 0.5 * float(np.sum(values * z0[:r] ** 2)))
    balance = (work - kinetic - strain - dissipated) / max(abs(work), kinetic + strain, 1e-300)
    return {"work_in_j": work, "kinetic_j": kinetic, "strain_j": strain,
            "dissipated_j": dissipated, "balance_error": balance}


def plausibility(sources: Sources, driver_rpm: np.ndarray, balance: float) -> None:
    """Warnings for runs whose results must not be trusted as they stand (called by
    :func:`~torvib.transient` itself: they point at its caller)."""
    m = sources.motor
    if m is not None and m.kind == "synchronous" and not sources.running \
            and sources.synchronous_rpm is not None \
            and float(np.max(driver_rpm)) > sources.synchronous_rpm * (1 + 1e-6):
        warnings.warn(ModelWarning(
            f"the synchronous motor ran past its synchronous speed "
            f"({float(np.max(driver_rpm)):.1f} > {sources.synchronous_rpm:g} rpm): its "
            f"asynchronous-start torque does not hold beyond pull-in; stop the run with "
            f"'until'", path="transient.until"), stacklevel=3)
    if abs(balance) > BALANCE_LIMIT:
        warnings.warn(ModelWarning(
            f"the energy balance of the run is off by {100 * abs(balance):.2g} %: the "
            f"integration is not accurate; lower rtol", path="transient.rtol"), stacklevel=3)


def unreached(result: Transient, spec: TransientSpec, case: str | None) -> None:
    """Warn where ``until`` ended the run before events of the file started: the run's
    checks pass without them (an event after the run's ``duration`` is refused on
    loading; one cut off by a shorter ``duration`` of the call is the caller's choice, and
    listed in ``events_not_applied`` alone)."""
    if not result.events_not_applied:
        return
    name = result.events_not_applied[0]
    where = "transient" if case is None else f"transient.cases.{case}"
    listed = ", ".join(f"'{n}' ({spec.events[n].start:g} s)" for n in result.events_not_applied)
    warn(f"'until' ended the run at {result.final_time_s:.4g} s, before the event"
         f"{'s' if len(result.events_not_applied) > 1 else ''} {listed} started: "
         f"{'they' if len(result.events_not_applied) > 1 else 'it'} never acted, and the "
         f"checks do not cover {'them' if len(result.events_not_applied) > 1 else 'it'}",
         model=result.model, path=f"{where}.events.{name}.start", stacklevel=3)


def stress_limits(model: Model, elements: tuple[ElementPeak, ...]) -> None:
    """Warn, once per material, where the run's shaft sections have a continuous vibratory
    limit (``allowable_shear_stress``) but no peak limit (``allowable_transient_shear_stress``):
    their peak stresses go unchecked. Checked against the continuous amplitude limit
    instead, a start-up's peaks failed as a matter of course (the mill's 154 MPa against 30
    MPa), and a check that always fails is one nobody reads."""
    named = []
    for peak in elements:
        if peak.kind == "shaft section" and peak.max_stress is not None:
            shaft = ElementRef.parse(peak.name).shaft(model)
            assert shaft is not None  # a stress is found for shaft sections only
            if shaft.material not in named:
                named.append(shaft.material)
    for name in named:
        material = model.materials[name]
        if material.allowable_shear_stress is not None \
                and material.allowable_transient_shear_stress is None:
            warn(f"material '{name}' gives allowable_shear_stress (the amplitude of continuous "
                 f"vibration) but no allowable_transient_shear_stress (the peak of a rare "
                 f"event): the run's peak shaft stresses are not checked",
                 model=model, path=f"materials.{name}.allowable_transient_shear_stress",
                 stacklevel=3)
