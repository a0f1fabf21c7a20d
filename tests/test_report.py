"""The HTML report (issue 11): header, contents, tables against the JSON outputs and
independent computations, self-containment, the tuning section and the CLI."""

from __future__ import annotations

import hashlib
import json
import re

import pytest
from markupsafe import escape

import torvib
from tests.conftest import EXAMPLES, MILL
from tests.report_tables import Tables, keyed
from torvib.cli.main import main

ORDER = ["drawing", "mass-elastic", "speeds", "frequencies", "mode-shapes", "interference",
         "margins", "sensitivities", "forced", "transient"]


def test_header_contents_and_self_containment(example_report):
    r = example_report(MILL)
    page = r.html
    assert r.sha256 == hashlib.sha256(MILL.read_bytes()).hexdigest()
    assert r.sha256 in page and str(MILL) in page and r.version in page
    assert "2026-01-01T00:00:00+00:00" in page and r.title in page
    # the mill violates (sensitivities follow), has loads (the forced response) and a start-up
    assert [s for s, _ in r.sections] == ORDER
    for section, title in r.sections:
        assert f'href="#{section}"' in page and f'id="{section}"' in page and title in page
    assert "Content-Security-Policy" in page and "default-src 'none'" in page
    assert "<script" not in page and "<link" not in page and "@import" not in page
    assert not re.search(r"""(src|href)=["']?(https?:)?//""", page)
    assert not re.search(r"url\((?!#)", page)  # no CSS or SVG url() but local references
    assert page.count("<svg") == len(r.figures)
    assert "@page { size: A4" in page and "break-before: page" in page


def test_mass_elastic_data_referred_to_the_driver(example_report):
    r = example_report(MILL)
    rows = {row["attrs"]["data-element"]: row for row in Tables(r.html).tables[
        "mass-elastic-table"]}
    # wheel_2 turns at 27/83 of the motor's speed: J_ref = J (27/83)^2 (API 684)
    cells = keyed(rows["wheel_2"])
    assert float(cells["inertia"][0]) == 48.0
    assert float(cells["inertia_ref"][0]) == pytest.approx(48.0 * (27 / 83) ** 2, rel=1e-12)
    assert "48 kg*m^2" in rows["wheel_2"]["cells"][2][1]  # as the file writes it
    # a shaft section: k = G J_p / L and J = rho J_p L, from the data of the file
    g, rho, d, length = 80.8e9, 7850.0, 0.190, 0.550
    jp = 3.141592653589793 * d ** 4 / 32
    cells = keyed(rows["input.sections.1"])
    assert float(cells["stiffness"][0]) == pytest.approx(g * jp / length, rel=1e-12)
    assert float(cells["inertia"][0]) == pytest.approx(rho * jp * length, rel=1e-12)
    assert "550 mm" in rows["input.sections.1"]["cells"][2][1]
    # output shafts turn at (27/83)(23/41): stiffness referred by the square
    ratio = 27 / 83 * 23 / 41
    cells = keyed(rows["gear_coupling_a"])
    assert float(cells["stiffness_ref"][0]) == pytest.approx(900e6 * ratio ** 2, rel=1e-12)


def _json(args, tmp_path, name):
    out = tmp_path / name
    assert main([*args, "--json", str(out)]) == 0
    return json.loads(out.read_text())


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.*")), ids=lambda p: p.name)
def test_tables_equal_the_json_outputs(path, example_report, tmp_path, capsys):
    tables = Tables(example_report(path).html).tables
    modal = _json(["modal", str(path)], tmp_path, "modal.json")
    resonance = _json(["resonance", str(path)], tmp_path, "resonance.json")
    capsys.readouterr()
    rows = tables["frequencies-table"]
    assert rows
    for row in rows:
        mode = int(row["attrs"]["data-mode"])
        value, text = keyed(row)["frequency_hz"]
        assert float(value) == modal["frequencies_hz"][mode - 1]
        assert text == f"{modal['frequencies_hz'][mode - 1]:.3f}"
    rows = tables["margins-table"]
    assert [int(r["attrs"]["data-mode"]) for r in rows] == [c["mode"]
                                                           for c in resonance["checks"]]
    for row, check in zip(rows, resonance["checks"], strict=True):
        cells = keyed(row)
        assert float(cells["frequency_hz"][0]) == check["frequency_hz"]
        assert float(cells["excitation_hz"][0]) == check["excitation_hz"]
        assert float(cells["margin"][0]) == check["margin"]
        assert cells["nearest_excitation"][1] == check["nearest_excitation"]
        assert cells["ok"][1] == ("ok" if check["ok"] else "FAIL")


def test_tuning_section_when_the_model_has_one(tmp_path):
    source = tmp_path / "two.yaml"
    source.write_text("""
name: two inertias with a tuning section
disks: {a: {inertia: 2 kg*m^2}, b: {inertia: 3 kg*m^2}}
springs: {k: {between: [a, b], stiffness: 522 kN*m/rad}}
operation: {driver: a, speed: 60 rpm}
resonance: {frequencies: {exc: {frequency: 100 Hz}}}
tuning: {vary: {springs.k.stiffness: {low: 200 kN*m/rad, high: 2 MN*m/rad}}}
""")
    r = torvib.html_report(source)
    ids = [s for s, _ in r.sections]
    assert "tuning" in ids and "sensitivities" in ids
    tuned = torvib.tune(torvib.load(source))
    table = Tables(r.html).tables["tuning-changes"]
    assert float(table[0]["cells"][2][0]["data-value"]) == tuned.changes[0].tuned
    assert ("Feasible" in r.html) is tuned.feasible
    # a model without operation: no speeds, margins or tuning, and a note says so
    bare = tmp_path / "bare.yaml"
    bare.write_text("name: bare\ndisks: {a: {inertia: 2}, b: {inertia: 3}}\n"
                    "springs: {k: {between: [a, b], stiffness: 1e5}}\n")
    r = torvib.html_report(bare)
    assert [s for s, _ in r.sections] == ["drawing", "mass-elastic", "frequencies",
                                          "mode-shapes"]
    assert any("operation" in note for note in r.notes)


def test_forced_response_section_equals_the_stage(example_report):
    # the mill has loads: the table holds torvib.response's maxima and limits
    r = example_report(MILL)
    forced = torvib.response(torvib.load(MILL))
    rows = {row["attrs"]["data-element"]: keyed(row)
            for row in Tables(r.html).tables["forced-table"]}
    assert set(rows) == {e.name for e in forced.elements}
    for e in forced.elements:
        assert float(rows[e.name]["torque"][0]) == e.max_torque_amplitude
        assert float(rows[e.name]["speed"][0]) == e.speed_at_max_rpm
    assert ("Every check passes." in r.html) is forced.passed


def test_transient_section_equals_the_stage(example_report):
    # the compressor train has a transient section (a start-up) and two cases: one table per
    # run, each holding torvib.transient's peaks of that run, exactly
    path = EXAMPLES / "synchronous-compressor.yaml"
    r = example_report(path)
    model = torvib.load(path)
    cases = (None, *model.transient.cases)
    tables = Tables(r.html).tables
    for i, case in enumerate(cases, start=1):
        run = torvib.transient(model, case=case)
        rows = {row["attrs"]["data-element"]: keyed(row)
                for row in tables[f"transient-table-{i}"]}
        assert set(rows) == {e.name for e in run.elements}
        for e in run.elements:
            assert float(rows[e.name]["max"][0]) == e.max_torque
            assert float(rows[e.name]["t_max"][0]) == e.time_of_max_s
    assert "transient" in [section_id for section_id, _ in r.sections]
    assert not any("transient" in note for note in r.notes)


def test_every_section_is_a_builder_and_later_stages_plug_in(tmp_path):
    from torvib.report import SECTIONS

    names = [f.__name__ for f in SECTIONS]
    assert names[-2:] == ["forced_section", "transient_section"]
    # a model with loads: the forced-response section, or (while that stage is not part of
    # torvib) a note that says it is left out; never silence
    source = tmp_path / "loaded.yaml"
    source.write_text("""
name: two inertias with a load
disks: {a: {inertia: 2 kg*m^2}, b: {inertia: 3 kg*m^2}}
springs: {k: {between: [a, b], stiffness: 1 MN*m/rad}}
operation: {driver: a, speed: 600 rpm}
loads:
  fixed: {at: b, torque: 290 N*m, frequency: 100 Hz}
""")
    r = torvib.html_report(source, max_mode_shapes=1)
    ids = [s for s, _ in r.sections]
    assert "forced" in ids or any("forced-response" in note for note in r.notes)
    assert all(str(escape(note)) in r.html for note in r.notes)  # as Jinja2 escapes it


def test_report_command(tmp_path, capsys):
    target = tmp_path / "report.html"
    assert main(["report", str(EXAMPLES / "compressor-train.toml"), "-o", str(target),
                 "--max-mode-shapes", "2", "--raw-angles"]) == 0
    out = capsys.readouterr().out
    assert "report written to" in out and "MB" in out
    html = target.read_text()
    assert "2 mode shapes on 1 page" in html and "as computed (raw)" in html
    assert main(["report", str(tmp_path / "missing.yaml"), "-o", str(tmp_path / "x.html")]) == 2
    # outputs are checked before the work (issue 13's rules): a file that exists needs
    # --force, the suffix must say HTML, the PDF may not be the HTML
    args = ["report", str(EXAMPLES / "compressor-train.toml"), "--max-mode-shapes", "1"]
    assert main([*args, "-o", str(target)]) == 2
    assert "--force" in capsys.readouterr().err
    assert main([*args, "-o", str(tmp_path / "report.yaml")]) == 2
    assert "for the report" in capsys.readouterr().err
    assert main([*args, "-o", str(target), "--force", "--pdf", str(target)]) == 2
    assert main([*args, "-o", str(target), "--force"]) == 0
