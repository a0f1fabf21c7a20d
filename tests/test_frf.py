"""The frequency response tells the truth (issue 20): a sweep holds the damped peaks, an
undamped resonance is refused, bad frequencies are refused, the default outputs are named,
and the command line reads units.

Every expected value comes from a computation written here: a closed form of one inertia on
a spring, or NumPy's dense solve of Z(omega) x = e and its dense quadratic eigenproblem.
"""

import json
import math
import warnings

import numpy as np
import pytest
import scipy.linalg

import torvib
from torvib import ArgumentError, ModelError, ModelWarning
from torvib.cli import main
from torvib.fe import damping_matrices
from torvib.model._refs import ElementRef

from .conftest import MILL

J, K = 2.0, 8.0e5                                 # one inertia on a spring to the frame
F_N = math.sqrt(K / J) / (2 * math.pi)            # its natural frequency [Hz]


def one_inertia(damping: str = "damping: {modal: 2 %}", extra: str = "") -> torvib.Model:
    return torvib.loads(f"""
name: one inertia
{damping}
disks:
  j: {{inertia: {J} kg*m^2}}
springs:
  k: {{between: [j, ground], stiffness: {K} N*m/rad{extra}}}
""")


def three_disks(node_damper: bool = True) -> torvib.Model:
    """Three equal disks a, b, c on two equal springs, a damper from b to the frame: the
    antisymmetric mode (a = -c, b = 0) at omega^2 = k / J is untouched by the damper."""
    damper = "dampers: {d: {between: [b, ground], coefficient: 400 N*m*s/rad}}" \
        if node_damper else ""
    return torvib.loads(f"""
name: three disks
disks: {{a: {{inertia: {J}}}, b: {{inertia: {J}}}, c: {{inertia: {J}}}}}
springs: {{ab: {{between: [a, b], stiffness: {K}}}, bc: {{between: [b, c], stiffness: {K}}}}}
{damper}
""")


def _dense(system):
    """K + i H, C and M of a model, dense; the modal damping C_m = M Phi diag(2 zeta omega)
    Phi^T M built here from SciPy's eigen-solution of (K, M)."""
    k, m = system.dense()
    c, h = damping_matrices(system).dense()
    zeta = system.model.damping.modal
    if zeta:
        lam, phi = scipy.linalg.eigh(k, m)
        flexible = lam > 1e-12 * lam.max()  # a rigid-body lambda is round-off, eps lam.max()
        w = np.sqrt(lam[flexible])
        mphi = m @ phi[:, flexible]
        c = c + mphi @ np.diag(2 * zeta * w) @ mphi.T
    return k + 1j * h, c, m


def _receptance(system, node, f_hz):
    """x of Z(omega) x = e_node at every frequency, by NumPy's dense solve (columns)."""
    kh, c, m = _dense(system)
    e = np.zeros(system.n_dof)
    e[system.nodes.resolve(node, path="")] = 1.0
    return np.column_stack([np.linalg.solve(kh + 1j * w * c - w * w * m, e)
                            for w in 2 * np.pi * np.atleast_1d(f_hz)])


def _damped_frequencies(system):
    """Im(lambda) / (2 pi) [Hz] of the roots of (lambda^2 M + lambda C + K + i H) x = 0 with
    a positive imaginary part, ascending: the dense companion matrix in physical DOFs, time
    scaled by the lowest undamped omega (its conditioning)."""
    kh, c, m = _dense(system)
    w0 = math.sqrt(scipy.linalg.eigh(kh.real, m, eigvals_only=True)[0])
    n = system.n_dof
    minv = np.linalg.inv(m)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ kh / w0**2, -minv @ c / w0]])
    lam = np.linalg.eigvals(a) * w0
    return np.sort(lam.imag[lam.imag > 0]) / (2 * np.pi)


# -- the sweep holds the damped peaks ------------------------------------------------------


def test_one_inertia_sweep_peak_on_a_coarse_grid():
    # modal zeta = 2 %: the spring torque per unit torque (modal damping is not the spring's)
    # |k x / T| = 1 / sqrt((1 - r^2)^2 + (2 zeta r)^2) peaks at 1 / (2 zeta sqrt(1 - zeta^2))
    # at r = sqrt(1 - 2 zeta^2); the damped natural frequency is f_n sqrt(1 - zeta^2). A grid
    # of 7 frequencies from 0.5 f_n to 2 f_n (0.25 f_n apart) misses it by far.
    zeta = 0.02
    h = torvib.frf(one_inertia(), "j", (0.5 * F_N, 2 * F_N, 7))
    f_d = F_N * math.sqrt(1 - zeta**2)
    assert np.abs(h.frequencies_hz - f_d).min() <= 1e-12 * f_d and len(h.frequencies_hz) == 8
    assert h.refined and h.natural_modes == (1,)
    assert h.natural_frequencies_hz[0] == pytest.approx(f_d, rel=1e-12)
    peak = h.element_peaks[h.element_names.index("k")]
    # the search stops within 1e-9 f of the peak: the value to (1e-9 / (2 zeta))^2, far below
    assert peak.value == pytest.approx(1 / (2 * zeta * math.sqrt(1 - zeta**2)), rel=1e-10)
    # a flat maximum: its place is resolved to about sqrt(eps) zeta = 3e-10 relative, and
    # the search stops within 1e-9 f of it
    assert peak.frequency_hz == pytest.approx(F_N * math.sqrt(1 - 2 * zeta**2), rel=1e-7)
    # the receptance of the node: the same curve over k
    node = h.node_peaks[0]
    assert node.name == "j" and node.value == pytest.approx(peak.value / K, rel=1e-10)


def test_one_inertia_loss_factor_damped_frequency_on_the_grid():
    # lambda^2 J + k (1 + i eta) = 0: lambda = i Omega_n sqrt(1 + i eta), the damped natural
    # frequency f_n Re(sqrt(1 + i eta)); at it |x| = 1 / |k (1 + i eta) - omega^2 J|
    eta = 0.05
    h = torvib.frf(one_inertia(damping="", extra=f", loss_factor: {eta}"), "j",
                   (1.0, 400.0, 5))
    f_d = F_N * np.sqrt(1 + 1j * eta).real
    i = int(np.argmin(np.abs(h.frequencies_hz - f_d)))
    assert h.frequencies_hz[i] == pytest.approx(f_d, rel=1e-12)
    w = 2 * np.pi * f_d
    assert abs(h.receptance[0, i]) == pytest.approx(1 / abs(K * (1 + 1j * eta) - w * w * J),
                                                    rel=1e-9)
    # the receptance peaks at r = 1 exactly: 1 / (k eta)
    assert h.node_peaks[0].value == pytest.approx(1 / (K * eta), rel=1e-10)


def test_mill_readme_sweep_finds_the_first_peak():
    # README: torvib response examples/mill-side-drive.yaml --frf motor --frequencies
    # 1:500:1000. The grid (0.5 Hz apart) showed 41.1 for the intermediate shaft's torque per
    # unit torque; its peak near 7.15 Hz is 50.0. Reference: NumPy's dense solve on 3,001
    # frequencies 7.0..7.3 Hz (1e-4 Hz apart: the sampled maximum lies below the peak by
    # about (1e-4 / half-width 0.22 Hz)^2 = 2e-7).
    model = torvib.load(MILL)
    system = torvib.assemble(model)
    h = torvib.frf(system, "motor", (1.0, 500.0, 1000))
    fine = np.linspace(7.0, 7.3, 3001)
    x = _receptance(system, "motor", fine)
    # intermediate.sections.2: 5 elements of D = 240 mm, 100 mm long, nodes 7..12
    k_e = 80.8e9 * math.pi * 0.24**4 / 32 / 0.1
    rows = [system.dof_labels.index(f"intermediate.{i}") for i in range(7, 13)]
    torque = (k_e * np.abs(np.diff(x[rows], axis=0))).max(axis=0)
    sampled = torque.max()
    assert sampled == pytest.approx(50.0, abs=0.05)
    curve = h.torque_per_unit_torque[h.element_names.index("intermediate.sections.2")]
    assert curve.max() >= sampled * (1 - 1e-3)  # the grid alone gave 41.1 (18 % short)
    peak = h.element_peaks[h.element_names.index("intermediate.sections.2")]
    assert sampled * (1 - 1e-9) <= peak.value <= sampled * (1 + 1e-6)
    assert peak.frequency_hz == pytest.approx(fine[torque.argmax()], abs=2e-4)
    # the damped natural frequencies of the range are on the grid (the dense quadratic
    # eigenproblem: its roots to about eps ||A|| / |lambda| = 1e-9 relative, A scaled by the
    # lowest omega, ||A|| about (f_max / f_1)^2 = 6e6)
    damped = _damped_frequencies(system)
    in_range = damped[(damped >= 1.0) & (damped <= 500.0)]
    assert h.natural_frequencies_hz == pytest.approx(in_range, rel=1e-8)
    assert set(h.natural_frequencies_hz) <= set(h.frequencies_hz)
    # the curve itself, at the frequency added: the dense solve there
    i = int(np.argmin(np.abs(h.frequencies_hz - in_range[0])))
    at = (k_e * np.abs(np.diff(_receptance(system, "motor", h.frequencies_hz[i])[rows],
                               axis=0))).max()
    assert curve[i] == pytest.approx(at, rel=1e-8)


def test_frequencies_given_one_by_one_are_kept_unless_refined():
    # an array is evaluated as given; refine=True adds the damped natural frequency between
    # its ends and finds the peak, as a sweep does (the closed form of the first test)
    zeta = 0.02
    given = [0.5 * F_N, 1.5 * F_N]
    h = torvib.frf(one_inertia(), "j", given)
    assert list(h.frequencies_hz) == given and not h.refined and not h.natural_modes
    assert h.element_peaks[0].value == pytest.approx(h.torque_per_unit_torque[0].max())
    r = torvib.frf(one_inertia(), "j", given, refine=True)
    assert r.refined and r.natural_modes == (1,) and len(r.frequencies_hz) == 3
    assert r.element_peaks[0].value == pytest.approx(1 / (2 * zeta * math.sqrt(1 - zeta**2)),
                                                     rel=1e-10)


# -- an undamped resonance -----------------------------------------------------------------


def test_undamped_sweep_over_a_mode_is_refused():
    # without damping the receptance is infinite at f_n: a sweep over it showed a finite peak
    # that only the grid decided
    model = one_inertia(damping="")
    with pytest.raises(ModelError, match=r"no damping.*infinite at mode 1 \(100\.7 Hz\)") as e:
        torvib.frf(model, "j", (1.0, 200.0, 1000))
    assert e.value.path == "damping" and "Add damping" in e.value.message
    # below the mode the undamped receptance is finite and exact: 1 / (k - omega^2 J)
    h = torvib.frf(model, "j", (1.0, 90.0, 30))
    w = 2 * np.pi * h.frequencies_hz
    assert h.undamped and not h.natural_modes
    assert h.receptance[0] == pytest.approx(1 / (K - w * w * J), rel=1e-10)
    assert h.node_peaks[0].frequency_hz == pytest.approx(90.0, rel=1e-9)  # the range's end


def test_a_mode_no_damping_reaches_is_refused_where_the_load_excites_it():
    # a damper at the middle disk leaves the antisymmetric mode (a = -c, b = 0, omega^2 =
    # k / J; mode 2 after the rigid-body mode) undamped: loaded at a it is infinite there;
    # loaded at b (its node) it is not excited, and the receptance is finite: the dense
    # solve's, to the bound its residual gives (relative error <= cond(Z) residual)
    model = three_disks()
    with pytest.raises(ModelError, match=r"no damping acts on this mode.*mode 2 \(100\.7 Hz\)"):
        torvib.frf(model, "a", (1.0, 300.0, 200))
    h = torvib.frf(model, "b", (1.0, 300.0, 200))
    assert np.abs(h.frequencies_hz - F_N).min() > 1e-3 * F_N  # not on the grid: not added
    assert np.all(np.isfinite(h.receptance))
    system = torvib.assemble(model)
    kh, c, m = _dense(system)
    reference = _receptance(system, "b", h.frequencies_hz)
    for col, w in enumerate(2 * np.pi * h.frequencies_hz):
        err = np.linalg.norm(h.receptance[:, col] - reference[:, col])
        cond = np.linalg.cond(kh + 1j * w * c - w * w * m)
        assert err <= cond * (h.residual_max + 1e-15) * np.linalg.norm(reference[:, col])
    # the symmetric mode (omega^2 = 3 k / J, mode 3) is damped by the damper: added
    assert h.natural_modes == (3,)


def test_a_frequency_on_a_mode_no_damping_reaches_is_refused():
    # given one by one: the frequency on the undamped antisymmetric mode makes Z singular
    with pytest.raises(ModelError, match="exact resonance without damping"):
        torvib.frf(three_disks(), "a", [10.0, F_N])


# -- bad frequencies -----------------------------------------------------------------------


@pytest.mark.parametrize(("frequencies", "said"), [
    ([0.0, 10.0], "0 Hz is at or below 0 Hz"), ([-3.0, 10.0], "-3 Hz is at or below 0 Hz"),
    ([10.0, np.inf], "inf Hz is not a finite number"), ([np.nan], "nan Hz is not a finite"),
    ((0.0, 10.0, 5), "0 Hz is at or below 0 Hz"), ((1.0, np.inf, 5), "inf Hz is not a finite"),
    ((10.0, 1.0, 5), "need low < high"), ((1.0, 10.0, 1), "n must be 2 to 100,000"),
    ((1.0, 10.0, 2.5), "n must be a whole number"), ([], "give 1 to 100,000 frequencies"),
])
def test_bad_frequencies_are_refused_not_dropped(frequencies, said):
    # frequencies at or below 0 Hz were left out silently, and inf gave NaN
    with pytest.raises(ArgumentError, match="frequencies_hz") as e:
        torvib.frf(one_inertia(), "j", frequencies)
    assert said in str(e.value)


@pytest.mark.parametrize(("value", "said"), [
    ("0:10:5", "LOW 0 is at or below 0 Hz"), ("-5:10:5", "LOW -5 is at or below 0 Hz"),
    ("1:inf:10", "HIGH inf is not a finite number"),
    ("nan:10:5", "LOW nan is not a finite number"),
    ("1Hz:1e999Hz:5", "--frequencies 1e999Hz:"), ("10:1:5", "need LOW < HIGH"),
    ("1:10:1", "N must be 2 or more"), ("1:10:x", "N 'x' is not a whole number"),
    ("1:10", "expected LOW:HIGH:N"), ("1 mm:10:5", "--frequencies 1 mm:"),
])
def test_bad_frequencies_option_names_option_and_value(value, said, capsys):
    assert main(["response", str(MILL), "--frf", "motor", f"--frequencies={value}"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("torvib: error:") and "Traceback" not in err
    assert said in err and "--frequencies" in err


# -- units on the command line -------------------------------------------------------------


def _json(argv, tmp_path, name):
    target = tmp_path / name
    assert main([*argv, "--json", str(target)]) == 0
    return json.loads(target.read_text())


def test_frequencies_with_units(tmp_path):
    # plain numbers are Hz; 1Hz, 0.5kHz and 60rpm (one turn a second: 1 Hz) name the same
    plain = _json(["response", str(MILL), "--frf", "motor", "--frequencies", "1:500:20"],
                  tmp_path, "a.json")
    units = _json(["response", str(MILL), "--frf", "motor", "--frequencies",
                   "60rpm:0.5kHz:20"], tmp_path, "b.json")
    grid = np.linspace(1.0, 500.0, 20)
    assert set(grid) <= set(plain["frequencies_hz"])
    assert units["frequencies_hz"] == pytest.approx(plain["frequencies_hz"], rel=1e-15)


SHAFT_LINE = """
name: line
damping: {modal: 2 %}
disks: {m: {inertia: 30 kg*m^2}, l: {inertia: 80 kg*m^2}}
springs: {c: {between: [m, l], stiffness: 3e5 N*m/rad}, g: {between: [l, ground],
          stiffness: 1e6 N*m/rad}}
operation: {driver: m, speed: {min: 100 rpm, max: 1500 rpm}}
loads:
  ripple: {at: m, order: 6, torque: 400 N*m}
"""


def test_speeds_with_units(tmp_path):
    # plain numbers are rpm; 100rpm:900rpm and 10.471975511965978rad/s (= 100 rpm) alike
    path = tmp_path / "line.yaml"
    path.write_text(SHAFT_LINE)
    plain = _json(["response", str(path), "--speeds", "100:900:5"], tmp_path, "a.json")
    rpm = _json(["response", str(path), "--speeds", "100rpm:900rpm:5"], tmp_path, "b.json")
    rad = _json(["response", str(path), "--speeds", f"{100 * math.pi / 30!r}rad/s:900:5"],
                tmp_path, "c.json")
    assert plain["speeds_rpm"] == pytest.approx(list(np.linspace(100, 900, 5)), rel=1e-15)
    assert rpm["speeds_rpm"] == plain["speeds_rpm"]
    assert rad["speeds_rpm"] == pytest.approx(plain["speeds_rpm"], rel=1e-14)


@pytest.mark.parametrize(("value", "said"), [
    ("5Hz:10Hz:5", "ambiguous"), ("-100:900:5", "LOW -100 is below 0 rpm"),
    ("100:inf:5", "--speeds 100:inf:5: HIGH inf is not a finite number"),
])
def test_bad_speeds_option(value, said, capsys, tmp_path):
    path = tmp_path / "line.yaml"
    path.write_text(SHAFT_LINE)
    assert main(["response", str(path), f"--speeds={value}"]) == 2
    err = capsys.readouterr().err
    assert "--speeds" in err and said in err and "Traceback" not in err


# -- named default outputs -----------------------------------------------------------------


def test_default_outputs_are_named_driver_disks_meshes():
    # the plot showed the six largest receptances: neighbouring nodes of one shaft, not the
    # motor's. Now: the driver, each disk (named by the model, at its first node), each mesh
    # and spring
    from torvib.plot import frf_plot

    model = torvib.load(MILL)
    h = torvib.frf(model, "motor", (1.0, 60.0, 40))
    fig = frf_plot(h)
    left, right = fig.axes
    shown = [line.get_label() for line in left.get_lines()
             if not line.get_label().startswith("_")]
    first = {name: disk.at[0] if disk.at else name for name, disk in model.disks.items()}
    labels = {name: torvib.assemble(model).dof_labels[torvib.assemble(model).nodes.resolve(
        ref, path="")] for name, ref in first.items()}
    assert shown[:len(model.disks)] == [n if labels[n] == n else f"{n} ({labels[n]})"
                                        for n in model.disks]  # the driver, motor, first
    elements = [line.get_label() for line in right.get_lines()
                if not line.get_label().startswith("_")]
    assert elements[:9] == [*model.springs, *model.gear_meshes]
    # then each shaft by its section with the largest peak
    shafts = elements[9:len(elements) - 2]  # the legend's two markers last
    assert [ElementRef.parse(n).name for n in shafts] == list(model.shafts)
    largest = h.element_names[int(np.argmax(h.torque_per_unit_torque.max(axis=1)))]
    assert largest in shafts
    import matplotlib.pyplot as plt

    plt.close(fig)
    assert h.named_nodes == labels and list(h.named_nodes) == list(model.disks)
    assert h.named_nodes["coupling_gear_half"] == "input.0"  # a disk at two nodes: the first
    assert [p.name for p in h.node_peaks] == list(model.disks)
    assert np.array_equal(h.node("motor"), h.receptance[h.labels.index("motor")])


def test_loaded_node_not_a_disk_is_shown_too():
    h = torvib.frf(torvib.load(MILL), "input.8", (1.0, 60.0, 10))
    assert list(h.named_nodes)[-1] == "input.8" and h.named_nodes["input.8"] == "input.8"


def test_table_and_json_name_the_peaks(tmp_path, capsys):
    data = _json(["response", str(MILL), "--frf", "motor", "--frequencies", "1:60:30"],
                 tmp_path, "f.json")
    text = capsys.readouterr().out
    assert "natural frequencies added (mode): 7.154 Hz (1), 54.96 Hz (2)" in text
    assert "(30 frequencies and 2 natural)" in text and "peaks: refined" in text
    assert data["refined"] and not data["undamped"]
    assert [m["mode"] for m in data["natural_frequencies"]] == [1, 2]
    motor = data["named_nodes"][0]
    assert motor["name"] == "motor" and motor["label"] == "motor"
    assert motor["frequency_at_peak_hz"] == pytest.approx(7.15, abs=0.01)
    e = next(e for e in data["elements"] if e["name"] == "intermediate.sections.2")
    assert e["peak_torque_per_unit_torque"] == pytest.approx(50.0, abs=0.05)
    assert e["peak_torque_per_unit_torque"] >= max(e["torque_per_unit_torque"])


# -- what the sweep cannot see -------------------------------------------------------------


def test_modes_not_computed_are_warned_about():
    # two of three flexible modes computed: the third, in the sweep, is not on the grid
    model = torvib.loads("""
name: chain
damping: {modal: 2 %}
disks: {a: {inertia: 2}, b: {inertia: 2}, c: {inertia: 2}}
springs: {g: {between: [a, ground], stiffness: 8e5}, ab: {between: [a, b], stiffness: 8e5},
          bc: {between: [b, c], stiffness: 8e5}}
""")
    top = math.sqrt(scipy.linalg.eigh(torvib.assemble(model).dense()[0],
                                      torvib.assemble(model).dense()[1],
                                      eigvals_only=True)[-1]) / (2 * math.pi)
    with pytest.warns(ModelWarning, match="only the lowest 2 modes are computed"):
        torvib.frf(model, "a", (1.0, 1.2 * top, 50), n_modes=2)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        torvib.frf(model, "a", (1.0, 1.2 * top, 50))  # all modes: no warning
