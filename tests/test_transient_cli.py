"""``torvib transient``: the JSON contract, the history file, the plot, --strict, bad input."""

import csv
import json
import math

import pytest

import torvib
from torvib.cli import main

from .conftest import EXAMPLES

COMPRESSOR = EXAMPLES / "synchronous-compressor.yaml"
TEXT = COMPRESSOR.read_text()

ELEMENT_KEYS = {"name", "kind", "max_torque", "time_of_max_s", "speed_at_max_rpm",
                "min_torque", "time_of_min_s", "reversals", "damage_per_event",
                "allowable_events"}


def test_load_step_case_json_history_and_plot(tmp_path, capsys):
    history = tmp_path / "history.csv"
    plot = tmp_path / "step.png"
    code = main(["transient", str(COMPRESSOR), "--case", "load_step", "--duration", "0.6 s",
                 "--json", "-", "--history", str(history), "--plot", str(plot)])
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    # the contract of the issue, checked against the Python API (an independent path)
    run = torvib.transient(torvib.load(COMPRESSOR), case="load_step", duration=0.6)
    assert data["model"] == run.model.name
    assert data["final_time_s"] == pytest.approx(0.6)
    assert data["stopped_by"] == "duration"
    assert [e["name"] for e in data["elements"]] == list(run.element_names)
    for item, peak in zip(data["elements"], run.elements, strict=True):
        assert set(item) >= ELEMENT_KEYS
        assert item["max_torque"] == pytest.approx(peak.max_torque, rel=1e-12)
        assert item["reversals"] == peak.reversals
        if peak.kind == "shaft section":  # the steel has an S-N curve
            assert item["damage_per_event"] > 0 and item["allowable_events"] > 0
        else:
            assert item["damage_per_event"] is None and item["allowable_events"] is None
    assert "equivalent viscous" in data["damping"] and "DOP853" in data["method"]
    assert data["warnings"] == []
    with history.open() as handle:
        rows = list(csv.reader(handle))
    header = rows[0]
    assert header[:2] == ["time_s", "driver_speed_rpm"]
    assert f"speed_rpm:{run.dof_labels[0]}" in header
    assert [h for h in header if h.startswith("torque_Nm:")] == [
        f"torque_Nm:{n}" for n in run.element_names]
    assert len(rows) == len(run.times) + 1
    assert plot.stat().st_size > 10_000


def test_the_mill_start_up_turns_the_girth_gear(capsys):
    # The modal model takes the girth gear as the frame; the run turns it with the mill.
    code = main(["transient", str(EXAMPLES / "mill-side-drive.yaml"), "--duration", "0.3 s",
                 "--json", "-"])
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    assert "mill" in data["final_state"]["node_speeds_rpm"]
    assert data["final_state"]["driver_speed_rpm"] > 10.0
    names = [e["name"] for e in data["elements"]]
    assert "girth_a" in names and "pencoflex" in names


def _write(tmp_path, old: str, new: str):
    assert TEXT.count(old) == 1, f"test setup: {old!r} must occur once"
    path = tmp_path / "model.yaml"
    path.write_text(TEXT.replace(old, new))
    return path


def test_strict_fails_on_a_rated_torque(tmp_path, capsys):
    path = _write(tmp_path, "rated_torque: 180 kN*m", "rated_torque: 45 kN*m")
    args = ["transient", str(path), "--case", "load_step", "--duration", "0.6 s"]
    assert main(args) == 0
    assert main(args + ["--strict"]) == 1
    assert "check failed: coupling rated_torque" in capsys.readouterr().out


BAD = [
    ("unknown node", "compressor: {at: compressor, torque",
     "compressor: {at: compresor, torque", "transient.resisting.compressor.at",
     "'compresor' is no node"),
    ("slip outside 0..1", "average_torque:   {slip: [1, 0.5, 0]",
     "average_torque:   {slip: [1.2, 0.5, 0]", "transient.motor.average_torque.slip.0",
     "slip lies in 0..1"),
    ("negative duration", "duration: 10 s", "duration: -10 s", "transient.duration",
     "must be positive"),
    ("running without speed", "  driver: motor\n  speed: 1800 rpm\n", "  driver: motor\n",
     "operation.speed", "missing key 'speed'"),
    # 1e300 s at the default output step: refused before any array is made (it was a
    # traceback from numpy.arange); with an output step, refused on loading
    ("endless duration", "duration: 10 s", "duration: 1e300 s", "transient.duration",
     "output samples, more than torvib keeps (1,000,000)"),
    # the transient section reads its values with the model's own bounded readers
    # (model/_reading/_readers.py): a 401-digit integer was an OverflowError traceback
    ("huge integer", "duration: 10 s", "duration: 1" + "0" * 400, "transient.duration",
     "beyond the range torvib reads"),
    # a torque beyond any drivetrain's (1e12 N*m): refused on loading, where it stands (a
    # value of the section was reported under the first case inheriting it); at 1e300 N*m
    # the run went non-finite and the CLI's warnings loop filled the memory
    ("absurd torque", "torque: [53.05 kN*m,", "torque: [1e300 N*m,",
     "transient.motor.average_torque.torque.0", "too large to be physical"),
    # 200 short-circuit harmonics: forcing at 12 kHz (at most MAX_HARMONICS)
    ("too many harmonics", "amplitudes: [1.5]", "amplitudes: [" + ", ".join(["1"] * 101) + "]",
     "transient.events.switch_on.amplitudes", "101 values: at most 100"),
    ("too many samples", "duration: 10 s", "duration: 10 s\n  output_step: 1 us",
     "transient.duration", "would keep 1e+07 output samples"),
    # integers beyond any float were an OverflowError traceback (issue 20); a million pole
    # pairs (a synchronous speed of 0.0036 rpm) was accepted
    ("huge events_required", "events_required: 5000 ", "events_required: 1" + "0" * 400 + " ",
     "transient.events_required", "beyond the range torvib reads"),
    ("huge fatigue cycles", "cycles: 1e6", "cycles: 1" + "0" * 400,
     "materials.steel.fatigue.cycles", "beyond the range torvib reads"),
    ("huge pole pairs", "pole_pairs: 2 ", "pole_pairs: 1" + "0" * 400 + " ",
     "transient.motor.pole_pairs", "pole_pairs must be at most 500"),
    ("a million pole pairs", "pole_pairs: 2 ", "pole_pairs: 1000000 ",
     "transient.motor.pole_pairs", "pole_pairs must be at most 500, got 1000000"),
    ("half an event", "events_required: 5000 ", "events_required: 0.5 ",
     "transient.events_required", "events required 0.5 is too small"),
    # 1e7 N*m against a motor of at most 63.66 kN*m, at the motor's speed: 1e7 / 63.66e3 =
    # 157 times; it ran on, and 1e12 went non-finite after 22 s (issue 20)
    ("absurd resisting torque", "value: 13.26 kN*m", "value: 1e7 N*m",
     "transient.resisting.compressor.torque", "157 times the driver's rated torque"),
    ("negative peak stress limit", "allowable_transient_shear_stress: 250 MPa",
     "allowable_transient_shear_stress: -250 MPa",
     "materials.steel.allowable_transient_shear_stress", "must be positive"),
    # a fault after the end of its 1.5 s run was dropped: the case's checks passed on the
    # steady state (issue 20)
    ("event after the run", "fault: {at: motor, start: 0.1 s", "fault: {at: motor, start: 2 s",
     "transient.cases.short_circuit.events.fault.start",
     "starts at 2 s, at or after the end of the run (1.5 s): it would never act"),
]


@pytest.mark.parametrize("case", BAD, ids=[c[0] for c in BAD])
def test_bad_input(tmp_path, capsys, case):
    _, old, new, path, message = case
    model = _write(tmp_path, old, new)
    assert main(["transient", str(model)]) == 2
    err = capsys.readouterr().err
    assert f"key '{path}'" in err and message in err and str(model) in err
    assert "Traceback" not in err


def test_sample_limit_at_its_edge_and_an_infinite_duration_override():
    # the limit counts duration / output step: 500,000 s at 0.5 s is exactly 1e6 samples
    # (kept, binary-exact), one step more is beyond; an infinite duration= is no duration
    from torvib.model._reading._limits import MAX_TRANSIENT_SAMPLES
    from torvib.model._validation._transient import check_samples

    check_samples(MAX_TRANSIENT_SAMPLES * 0.5, 0.5, path="transient.duration")
    with pytest.raises(torvib.ModelError, match="output samples") as info:
        check_samples((MAX_TRANSIENT_SAMPLES + 1) * 0.5, 0.5, path="transient.duration")
    assert info.value.path == "transient.duration"
    with pytest.raises(torvib.ModelError, match="positive and finite"):
        torvib.transient(torvib.load(COMPRESSOR), duration=math.inf)
    # a duration given to the call is the call's error, not a line of the model's file
    with pytest.raises(torvib.ArgumentError, match="duration 1e\\+300 s: a run of"):
        torvib.transient(torvib.load(COMPRESSOR), duration=1e300)


def test_running_start_without_operation_speed():
    # A model may have no operation section at all; a running start then has no speed.
    model = torvib.model_from_dict({
        "name": "no speed",
        "disks": {"a": {"inertia": 1}, "b": {"inertia": 1}},
        "springs": {"s": {"between": ["a", "b"], "stiffness": 1e4}},
        "transient": {"start": "running", "events": {"e": {"at": "a", "start": 0,
                                                           "torque": 1}}}})
    with pytest.raises(torvib.ModelError, match="needs operation.speed") as info:
        torvib.validate(model)
    assert info.value.path == "transient.start"


def test_no_transient_section(capsys):
    assert main(["transient", str(EXAMPLES / "compressor-train.toml")]) == 2
    assert "no 'transient' section" in capsys.readouterr().err


def test_a_transient_names_an_unknown_load():
    model = torvib.model_from_dict({
        "name": "loads", "disks": {"a": {"inertia": 1}, "b": {"inertia": 1}},
        "springs": {"s": {"between": ["a", "b"], "stiffness": 1e4}},
        "operation": {"driver": "a", "speed": 300},
        "transient": {"start": "running", "loads": ["pulse"]}})
    with pytest.raises(torvib.ModelError, match="no load 'pulse'") as info:
        torvib.validate(model)
    assert info.value.path == "transient.loads.0"


def test_a_running_start_of_a_train_tied_to_the_frame(tmp_path, capsys):
    # The mill's girth gear is the frame: it cannot run steadily unless the gear turns.
    text = (EXAMPLES / "mill-side-drive.yaml").read_text()
    old = "  start: rest\n  duration: 6 s\n  ground_gears: {name: mill, inertia: 1.5e6 kg*m^2}"
    assert text.count(old) == 1
    path = tmp_path / "mill.yaml"
    path.write_text(text.replace(old, "  start: running\n  duration: 6 s").replace(
        "charge: {at: mill,", "charge: {at: pinion_a,"))
    assert main(["transient", str(path)]) == 2
    err = capsys.readouterr().err
    assert "tied to the frame" in err
    assert f"{path}:" in err  # found by the run, located in the file all the same


def test_a_run_that_goes_non_finite_stops_with_an_error():
    # Built in Python, past the file's bounds: a motor torque of 1e300 N*m overflows the
    # equations at once; the run stops there with a ModelError (it took the solver minutes
    # of shrinking steps, one RuntimeWarning each, to give up)
    import dataclasses

    model = torvib.load(COMPRESSOR)
    spec = model.transient
    table = spec.motor.average_torque
    huge = dataclasses.replace(table, torque=tuple(1e300 for _ in table.torque))
    spec = dataclasses.replace(spec, motor=dataclasses.replace(spec.motor, average_torque=huge))
    model = dataclasses.replace(model, transient=spec)
    with pytest.raises(torvib.ModelError, match="became non-finite at t ="):
        torvib.transient(model, duration=0.05)


def test_infinite_life_and_failure_read_as_words():
    # allowable events are infinite where nothing is damaged, damage infinite where a mean
    # stress reaches the ultimate strength (transients/_fatigue.py): words, not "inf"
    from torvib.cli.transient import _damage, _events

    assert _events(math.inf) == "unlimited" and _events(1.85e9) == "1.85e+09"
    assert _damage(math.inf) == "failure" and _damage(5.4e-10) == " 5.40e-10"


def test_an_until_met_before_the_first_sample(tmp_path):
    # A motor on a 60 uHz line is synchronous at once: the `until` speed is met at about
    # 1e-6 s, before the first output sample; SciPy then returns its output as empty lists
    # (an AttributeError before; found by benchmarks/fuzz.py --dynamics)
    text = TEXT.replace("    line_frequency: 60 Hz\n", "    line_frequency: 6e-5 Hz\n")
    assert text != TEXT
    path = tmp_path / "slow-line.yaml"
    path.write_text(text)
    with pytest.warns(torvib.ModelWarning, match="drivetrains use 0.001 Hz"):
        model = torvib.load(path)  # implausible, and said so
    run = torvib.transient(model, duration=0.05)
    assert run.stopped_by == "until"
    assert 0 < run.final_time_s < 1e-3  # before the first sample of the default step
    assert run.times[-1] == pytest.approx(run.final_time_s)


def test_a_ramp_starting_beside_a_sample(tmp_path, capsys):
    # The surge ramp moved to 0.013 s: its start lies a rounding error before the sample
    # 13 x 1 ms, where the peak refinement re-integrates; that window held 42 states for 41
    # times and the command ended in a broadcast traceback (issue 20: any ramp crashed)
    path = _write(tmp_path, "surge: {at: hp_shaft.impeller, start: 0.2 s",
                  "surge: {at: hp_shaft.impeller, start: 0.013 s")
    assert main(["transient", str(path), "--case", "load_step", "--duration", "0.1 s",
                 "--json", "-"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["final_time_s"] == pytest.approx(0.1)


UNTIL_FIRST = """
name: until first
disks:
  motor: {inertia: 0.5}
  load: {inertia: 0.5}
springs:
  shaft: {between: [motor, load], stiffness: 2.0e4}
operation: {driver: motor, speed: 1500 rpm}
transient:
  duration: 5 s
  until: {speed: 90 %}
  motor:
    kind: synchronous
    line_frequency: 50 Hz
    pole_pairs: 2
    average_torque: {slip: [1, 0], torque: [400 N*m, 300 N*m]}
  events:
    jam: {at: load, start: 4 s, torque: -2 kN*m}
"""


def test_an_event_that_until_cut_off_warns_and_fails_strict(tmp_path, capsys):
    # The pair reaches 90 % of 1500 rpm after J w / T = 1 kg*m^2 x 141 rad/s / (300 to 400
    # N*m), well before the jam at 4 s: the jam never acts, the run says so (a warning that
    # names the event's key, the result's events_not_applied, the text and the JSON), and
    # --strict fails (exit 1) although every check passes
    path = tmp_path / "until.yaml"
    path.write_text(UNTIL_FIRST)
    model = torvib.load(path)
    with pytest.warns(torvib.ModelWarning, match="before the event 'jam' \\(4 s\\) started"):
        run = torvib.transient(model)
    assert run.stopped_by == "until" and run.final_time_s < 1.0
    assert run.events_not_applied == ("jam",)
    assert main(["transient", str(path), "--json", "-"]) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out)["events_not_applied"] == ["jam"]
    assert "key 'transient.events.jam.start'" in captured.err
    assert main(["transient", str(path), "--strict"]) == 1
    assert "events not applied (the run ended first" in capsys.readouterr().out


def test_a_shorter_duration_of_the_call_lists_the_events_it_cut_off(capsys):
    # --duration 0.6 s leaves out the load step's recovery at 0.7 s: the caller's choice, so
    # no warning, but the result, the text and the JSON name it, and --strict fails
    args = ["transient", str(COMPRESSOR), "--case", "load_step", "--duration", "0.6 s"]
    assert main(args + ["--json", "-"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["events_not_applied"] == ["recover"] and data["warnings"] == []
    assert main(args + ["--strict"]) == 1
    assert "recover at 0.7 s" in capsys.readouterr().out
    run = torvib.transient(torvib.load(COMPRESSOR), case="load_step", duration=0.75)
    assert run.events_not_applied == ()  # the recovery started within the run


def test_the_mill_start_up_is_checked_against_its_peak_stress_limit():
    # The start-up's peaks were checked against the continuous vibratory amplitude limit
    # (allowable_shear_stress 30 MPa): 11 of 13 shaft sections failed, at up to 154 MPa. The
    # peak limit of the mill's steel is allowable_transient_shear_stress (190 MPa, 2/3 of the
    # shear yield, the example's comment): each shaft section is checked against it alone.
    model = torvib.load(EXAMPLES / "mill-side-drive.yaml")
    steel = model.materials["steel"]
    assert steel.allowable_shear_stress == 30e6
    assert steel.allowable_transient_shear_stress == 190e6
    run = torvib.transient(model, duration=0.2)  # the peaks come at about 50 ms
    sections = [e for e in run.elements if e.kind == "shaft section"]
    stress = {c.element: c for c in run.checks if c.criterion.endswith("shear_stress")}
    assert set(stress) == {e.name for e in sections}
    for e in sections:
        check = stress[e.name]
        assert check.criterion == "allowable_transient_shear_stress"
        assert (check.value, check.limit, check.ok) == (e.max_stress, 190e6,
                                                        e.max_stress <= 190e6)
    assert max(e.max_stress for e in sections) > 100e6  # a peak far above 30 MPa
    assert run.ok


def test_a_continuous_limit_alone_leaves_the_peaks_unchecked_and_says_so():
    # A material with allowable_shear_stress (continuous vibration) but no transient limit:
    # its shafts' peaks are not checked against the continuous one (they would fail as a
    # matter of course), and the run says that they went unchecked
    text = (EXAMPLES / "mill-side-drive.yaml").read_text()
    old = ", allowable_transient_shear_stress: 190 MPa}"
    assert text.count(old) == 1
    model = torvib.loads(text.replace(old, "}"))
    with pytest.warns(torvib.ModelWarning, match="no allowable_transient_shear_stress") as info:
        run = torvib.transient(model, duration=0.05)
    assert [w.message.path for w in info if "shear" in str(w.message)] == [
        "materials.steel.allowable_transient_shear_stress"]
    assert not [c for c in run.checks if c.criterion.endswith("shear_stress")]


def test_a_steep_s_n_curve_leaks_no_raw_warning(tmp_path, capsys):
    # An S-N exponent of 100: (tau_ref / tau_a)^100 overflows for the small cycles, and numpy
    # warned "overflow encountered in power" for each (a raw RuntimeWarning on stderr; an
    # error under the tests' filter). Their life is infinite, their damage 0.
    path = _write(tmp_path, "exponent: 8", "exponent: 100")
    assert main(["transient", str(path), "--case", "load_step", "--duration", "0.3 s"]) == 0
    err = capsys.readouterr().err
    assert "RuntimeWarning" not in err and "overflow" not in err


def test_an_output_step_of_a_microsecond(tmp_path, capsys):
    # The mill's start-up sampled every 1 us: its highest integrated mode (some 390 Hz, the
    # 500 Hz cutoff) thousands of times a period; 0.1 s of it took 9 s (1.7 s at 1 ms), its
    # 6 s would have taken minutes. Refused, with the step that would do.
    text = (EXAMPLES / "mill-side-drive.yaml").read_text()
    assert text.count("output_step: 1 ms") == 1 and text.count("duration: 6 s") == 1
    path = tmp_path / "mill.yaml"
    path.write_text(text.replace("output_step: 1 ms", "output_step: 1 us").replace(
        "duration: 6 s", "duration: 0.1 s"))
    assert main(["transient", str(path)]) == 2
    err = capsys.readouterr().err
    assert "key 'transient.output_step'" in err and str(path) in err
    assert "times a period: more than 1000 add nothing" in err
    # the rule, from the modes of the model (its girth gear on the frame; the run's differ
    # little): 1 us is finer than 1/1000 of the period of the highest mode below 500 Hz
    f = torvib.modal(torvib.assemble(torvib.load(path))).frequencies_hz
    assert 1e-6 * 1000 * f[f <= 500.0].max() < 1
