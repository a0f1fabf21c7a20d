"""Results in notebooks: short reprs, HTML tables, records, DataFrames (issue 12, item 12)."""

from __future__ import annotations

import importlib.util

import pytest

import torvib
from torvib.analysis._convergence import convergence


@pytest.fixture(scope="module")
def results(mill_model):
    res = torvib.resonance(mill_model)
    sens = torvib.sensitivity(res.modes, numbers=[13])
    return {"modes": res.modes, "resonance": res, "excitations": res.excitations,
            "sensitivity": sens, "convergence": convergence(res.modes, numbers=[1, 2])}


def test_reprs_are_one_short_line(results):
    for name, result in results.items():
        text = repr(result)
        assert len(text) < 200 and "\n" not in text, name
    assert repr(results["resonance"]) == ("<Resonance: 6 of 13 checked modes violate the 10 % "
                                          "margin (17 excitations, cut-off 1470 Hz)>")


def test_records_and_html(results):
    res = results["resonance"]
    rows = res.records()
    assert [r["mode"] for r in rows] == [c.mode for c in res.checks]
    assert rows[0].keys() == {"mode", "frequency_hz", "nearest_excitation", "excitation_hz",
                              "margin", "ok"}
    html = results["modes"]._repr_html_()
    assert html.count("<tr>") == 1 + 30 and "24 more rows" in html  # 54 modes, 30 shown
    sens = results["sensitivity"].records()
    assert len(sens) == 67 and abs(sens[0]["relative"]) >= abs(sens[1]["relative"])


def test_to_frame(results):
    if importlib.util.find_spec("pandas") is None:
        with pytest.raises(ImportError, match=r"pip install 'torvib\[pandas\]'"):
            results["resonance"].to_frame()
    pandas = pytest.importorskip("pandas")
    frame = results["resonance"].to_frame()
    assert isinstance(frame, pandas.DataFrame) and len(frame) == 13


def test_tuning_repr():
    model = torvib.loads("""
name: two
disks: {a: {inertia: 2 kg*m^2}, b: {inertia: 3 kg*m^2}}
springs: {k: {between: [a, b], stiffness: 522 kN*m/rad}}   # mode 2 at 105 Hz
operation: {driver: a, speed: 60 rpm}
resonance: {frequencies: {exc: 100 Hz}}
""")
    result = torvib.tune(model, vary={"k.stiffness": torvib.Variable(3e5, 9e5)})
    assert repr(result).startswith("<Tuning: feasible, 1 parameter(s)") and len(repr(result)) < 200
    assert result.records()[0]["parameter"] == "springs.k.stiffness"
