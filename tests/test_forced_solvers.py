"""The forced response's solvers: every solution checked by its residual, a wrong fast solver
caught and replaced by LU (and reported), the state space solved once per response.

The references are independent: dense K, M, C, H from the element triplets and NumPy's own
solve of Z(omega) x = F, written here.
"""

import math
import re

import numpy as np
import pytest

import torvib
from torvib.analysis import modal_damping
from torvib.fe import damping_matrices
from torvib.forced import _expansion

from .test_response import _damped_model

F = np.array([3.0, 17.0, 55.0, 140.0])
NODE = "s.3"


def _z(system, w, n_modes=None):
    """Z(omega), the modal damping on the ``n_modes`` lowest modes (default all) as the
    response takes it: the modes not computed are undamped."""
    k, m = system.dense()
    c, h = damping_matrices(system).dense()
    if system.model.damping.has_modal:
        c = c + modal_damping(torvib.modal(system, n_modes=n_modes)).matrix()
    return k + 1j * h + 1j * w * c - w * w * m


def _independent(system, node, f):
    """(receptances ``n_dof x len(f)``, condition numbers of Z) by NumPy's dense solve."""
    i = system.nodes.resolve(node, path="")
    x, cond = [], []
    for w in 2 * np.pi * np.asarray(f):
        z = _z(system, w)
        x.append(np.linalg.solve(z, np.eye(len(z))[i]))
        cond.append(np.linalg.cond(z))
    return np.array(x).T, np.array(cond)


def _residuals(system, node, f, x, n_modes=None):
    """||Z x - e_node|| / ||e_node|| of every column, evaluated here."""
    i = system.nodes.resolve(node, path="")
    out = []
    for col, w in enumerate(2 * np.pi * np.asarray(f)):
        z = _z(system, w, n_modes)
        out.append(np.linalg.norm(z @ x[:, col] - np.eye(len(z))[i]))
    return np.array(out)


@pytest.mark.parametrize("method", ["state space", "dense", "sparse", "modal"])
def test_every_solution_meets_the_residual_check(method):
    # the residual evaluated here of what each solver returns is at most the limit, and the
    # reported one is of the same size (both are round-off: within a factor 100)
    system = torvib.assemble(_damped_model())
    h = torvib.frf(system, NODE, F, method=method)
    mine = _residuals(system, NODE, F, h.receptance)
    assert np.all(mine <= 1e-10) and 0 <= h.residual_max <= 1e-10
    assert mine.max() <= 100 * h.residual_max + 1e-14
    # and the receptance is the independent solve's, to the bound its residual gives:
    # relative error <= cond(Z) r (with r = residual_max, ||F|| = 1)
    reference, cond = _independent(system, NODE, F)
    err = np.linalg.norm(h.receptance - reference, axis=0) / np.linalg.norm(reference, axis=0)
    assert np.all(err <= cond * (h.residual_max + mine) + 1e-13)
    assert "frequencies (residual" not in h.solver  # nothing re-solved


def test_a_wrong_fast_solver_is_caught_and_replaced(monkeypatch):
    # The expansion spoilt on purpose at two of the four frequencies (a relative error of
    # 1e-6, far above what its residual check accepts): those two are solved again by the
    # dense LU, the solver line says so, and the result is the independent solve's.
    exact = _expansion.StateSpaceExpansion.solve

    def spoilt(self, omega, loads):
        x = exact(self, omega, loads)
        bad = np.isin(np.round(omega / (2 * np.pi), 6), [17.0, 140.0])
        x[:, bad] *= 1 + 1e-6
        return x

    monkeypatch.setattr(_expansion.StateSpaceExpansion, "solve", spoilt)
    system = torvib.assemble(_damped_model())
    h = torvib.frf(system, NODE, F)
    assert h.solver == ("exact expansion in all 2n complex modes of the damped state space; "
                        "direct dense LU at 2 of 4 frequencies (residual above 1e-10)")
    assert h.residual_max <= 1e-10
    reference, cond = _independent(system, NODE, F)
    err = np.linalg.norm(h.receptance - reference, axis=0) / np.linalg.norm(reference, axis=0)
    assert np.all(err <= cond * h.residual_max + 1e-13)
    # the response reports it too, in its text and JSON
    from torvib.cli.response import response_json, response_table

    r = torvib.response(system, speeds_rpm=np.array([170.0]))  # order 6 of 170 rpm: 17 Hz
    assert re.search(r"; direct dense LU at [1-9]\d* of \d+ frequencies", r.solver)
    assert r.residual_max <= 1e-10
    assert response_json(r)["residual_max"] == r.residual_max
    assert f"residual: {r.residual_max:.1e}" in response_table(r)


def test_the_residual_of_a_solver_that_is_not_exact_is_reported_not_hidden():
    # modal superposition on 3 of 7 modes takes the others statically (static correction),
    # not exactly: it is not re-solved, and its residual says how far off it is (evaluated
    # here: the same, with the modal damping on the 3 computed modes, as the response has
    # it; the static part of x lies outside their span, where the modal damping of all 7
    # would differ)
    system = torvib.assemble(_damped_model())
    h = torvib.frf(system, NODE, F, method="modal", n_modes=3)
    assert "static correction of the 4 left out" in h.solver and "frequencies" not in h.solver
    mine = _residuals(system, NODE, F, h.receptance, n_modes=3)
    assert h.residual_max == pytest.approx(mine.max(), rel=1e-6)
    assert h.residual_max > 1e-3


def _count_eigen(monkeypatch):
    """Count the solutions of a non-symmetric eigenproblem (the state space's)."""
    calls = []
    eig = np.linalg.eig

    def counted(a):
        calls.append(len(a))
        return eig(a)

    monkeypatch.setattr(np.linalg, "eig", counted)
    return calls


def test_a_response_solves_the_state_space_once(monkeypatch):
    # the refined sweep needs the damped modes (the crossings) and the expansion: one
    # eigen-solution serves both; given the damped modes, the response solves none
    model = _damped_model()
    calls = _count_eigen(monkeypatch)
    plain = torvib.response(model, speeds_rpm=(100, 1500, 8))
    assert len(calls) == 1 and "state space" in plain.solver and plain.crossings
    system = torvib.assemble(model)
    damped = torvib.damped_modes(torvib.modal(system))
    assert len(calls) == 2  # non-classical damping: damped_modes solved it
    again = torvib.response(system, speeds_rpm=(100, 1500, 8), damped=damped)
    assert len(calls) == 2
    assert again.solver == plain.solver
    assert [c.speed_rpm for c in again.crossings] == pytest.approx(
        [c.speed_rpm for c in plain.crossings], rel=1e-12)
    for a, b in zip(again.elements, plain.elements, strict=True):
        assert a.max_torque_amplitude == pytest.approx(b.max_torque_amplitude, rel=1e-12)


def test_damped_modes_of_another_model_are_refused():
    model = _damped_model()
    damped = torvib.damped_modes(torvib.modal(torvib.assemble(model)))
    with pytest.raises(ValueError, match="another model"):
        torvib.response(_damped_model(), damped=damped)
    for same in (model, torvib.assemble(model), damped.modes.system):
        assert math.isfinite(torvib.response(same, damped=damped,
                                             speeds_rpm=[500.0]).residual_max)
