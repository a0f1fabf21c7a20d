"""Tuning eigenfrequencies out of resonance bands (issue 5)."""

import json
import math

import numpy as np
import pytest
import scipy.linalg
from numpy.testing import assert_allclose

import torvib
from torvib import Disk, Excitation, Model, Operation, ResonanceSpec, Spring
from torvib.model._types import Variable
from torvib.tuning._problem import INSIDE
from torvib.tuning._tune import tune

from .test_reference_assembly import reference_matrices

J1, J2, K0 = 2.0, 3.0, 4.0e5
F_EXC = 100.0  # Hz, a fixed excitation
MARGIN = 0.10


def two_inertias(k: float = K0, margin: float = MARGIN) -> Model:
    """Two inertias on a spring, free, and one fixed excitation at 100 Hz.

    The driver turns at 60 rpm, so the running orders (1 and 2 Hz) stay far below the mode.
    """
    return Model(name="two inertias", disks={"a": Disk(inertia=J1), "b": Disk(inertia=J2)},
                 springs={"k": Spring(between=("a", "b"), stiffness=k)},
                 operation=Operation(driver="a", speed_rpm=60.0),
                 resonance=ResonanceSpec(separation_margin=margin,
                                         frequencies={"exc": Excitation(F_EXC)}))


def frequency(k: float) -> float:
    """Closed form: f = sqrt(k (J1 + J2) / (J1 J2)) / (2 pi)."""
    return math.sqrt(k * (J1 + J2) / (J1 * J2)) / (2 * math.pi)


def stiffness_for(f: float) -> float:
    return (2 * math.pi * f) ** 2 * J1 * J2 / (J1 + J2)


K_START = stiffness_for(1.05 * F_EXC)  # the mode 5 % above the excitation: inside the band


def test_closed_form_two_inertias():
    # Leaving upwards needs f = f_e (1 + m): k* = k0 ((1 + m) / 1.05)^2, a +9.75 % change;
    # downwards (1 - m) / 1.05 would need -26.5 %: the optimum goes up, to the edge plus the
    # documented clearance INSIDE (closed form with f = f_e (1 + m)(1 + INSIDE)).
    model = two_inertias(K_START)
    result = tune(model, vary={"springs.k.stiffness": Variable(0.5 * K_START, 2 * K_START)})
    assert result.feasible
    expected = stiffness_for((1 + MARGIN) * F_EXC * (1 + INSIDE))
    (change,) = result.changes
    # tuned values are rounded to 6 significant digits (as the tuned file writes them):
    # within 5e-6 of the closed form, which moves the objective by 2 x 5e-6 / 0.098 ~ 1e-4
    assert_allclose(change.tuned, expected, rtol=5e-6)
    assert change.tuned > stiffness_for((1 + MARGIN) * F_EXC)  # exactly m would fail
    assert_allclose(result.objective, (expected / K_START - 1) ** 2, rtol=2e-4)
    (check,) = result.after.checks
    assert check.ok and check.margin > MARGIN
    assert_allclose(check.frequency_hz, frequency(change.tuned), rtol=1e-12)


def test_downward_when_the_band_is_left_cheaper_below():
    # The mode 5 % below the excitation: down to f_e (1 - m) is the smaller change.
    k_start = stiffness_for(0.95 * F_EXC)
    result = tune(two_inertias(k_start),
                  vary={"springs.k.stiffness": Variable(0.5 * k_start, 2 * k_start)})
    assert result.feasible
    # f = f_e (1 - m) / (1 + INSIDE): the upper constraint is f / U <= 1 - INSIDE
    assert_allclose(result.changes[0].tuned,  # 6 significant digits, as written
                    stiffness_for((1 - MARGIN) * F_EXC * (1 - INSIDE)), rtol=5e-6)


def test_discrete_step_rounds_to_the_next_feasible_size():
    step = 1e4
    result = tune(two_inertias(K_START),
                  vary={"springs.k.stiffness": Variable(0.5 * K_START, 2 * K_START, step=step)})
    expected = math.ceil(stiffness_for((1 + MARGIN) * F_EXC) / step) * step
    assert result.feasible
    assert result.changes[0].tuned == pytest.approx(expected, rel=1e-12)


def test_bound_too_tight_is_reported_with_the_bound():
    high = 1.05 * K_START  # +5 % allowed, +9.75 % needed
    result = tune(two_inertias(K_START),
                  vary={"springs.k.stiffness": Variable(0.9 * K_START, high)})
    assert not result.feasible
    (u,) = result.uncleared
    assert u.mode == 2
    assert "bounds are too tight" in u.reason and "springs.k.stiffness" in u.reason
    # Best compromise: the largest margin reachable, the stiffness at its high bound.
    assert result.changes[0].at_bound == "high"
    assert_allclose(result.changes[0].tuned, high, rtol=1e-9)
    assert_allclose(u.tuned_frequency_hz, frequency(high), rtol=1e-12)


def three_inertias() -> Model:
    """motor -soft coupling- hub -stiff shaft- load: the first mode lives in the coupling."""
    return Model(name="three", disks={"motor": Disk(inertia=50.0), "hub": Disk(inertia=1.0),
                                      "load": Disk(inertia=40.0)},
                 springs={"coupling": Spring(between=("motor", "hub"), stiffness=1e5),
                          "shaft": Spring(between=("hub", "load"), stiffness=1e9)},
                 operation=Operation(driver="motor", speed_rpm=60.0),
                 resonance=ResonanceSpec(frequencies={"exc": Excitation(10.0)}))


def test_a_mode_no_allowed_parameter_touches_is_named_with_its_energy():
    model = three_inertias()
    before = torvib.resonance(model)
    violating = [c.mode for c in before.violations]
    # Set-up check, closed form with a rigid shaft: f = sqrt(k (Jm + Jh + Jl) / (Jm (Jh + Jl)))
    # / (2 pi) = 10.60 Hz, 6 % above the 10 Hz excitation.
    f = math.sqrt(1e5 * 91.0 / (50.0 * 41.0)) / (2 * math.pi)
    assert_allclose(before.modes.frequencies_hz[1], f, rtol=1e-3)
    assert violating == [2]
    result = tune(model, vary={"springs.shaft.stiffness": Variable(5e8, 2e9)}, modes=[2])
    assert not result.feasible
    (u,) = result.uncleared
    assert "hardly move it" in u.reason and "coupling" in u.reason


def test_the_verdict_is_the_exact_reanalysis(mill_model):
    result = tune(mill_model, modes=[13], vary={
        "gear_meshes.stage_1.face_width": Variable(0.150, 0.320)})
    # The verdict is about the returned model: a fresh analysis of it reproduces `after` (the
    # same functions as the tuner: a consistency check, not an independent one) ...
    again = torvib.resonance(result.model, max_frequency_hz=1.25 * result.before.max_frequency_hz)
    assert_allclose([c.frequency_hz for c in again.checks],
                    [c.frequency_hz for c in result.after.checks], rtol=1e-12)
    pair = int(result.pairing[12])
    # ... and independently, the tuned model's eigenfrequencies from the reference dense
    # assembly written from theory.md alone (tests/test_reference_assembly.py), against the
    # stage_1 mesh band computed by hand.
    k_ref, m_ref = reference_matrices(result.model)
    reference_hz = np.sqrt(np.maximum(scipy.linalg.eigh(k_ref, m_ref, eigvals_only=True),
                                      0.0)) / (2 * np.pi)
    assert_allclose(reference_hz[pair], again.modes.frequencies_hz[pair], rtol=1e-10)
    tuned_f = reference_hz[pair]
    lo, hi = 3 * 445.5 * (1 - 0.1), 3 * 445.5 * (1 + 0.1)  # stage_1 mesh x3 band, by hand
    assert result.feasible == (not lo <= tuned_f <= hi)
    assert result.feasible
    # The mode followed is the stage_1 mesh mode (by shape), not whatever has number 13.
    shares = dict(zip(again.modes.element_names, again.modes.strain_energy[pair], strict=True))
    assert max(shares, key=shares.get) == "stage_1"
    # No new violations: every mode that kept the margin before keeps it.
    for check in result.before.checks:
        after = again.check_of(int(result.pairing[check.mode - 1]) + 1)
        if check.ok:
            assert after is None or after.ok


def test_cli_writes_a_tuned_model_that_reproduces_the_frequencies(tmp_path, capsys):
    from torvib.cli import main

    source = tmp_path / "two.yaml"
    source.write_text(f"""
name: two inertias
disks: {{a: {{inertia: {J1} kg*m^2}}, b: {{inertia: {J2} kg*m^2}}}}
springs: {{k: {{between: [a, b], stiffness: "{K_START / 1e3!r} kN*m/rad"}}}}
operation: {{driver: a, speed: 60 rpm}}
resonance: {{separation_margin: 10 %, frequencies: {{exc: 100 Hz}}}}
tuning:
  vary: {{springs.k.stiffness: {{low: 200 kN*m/rad, high: 2 MN*m/rad}}}}
""")
    tuned = tmp_path / "tuned.yaml"
    status = main(["tune", str(source), "-o", str(tuned), "--json", "-", "--quiet"])
    assert status == 0
    data = json.loads(capsys.readouterr().out)
    assert data["feasible"] is True
    assert set(data) >= {"feasible", "parameters", "before", "after", "uncleared_modes"}
    record = data["parameters"]["springs.k.stiffness"]
    assert set(record) >= {"initial", "tuned", "low", "high"}
    assert_allclose(record["low"], 2e5)
    assert "kN*m/rad" in tuned.read_text()  # written in the user's unit
    reloaded = torvib.modal(torvib.assemble(torvib.load(tuned)))
    after = {c["mode"]: c["frequency_hz"] for c in data["after"]}
    assert_allclose(reloaded.frequencies_hz[1], after[2], rtol=1e-11)
    assert after[2] > 110.0


def test_cli_strict_and_bad_input(tmp_path, capsys):
    from torvib.cli import main

    source = tmp_path / "m.yaml"
    source.write_text("""
name: two inertias
disks: {a: {inertia: 2}, b: {inertia: 3}}
springs: {k: {between: [a, b], stiffness: 521570}}
operation: {driver: a, speed: 60 rpm}
resonance: {frequencies: {exc: 100 Hz}}
""")
    args = ["tune", str(source), "--quiet", "--vary", "k.stiffness=450kN*m/rad:540kN*m/rad"]
    assert main(args) == 0
    assert main([*args, "--strict"]) == 1
    assert "NOT FEASIBLE" in capsys.readouterr().out
    assert main(["tune", str(source), "--vary", "k.stiffness=450kg:540kg"]) == 2
    assert "is not a torsional stiffness" in capsys.readouterr().err
    assert main(["tune", str(source), "--vary", "k.stiffness=450"]) == 2
    assert main(["tune", str(source), "--vary", "nothing=1:2"]) == 2
    assert main(["tune", str(source), "--vary", "k.stiffness=1e5:1e6", "--weight",
                 "k.stiffness=-1"]) == 2
    assert "weight must be positive, got -1" in capsys.readouterr().err
    assert main(["tune", str(source)]) == 2  # nothing to vary
    assert "nothing to vary" in capsys.readouterr().err
    assert main(["tune", str(source), "--modes", "1", "--vary", "k.stiffness=1e5:1e6"]) == 2
    assert "not checked" in capsys.readouterr().err  # mode 1 is the rigid-body mode


def test_weights_steer_the_change_to_the_cheaper_parameter():
    # Either inertia can lift the mode; a large weight on J1 makes the tuner change J2.
    model = two_inertias(K_START)
    vary = {"disks.a.inertia": Variable(0.5 * J1, 1.5 * J1, weight=100.0),
            "disks.b.inertia": Variable(0.5 * J2, 1.5 * J2)}
    result = tune(model, vary=vary)
    assert result.feasible
    a, b = result.changes
    assert abs(a.relative) < 0.1 * abs(b.relative)
    # independent check of the claimed frequency from the closed form
    f = math.sqrt(K_START * (a.tuned + b.tuned) / (a.tuned * b.tuned)) / (2 * math.pi)
    assert f > (1 + MARGIN) * F_EXC
    assert_allclose(result.after.checks[0].frequency_hz, f, rtol=1e-12)


def test_tuning_section_of_the_model_file(tmp_path):
    path = tmp_path / "m.yaml"
    path.write_text("""
name: m
disks: {a: {inertia: 2}, b: {inertia: 3}}
springs: {k: {between: [a, b], stiffness: 5e5}}
operation: {driver: a, speed: 60 rpm}
tuning:
  vary:
    k.stiffness: {low: 0.1 MN*m/rad, high: 1 MN*m/rad, step: 5 kN*m/rad, weight: 2}
  modes: [2]
  margin: 12 %
""")
    model = torvib.load(path)
    v = model.tuning.vary["springs.k.stiffness"]
    assert (v.low, v.high, v.step, v.weight) == (1e5, 1e6, 5e3, 2.0)
    assert model.tuning.modes == (2,) and model.tuning.margin == pytest.approx(0.12)
    bad = path.read_text().replace("low: 0.1 MN*m/rad", "low: 2 MN*m/rad")
    path.write_text(bad)
    with pytest.raises(torvib.ModelError, match="below the high bound") as info:
        torvib.load(path)
    assert info.value.path == "tuning.vary.springs.k.stiffness.low"


def _reference_modes(model):
    """Frequencies [Hz] and M-normalised shapes from the independent dense assembly."""
    from .test_reference_assembly import reference_index

    k_ref, m_ref = reference_matrices(model)
    values, shapes = scipy.linalg.eigh(k_ref, m_ref)
    return (np.sqrt(np.maximum(values, 0.0)) / (2 * np.pi), shapes, m_ref,
            reference_index(model))


def _converged_hz(model, number: int) -> float:
    """Richardson's estimate of mode ``number``'s converged frequency, computed here: the
    reference assembly (theory.md alone) of the model and of the model with every shaft
    element halved (theory.md section 2: f_h = f + C h^2, so f ~ f_h/2 + (f_h/2 - f_h) / 3),
    the refined mode found by its shape (MAC, mass-weighted, on the nodes both share)."""
    from torvib.model._discretise import doubled

    f_h, phi_h, m_h, index_h = _reference_modes(model)
    f_half, phi_half, _, index_half = _reference_modes(doubled(model))
    rows = []
    for ref, row in sorted(index_h.items(), key=lambda item: item[1]):
        shaft, _, node = ref.rpartition(".")
        if shaft in model.shafts and node.isdigit():
            rows.append((row, index_half[f"{shaft}.{2 * int(node)}"]))
        elif ref in model.disks and model.disks[ref].at is None:
            rows.append((row, index_half[ref]))
    rows = sorted(set(rows))
    coarse = np.array([r for r, _ in rows])
    fine = np.array([r for _, r in rows])
    v = phi_h[coarse, number - 1]
    w = phi_half[fine, :]
    m = m_h[np.ix_(coarse, coarse)]
    mac = (v @ m @ w) ** 2 / ((v @ m @ v) * np.einsum("ij,ik,kj->j", w, m, w))
    j = int(np.argmax(mac))
    assert mac[j] > 0.9  # a clear counterpart
    return float(f_half[j] + (f_half[j] - f_h[number - 1]) / 3)


@pytest.fixture(scope="module")
def mill_tuned(mill_model):
    """The mill's mode 13 tuned by the stage_1 face width (the README's tuning), once."""
    return tune(mill_model, modes=[13], vary={
        "gear_meshes.stage_1.face_width": Variable(0.150, 0.320)})


def test_feasible_means_cleared_with_the_converged_estimate(mill_tuned):
    # issue 20: `tune --modes 13 --vary stage_1.face_width` said FEASIBLE at +10.01 % while
    # the converged frequency of the tuned mode lay at +9.7 %, inside the stage_1 mesh x3
    # band. The verdict now includes the estimate: feasible means the tuned stage_1 mode
    # clears the band [1336.5 (1 - 0.1), 1336.5 (1 + 0.1)] Hz (by hand: 3 x 27 teeth x
    # 990 rpm / 60) at its frequency and at its converged frequency, both computed here.
    result = mill_tuned
    assert result.feasible
    pair = int(result.pairing[12]) + 1
    f_h = _reference_modes(result.model)[0][pair - 1]
    f_x = _converged_hz(result.model, pair)
    lo, hi = 3 * 445.5 * (1 - 0.1), 3 * 445.5 * (1 + 0.1)
    for f in (f_h, f_x):
        assert not lo <= f <= hi, f
    # the result reports the same converged estimate (Richardson, both halvings the same)
    assert_allclose(result.after_converged_hz[pair - 1], f_x, rtol=1e-9)
    # and its margin is that of the band from f_h to f_x: the nearer edge, f_x here
    check = result.after.check_of(pair)
    assert_allclose(check.margin, (min(f_h, f_x) - hi / 1.1) / (hi / 1.1), rtol=1e-9)


def test_verdict_table_and_chart_title_agree(mill_tuned, tmp_path, capsys):
    from torvib.cli import main
    from torvib.plot import tuning_chart

    from .conftest import MILL

    out = tmp_path / "tune.json"
    assert main(["tune", str(MILL), "--quiet", "--modes", "13", "--vary",
                 "gear_meshes.stage_1.face_width=150mm:320mm", "--json", str(out)]) == 0
    text = capsys.readouterr().out
    data = json.loads(out.read_text())
    # every mode left in a band, by the table's result column ...
    left = [int(row.split()[0].rstrip("*")) for row in text.splitlines()
            if row.rstrip().endswith(("still violates", "NEW VIOLATION"))]
    # ... is the JSON's list, is named by the verdict, and by the chart's title
    assert left == data["still_violating"]
    assert data["feasible"] is ("FEASIBLE: every chosen mode" in text)
    others = [n for n in left if n not in data["targets"]]
    assert f"still violating, not chosen: modes {', '.join(map(str, others))}" in text
    result = mill_tuned  # the same tuning from Python
    assert result.feasible is data["feasible"]
    assert list(result.still_violating) == left
    title = tuning_chart(result)._suptitle.get_text()
    assert ("tuning feasible" in title) is data["feasible"]
    assert f"modes {', '.join(map(str, others))} still violate (not chosen)" in title
    # the converged estimates are in the table and in the JSON
    assert all("converged_hz" in c for c in data["after"])
    assert " converged " in text.splitlines()[5]


def test_a_side_that_passes_a_neighbour_constrains_the_next_eigenvalue():
    # Bookkeeping of the sides, by hand: mode 2 lies in the band [90, 110] Hz, mode 3 (105 Hz)
    # too and cannot move; "up past 1" puts eigenvalue 3 above max(110, 105 (1 + PASSED)) and
    # leaves eigenvalue 2 free (mode 3 was free: a violating mode that is not chosen); mode 4
    # keeps its gap. With an estimated error e of eigenvalue 3, its bound narrows by (1 + e).
    from torvib.tuning._sides import PASSED, Sides, narrowed

    frequencies = np.array([0.0, 100.0, 105.0, 150.0])
    sides = Sides(numbers=np.array([2, 3, 4]), fixed={4: (110.0, 200.0)},
                  options={2: {"down": (0.0, 90.0), "up": (110.0, 200.0)}},
                  frequencies=frequencies, errors={})
    sides.cross_where_held(2, "up", reach=lambda m: (0.0, 0.0))  # mode 3 cannot move
    assert set(sides.options[2]) == {"down", "up past 1"}
    bounds = sides.bounds({2: "up past 1"})
    assert bounds == {3: (110.0, 200.0), 4: (110.0, 200.0)}
    assert 105.0 * (1 + PASSED) < 110.0  # the band edge binds here
    assert sides.bounds({2: "up past 1"}, {3: 0.004}) == {3: (110.0 * 1.004, 200.0),
                                                          4: (110.0, 200.0)}
    assert narrowed((110.0, 200.0), -0.01) == (110.0, 200.0 * 0.99)
    # a neighbour that the parameters can move along is not passed
    movable = Sides(numbers=np.array([2, 3, 4]), fixed={4: (110.0, 200.0)},
                    options={2: {"down": (0.0, 90.0), "up": (110.0, 200.0)}},
                    frequencies=frequencies, errors={})
    movable.cross_where_held(2, "up", reach=lambda m: (-0.5, 0.5))
    assert set(movable.options[2]) == {"down", "up"}
    # one more neighbour to pass, where the pairing stays ambiguous: eigenvalue 4, beyond
    # mode 4's 150 Hz by PASSED
    assert sides.pass_one_more(2, "up past 1") == "up past 2"
    bounds = sides.bounds({2: "up past 2"})
    assert bounds[4] == (150.0 * (1 + PASSED), 200.0) and bounds[3] == (110.0, 200.0)
    assert 2 not in bounds
