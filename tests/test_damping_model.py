"""Damping, loads and power in the model file; C, H, element torques, static torques.

Numbers come from hand assembly of two- and three-DOF models (written out in each test) and
from the power balance T = P / omega through the teeth ratios (dynamics.md 4).
"""

import math
import textwrap

import numpy as np
import pytest

import torvib
from torvib import ModelError, ModelWarning
from torvib.analysis import modal_damping
from torvib.fe import damping_matrices, static_torques, torque_rows

BASE = """\
name: damped pair
materials:
  steel: {shear_modulus: 80 GPa, density: 7850 kg/m^3, loss_factor: 0.002,
          allowable_shear_stress: 30 MPa}
shafts:
  s:
    material: steel
    sections:
      - {length: 1 m, outer_diameter: 100 mm, elements: 2, stress_concentration: 1.6}
disks:
  a: {inertia: 10 kg*m^2, at: s.0, damping: 40 N*m*s/rad}
  b: {inertia: 20 kg*m^2}
  c: {inertia: 5 kg*m^2}
springs:
  cp: {between: [s.2, b], stiffness: 1 MN*m/rad, relative_damping: 0.6, damping: 30 N*m*s/rad,
       rated_vibratory_torque: 20 kN*m}
gear_meshes:
  g:
    pinion: {at: b, teeth: 20, radius: 100 mm}
    wheel: {at: c, teeth: 40, radius: 200 mm}
    mesh_stiffness: 1 GN/m
    pressure_angle: 20 deg
    loss_factor: 0.02
dampers:
  d1: {between: [s.1, ground], coefficient: 3 kN*m*s/rad}
  d2: {between: [b, c], coefficient: 100 N*m*s/rad}
damping:
  modal: {default: 2 %, modes: {2: 5 %}}
  rayleigh: {mass: 0.5 1/s, stiffness: 2e-5 s}
operation:
  driver: s.0
  speed: 1000 rpm
  power: 100 kW
  absorbed: {c: 100 %}
loads:
  te: {mesh: g, transmission_error: [4 um, 1.5 um]}
  fixed: {at: b, torque: 290 N*m, frequency: 100 Hz, phase: 30 deg}
  law: {at: c, order: 5, torque: {value: 1 kN*m, at_speed: 500 rpm, exponent: 2}}
  table: {at: s.1, order: 2, torque: {speeds: [0 rpm, 100 rpm, 200 rpm],
                                      values: [0 N*m, 5 kN*m, 8 kN*m]}}
"""


def model(text: str = BASE):
    return torvib.loads(text, source="m.yaml")


def test_keys_parse_to_si():
    m = model()
    assert m.materials["steel"].loss_factor == 0.002
    assert m.materials["steel"].allowable_shear_stress == 30e6
    assert m.shafts["s"].sections[0].stress_concentration == 1.6
    sp = m.springs["cp"]
    assert sp.hysteretic_loss_factor == pytest.approx(0.6 / (2 * math.pi))
    assert (sp.damping, sp.rated_vibratory_torque) == (30.0, 20e3)
    assert m.disks["a"].damping == 40.0
    assert m.gear_meshes["g"].loss_factor == 0.02
    assert m.dampers["d1"].coefficient == 3e3
    assert m.damping.modal == 0.02 and m.damping.modal_ratio(2) == 0.05
    assert m.damping.modal_ratio(3) == 0.02
    assert (m.damping.rayleigh_mass, m.damping.rayleigh_stiffness) == (0.5, 2e-5)
    assert m.operation.power == 100e3 and m.operation.absorbed == {"c": 1.0}
    te = m.loads["te"]
    assert te.mesh == "g" and te.amplitudes == pytest.approx((4e-6, 1.5e-6))
    assert m.loads["fixed"].frequency_hz == 100 and m.loads["fixed"].phase == pytest.approx(
        math.pi / 6)
    law = m.loads["law"].torque
    # T = value (n / at_speed)^exponent
    assert law.at(1000.0) == pytest.approx(4e3) and law.at(-250.0) == pytest.approx(250.0)
    table = m.loads["table"].torque
    assert table.at([50.0, 150.0, 400.0]) == pytest.approx([2.5e3, 6.5e3, 8e3])
    assert model(BASE.replace("290 N*m", "0.29 kN*m")).loads["fixed"].torque.at(7) == 290


def test_existing_examples_load_undamped():
    from .conftest import EXAMPLES

    for path in EXAMPLES.iterdir():
        m = torvib.load(path)
        d = damping_matrices(torvib.assemble(m))
        if not (m.damping.has_modal or m.loads or m.dampers):
            assert not d.has_viscous and not d.has_hysteretic, path


def test_viscous_and_hysteretic_matrices_by_hand():
    m = model()
    s = torvib.assemble(m)
    d = damping_matrices(s)
    c, h = d.dense()
    k, mm = s.dense()
    lab = {label: i for i, label in enumerate(s.dof_labels)}
    s0, s1, s2, b, cc = (lab[x] for x in ("s.0", "s.1", "s.2", "b", "c"))
    expected = np.zeros_like(c)
    expected[s0, s0] += 40.0          # disk a to the frame
    expected[s1, s1] += 3e3           # damper d1 to the frame
    for i, j, v in ((s2, b, 30.0), (b, cc, 100.0)):   # spring cp's parallel part, damper d2
        expected[np.ix_([i, j], [i, j])] += v * np.array([[1, -1], [-1, 1]])
    expected += 0.5 * mm + 2e-5 * k   # Rayleigh
    assert c == pytest.approx(expected, rel=1e-12, abs=1e-9)
    # H: eta_e K_e. shaft k_e = G Jp / l_e, l_e = 0.5 m; spring psi/(2 pi); mesh 0.02.
    jp = math.pi * 0.1**4 / 32
    ke = 80e9 * jp / 0.5
    hx = np.zeros_like(h)
    for i, j in ((s0, s1), (s1, s2)):
        hx[np.ix_([i, j], [i, j])] += 0.002 * ke * np.array([[1, -1], [-1, 1]])
    hx[np.ix_([s2, b], [s2, b])] += 0.6 / (2 * math.pi) * 1e6 * np.array([[1, -1], [-1, 1]])
    cg = 1e9 * math.cos(math.radians(20)) ** 2
    hx[np.ix_([b, cc], [b, cc])] += 0.02 * cg * np.array([[0.01, 0.02], [0.02, 0.04]])
    assert h == pytest.approx(hx, rel=1e-12, abs=1e-6)


def test_element_torque_rows():
    m = model()
    s = torvib.assemble(m)
    rows = torque_rows(s)
    x = np.arange(1.0, s.n_dof + 1)
    lab = {label: i for i, label in enumerate(s.dof_labels)}
    names = s.element_names
    t = rows.torques(x, omega=10.0)
    by = {names[e]: t[a:b] for e, (a, b) in enumerate(rows.spans)}
    jp = math.pi * 0.1**4 / 32
    ke = 80e9 * jp / 0.5
    d = x[lab["s.1"]] - x[lab["s.0"]]
    assert by["s.sections.0"][0] == pytest.approx(ke * (1 + 0.002j) * d)
    dcp = x[lab["b"]] - x[lab["s.2"]]
    assert by["cp"][0] == pytest.approx((1e6 * (1 + 0.6j / (2 * math.pi)) + 10j * 30) * dcp)
    cg = 1e9 * math.cos(math.radians(20)) ** 2
    # pinion torque: c r_p (r_p x_p + r_w x_w), external mesh
    assert by["g"][0] == pytest.approx(
        (1 + 0.02j) * cg * 0.1 * (0.1 * x[lab["b"]] + 0.2 * x[lab["c"]]))
    assert by["d1"][0] == pytest.approx(10j * 3e3 * x[lab["s.1"]])
    assert len(by["a"]) == 0


def test_static_torques_free_train():
    m = model()
    st = static_torques(torvib.assemble(m))
    torque = 100e3 / (1000 * math.pi / 30)    # T = P / omega at the driver
    assert abs(st.element_torques["s.sections.0"]) == pytest.approx(torque, rel=1e-9)
    assert abs(st.element_torques["cp"]) == pytest.approx(torque, rel=1e-9)
    # the pinion carries the driver torque; the wheel (c) absorbs all the power at half speed
    assert abs(st.element_torques["g"]) == pytest.approx(torque, rel=1e-9)
    omega = torvib.kinematics(torvib.assemble(m)).speed_rpm() * math.pi / 30
    assert st.load @ omega == pytest.approx(0.0, abs=1e-9 * 100e3)  # power in = power out
    assert np.sort(np.abs(st.load[st.load != 0])) == pytest.approx([torque, 2 * torque])
    assert "d1" not in st.element_torques


def test_static_torques_grounded_mill(mill_model):
    import dataclasses

    m = dataclasses.replace(mill_model, operation=dataclasses.replace(
        mill_model.operation, power=6e6))
    st = static_torques(torvib.assemble(m))
    t1 = 6e6 / (990 * math.pi / 30)
    e = st.element_torques
    assert abs(e["pencoflex"]) == pytest.approx(t1, rel=1e-9)
    assert abs(e["intermediate.sections.1"]) == pytest.approx(t1 * 83 / 27, rel=1e-9)
    # the power splits equally between the two symmetric branches
    assert abs(e["stage_2a"]) == pytest.approx(t1 * 83 / 27 / 2, rel=1e-9)
    assert abs(e["gear_coupling_b"]) == pytest.approx(t1 * 83 / 27 / 2 * 41 / 23, rel=1e-9)


def test_modal_damping_matrix_diagonalises():
    m = model()
    modes = torvib.modal(torvib.assemble(m))
    md = modal_damping(modes)
    c = md.matrix()
    phi = modes.shapes
    modal = phi.T @ c @ phi
    zeta = np.where(modes.rigid, 0.0, 0.02)
    zeta[1] = 0.05
    assert modes.rigid[0] and not modes.rigid[1]
    # Phi^T C Phi = diag(2 zeta omega), rigid modes undamped
    assert modal == pytest.approx(np.diag(2 * zeta * modes.omega), abs=1e-8 * np.abs(modal).max())
    assert md.complete
    x = np.linspace(0, 1, s_n := modes.system.n_dof)
    assert md.apply(x) == pytest.approx(c @ x)
    assert s_n == 5


def _bad(old: str, new: str):
    assert BASE.count(old) == 1, old
    text = BASE.replace(old, new)
    with pytest.raises(ModelError) as info:
        model(text)
    return info.value, text


BAD = [
    ("negative ratio", "default: 2 %", "default: -2 %", "damping.modal.default", "[0, 1)"),
    ("ratio of one", "modes: {2: 5 %}", "modes: {2: 100 %}", "damping.modal.modes.2", "[0, 1)"),
    ("both eta and psi", "relative_damping: 0.6,", "relative_damping: 0.6, loss_factor: 0.1,",
     "springs.cp.relative_damping", "not both"),
    ("load on missing node", "at: b, torque: 290", "at: bb, torque: 290",
     "loads.fixed.at", "'bb' is no node"),
    ("load on missing mesh", "{mesh: g,", "{mesh: gg,", "loads.te.mesh", "unknown gear mesh"),
    ("power without absorbed on a free train", "  absorbed: {c: 100 %}\n", "",
     "operation.power", "free"),
    ("shares not 100 %", "absorbed: {c: 100 %}", "absorbed: {c: 60 %, b: 30 %}",
     "operation.absorbed", "sum to 90 %"),
    ("frequency and order", "torque: 290 N*m, frequency: 100 Hz",
     "torque: 290 N*m, frequency: 100 Hz, order: 2", "loads.fixed.frequency", "either"),
    ("negative damper", "coefficient: 3 kN", "coefficient: -3 kN", "dampers.d1.coefficient",
     "positive"),
    ("table lengths", "values: [0 N*m, 5 kN*m, 8 kN*m]", "values: [0 N*m, 5 kN*m]",
     "loads.table.torque.values", "one torque per speed"),
    ("damper unknown node", "between: [s.1, ground]", "between: [s.9, ground]",
     "dampers.d1.between.0", "does not exist"),
    ("wrong damping unit", "damping: 40 N*m*s/rad", "damping: 40 N*m/rad", "disks.a.damping",
     "not a torsional damping coefficient"),
    # values read by the bounded reader, as every other value (they skipped it): a table
    # torque of 1e300 N*m ran to torques of 1e296 kN*m; 200 transmission-error harmonics
    # took 10 s and several GB (limit: MAX_HARMONICS)
    ("absurd table torque", "values: [0 N*m, 5 kN*m, 8 kN*m]",
     "values: [0 N*m, 1e300 N*m, 8 kN*m]", "loads.table.torque.values.1",
     "too large to be physical"),
    ("too many harmonics", "transmission_error: [4 um, 1.5 um]",
     "transmission_error: [" + ", ".join(["1 um"] * 101) + "]",
     "loads.te.transmission_error", "at most 100 mesh harmonics"),
    # an SCF of 1e300 scaled stresses to 1e300 MPa (MAX_STRESS_CONCENTRATION: 20)
    ("absurd stress concentration", "stress_concentration: 1.6}", "stress_concentration: 25}",
     "shafts.s.sections.0.stress_concentration", "lies in 1..20, got 25"),
    # psi = 1e15 made the transient equations so stiff that the run never ended
    ("absurd relative damping", "relative_damping: 0.6, damping", "relative_damping: 1e15, damping",
     "springs.cp.relative_damping", "lies in 0..12.6"),
    ("absurd loss factor", "loss_factor: 0.002,", "loss_factor: 2.5,",
     "materials.steel.loss_factor", "a loss factor lies in 0..2"),
    ("huge modal ratio", "modes: {2: 5 %}", "modes: {2: " + "1" + "0" * 400 + "}",
     "damping.modal.modes.2", "beyond the range torvib reads"),
]


@pytest.mark.parametrize(("old", "new", "path", "fragment"), [c[1:] for c in BAD],
                         ids=[c[0] for c in BAD])
def test_bad_input(old, new, path, fragment):
    error, text = _bad(old, new)
    assert error.path == path
    assert fragment in str(error)
    assert error.source == "m.yaml" and error.line is not None
    # the line is that of the key named
    key = path.split(".")[-1] if not path.split(".")[-1].isdigit() else path.split(".")[-2]
    assert key in text.splitlines()[error.line - 1] or path.endswith("power")


def test_a_transmission_error_in_plain_metres_warns():
    # 4 written without a unit is 4 m: far outside what gears have (0.01 um .. 1 mm); the
    # warning names the unit meant (units.PLAUSIBLE["transmission_error"])
    with pytest.warns(ModelWarning, match="4 is 4 m .*did you mean 4 um") as caught:
        model(BASE.replace("transmission_error: [4 um, 1.5 um]", "transmission_error: [4, 1.5 um]"))
    assert [w.message.path for w in caught if issubclass(w.category, ModelWarning)] == [
        "loads.te.transmission_error.0"]


def test_transmission_error_on_ground_gear():
    text = textwrap.dedent("""\
    name: grounded
    disks:
      p: {inertia: 1 kg*m^2}
    gear_meshes:
      girth:
        pinion: {at: p, teeth: 20, radius: 100 mm}
        wheel: {ground: true, teeth: 200, radius: 1 m}
        mesh_stiffness: 1 GN/m
    loads:
      te: {mesh: girth.wheel, transmission_error: [4 um]}
    """)
    with pytest.raises(ModelError, match="gear on the ground of mesh 'girth'") as info:
        torvib.loads(text, source="g.yaml")
    assert info.value.path == "loads.te.mesh" and info.value.line == 10
    with pytest.raises(ModelError, match="a gear on the ground"):
        torvib.loads(text.replace("{mesh: girth.wheel, transmission_error: [4 um]}",
                                  "{at: girth.wheel, torque: 1 N*m, frequency: 1 Hz}"))
