"""``torvib resonance``: table, JSON contract, plots and exit statuses."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from numpy.testing import assert_allclose

import torvib
from torvib.cli import main

from .conftest import EXAMPLES, MILL

CONVEYOR = EXAMPLES / "variable-speed-conveyor.yaml"


def rows(text: str) -> list[list[str]]:
    """The check table's rows, split into fields."""
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("mode  "))
    out = []
    for line in lines[start + 1:]:
        if not line.strip():
            break
        out.append(line.split())
    return out


def test_table_lists_violations_first(capsys):
    assert main(["resonance", str(MILL)]) == 0
    text = capsys.readouterr().out
    table = rows(text)
    # The modes the Python API finds violating, in mode order, first (the same functions
    # compute both: this checks the command's table, not the numbers).
    violating = [c.mode for c in torvib.resonance(torvib.load(MILL)).violations]
    assert [int(r[0]) for r in table[:len(violating)]] == violating
    assert all("FAIL" in r for r in table[:len(violating)])
    assert all("ok" in r for r in table[len(violating):])
    assert "exactly 10 % fails" in text
    assert "left out: modes 14-54 above the cut-off 1470.2 Hz" in text


def test_strict_exit_status(capsys):
    assert main(["resonance", str(MILL), "--strict"]) == 1
    # With no margin required only an exact coincidence could fail; there is none here.
    assert main(["resonance", str(MILL), "--strict", "--margin", "0%"]) == 0
    capsys.readouterr()


@pytest.mark.parametrize("argv, message", [
    (["--margin", "10kg"], "--margin 10kg: '10kg' is not a fraction"),
    (["--margin", "150%"], "separation margin must lie in [0 %, 100 %)"),
    (["--speed", "990Hz"], "ambiguous"),
    (["--speed-range", "600rpm"], "expected MIN:MAX"),
    (["--speed-range", "1000rpm:600rpm"], "0 <= min < max"),
])
def test_bad_options_exit_with_status_2(argv, message, capsys):
    assert main(["resonance", str(MILL), *argv]) == 2
    err = capsys.readouterr().err
    assert err.startswith("torvib: error: ")
    assert message in err
    assert len(err.strip().splitlines()) == 1


def test_speed_and_speed_range_exclude_each_other(capsys):
    with pytest.raises(SystemExit) as info:
        main(["resonance", str(MILL), "--speed", "990rpm", "--speed-range", "1:2"])
    assert info.value.code == 2
    capsys.readouterr()


def test_json_contract(capsys):
    assert main(["resonance", str(MILL), "--json", "-"]) == 0
    captured = capsys.readouterr()
    data = json.loads(captured.out)
    assert captured.err == ""  # no table when the JSON takes stdout
    for line in data["excitations"]:
        assert {"name", "frequency_hz", "low_hz", "high_hz", "kind"} <= set(line)
    for c in data["checks"]:
        assert {"mode", "frequency_hz", "nearest_excitation", "excitation_hz", "margin",
                "ok"} <= set(c)
        assert len(c["margins"]) == len(data["excitations"])
    # Against the Python API (the same functions: this checks the JSON, not the numbers).
    result = torvib.resonance(torvib.load(MILL))
    assert [c["mode"] for c in data["checks"]] == [c.mode for c in result.checks]
    assert_allclose([c["margin"] for c in data["checks"]], [c.margin for c in result.checks],
                    rtol=1e-14)
    by_mode = {c["mode"]: c for c in data["checks"]}
    # Signed: the coupling mode 2 (54.9 Hz) lies below the girth mesh (57.2 Hz).
    assert by_mode[2]["margin"] < 0 and by_mode[2]["excitation_hz"] > by_mode[2]["frequency_hz"]
    assert data["violations"] == [2, 3, 5, 6, 12, 13]
    assert data["speed_rpm"] == pytest.approx(990.0) and data["speed_range_rpm"] is None
    assert data["separation_margin"] == 0.1
    assert "exactly m fails" in data["margin_definition"]
    assert {x["reason"] for x in data["left_out"]} == {"above the cut-off"}


def test_electrical_lines_in_the_table_the_json_and_every_violation_named(capsys, tmp_path):
    # The mill's motor runs direct on line from 50 Hz: lines at 50 and 100 Hz (closed form:
    # 1x and 2x the line frequency); its mode 2 violates the girth mesh (-4.0 %) and the
    # 50 Hz line (+9.9 %), and the report says both, not only the nearer
    target = tmp_path / "r.json"
    assert main(["resonance", str(MILL), "--json", str(target)]) == 0
    text = capsys.readouterr().out
    assert "  line 1x                    electrical  50.000" in text
    assert "  line 2x                    electrical  100.000" in text
    assert ("modes within the margin of more than one excitation (nearest first):\n"
            "     2: girth_a/girth_b mesh x1 -4.0%, line 1x +9.9%") in text
    data = json.loads(target.read_text())
    assert data["line_frequency_hz"] == 50.0
    lines = {x["name"]: x for x in data["excitations"]}
    assert (lines["line 1x"]["kind"], lines["line 1x"]["frequency_hz"]) == ("electrical", 50.0)
    assert lines["line 2x"]["fixed_hz"] == 100.0 and lines["line 2x"]["hz_per_rpm"] == 0.0
    by_mode = {c["mode"]: c for c in data["checks"]}
    hits = by_mode[2]["violated_by"]
    assert [h["excitation"] for h in hits] == ["girth_a/girth_b mesh x1", "line 1x"]
    f2 = by_mode[2]["frequency_hz"]
    assert hits[1]["margin"] == pytest.approx((f2 - 50.0) / 50.0, rel=1e-12)
    assert all(c["violated_by"] == [] for c in data["checks"] if c["ok"])
    # a model without a line frequency keeps its lines, and says so in the JSON
    assert main(["resonance", str(CONVEYOR), "--json", str(target), "--force"]) == 0
    capsys.readouterr()
    data = json.loads(target.read_text())
    assert data["line_frequency_hz"] is None
    assert not any(x["kind"] == "electrical" for x in data["excitations"])


def test_speed_written_without_space_matches_the_model(capsys):
    assert main(["resonance", str(MILL), "--json", "-"]) == 0
    model_speed = json.loads(capsys.readouterr().out)
    assert main(["resonance", str(MILL), "--speed", "990rpm", "--json", "-"]) == 0
    given = json.loads(capsys.readouterr().out)
    assert_allclose([c["margin"] for c in given["checks"]],
                    [c["margin"] for c in model_speed["checks"]], rtol=1e-12)


def test_speed_range_json_and_interference_plot(tmp_path, capsys):
    out, png = tmp_path / "r.json", tmp_path / "campbell.png"
    assert main(["resonance", str(MILL), "--speed-range", "600rpm:1000rpm", "--json",
                 str(out), "--plot", str(png)]) == 0
    data = json.loads(out.read_text())
    assert data["speed_range_rpm"] == pytest.approx([600.0, 1000.0])
    line = next(x for x in data["excitations"] if x["name"] == "stage_1 mesh x1")
    # Hand computation: 27 teeth x 600 / 60 and x 1000 / 60.
    assert_allclose([line["low_hz"], line["high_hz"]], [270.0, 450.0], rtol=1e-12)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "at rpm" in capsys.readouterr().out


@pytest.mark.parametrize("path", [MILL, CONVEYOR, EXAMPLES / "compressor-train.toml"],
                         ids=lambda p: p.name)
def test_examples_run_with_a_plot(path, tmp_path, capsys):
    png = tmp_path / "resonance.png"
    assert main(["resonance", str(path), "--plot", str(png)]) == 0
    assert png.stat().st_size > 10_000
    assert "checked modes violate" in capsys.readouterr().out


def test_conveyor_table_shows_bands_and_ranges(capsys):
    assert main(["resonance", str(CONVEYOR)]) == 0
    text = capsys.readouterr().out
    # in the unit the file wrote the parameter in (issue 12)
    assert "springs.tyre_coupling.stiffness: 45 kN*m/rad .. 85 kN*m/rad" in text
    assert "left out: mode 1 (rigid-body, never checked)" in text
    assert [int(r[0]) for r in rows(text)[:2]] == [4, 7]


def test_subprocess_exit_statuses():
    def run(*argv):
        return subprocess.run([sys.executable, "-m", "torvib", "resonance", str(MILL), *argv],
                              capture_output=True, text=True, check=False)

    strict = run("--strict")
    assert strict.returncode == 1
    assert "6 of 13 checked modes violate the 10 % margin" in strict.stdout
    bad = run("--margin", "10kg")
    assert bad.returncode == 2
    assert "Traceback" not in bad.stderr and bad.stdout == ""


def test_plots_return_figures():
    from torvib.plot import campbell_diagram, frequency_chart

    model = torvib.load(MILL)
    result = torvib.resonance(model)
    tuned = torvib.resonance(torvib.with_values(
        model, {"gear_meshes.stage_1.face_width": 0.26}))
    swept = torvib.resonance(model, speed_range_rpm=(600.0, 1000.0))
    for figure in (frequency_chart(result), frequency_chart(result, tuned=tuned),
                   campbell_diagram(swept), campbell_diagram(result)):
        assert figure.axes and figure.axes[0].get_ylabel() == "frequency [Hz]"
        figure.clf()
    import matplotlib.pyplot as plt

    plt.close("all")
