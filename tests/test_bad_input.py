"""Bad parameters, bad inputs, bad calls while stepping, and logging
(docs/ROBUSTNESS.md, parts 2, 3 and 9).

Every refusal must be a defined status with a logged message that names
the variable (or argument) and its value (the loop FMU, both flavours, by its
parts' prefixed names, with a line naming the part the message comes from), and must leave the instance as it
was before the call: the outputs read back (fmi2GetReal is allowed in the
error state, for debugging) and the serialized FMU state (its model data,
time and stop time) are compared bit for bit. Each case runs in a forked
child (fmu_fixtures.isolated), so that a crash fails only that case.
"""
import ctypes
import math

import pytest

from fmu_fixtures import (ALL_FMUS, LOOPS, MODELS, Instance, LOGGER, CallbackFunctions, ALLOCATE, FREE, blob_parts,
                          description, fmi2CoSimulation, fmi2Discard, fmi2Error, fmi2OK, fmi2Warning, isolated,
                          library, qualified, real_outputs, unpacked, vector, vr_array)

PLANT, CONTROLLER = MODELS
HALF_PI = math.pi / 2
INITIALIZATION_FAILED = "fmi2ExitInitializationMode: the outputs cannot be computed"


def _kept(fmu, outputs_before, blob_before):
    """The outputs and the serialized model data, time and stop time are those before the call."""
    status, outputs_after = fmu.get_reals(real_outputs(fmu.model))
    assert status <= fmi2Warning
    assert [v.hex() for v in outputs_after] == [v.hex() for v in outputs_before]
    header_before, data_before = blob_parts(blob_before)
    header_after, data_after = blob_parts(fmu.snapshot())
    assert data_after == data_before, "the model data changed"
    for field in ("time", "stop_time", "stop_time_defined"):
        assert header_after[field] == header_before[field], field


def _before(fmu):
    return fmu.get(real_outputs(fmu.model)), fmu.snapshot()


# ---------------------------------------------------------------- part 2: bad parameters at initialisation

def _matrix(name, rows):
    return {f"{name}[{i + 1},{j + 1}]": rows[i][j] for i in range(3) for j in range(3)}


BAD_PARAMETERS = [
    # (model, parameters, substrings of one error message)
    (PLANT, {"J[1,2]": 0.5}, ["J[1,2] = 0.5 and J[2,1] = 0", "must be symmetric"]),
    (PLANT, {"J[3,1]": -0.25}, ["J[1,3] = 0 and J[3,1] = -0.25", "must be symmetric"]),
    (PLANT, {"J[1,1]": -1.0}, ["J = [[-1, 0, 0], [0, 1, 0], [0, 0, 1]]", "not positive definite"]),
    (PLANT, {"J[2,2]": 0.0}, ["J = [[1, 0, 0], [0, 0, 0], [0, 0, 1]]", "not positive definite"]),
    (PLANT, _matrix("J", [[1, 2, 0], [2, 1, 0], [0, 0, 1]]), ["J = [[1, 2, 0], [2, 1, 0], [0, 0, 1]]",
                                                              "not positive definite"]),
    (PLANT, {"mu": 0.0}, ["mu = 0 must be > 0"]),
    (PLANT, {"mu": -3.986004e14}, ["mu = -3.986e+14 must be > 0"]),
    (PLANT, {"R": 0.0}, ["R = 0 must be > 0"]),
    (PLANT, {"R": -1.0}, ["R = -1 must be > 0"]),
    (PLANT, {"internalStep": 0.0}, ["internalStep = 0 must be > 0"]),
    (PLANT, {"internalStep": -1e-3}, ["internalStep = -0.001 must be > 0"]),
    (PLANT, {"internalStep": 1.5}, ["internalStep = 1.5 s is longer than 1 s"]),
    (PLANT, {"internalStep": 5e-324}, None),  # the smallest positive double: accepted (> 0, <= 1 s)
    (PLANT, {"parameterization": 2, **{f"Lambda_start[{i}]": 0.0 for i in range(1, 5)}},
     ["Lambda_start = (0, 0, 0, 0) is zero"]),
    (PLANT, {"parameterization": 1, "Phi_start[1]": HALF_PI}, ["Phi_start[1] = 1.5708 rad (gamma)", "beyond gammaMax"]),
    (PLANT, {"parameterization": 1, "Phi_start[1]": -HALF_PI},
     ["Phi_start[1] = -1.5708 rad (gamma)", "beyond gammaMax"]),
    (PLANT, {"parameterization": 1, "Phi_start[1]": 1.56}, ["Phi_start[1] = 1.56 rad (gamma)", "beyond gammaMax"]),
    (PLANT, {"parameterization": 3, "q_start[2]": 150.0}, ["|q_start| = 150 is beyond qNormMax = 100"]),
    (PLANT, {"gammaMax": 0.0}, ["gammaMax = 0 rad must lie in (0, pi/2)"]),
    (PLANT, {"gammaMax": HALF_PI}, ["gammaMax = 1.5708 rad must lie in (0, pi/2)"]),
    (PLANT, {"qNormMax": 0.0}, ["qNormMax = 0 must be > 0"]),
    (CONTROLLER, {"tau": 0.0}, ["tau = 0 must be > 0"]),
    (CONTROLLER, {"tau": -0.5}, ["tau = -0.5 must be > 0"]),
    (CONTROLLER, {"J[2,3]": 0.1}, ["J[2,3] = 0.1 and J[3,2] = 0", "must be symmetric"]),
    (CONTROLLER, {"J[3,3]": -2.0}, ["J = [[1, 0, 0], [0, 1, 0], [0, 0, -2]]", "not positive definite"]),
    (CONTROLLER, _matrix("J", [[1, 0, 3], [0, 1, 0], [3, 0, 1]]), ["not positive definite"]),
    (CONTROLLER, {"mu": 0.0}, ["mu = 0 must be > 0"]),
    (CONTROLLER, {"R": -6.878137e6}, ["R = -6.87814e+06 must be > 0"]),
    (CONTROLLER, {"law": 2, **{f"Lambda_target[{i}]": 0.0 for i in range(1, 5)}},
     ["Lambda_target = (0, 0, 0, 0) is zero"]),
    (CONTROLLER, {"program": True, "Phi_amplitude[2]": 0.1, "Phi_period[2]": 0.0},
     ["Phi_period[2] = 0 s must be > 0 where Phi_amplitude[2] = 0.1"]),
    (CONTROLLER, {"program": True, "Phi_amplitude[3]": 0.1, "Phi_period[3]": -100.0},
     ["Phi_period[3] = -100 s must be > 0 where Phi_amplitude[3] = 0.1"]),
    (CONTROLLER, {"gammaMax": 2.0}, ["gammaMax = 2 rad must lie in (0, pi/2)"]),
    (CONTROLLER, {"qNormMax": -1.0}, ["qNormMax = -1 must be > 0"]),
]


# The loop, both flavours: a choice of the parts' sets with prefixed names (the part's
# message, then the loop's line naming the part), and its own loopStep.
LOOP_BAD_PARAMETERS = [
    (loop, {f"{'plant' if model == PLANT else 'controller'}.{name}": value for name, value in parameters.items()},
     expected, "plant" if model == PLANT else "controller")
    for loop in LOOPS
    for model, parameters, expected in BAD_PARAMETERS
    if any(key in parameters for key in ("J[1,2]", "mu", "internalStep", "Phi_start[1]", "q_start[2]", "gammaMax",
                                         "tau", "J[3,3]", "R", "Lambda_target[1]", "Phi_period[3]", "qNormMax"))
] + [(loop, {"loopStep": value}, [f"loopStep = {value:g} must be > 0"], None) for loop in LOOPS for value in (0.0, -0.01)]


def _bad_parameters(model, parameters, expected, part=None):
    fmu = Instance(model)
    assert fmu.setup(0.0, 10.0) == fmi2OK and fmu.enter() == fmi2OK
    assert fmu.set(parameters) == fmi2OK  # any finite value is accepted here; the check is on leaving
    mark = fmu.mark()
    status = fmu.exit()
    errors = fmu.errors_since(mark)
    if expected is None:
        assert status == fmi2OK, errors
        return
    assert status == fmi2Error
    assert any(all(piece in text for piece in expected) for text in errors), errors
    assert INITIALIZATION_FAILED in errors
    if part:  # the loop names the part the message comes from
        assert f"(the message above is from the {part}: variables {part}.*)" in errors, errors
    # the instance is in the error state: no step; fmi2Reset and a valid run recover it
    assert fmu.step(0.0, 0.1) == fmi2Error
    assert fmu.reset() == fmi2OK
    assert fmu.initialize() == fmi2OK
    assert fmu.step(0.0, 0.1) == fmi2OK
    fmu.free()


@pytest.mark.parametrize("model, parameters, expected", BAD_PARAMETERS,
                         ids=[f"{m}-{'-'.join(f'{k}={v:g}' for k, v in p.items())}"[:90] for m, p, _ in BAD_PARAMETERS])
def test_bad_parameter_is_refused_when_leaving_initialization(model, parameters, expected):
    isolated(_bad_parameters, model, parameters, expected)


@pytest.mark.parametrize("model, parameters, expected, part", LOOP_BAD_PARAMETERS,
                         ids=[f"{m}-{'-'.join(f'{k}={v:g}' for k, v in p.items())}"[:90]
                              for m, p, _, _ in LOOP_BAD_PARAMETERS])
def test_bad_parameter_of_the_loop_is_refused_with_its_part_named(model, parameters, expected, part):
    isolated(_bad_parameters, model, parameters, expected, part)


ENUMERATIONS = [(PLANT, "parameterization", 4), (PLANT, "referenceFrame", 2), (CONTROLLER, "law", 4),
                (CONTROLLER, "referenceFrame", 2)] + [
    (loop, name, n) for loop in LOOPS for name, n in (("plant.parameterization", 4), ("plant.referenceFrame", 2),
                                                      ("controller.law", 4), ("controller.referenceFrame", 2))]


def _enumeration_out_of_range(model, name, n_items, value):
    fmu = Instance(model)
    start = fmu.variables[name].start
    mark = fmu.mark()
    status = fmu.set({name: value})
    assert status == fmi2Error
    assert any(text.startswith(f"fmi2SetInteger: {name} = {value} is not a value of ") and f"(1..{n_items})" in text
               for text in fmu.errors_since(mark)), fmu.messages
    assert fmu.get_integer(name) == (fmi2OK, start)  # the value is kept
    fmu.free()


@pytest.mark.parametrize("model, name, n_items", ENUMERATIONS)
@pytest.mark.parametrize("offset", ["zero", "above", "negative", "int_max", "int_min"])
def test_enumeration_out_of_range_is_refused_by_set_integer(model, name, n_items, offset):
    value = {"zero": 0, "above": n_items + 1, "negative": -1, "int_max": 2**31 - 1, "int_min": -2**31}[offset]
    isolated(_enumeration_out_of_range, model, name, n_items, value)


def _every_value_of_an_enumeration_is_accepted(model, name, n_items):
    for value in range(1, n_items + 1):
        fmu = Instance(model)
        assert fmu.set({name: value}) == fmi2OK
        assert fmu.initialize() in (fmi2OK, fmi2Warning), fmu.messages
        assert fmu.get_integer(name) == (fmi2OK, value)
        fmu.free()


@pytest.mark.parametrize("model, name, n_items", ENUMERATIONS)
def test_every_enumeration_value_is_accepted(model, name, n_items):
    isolated(_every_value_of_an_enumeration_is_accepted, model, name, n_items)


NON_FINITE = {"nan": math.nan, "inf": math.inf, "-inf": -math.inf}


def _non_finite_everywhere(model, spelling):
    """NaN / +-Inf into every Real parameter (instantiated and initializationMode) and
    every Real input (the same, and stepComplete): fmi2SetReal refuses each, names it,
    and keeps its value."""
    value = NON_FINITE[spelling]
    variables = [v for v in description(model).variables.values()
                 if v.type == "Real" and v.causality in ("parameter", "input")]
    tried = 0
    for v in variables:
        for state in ("instantiated", "initializationMode", "stepComplete"):
            if state == "stepComplete" and v.causality != "input":
                continue
            fmu = Instance(model)
            if state != "instantiated":
                assert fmu.setup(0.0, 10.0) == fmi2OK and fmu.enter() == fmi2OK
            if state == "stepComplete":
                assert fmu.exit() in (fmi2OK, fmi2Warning) and fmu.step(0.0, 0.1) == fmi2OK
            before = fmu.get([v.name]) if state != "instantiated" else [v.start]
            mark = fmu.mark()
            assert fmu.set({v.name: value}) == fmi2Error, v.name
            assert f"fmi2SetReal: {v.name} = {spelling} is not a finite number" in fmu.errors_since(mark)
            assert [x.hex() for x in fmu.get([v.name])] == [x.hex() for x in before], v.name
            fmu.free()
            tried += 1
    return tried


@pytest.mark.parametrize("model", ALL_FMUS)
@pytest.mark.parametrize("spelling", list(NON_FINITE))
def test_non_finite_value_is_refused_everywhere(model, spelling):
    tried = isolated(_non_finite_everywhere, model, spelling, timeout=300)
    n_parameters = len([v for v in description(model).of("parameter", "Real")])
    n_inputs = len([v for v in description(model).of("input", "Real")])
    assert tried == 2 * n_parameters + 3 * n_inputs


def _one_refused_value_sets_nothing(model):
    fmu = Instance(model)
    names = [v.name for v in description(model).of("input", "Real")][:3]
    assert fmu.initialize() == fmi2OK
    before = fmu.get(names)
    assert fmu.set_reals(names, [0.25, math.nan, 0.5]) == fmi2Error
    assert fmu.get(names) == before  # all or nothing
    fmu.free()


@pytest.mark.parametrize("model", MODELS)
def test_a_refused_value_in_a_vector_call_sets_none_of_it(model):
    isolated(_one_refused_value_sets_nothing, model)


def _parameters_and_outputs_are_not_settable_while_stepping(model):
    fmu = Instance(model)
    assert fmu.initialize() == fmi2OK
    mark = fmu.mark()
    mu = qualified(model, "plant", "mu")
    assert fmu.set({mu: 1.0}) == fmi2Error
    assert f"fmi2SetReal: {mu} (a parameter) cannot be set in state stepComplete" in fmu.errors_since(mark)
    fmu.free()
    fmu = Instance(model)
    output = real_outputs(model)[0]
    mark = fmu.mark()
    assert fmu.set({output: 1.0}) == fmi2Error
    assert f"fmi2SetReal: {output} (an output) cannot be set in state instantiated" in fmu.errors_since(mark)
    fmu.free()


@pytest.mark.parametrize("model", ALL_FMUS)
def test_parameters_while_stepping_and_outputs_are_not_settable(model):
    isolated(_parameters_and_outputs_are_not_settable_while_stepping, model)


# ---------------------------------------------------------------- part 3: bad inputs and calls while stepping

def _stepping(model, parameters=None, stop=None, steps=3):
    fmu = Instance(model)
    assert fmu.initialize(parameters, stop=stop) in (fmi2OK, fmi2Warning), fmu.messages
    time = 0.0
    for _ in range(steps):
        assert fmu.step(time, 0.1) == fmi2OK, fmu.messages
        time += 0.1
    return fmu, time


BAD_INPUTS = [(PLANT, f"M_c[{i}]", None) for i in (1, 2, 3)] + [
    (CONTROLLER, name, {"law": law}) for law, names in
    ((1, vector("Phi", 3)), (2, vector("Lambda", 4)), (3, vector("q", 3)), (4, vector("sigma", 3)))
    for name in names] + [(CONTROLLER, name, None) for name in vector("omega", 3)]


def _non_finite_input_while_stepping(model, name, parameters, spelling):
    fmu, time = _stepping(model, parameters)
    good = 1.0 if name == "Lambda[1]" else 0.0004  # keeps the measured quaternion a unit one
    assert fmu.set({name: good}) == fmi2OK
    outputs, blob = _before(fmu)
    mark = fmu.mark()
    assert fmu.set({name: NON_FINITE[spelling]}) == fmi2Error
    assert f"fmi2SetReal: {name} = {spelling} is not a finite number" in fmu.errors_since(mark)
    assert fmu.get([name]) == [good]
    _kept(fmu, outputs, blob)
    # no step from the error state, but the state saved before the refusal restores
    assert fmu.step(time, 0.1) == fmi2Error
    fmu.free()


@pytest.mark.parametrize("model, name, parameters", BAD_INPUTS, ids=[f"{m}-{n}" for m, n, _ in BAD_INPUTS])
@pytest.mark.parametrize("spelling", list(NON_FINITE))
def test_non_finite_input_while_stepping_is_refused_and_the_state_kept(model, name, parameters, spelling):
    isolated(_non_finite_input_while_stepping, model, name, parameters, spelling)


def _recovery_after_a_refused_input(model):
    """The run that met a refused input and went back to a saved state continues
    exactly as a run that never met it."""
    name = "M_c[1]" if model == PLANT else "omega[1]"
    clean, time = _stepping(model)
    status, saved = clean.get_state()
    assert status == fmi2OK
    reference = []
    for k in range(5):
        assert clean.set({name: 0.001 * k}) == fmi2OK and clean.step(time + 0.1 * k, 0.1) == fmi2OK
        reference.append(clean.get(real_outputs(model)))
    assert clean.set_state(saved) == fmi2OK
    assert clean.set({name: math.inf}) == fmi2Error
    assert clean.set_state(saved) == fmi2OK  # fmi2SetFMUstate is allowed in the error state
    again = []
    for k in range(5):
        assert clean.set({name: 0.001 * k}) == fmi2OK and clean.step(time + 0.1 * k, 0.1) == fmi2OK
        again.append(clean.get(real_outputs(model)))
    assert [[v.hex() for v in row] for row in again] == [[v.hex() for v in row] for row in reference]
    clean.free()


@pytest.mark.parametrize("model", MODELS)
def test_recovery_from_a_refused_input_through_a_saved_state(model):
    isolated(_recovery_after_a_refused_input, model)


def _connected_inputs_of_the_loop_are_refused(model):
    """The parts' inputs are connected inside the loop and reported as outputs: fmi2SetReal
    refuses each, by its prefixed name, in every state, and the instance is kept."""
    connected = [f"{part}.{v.name}" for part, own in (("plant", PLANT), ("controller", CONTROLLER))
                 for v in description(own).of("input", "Real")]
    assert len(connected) == 19 and all(description(model).variables[name].causality == "output"
                                        for name in connected)
    for name in connected:
        for state in ("instantiated", "initializationMode", "stepComplete"):
            fmu = Instance(model)
            if state != "instantiated":
                assert fmu.setup(0.0, 10.0) == fmi2OK and fmu.enter() == fmi2OK
            if state == "stepComplete":
                assert fmu.exit() == fmi2OK and fmu.step(0.0, 0.1) == fmi2OK
                outputs, blob = _before(fmu)
            mark = fmu.mark()
            assert fmu.set({name: 0.25}) == fmi2Error
            assert f"fmi2SetReal: {name} (an output) cannot be set in state {state}" in fmu.errors_since(mark)
            if state == "stepComplete":
                _kept(fmu, outputs, blob)
            fmu.free()
    return len(connected)


@pytest.mark.parametrize("model", LOOPS)
def test_connected_inputs_of_the_loop_are_not_settable(model):
    assert isolated(_connected_inputs_of_the_loop_are_refused, model) == 19


def _quaternion_input_far_from_unit(value, expected):
    fmu, time = _stepping(CONTROLLER, {"law": 2})
    norm = math.sqrt(sum(x * x for x in value))
    assert fmu.set_reals(vector("Lambda", 4), value) == fmi2OK  # a finite input is taken ...
    blob = fmu.snapshot()
    mark = fmu.mark()
    status, _ = fmu.get_reals(["M_c[1]", "M_c[2]", "M_c[3]"])
    if expected == "accepted":
        assert status == fmi2OK, fmu.messages_since(mark)
        assert fmu.step(time, 0.1) == fmi2OK
        return
    assert status == fmi2Error  # ... and refused when the law reads it
    errors = fmu.errors_since(mark)
    assert f"input |Lambda| = {norm:g} is farther than 0.001 from 1: not an attitude quaternion" in errors, errors
    assert "fmi2GetReal: the outputs cannot be computed" in errors
    # the refused evaluation wrote nothing: model data and time as before the call
    header_before, data_before = blob_parts(blob)
    header_after, data_after = blob_parts(fmu.snapshot())
    assert header_after["time"] == header_before["time"]
    assert data_after == data_before
    assert fmu.step(time, 0.1) == fmi2Error  # the error state
    fmu.free()


@pytest.mark.parametrize("value, expected", [
    ([2.0, 0.0, 0.0, 0.0], "refused"), ([0.0, 0.0, 0.0, 0.0], "refused"), ([0.5, 0.5, 0.0, 0.0], "refused"),
    ([1.0011, 0.0, 0.0, 0.0], "refused"), ([0.9989, 0.0, 0.0, 0.0], "refused"),
    ([1.0009, 0.0, 0.0, 0.0], "accepted"), ([0.0, 0.0, -0.9991, 0.0], "accepted"),
])
def test_controller_quaternion_input_far_from_unit_norm(value, expected):
    isolated(_quaternion_input_far_from_unit, value, expected)


def g17(x):
    """x as the FMU prints times (%.17g)."""
    return "%.17g" % x


def _bad_step(model, kind):
    stop = 1.0 if kind.startswith("past stop") else None
    fmu, time = _stepping(model, stop=stop, steps=9 if stop else 3)
    outputs, blob = _before(fmu)
    t, h, message = {
        "later point": (time + 0.05, 0.1, f"fmi2DoStep: currentCommunicationPoint = {g17(time + 0.05)} does not "
                                          f"match the FMU time {g17(time)}"),
        "earlier point": (0.0, 0.1, f"fmi2DoStep: currentCommunicationPoint = 0 does not match the FMU time {g17(time)}"),
        "NaN point": (math.nan, 0.1, f"fmi2DoStep: currentCommunicationPoint = nan does not match the FMU time "
                                     f"{g17(time)}"),
        "zero step": (time, 0.0, "fmi2DoStep: communicationStepSize = 0 must be > 0"),
        "negative step": (time, -0.1, "fmi2DoStep: communicationStepSize = -0.1 must be > 0"),
        "NaN step": (time, math.nan, "fmi2DoStep: communicationStepSize = nan must be > 0"),
        "infinite step": (time, math.inf, "fmi2DoStep: communicationStepSize = inf must be > 0"),
        "past stop": (time, 0.2, f"fmi2DoStep: a step to t = {g17(time + 0.2)} goes past stopTime = 1"),
        "past stop, far": (time, 100.0, f"fmi2DoStep: a step to t = {g17(time + 100.0)} goes past stopTime = 1"),
    }[kind]
    mark = fmu.mark()
    assert fmu.step(t, h) == fmi2Error
    errors = fmu.errors_since(mark)
    assert any(text.startswith(message) for text in errors), (message, errors)
    _kept(fmu, outputs, blob)
    assert fmu.step(time, 0.1) == fmi2Error  # the error state
    fmu.free()


@pytest.mark.parametrize("model", ALL_FMUS)
@pytest.mark.parametrize("kind", ["later point", "earlier point", "NaN point", "zero step", "negative step",
                                  "NaN step", "infinite step", "past stop", "past stop, far"])
def test_bad_communication_step_is_refused_and_the_state_kept(model, kind):
    isolated(_bad_step, model, kind)


def _steps_to_the_stop_time(model):
    fmu, time = _stepping(model, stop=1.0, steps=9)  # t = 0.9 (rounded)
    assert fmu.step(time, 1.0 - time) == fmi2OK  # exactly to stopTime
    status, now = fmu.real_status()
    assert status == fmi2OK and now == pytest.approx(1.0, abs=1e-15)
    fmu.free()
    fmu, time = _stepping(model, steps=3)  # no stop time: any step
    assert fmu.step(time, 1e3 if model == CONTROLLER else 5.0) == fmi2OK
    fmu.free()


@pytest.mark.parametrize("model", ALL_FMUS)
def test_a_step_to_the_stop_time_and_without_one_is_accepted(model):
    isolated(_steps_to_the_stop_time, model)


def _bad_experiment(model, start, stop):
    fmu = Instance(model)
    mark = fmu.mark()
    assert fmu.setup(start, stop) == fmi2Error
    assert any(text.startswith("fmi2SetupExperiment: startTime = ") for text in fmu.errors_since(mark))
    fmu.free()


@pytest.mark.parametrize("model", ALL_FMUS)
@pytest.mark.parametrize("start, stop", [(math.nan, None), (math.inf, None), (1.0, 0.5), (0.0, math.nan),
                                         (0.0, math.inf)])
def test_bad_experiment_times_are_refused(model, start, stop):
    isolated(_bad_experiment, model, start, stop)


def _bad_value_references(model):
    fmu = Instance(model)
    assert fmu.initialize() == fmi2OK
    n = len(description(model).variables)
    real = ctypes.c_double()
    for vr, message in [(n, f"value reference {n} is not a Real variable of {description(model).identifier}"),
                        (2**32 - 1, "value reference 4294967295 is not a Real variable"),
                        (fmu.vr(qualified(model, "plant", "referenceFrame")), "is not a Real variable")]:
        mark = fmu.mark()
        assert fmu.dll.fmi2GetReal(fmu.c, vr_array([vr]), 1, ctypes.byref(real)) == fmi2Error
        assert any(message in text for text in fmu.errors_since(mark)), fmu.messages_since(mark)
        assert fmu.reset() == fmi2OK and fmu.initialize() == fmi2OK
    mark = fmu.mark()
    assert fmu.dll.fmi2GetReal(fmu.c, None, 1, ctypes.byref(real)) == fmi2Error
    assert "fmi2GetReal: vr[] or value[] is NULL" in fmu.errors_since(mark)
    fmu.free()


@pytest.mark.parametrize("model", ALL_FMUS)
def test_bad_value_references_and_null_arrays_are_refused(model):
    isolated(_bad_value_references, model)


# ---------------------------------------------------------------- part 9: logging

def _errors_reach_the_logger_with_logging_off(model):
    fmu = Instance(model, logging_on=False)
    assert not any(status == fmi2OK for status, _, _ in fmu.messages)  # no debug message
    assert fmu.terminate() == fmi2Error  # illegal in instantiated
    assert ("logStatusError" in {c for _, c, _ in fmu.messages}
            and "fmi2Terminate: illegal call in state instantiated" in [t for _, _, t in fmu.messages])
    assert fmu.reset() == fmi2OK
    assert fmu.initialize({qualified(model, "plant", "mu"): -1.0}) == fmi2Error
    assert any("mu = -1 must be > 0" in t for t in fmu.errors_since(0))
    fmu.free()
    # with loggingOn the debug messages come too, under logDebug
    fmu = Instance(model, logging_on=True)
    assert any(status == fmi2OK and category == "logDebug" for status, category, _ in fmu.messages)
    fmu.free()


@pytest.mark.parametrize("model", ALL_FMUS)
def test_errors_reach_the_logger_when_logging_is_off(model):
    isolated(_errors_reach_the_logger_with_logging_off, model)


def _debug_categories(model):
    fmu = Instance(model, logging_on=True)
    categories = (ctypes.c_char_p * 1)(b"logStatusError")
    assert fmu.dll.fmi2SetDebugLogging(fmu.c, 1, 1, categories) == fmi2OK
    mark = fmu.mark()
    assert fmu.initialize() == fmi2OK
    assert fmu.step(0.0, 0.1) == fmi2OK
    assert fmu.messages_since(mark) == []  # logDebug is off
    assert fmu.step(5.0, 0.1) == fmi2Error
    assert [c for _, c, _ in fmu.messages_since(mark)] == ["logStatusError"]
    # an unknown category: a warning naming it; its '%' reach the logger as text, not as a format
    odd = (ctypes.c_char_p * 2)(b"noSuchCategory %s %n 100%", None)
    mark = fmu.mark()
    assert fmu.dll.fmi2SetDebugLogging(fmu.c, 1, 2, odd) == fmi2Warning
    texts = [t for _, _, t in fmu.messages_since(mark)]
    assert "fmi2SetDebugLogging: unknown log category 'noSuchCategory %s %n 100%'" in texts, texts
    assert "fmi2SetDebugLogging: unknown log category '(null)'" in texts
    mark = fmu.mark()
    assert fmu.dll.fmi2SetDebugLogging(fmu.c, 1, 3, None) == fmi2Error
    assert "fmi2SetDebugLogging: categories[] is NULL" in fmu.errors_since(mark)
    fmu.free()


@pytest.mark.parametrize("model", ALL_FMUS)
def test_debug_log_categories(model):
    isolated(_debug_categories, model)


def _null_logger_and_environment(model):
    # a NULL logger: the instance works and its errors go nowhere, without crashing
    fmu = Instance(model, logger=False, logging_on=True)
    assert fmu.c
    assert fmu.terminate() == fmi2Error
    assert fmu.reset() == fmi2OK
    assert fmu.initialize({"tau" if model == CONTROLLER else qualified(model, "plant", "mu"): -1.0}) == fmi2Error
    assert fmu.reset() == fmi2OK and fmu.initialize() == fmi2OK and fmu.step(0.0, 0.1) == fmi2OK
    assert fmu.step(1.0, 0.1) == fmi2Error
    fmu.free()
    assert Instance(model, logger=False, guid="{not the GUID}").c is None
    assert Instance(model, logger=False, name="").c is None
    # a NULL componentEnvironment is handed back to the logger as it is
    environments = []

    def log(environment, name, status, category, message):
        environments.append(environment)

    logger = LOGGER(log)
    callbacks = CallbackFunctions(logger, ALLOCATE(), FREE(), None, None)
    dll = library(model)
    guid = description(model).guid.encode()
    c = dll.fmi2Instantiate(b"env", fmi2CoSimulation, guid, f"file://{unpacked(model)}".encode(),
                            ctypes.byref(callbacks), 0, 1)
    assert c
    assert dll.fmi2Terminate(c) == fmi2Error
    dll.fmi2FreeInstance(c)
    assert dll.fmi2Instantiate(b"env", fmi2CoSimulation, b"{wrong}", None, ctypes.byref(callbacks), 0, 0) is None
    assert environments and all(e is None for e in environments)
    # no callback struct at all
    assert dll.fmi2Instantiate(b"none", fmi2CoSimulation, guid, None, None, 0, 0) is None


@pytest.mark.parametrize("model", ALL_FMUS)
def test_null_logger_and_null_environment_are_handled(model):
    isolated(_null_logger_and_environment, model)


def _instantiate_refusals(model):
    cases = {"name": dict(name=None), "empty name": dict(name=""), "GUID": dict(guid="{00000000-0000}"),
             "unknown fmuType": dict(fmu_type=2)}
    expected = {"name": "fmi2Instantiate: instanceName is empty", "empty name": "fmi2Instantiate: instanceName is empty",
                "GUID": "fmi2Instantiate: fmuGUID does not match",
                "unknown fmuType": "fmuType is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"}
    for key, arguments in cases.items():
        fmu = Instance(model, **arguments)
        assert fmu.c is None, key
        assert any(status == fmi2Error and expected[key] in text for status, _, text in fmu.messages), fmu.messages


@pytest.mark.parametrize("model", ALL_FMUS)
def test_instantiate_refuses_bad_arguments_with_a_message(model):
    isolated(_instantiate_refusals, model)


def test_discards_are_logged_under_their_category():
    def case():
        fmu = Instance(PLANT)
        assert fmu.initialize({"parameterization": 1, "referenceFrame": 2, "gravityGradient": False,
                               "Phi_start[1]": 1.5, "omega_start[1]": 1.0}) == fmi2OK
        mark = fmu.mark()
        assert fmu.step(0.0, 0.1) == fmi2Discard
        assert {c for s, c, _ in fmu.messages_since(mark)} == {"logStatusDiscard"}
        fmu.free()
    isolated(case)


def _long_texts(model):
    long_name = "n" * 100_000
    fmu = Instance(model, name=long_name, logging_on=True)
    assert fmu.c
    category = (ctypes.c_char_p * 1)(b"%" * 5000)
    assert fmu.dll.fmi2SetDebugLogging(fmu.c, 1, 1, category) == fmi2Warning
    text = fmu.messages[-1][2]
    assert text.startswith("fmi2SetDebugLogging: unknown log category '%%%%") and len(text) < 2048
    assert fmu.initialize() == fmi2OK and fmu.step(0.0, 0.1) == fmi2OK
    fmu.free()


@pytest.mark.parametrize("model", ALL_FMUS)
def test_very_long_names_and_categories_are_handled(model):
    isolated(_long_texts, model)


# ---------------------------------------------------------------- finite inputs and parameters, non-finite results
# Every value here is finite and accepted by fmi2SetReal and the initialisation checks, but
# overflows inside the model. The standard's contract is that fmi2OK means usable results:
# the FMU must either refuse (fmi2Discard / fmi2Error, with a message, state kept) or
# produce finite outputs. The plant refuses a step whose state is not finite; the generic
# layer refuses non-finite outputs when they are computed (docs/ROBUSTNESS.md).

def _overflowing(model, parameters, inputs):
    fmu = Instance(model)
    status = fmu.initialize(parameters)
    names = real_outputs(model)
    if status <= fmi2Warning:
        status, outputs = fmu.get_reals(names)
    if status > fmi2Warning:
        return "refused at initialisation", fmu.errors_since(0)
    assert all(math.isfinite(v) for v in outputs), f"initialisation returned {status} with non-finite outputs"
    before = fmu.get(names)
    assert fmu.set(inputs) == fmi2OK
    mark = fmu.mark()
    status = fmu.step(0.0, 0.1)
    if status in (fmi2Discard, fmi2Error):
        assert fmu.messages_since(mark)
        status_after, after = fmu.get_reals(names)
        if status == fmi2Discard:
            assert after == before or all(math.isfinite(v) for v in after)
        return "refused the step", [t for _, _, t in fmu.messages_since(mark)]
    status, after = fmu.get_reals(names)
    assert all(math.isfinite(v) for v in after), f"fmi2DoStep and fmi2GetReal returned {status} with non-finite outputs"
    return "finite", None


OVERFLOWS = [
    pytest.param(PLANT, {"parameterization": 1}, {"M_c[1]": 1e300, "M_c[2]": 1e300}, id="plant-euler-torque-1e300"),
    pytest.param(PLANT, {"parameterization": 3}, {"M_c[1]": 1e300, "M_c[2]": 1e300}, id="plant-rodrigues-torque-1e300"),
    pytest.param(PLANT, {"parameterization": 2}, {"M_c[1]": 1e300, "M_c[2]": 1e300}, id="plant-quaternion-torque-1e300"),
    pytest.param(PLANT, {"parameterization": 4}, {"M_c[1]": 1e300, "M_c[2]": 1e300}, id="plant-mrp-torque-1e300"),
    pytest.param(PLANT, {"R": 1e-100}, {}, id="plant-R-1e-100"),
    pytest.param(CONTROLLER, {"tau": 1e-320}, {"Phi[1]": 0.1}, id="controller-tau-1e-320"),
    pytest.param(CONTROLLER, {"program": True, "Phi_amplitude[2]": 0.1, "Phi_period[2]": 1e-200}, {},
                 id="controller-period-1e-200"),
    pytest.param(CONTROLLER, {"law": 2}, {"omega[1]": 1e300, "omega[2]": 1e300}, id="controller-rate-1e300"),
    *[pytest.param(loop, parameters, {}, id=f"{loop}-{name}") for loop in LOOPS for name, parameters in (
        ("R-1e-100", {"plant.R": 1e-100}), ("tau-1e-320", {"controller.tau": 1e-320}),
        ("rate-1e300", {"plant.omega_start[1]": 1e300, "plant.omega_start[2]": 1e300}))],
]


@pytest.mark.parametrize("model, parameters, inputs", OVERFLOWS)
def test_finite_values_that_overflow_are_refused_or_give_finite_outputs(model, parameters, inputs):
    isolated(_overflowing, model, parameters, inputs)
