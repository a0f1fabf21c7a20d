"""Forced response against closed forms (dynamics.md 2), invariants and cross-checks."""

import math
import warnings
from pathlib import Path

import numpy as np
import pytest

import torvib
from torvib import ModelError, ModelWarning
from torvib.analysis import modal_damping
from torvib.fe import damping_matrices
from torvib.forced._combine import multiples, waveform_peak
from torvib.forced._engine import Engine

J, K = 2.0, 8.0e5                 # one inertia on a spring to the frame
F_N = math.sqrt(K / J) / (2 * math.pi)


def single(damping: str = "damping: {modal: 2 %}", spring_extra: str = "", load: str = "",
           speed: str = "speed: 1000 rpm"):
    return torvib.loads(f"""
name: single
{damping}
disks:
  j: {{inertia: {J} kg*m^2}}
springs:
  k: {{between: [j, ground], stiffness: {K} N*m/rad{spring_extra}}}
operation: {{driver: j, {speed}}}
loads:
{load or f"  t: {{at: j, torque: 100 N*m, frequency: {F_N!r} Hz}}"}
""")


def test_single_inertia_modal_damping_at_resonance():
    # |T_k / T_0| = 1 / (2 zeta) at r = 1 (modal damping is not attributed to the spring)
    r = torvib.response(single())
    assert r.element("k").max_torque_amplitude == pytest.approx(100 / (2 * 0.02), rel=1e-9)


def test_single_inertia_sweep_peak_refined_on_a_coarse_grid():
    # order 1 of the inertia's own speed, 5 speeds only: the peak 1/(2 zeta sqrt(1 - zeta^2))
    # at r = sqrt(1 - 2 zeta^2) is found by the refinement at the crossing
    zeta = 0.02
    n_res = 60 * F_N
    model = single(load="  t: {at: j, torque: 100 N*m, order: 1}",
                   speed=f"speed: {{min: {0.5 * n_res}, max: {1.5 * n_res}}}")
    r = torvib.response(model, speeds_rpm=(0.5 * n_res, 1.5 * n_res, 5))
    e = r.element("k")
    assert e.max_torque_amplitude == pytest.approx(100 / (2 * zeta * math.sqrt(1 - zeta**2)),
                                                   rel=1e-6)
    assert e.speed_at_max_rpm == pytest.approx(n_res * math.sqrt(1 - 2 * zeta**2), rel=1e-4)
    assert len(e.torque_amplitude) == 5 and r.refined


def test_single_inertia_loss_factor():
    # hysteretic: Z = k (1 + i eta) - omega^2 J; at r = 1, k |x| / T0 = 1/eta, and the
    # spring's own torque |k (1 + i eta) x| = sqrt(1 + eta^2) / eta T0
    eta = 0.05
    model = single(damping="", spring_extra=f", loss_factor: {eta}")
    r = torvib.response(model)
    assert r.element("k").max_torque_amplitude == pytest.approx(
        100 * math.sqrt(1 + eta**2) / eta, rel=1e-9)
    h = torvib.frf(model, "j", [F_N])
    assert K * abs(h.receptance[0, 0]) == pytest.approx(1 / eta, rel=1e-9)


def two_inertias(form: str):
    return torvib.loads(f"""
name: two
disks:
  a: {{inertia: 3 kg*m^2}}
  b: {{inertia: 5 kg*m^2}}
springs:
  k: {{between: [a, b], stiffness: 2e5 N*m/rad{", damping: 40 N*m*s/rad" if form == "spring"
                                              else ""}}}
{"dampers: {c: {between: [a, b], coefficient: 40 N*m*s/rad}}" if form == "damper" else ""}
operation: {{driver: a, speed: 100 rpm}}
loads:
  t: {{at: a, torque: 10 N*m, frequency: 30 Hz}}
""")


@pytest.mark.parametrize("form", ["spring", "damper"])
def test_two_inertias_with_a_shaft_damper(form):
    # mu D'' + c D' + k D = T J2/(J1+J2), mu = J1 J2/(J1+J2): D = relative twist
    j1, j2, k, c, t = 3.0, 5.0, 2e5, 40.0, 10.0
    w = 2 * math.pi * 30
    mu = j1 * j2 / (j1 + j2)
    d = t * j2 / (j1 + j2) / (k - w**2 * mu + 1j * w * c)
    r = torvib.response(two_inertias(form))
    if form == "spring":   # the spring carries k D + i omega c D
        assert r.element("k").max_torque_amplitude == pytest.approx(abs((k + 1j * w * c) * d),
                                                                    rel=1e-9)
    else:
        assert r.element("k").max_torque_amplitude == pytest.approx(abs(k * d), rel=1e-9)
        assert r.element("c").max_torque_amplitude == pytest.approx(abs(1j * w * c * d),
                                                                    rel=1e-9)
        assert r.element("c").kind == "damper"
    assert not r.undamped


GEARED = """
name: geared pair
damping: {modal: 3 %}
disks:
  motor: {inertia: 20 kg*m^2}
  pinion: {inertia: 0.5 kg*m^2}
  wheel: {inertia: 8 kg*m^2}
  load: {inertia: 300 kg*m^2}
springs:
  input: {between: [motor, pinion], stiffness: 2e6 N*m/rad}
  output: {between: [wheel, load], stiffness: 3e7 N*m/rad}
gear_meshes:
  g:
    pinion: {at: pinion, teeth: 20, radius: 100 mm}
    wheel: {at: wheel, teeth: 80, radius: 400 mm}
    mesh_stiffness: 2 GN/m
    pressure_angle: 20 deg
    helix_angle: 10 deg
operation: {driver: motor, speed: 900 rpm}
loads:
  te: {mesh: g, transmission_error: [5 um]}
"""


def test_geared_pair_against_reflected_equivalent_with_te():
    # Reflected to the pinion side (i = 4): wheel-side J / i^2, k / i^2, the mesh a spring
    # k_m = k_G g^2 r_p^2 between the pinion and the reflected wheel psi = r_w phi_w / r_p
    # (external mesh, s = +1: the wheel turns the other way). The TE e acts as the torque
    # pair +-k_G g r_p e on them.
    geared = torvib.loads(GEARED)
    g = math.cos(math.radians(20)) * math.cos(math.radians(10))
    k_m = 2e9 * g**2 * 0.1**2
    t_e = 2e9 * g * 0.1 * 5e-6
    f_mesh = 20 * 900 / 60
    # with psi = -phi_w r_w / r_p the mesh twist is phi_p - psi; the TE load is
    # +t_e on the pinion and -t_e on psi (phase 180 deg)
    reflected = torvib.loads(f"""
name: reflected
damping: {{modal: 3 %}}
disks:
  motor: {{inertia: 20 kg*m^2}}
  pinion: {{inertia: 0.5 kg*m^2}}
  wheel: {{inertia: {8 / 16} kg*m^2}}
  load: {{inertia: {300 / 16} kg*m^2}}
springs:
  input: {{between: [motor, pinion], stiffness: 2e6 N*m/rad}}
  mesh: {{between: [wheel, pinion], stiffness: {k_m!r} N*m/rad}}
  output: {{between: [wheel, load], stiffness: {3e7 / 16!r} N*m/rad}}
operation: {{driver: motor, speed: 900 rpm}}
loads:
  plus: {{at: pinion, torque: {t_e!r} N*m, frequency: {f_mesh} Hz}}
  minus: {{at: wheel, torque: {t_e!r} N*m, frequency: {f_mesh} Hz, phase: 180 deg}}
""")
    a, b = torvib.response(geared), torvib.response(reflected)
    assert a.element("input").max_torque_amplitude == pytest.approx(
        b.element("input").max_torque_amplitude, rel=1e-9)
    # wheel-side torques are i times the reflected ones
    assert a.element("output").max_torque_amplitude == pytest.approx(
        4 * b.element("output").max_torque_amplitude, rel=1e-9)
    # the mesh force is the pinion torque over g r_p
    assert a.element("g").max_force_amplitude == pytest.approx(
        a.element("g").max_torque_amplitude / (g * 0.1), rel=1e-12)


def _damped_model():
    return torvib.loads("""
name: damped chain
damping: {modal: {default: 2 %, modes: {3: 4 %}}, rayleigh: {mass: 0.3 1/s, stiffness: 1e-5 s}}
materials:
  steel: {shear_modulus: 80 GPa, density: 7850 kg/m^3, loss_factor: 0.003}
shafts:
  s:
    material: steel
    sections: [{length: 1.5 m, outer_diameter: 120 mm, elements: 5}]
disks:
  m: {inertia: 30 kg*m^2, damping: 50 N*m*s/rad}
  l: {inertia: 80 kg*m^2, at: s.5}
springs:
  c: {between: [m, s.0], stiffness: 3e5 N*m/rad, relative_damping: 0.5}
dampers:
  d: {between: [s.2, ground], coefficient: 200 N*m*s/rad}
operation: {driver: m, speed: {min: 100 rpm, max: 1500 rpm}}
loads:
  ripple: {at: m, order: 6, torque: {speeds: [0 rpm, 1500 rpm], values: [0 N*m, 400 N*m]}}
  load: {at: s.5, order: 2, torque: {value: 1 kN*m, at_speed: 1500 rpm, exponent: 2}}
""")


def test_state_space_with_an_undamped_rigid_mode():
    # a free train with dampers between nodes only: its rigid-body mode is undamped (a Jordan
    # block of the state space), split off exactly; against the dense direct solve
    text = """
name: free
disks: {a: {inertia: 3}, b: {inertia: 5}, c: {inertia: 2}}
springs: {k1: {between: [a, b], stiffness: 2e5}, k2: {between: [b, c], stiffness: 1e5}}
dampers: {d: {between: [a, c], coefficient: 30}}
"""
    model = torvib.loads(text)
    f = np.array([0.3, 7.0, 31.0, 80.0])
    a = torvib.frf(model, "b", f, method="state space")
    b = torvib.frf(model, "b", f, method="dense")
    assert a.receptance == pytest.approx(b.receptance, rel=1e-8)
    assert a.torque_per_unit_torque == pytest.approx(b.torque_per_unit_torque, rel=1e-8)


def _dense_matrices(system):
    """K, M, C (with the modal damping), H of a model, dense, for the independent checks."""
    k, m = system.dense()
    c, h = damping_matrices(system).dense()
    if system.model.damping.has_modal:
        c = c + modal_damping(torvib.modal(system)).matrix()
    return k, m, c, h


def test_power_in_equals_power_dissipated():
    # (1/2) Re(conj(F)^T i omega x) = (1/2) omega^2 x^H C x + (1/2) omega x^H H x for the
    # exact x. For a computed x with residual rho = Z x - F (K, M, C, H real symmetric, so
    # x^H A x is real): Im(x^H Z x) = x^H H x + omega x^H C x = Im(x^H F) + Im(x^H rho), so
    # p_out - p_in = (omega / 2) Im(x^H rho), at most (omega / 2) ||x|| ||rho|| with
    # ||rho|| <= r ||F|| and r the reported residual_max (a bound on the relative error of
    # the power of the order cond(Z) r, sharper); plus the round-off of evaluating p_out here.
    model = _damped_model()
    system = torvib.assemble(model)
    k, m, c, h = _dense_matrices(system)
    f = np.array([3.0, 17.0, 55.0, 140.0])
    result = torvib.frf(system, "s.3", f)
    r = result.residual_max
    assert 0 <= r <= 1e-10  # the solver's check: above, the frequency is solved again
    i = system.nodes.resolve("s.3", path="")
    eps = np.finfo(float).eps
    for col, freq in enumerate(f):
        w = 2 * math.pi * freq
        x = result.receptance[:, col]
        p_in = 0.5 * (1j * w * x[i]).real
        p_out = 0.5 * w**2 * (x.conj() @ c @ x).real + 0.5 * w * (x.conj() @ h @ x).real
        bound = 0.5 * w * np.linalg.norm(x) * r * 1.0  # ||F|| = 1: a unit torque
        ax = np.abs(x)
        rounding = 4 * len(x) * eps * (0.5 * w**2 * ax @ np.abs(c) @ ax
                                       + 0.5 * w * ax @ np.abs(h) @ ax + abs(p_in))
        assert abs(p_in - p_out) <= bound + rounding
        assert p_in > 0


def test_receptance_reciprocity():
    model = _damped_model()
    f = [5.0, 40.0, 260.0]
    a, b = torvib.frf(model, "m", f), torvib.frf(model, "s.4", f)
    ia = a.labels.index("s.4")
    ib = b.labels.index("m")
    assert a.receptance[ia] == pytest.approx(b.receptance[ib], rel=1e-9)


@pytest.mark.parametrize("method", ["modal", "sparse", "state space"])
def test_other_solvers_against_dense(method):
    # modal superposition on the full (coupled) basis, the sparse LU with modal damping
    # through the Woodbury identity and the state-space expansion equal the dense direct solve
    model = _damped_model()
    a = torvib.response(model, speeds_rpm=np.linspace(100, 1500, 15), method="dense")
    b = torvib.response(model, speeds_rpm=np.linspace(100, 1500, 15), method=method)
    for x, y in zip(a.elements, b.elements, strict=True):
        assert y.torque_amplitude == pytest.approx(x.torque_amplitude, rel=1e-7)
        assert y.max_torque_amplitude == pytest.approx(x.max_torque_amplitude, rel=1e-6)


def test_refined_maximum_against_dense_sampling():
    # the maxima of a 4-speed sweep, refined, against a 20,001-speed sampling
    model = _damped_model()
    coarse = torvib.response(model, speeds_rpm=(100, 1500, 4))
    engine = Engine(torvib.assemble(model))
    dense = np.linspace(100, 1500, 20001)
    amplitude, _ = engine.combine(engine.torques(dense))
    sampled = engine.per_element(amplitude).max(axis=1)
    got = np.array([e.max_torque_amplitude for e in coarse.elements])
    assert np.all(got >= sampled * (1 - 1e-6))
    assert got == pytest.approx(sampled, rel=1e-3)


def test_waveform_peak():
    # one frequency: the peak is the amplitude; two: against a fine sampling of
    # cos(theta) + 0.6 cos(3 theta + 1)
    assert waveform_peak(np.array([[2.0 * np.exp(0.3j)]]), np.array([1]))[0] == pytest.approx(
        2.0)
    theta = np.linspace(0, 2 * np.pi, 1_000_001)
    exact = np.abs(np.cos(theta) + 0.6 * np.cos(3 * theta + 1)).max()
    got = waveform_peak(np.array([[1.0, 0.6 * np.exp(1j)]]), np.array([1, 3]))[0]
    assert got == pytest.approx(exact, rel=1e-9)
    # random waveforms of up to 6 harmonics up to 60: exact against 2,000,001 samples
    rng = np.random.default_rng(2)
    theta = np.linspace(0, 2 * np.pi, 2_000_001)
    for _ in range(20):
        q = np.sort(rng.choice(np.arange(1, 60), rng.integers(2, 7), replace=False))
        a = (rng.normal(size=len(q)) + 1j * rng.normal(size=len(q))) * rng.uniform(0.05, 1,
                                                                                   len(q))
        sampled = np.abs((a[:, None] * np.exp(1j * np.outer(q, theta))).real.sum(0)).max()
        # the sampled maximum lies a little below the true peak (spacing 3e-6 rad)
        got = waveform_peak(a[None], q)[0]
        assert sampled * (1 - 1e-12) <= got <= sampled * (1 + 1e-7)
    assert list(multiples([(0, 0.5), (0, 1.5), (0, 2.0)])) == [1, 3, 4]
    assert multiples([(0, 1.0), (100.0, 0)]) is None
    assert multiples([(0, 1.0), (0, math.sqrt(2))]) is None


def test_torque_peak_of_mesh_harmonics():
    # the harmonics of one mesh are multiples of the mesh frequency: torque_peak is given,
    # at most the amplitude sum, at least its largest harmonic
    r = torvib.response(torvib.loads(GEARED.replace("[5 um]", "[5 um, 2 um, 1 um]")))
    e = r.element("input")
    assert e.torque_peak is not None
    assert e.max_torque_peak <= e.max_torque_amplitude * (1 + 1e-12)
    assert e.max_torque_peak >= max(c.torque_amplitude for c in e.contributions)


def test_undamped_exact_resonance_is_an_error():
    with pytest.raises(ModelError, match="exact resonance") as info:
        torvib.response(single(damping=""))
    assert info.value.path == "loads.t"
    with pytest.raises(ModelError, match="exact resonance"):
        torvib.frf(single(damping=""), "j", [F_N])


def test_undamped_off_resonance_says_so():
    model = single(damping="", load="  t: {at: j, torque: 100 N*m, frequency: 50 Hz}")
    r = torvib.response(model)
    r_ = 50 / F_N
    assert r.undamped and "undamped" in r.damping
    assert r.element("k").max_torque_amplitude == pytest.approx(100 / abs(1 - r_**2), rel=1e-9)
    sweep = single(damping="", load="  t: {at: j, torque: 100 N*m, order: 1}",
                   speed="speed: {min: 100 rpm, max: 8000 rpm}")
    with pytest.warns(ModelWarning, match="unbounded"):
        torvib.response(sweep, speeds_rpm=(100, 8000, 6))


def test_no_loads_is_an_error():
    model = torvib.loads("name: x\ndisks: {a: {inertia: 10}}\nsprings: {k: {between: [a, "
                         "ground], stiffness: 1e6}}\n")
    with pytest.raises(ModelError, match="no loads"):
        torvib.response(model)


def test_an_error_of_the_run_names_the_models_file(tmp_path):
    # found by the analysis, not on loading: still located in the file it came from
    path = tmp_path / "unloaded.yaml"
    path.write_text("name: x\ndisks: {a: {inertia: 10}}\nsprings: {k: {between: [a, "
                    "ground], stiffness: 1e6}}\n")
    with pytest.raises(ModelError, match="no loads") as info:
        torvib.response(torvib.load(path))
    assert info.value.source == str(path)


def test_damped_modes_of_modal_damping():
    # modal damping alone: lambda = -zeta omega + i omega sqrt(1 - zeta^2) exactly
    model = _damped_model()
    import dataclasses

    only_modal = dataclasses.replace(model, damping=dataclasses.replace(
        model.damping, rayleigh_mass=0.0, rayleigh_stiffness=0.0), dampers={},
        disks={k: dataclasses.replace(v, damping=0.0) for k, v in model.disks.items()},
        springs={k: dataclasses.replace(v, relative_damping=None) for k, v in
                 model.springs.items()},
        materials={k: dataclasses.replace(v, loss_factor=0.0) for k, v in
                   model.materials.items()})
    modes = torvib.modal(torvib.assemble(only_modal))
    d = torvib.damped_modes(modes)
    zeta = np.array([only_modal.damping.modal_ratio(i + 1) for i in range(len(modes.omega))])
    flex = ~modes.rigid
    assert d.damping_ratio[flex] == pytest.approx(zeta[flex], rel=1e-8)
    assert d.damped_frequency_hz[flex] == pytest.approx(
        modes.frequencies_hz[flex] * np.sqrt(1 - zeta[flex] ** 2), rel=1e-8)
    assert np.all(d.pairing[flex] > 0.999)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert np.isnan(d.damping_ratio[modes.rigid]).all()


def test_full_rank_modal_damping_goes_to_the_state_space_above_200_dof():
    # The propeller drive with its long shaft in 244 elements (258 DOF) and its modal ratio
    # on every mode: LU per frequency would cost O(n^3) each (Woodbury of full rank), the
    # expansion O(n^3) once, so the automatic choice takes the state space (computed in the
    # undamped modes' coordinates); the direct dense solve is the independent check.
    text = (Path(__file__).parent.parent / "examples" / "propeller-drive.yaml").read_text()
    assert text.count("elements: 44}") == 1
    model = torvib.loads(text.replace("elements: 44}", "elements: 244}"), source="long.yaml")
    speeds = (150.0, 600.0, 21)
    auto = torvib.response(model, speeds_rpm=speeds)
    dense = torvib.response(model, speeds_rpm=speeds, method="dense")
    assert "state space" in auto.solver and "dense" in dense.solver
    assert len(auto.elements) == len(dense.elements)
    for a, d in zip(auto.elements, dense.elements, strict=True):
        assert a.max_torque_amplitude == pytest.approx(d.max_torque_amplitude, rel=1e-9)


def test_an_ill_conditioned_state_space_falls_back_to_lu(monkeypatch):
    # Past CONDITION_LIMIT the expansion is replaced by LU on the same (modal) matrices; with
    # the limit at zero every basis is "ill-conditioned": the result must still be the dense
    # direct solve's, and the solver line must say so
    import torvib.forced._expansion as solve

    model = torvib.load(Path(__file__).parent.parent / "examples" / "propeller-drive.yaml")
    speeds = (150.0, 600.0, 11)
    dense = torvib.response(model, speeds_rpm=speeds, method="dense")
    monkeypatch.setattr(solve, "CONDITION_LIMIT", 0.0)
    fallback = torvib.response(model, speeds_rpm=speeds, method="state space")
    assert "ill-conditioned" in fallback.solver
    for a, d in zip(fallback.elements, dense.elements, strict=True):
        assert a.max_torque_amplitude == pytest.approx(d.max_torque_amplitude, rel=1e-9)
