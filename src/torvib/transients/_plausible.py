"""Limits on the inputs of a run that only its set-up can judge: each resisting torque against
the driver's rated torque, the output step against the highest frequency the run follows.

Beyond them a run is no drivetrain's, and it would take minutes or hours: a resisting torque
many times what the driver can give holds the train in the smoothed sign of the torque, whose
slope (the torque over a band of 0.1 % of the speed) is a damping that forces steps of
nanoseconds; an output step of microseconds samples the highest mode thousands of times a
period, each sample evaluated and stored.
"""

from __future__ import annotations

import numpy as np

from ..errors import ModelError
from ..model._types import Model, TransientSpec
from ._setup import Setup
from ._sources import RPM, ResistingSource

RESISTING_LIMIT = 10.0
"""The largest resisting torque, reflected to the driver, as a multiple of the driver's rated
torque (a motor's breakdown torque is 2 to 3 times its rated one; a mill's charge at
standstill about once)."""

SAMPLES_PER_PERIOD = 1000
"""The most output samples a period of the run's highest frequency is sampled with: the
peaks are refined between samples by re-integration, so more add nothing."""


def rated_torque(model: Model, spec: TransientSpec) -> tuple[float, str] | None:
    """The driver's rated torque [N m] and where it comes from: operation.power at the
    operating speed, else the largest torque of the motor's curve or table (None: no motor
    and no power)."""
    op = model.operation
    if op is not None and op.power is not None and op.speed_rpm is not None:
        return op.power / (op.nominal_rpm * RPM), "operation.power at operation.speed"
    motor = spec.motor
    if motor is not None and motor.torques is not None:
        return max(abs(t) for t in motor.torques), "the largest of the motor's torque table"
    if motor is not None and motor.average_torque is not None:
        return (max(abs(t) for t in motor.average_torque.torque),
                "the largest of the motor's average torque")
    return None


def _largest(source: ResistingSource, reference_rpm: float) -> float:
    """The largest torque [N m] a resisting torque reaches from standstill to its node's
    reference speed (a table: its largest value; a law T (n / n_ref)^e, e >= 0: its value
    at standstill or at the reference speed)."""
    torque = source.torque
    if torque.values is not None:
        return max(abs(v) for v in torque.values)
    return max(abs(source.law(0.0)), abs(source.law(reference_rpm)))


def check_resisting(model: Model, spec: TransientSpec, setup: Setup, where: str) -> None:
    """Refuse a resisting torque that, reflected to the driver (times its node's speed
    ratio: the same power), exceeds :data:`RESISTING_LIMIT` times the driver's rated
    torque; ``where`` is the key path of the run (``transient`` or one of its cases)."""
    rated = rated_torque(model, spec)
    if rated is None or not rated[0] > 0:
        return
    sources = setup.sources
    for name, source in zip(spec.resisting, sources.resisting, strict=True):
        ratio = float(np.abs(setup.ratio[sources.dofs[source.slot]]))
        if not np.isfinite(ratio):
            continue  # a node the driver does not turn: no torque at the driver to compare
        largest = _largest(source, float(sources.reference_rpm[source.slot]))
        at_driver = largest * ratio
        if at_driver > RESISTING_LIMIT * rated[0]:
            raise ModelError(
                f"the resisting torque reaches {largest:.3g} N*m at its node, {at_driver:.3g} "
                f"N*m at the driver: {at_driver / rated[0]:.3g} times the driver's rated "
                f"torque ({rated[0]:.4g} N*m, {rated[1]}); no drivetrain is loaded beyond "
                f"{RESISTING_LIMIT:g} times it (a motor's breakdown torque is 2 to 3 times its "
                f"rated one), and such a run stalls and takes hours: check its value and unit",
                path=f"{where}.resisting.{name}.torque")


def check_output_step(step: float, setup: Setup, where: str) -> None:
    """Refuse a given output step that samples the run's highest frequency (its highest
    integrated mode, or its highest forcing frequency) more than
    :data:`SAMPLES_PER_PERIOD` times a period."""
    values = setup.reduction.eigenvalues
    top_hz = max(float(np.sqrt(np.max(values, initial=0.0))) / (2 * np.pi), setup.forcing_hz)
    if top_hz <= 0 or step * top_hz * SAMPLES_PER_PERIOD >= 1.0:
        return
    raise ModelError(
        f"an output step of {step:.3g} s samples the run's highest frequency ({top_hz:.4g} "
        f"Hz) {1.0 / (step * top_hz):.3g} times a period: more than {SAMPLES_PER_PERIOD} add "
        f"nothing (peaks are refined between samples) and cost minutes; give an output_step "
        f"of {1.0 / (SAMPLES_PER_PERIOD * top_hz):.2g} s or more", path=f"{where}.output_step")
