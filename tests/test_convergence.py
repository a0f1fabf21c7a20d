"""Discretisation error of the eigenfrequencies: Richardson estimate (issue 12, item 3)."""

from __future__ import annotations

import json
import math
import re

import pytest

import torvib
from torvib.analysis._convergence import convergence
from torvib.cli import main
from torvib.model._types import Material, Model, Section, Shaft

from .conftest import MILL

G, RHO, L = 80e9, 7850.0, 1.0


def uniform_shaft(n_elements: int) -> Model:
    return Model(name="uniform", materials={"steel": Material(G, RHO)},
                 shafts={"s": Shaft("steel", (Section(L, 0.1, 0.0, n_elements),))})


@pytest.mark.parametrize("n_elements", [8, 16])
def test_estimate_against_the_continuum_solution_of_a_uniform_shaft(n_elements):
    # Free-free uniform shaft: exact f_k = k c / (2 L), c = sqrt(G / rho) (mode k + 1; mode 1
    # is the rigid rotation). The estimate of the error of the FE frequency must match the
    # true error, and the extrapolated frequency must be far closer than the FE one.
    c = math.sqrt(G / RHO)
    modes = torvib.modal(torvib.assemble(uniform_shaft(n_elements)))
    conv = convergence(modes, numbers=[2, 3, 4])
    for k, number in enumerate(conv.modes):
        exact = (number - 1) * c / (2 * L)
        true_error = (conv.frequencies_hz[k] - exact) / exact
        assert true_error > 0  # consistent mass: from above
        assert conv.relative_error[k] == pytest.approx(true_error, rel=2e-3)
        assert abs(conv.extrapolated_hz[k] / exact - 1) < 0.01 * true_error
    # O(h^2): doubling the elements quarters the error of mode 2
    assert conv.relative_error[0] == pytest.approx(
        (1 + (math.pi / n_elements) ** 2 / 24) - 1, rel=0.01)  # (kappa h)^2 / 24
    assert conv.sections == (("shafts.s.sections.0",),) * 3


def test_case6_default_single_elements_warn_and_name_the_sections(tmp_path, capsys):
    # The mill with the default 'elements: 1' everywhere: its high checked modes move by
    # percent when the elements are halved; resonance must say so and name sections.
    text = re.sub(r", elements: \d+", "", MILL.read_text())
    path = tmp_path / "coarse.yaml"
    path.write_text(text.replace("stations: {coupling: 0, pinion: 8, aux_coupling: 13}",
                                 "stations: {coupling: 0, pinion: 2, aux_coupling: 3}")
                    .replace("stations: {wheel: 3, pinion: 9}", "stations: {wheel: 1, pinion: 2}")
                    .replace("stations: {wheel: 2, gear_coupling: 10}",
                             "stations: {wheel: 1, gear_coupling: 3}")
                    .replace("[input.0, input.1]", "[input.0]")
                    .replace("[input.13, input.14]", "[input.3, input.4]"))
    target = tmp_path / "r.json"
    assert main(["resonance", str(path), "--json", str(target)]) == 0
    err = capsys.readouterr().err
    assert re.search(r"torvib: warning: .*coarse.yaml, key 'shafts\.\w+\.sections\.\d\."
                     r"elements': mode \d+ \([\d.]+ Hz\) is not converged", err)
    assert json.loads(target.read_text())["warnings"]


def test_bundled_examples_are_converged(capsys):
    from .conftest import EXAMPLES

    for path in sorted(EXAMPLES.iterdir()):
        assert main(["check", str(path)]) == 0
        assert "warning" not in capsys.readouterr().err, path


def test_check_and_modal_json_carry_the_estimate(tmp_path):
    target = tmp_path / "c.json"
    assert main(["check", str(MILL), "--json", str(target)]) == 0
    data = json.loads(target.read_text())
    assert data["warnings"] == [] and data["dof"] == 54
    assert data["mesh_frequencies_hz"]["stage_1"] == pytest.approx(27 * 990 / 60)  # z n / 60
    assert data["speeds_rpm"]["input"] == data["nodes"][0]["speed_rpm"] == 990
    assert [c["mode"] for c in data["convergence"]] == list(range(1, 14))
    assert main(["modal", str(MILL), "--convergence", "--json", str(target), "--force"]) == 0
    modal = json.loads(target.read_text())
    assert len(modal["convergence"]) == 54


def _with_discretisation(path, tolerance: str = "0.1 %") -> tuple[str, str]:
    text = path.read_text()
    if path.suffix == ".toml":  # a table after the top-level keys
        return text.replace("[materials.steel]", f'[discretisation]\nmax_frequency_error = '
                            f'"{tolerance}"\n\n[materials.steel]', 1), "toml"
    return text + f"\ndiscretisation: {{max_frequency_error: {tolerance}}}\n", "yaml"


@pytest.mark.parametrize("name", ["mill-side-drive.yaml", "compressor-train.toml",
                                  "variable-speed-conveyor.yaml"])
def test_discretisation_meets_its_tolerance_on_the_examples(name):
    from .conftest import EXAMPLES

    text, fmt = _with_discretisation(EXAMPLES / name)
    model = torvib.loads(text, format=fmt)
    result = torvib.resonance(model)
    conv = convergence(result.modes, numbers=[c.mode for c in result.checks])
    assert conv.tolerance == pytest.approx(0.001)
    assert conv.exceeded == () and max(abs(conv.relative_error)) <= 0.001
    # the given elements stay a grid of the refined ones: node references hold
    original = torvib.load(EXAMPLES / name)
    for shaft, s in model.shafts.items():
        for given, refined in zip(original.shafts[shaft].sections, s.sections, strict=True):
            assert refined.elements % given.elements == 0


def test_elements_auto_counts_by_the_elements_known_error():
    # One auto section of a uniform shaft, cut-off 2 kHz: h_max = c / omega sqrt(24 e)
    # (omega_h / omega = 1 + (kappa h)^2 / 24), so n = ceil(L / h_max); the shaft's own modes
    # below the cut-off then err by at most e against the continuum k c / (2 L).
    text = f"""
name: auto
materials: {{steel: {{shear_modulus: {G}, density: {RHO}}}}}
shafts:
  s:
    material: steel
    sections: [{{length: 2 m, outer_diameter: 100 mm, elements: auto}}]
resonance: {{max_frequency: 2 kHz}}
discretisation: {{max_frequency_error: 0.05 %}}
"""
    model = torvib.loads(text)
    c = math.sqrt(G / RHO)
    h_max = c / (2 * math.pi * 2000.0) * math.sqrt(24 * 0.0005)
    assert model.shafts["s"].sections[0].elements == math.ceil(2.0 / h_max)
    modes = torvib.modal(torvib.assemble(model))
    for k in range(1, 4):
        exact = k * c / (2 * 2.0)
        if exact < 2000:
            assert 0 < modes.frequencies_hz[k] / exact - 1 <= 0.0005


def test_elements_auto_keeps_node_references():
    # 'a.1' is the end of the shaft's single (auto) section: after refinement the disk
    # and spring must still sit at the end.
    text = """
name: refs
materials: {steel: {shear_modulus: 80 GPa, density: 7850 kg/m^3}}
shafts:
  a: {material: steel, sections: [{length: 1 m, outer_diameter: 100 mm, elements: auto}]}
disks: {end: {at: a.1, inertia: 5 kg*m^2}}
springs: {k: {between: [a.0, ground], stiffness: 1 MN*m/rad}}
resonance: {max_frequency: 3 kHz}
"""
    model = torvib.loads(text)
    n = model.shafts["a"].sections[0].elements
    assert n > 1 and model.disks["end"].at == (f"a.{n}",)
    with pytest.raises(torvib.ModelError, match="give 'resonance.max_frequency' or an "
                                                "'operation'"):
        torvib.loads(text.replace("resonance: {max_frequency: 3 kHz}", ""))


def test_refinement_renumbers_every_node_reference():
    # dampers, loads, the driver and the absorbed power follow the refined numbering:
    # node k of the given shaft is node 2k of the doubled one (the same physical node)
    from torvib.model._discretise import doubled

    from .test_damping_model import BASE

    model = torvib.loads(BASE, source="m.yaml")
    fine = doubled(model)
    assert fine.dampers["d1"].between == ("s.2", "ground")
    assert fine.loads["table"].at == "s.2" and fine.loads["fixed"].at == "b"
    assert fine.operation.driver == "s.0" and fine.springs["cp"].between == ("s.4", "b")
    assert fine.disks["a"].at == ("s.0",)
    torvib.validate(fine)


def test_resonance_json_carries_the_estimate(tmp_path):
    target = tmp_path / "r.json"
    assert main(["resonance", str(MILL), "--json", str(target)]) == 0
    data = json.loads(target.read_text())
    assert [c["mode"] for c in data["convergence"]] == [c["mode"] for c in data["checks"]]
    assert max(abs(c["relative_error"]) for c in data["convergence"]) < 0.01  # no warning
    assert data["warnings"] == []
