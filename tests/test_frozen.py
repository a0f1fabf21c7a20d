"""Frozen means frozen: every model and result object is immutable, never raises on ==,
and hashes (by value for model data, by identity for results that hold arrays)."""

import copy
import dataclasses
import pickle

import numpy as np
import pytest

import torvib
from torvib.model._frozen import FrozenDict

from .conftest import MILL


@pytest.fixture(scope="module")
def results(mill_model, mill_modes):
    system = mill_modes.system
    resonance = torvib.resonance(mill_model)
    sens = torvib.sensitivity(mill_modes, numbers=[13, 20], parameters=[
        "stage_1.face_width", "output_a.sections.1.length"])
    return {
        "model": mill_model,
        "nodes": system.nodes,
        "system": system,
        "layout": system.layout,
        "element": system.elements[0],
        "modes": mill_modes,
        "kinematics": torvib.kinematics(system),
        "excitations": resonance.excitations,
        "line": resonance.excitations.lines[0],
        "resonance": resonance,
        "check": resonance.checks[0],
        "left_out": resonance.left_out[0],
        "bands": torvib.frequency_bands(mill_modes, {"pencoflex.stiffness": (2e6, 3e6)}),
        "crossing": torvib.Crossing(1, "x", 100.0, 10.0, True),
        "sensitivity": sens,
        "cluster": sens.clusters[0],
        "derivatives": torvib.parameter_derivatives(system),
        "shape": torvib.shape_sensitivity(mill_modes, 13, parameters=["stage_1.face_width"]),
        "gaps": torvib.exclusion_gaps(resonance),
        "parameter": torvib.parameters(mill_model)[0],
    }


NAMES = ["model", "nodes", "system", "layout", "element", "modes", "kinematics", "excitations",
         "line", "resonance", "check", "left_out", "bands", "crossing", "sensitivity",
         "cluster", "derivatives", "shape", "gaps", "parameter"]


def _fields(obj):
    return [getattr(obj, f.name) for f in dataclasses.fields(obj)]


@pytest.mark.parametrize("name", NAMES)
def test_results_are_frozen_and_compare_without_raising(results, name):
    obj = results[name]
    assert dataclasses.is_dataclass(obj)
    first = dataclasses.fields(obj)[0].name
    with pytest.raises(dataclasses.FrozenInstanceError):
        setattr(obj, first, None)
    assert obj == obj  # never raises (arrays inside: identity)
    assert not (obj != obj)
    hash(obj)
    for value in _fields(obj):
        # no plain mutable containers inside: mappings are FrozenDict, sequences tuples
        assert not isinstance(value, list | set)
        assert not isinstance(value, dict) or isinstance(value, FrozenDict)


@pytest.mark.parametrize("name", ["kinematics", "gaps", "modes", "resonance", "bands"])
def test_results_with_arrays_compare_by_identity(results, name):
    obj = results[name]
    assert any(isinstance(v, np.ndarray) for v in _fields(obj))
    twin = copy.copy(obj)
    assert twin is not obj and twin != obj


def test_model_compares_by_value_and_hashes(mill_model):
    again = torvib.load(MILL)
    assert again == mill_model and again is not mill_model
    assert hash(again) == hash(mill_model)
    assert len({again, mill_model}) == 1
    changed = torvib.with_values(mill_model, {"shafts.input.sections.1.length": 0.6})
    assert changed != mill_model
    assert pickle.loads(pickle.dumps(mill_model)) == mill_model
    assert copy.deepcopy(mill_model) == mill_model


def test_model_cannot_be_changed_in_place(mill_model):
    for mutate in (lambda: mill_model.shafts.__setitem__("x", None),
                   lambda: mill_model.shafts.pop("input"),
                   lambda: mill_model.disks.update({}),
                   lambda: mill_model.shafts["input"].stations.clear(),
                   lambda: mill_model.resonance.ranges.setdefault("a", (1, 2)),
                   lambda: mill_model.tuning.vary.popitem()):
        with pytest.raises(TypeError, match="immutable"):
            mutate()
    assert "x" not in mill_model.shafts and "input" in mill_model.shafts


def test_construction_from_plain_dicts_and_lists_keeps_working():
    shaft = torvib.Shaft(material="steel",
                         sections=[torvib.Section(length=1.0, outer_diameter=0.1)],
                         stations={"end": 1})
    model = torvib.Model(name="plain", materials={"steel": torvib.Material(8e10, 7850.0)},
                         shafts={"s": shaft},
                         disks={"d": torvib.Disk(inertia=1.0, at=["s.0"])},
                         springs={"k": torvib.Spring(between=["s.end", "ground"],
                                                     stiffness=1e5)},
                         resonance=torvib.ResonanceSpec(ranges={"k.stiffness": [1e5, 2e5]},
                                                        running_orders=[1.0]))
    assert isinstance(model.shafts, FrozenDict) and isinstance(shaft.stations, FrozenDict)
    assert shaft.sections == (torvib.Section(length=1.0, outer_diameter=0.1),)
    assert model.disks["d"].at == ("s.0",) and model.springs["k"].between == ("s.end", "ground")
    assert model.resonance.ranges == {"k.stiffness": (1e5, 2e5)}
    assert model.resonance.running_orders == (1.0,)
    hash(model)
    # plain-dict equality, JSON and dict operations keep working
    assert model.shafts == {"s": shaft}
    assert {**model.shafts} == dict(model.shafts)
    import json

    assert json.loads(json.dumps(dict(shaft.stations))) == {"end": 1}
    assert torvib.modal(torvib.assemble(model)).frequencies_hz[0] > 0


def test_every_public_dataclass_is_frozen_and_compares_safely():
    # Generic over torvib.__all__ (stages added later are covered): frozen, and a class that
    # holds arrays compares by identity (eq=False), since == of arrays raises.
    import typing

    from .test_api import _Lenient

    names = _Lenient(vars(torvib))
    offenders = []
    for name in torvib.__all__:
        cls = getattr(torvib, name)
        if not (isinstance(cls, type) and dataclasses.is_dataclass(cls)):
            continue
        params = cls.__dataclass_params__
        hints = typing.get_type_hints(cls, localns=names)
        arrays = [f for f, t in hints.items() if "ndarray" in repr(t) or "matrix" in repr(t)]
        if not params.frozen or (arrays and params.eq):
            offenders.append(f"{name} (frozen={params.frozen}, eq={params.eq}, arrays={arrays})")
    assert offenders == []


def test_result_arrays_are_read_only(results):
    # A result's arrays cannot be changed behind the values derived from them (energies,
    # sensitivities, cached dense matrices): they are handed over read-only.
    modes, system, kin = results["modes"], results["system"], results["kinematics"]
    for array in (modes.shapes, modes.eigenvalues, modes.rigid, system.k_values,
                  system.m_values, system.rigid_shapes, kin.ratio):
        with pytest.raises(ValueError, match="read-only"):
            array[0] = array[0]
    # derived arrays (computed per access) are the caller's own to change
    f = modes.frequencies_hz
    f[0] = -1.0
    assert modes.frequencies_hz[0] >= 0.0
