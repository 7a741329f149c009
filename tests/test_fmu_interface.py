"""Both FMUs as an importer sees them: valid FMUs whose every variable can be
read, and every settable one set, in the states the standard allows."""
import fmpy
import pytest
from fmpy.validation import validate_fmu

from orchestration.fmus import fmu_path
from single_fmu import SingleFmu

MODELS = ["SpacecraftPlant", "AttitudeController"]


@pytest.mark.parametrize("model", MODELS)
def test_fmpy_validate_finds_no_problem(model):
    assert validate_fmu(str(fmu_path(model))) == []


@pytest.mark.parametrize("model", MODELS)
def test_every_variable_is_read_and_every_settable_one_set(model):
    fmu = SingleFmu(model)
    description = fmu.description
    parameters = [v for v in description.modelVariables if v.causality == "parameter"]
    inputs = [v for v in description.modelVariables if v.causality == "input"]
    # parameters and inputs to their own start values, in the instantiated state
    fmu.set({v.name: _start(v) for v in parameters + inputs})
    fmu.slave.setupExperiment(startTime=0.0)
    fmu.slave.enterInitializationMode()
    fmu.slave.exitInitializationMode()
    values = {v.name: _get(fmu, v) for v in description.modelVariables}
    for v in parameters + inputs:
        assert values[v.name] == _start(v), v.name
    # inputs stay settable while stepping
    fmu.set({v.name: _start(v) for v in inputs})
    fmu.step(0.0, 0.1)  # fmpy raises on a status above fmi2Warning
    fmu.close()


@pytest.mark.parametrize("model", MODELS)
def test_model_structure_lists_every_output(model):
    description = fmpy.read_model_description(str(fmu_path(model)))
    outputs = {v.name for v in description.modelVariables if v.causality == "output"}
    assert {u.variable.name for u in description.outputs} == outputs
    assert {u.variable.name for u in description.initialUnknowns} == outputs


def test_controller_torque_depends_directly_on_the_measurement():
    description = fmpy.read_model_description(str(fmu_path("AttitudeController")))
    torque = next(u for u in description.outputs if u.variable.name == "M_c[1]")
    assert {v.name for v in torque.dependencies} >= {"Phi[1]", "Lambda[1]", "omega[3]"}
    plant = fmpy.read_model_description(str(fmu_path("SpacecraftPlant")))
    assert all(u.dependencies == [] for u in plant.outputs)


ATTITUDE_INPUTS = [f"{name}[{i}]" for name, n in (("Phi", 3), ("Lambda", 4), ("q", 3), ("sigma", 3))
                   for i in range(1, n + 1)]
RATE_INPUTS = [f"omega[{i}]" for i in (1, 2, 3)]
#: the inputs each output depends on directly (the groups of the variable tables):
#: the laws (31), (35), (37), (41), (45), (47) read the attitude and the rate
DIRECT_INPUTS = {
    "SpacecraftPlant": {},      # its outputs are its state: no input reaches them directly
    "AttitudeController": {"M_c": ATTITUDE_INPUTS + RATE_INPUTS, "omega_c": ATTITUDE_INPUTS,
                           "omega_c_dot": ATTITUDE_INPUTS + RATE_INPUTS, "V_c": ATTITUDE_INPUTS,
                           "V_d": ATTITUDE_INPUTS + RATE_INPUTS, "attitudeError": ATTITUDE_INPUTS,
                           "Phi_s": []},
    "AttitudeLoop": {},         # no inputs
}


@pytest.mark.parametrize("model", sorted(DIRECT_INPUTS))
def test_model_structure_dependencies(model):
    """Outputs list the inputs of their groups; InitialUnknowns (the same outputs) list
    those inputs and every parameter, the knowns the initial outputs are computed from,
    so that no importer assumes a dependency on every input (an absent attribute)."""
    description = fmpy.read_model_description(str(fmu_path(model)))
    parameters = {v.name for v in description.modelVariables if v.causality == "parameter"}
    assert [u.variable.name for u in description.initialUnknowns] == [
        u.variable.name for u in description.outputs]
    for output, initial in zip(description.outputs, description.initialUnknowns):
        name = output.variable.name.split("[")[0]
        expected = set(DIRECT_INPUTS[model].get(name, []))
        assert output.dependencies is not None and initial.dependencies is not None, name
        assert {v.name for v in output.dependencies} == expected, output.variable.name
        assert {v.name for v in initial.dependencies} == expected | parameters, initial.variable.name


def _start(variable):
    if variable.type == "Real":
        return float(variable.start)
    if variable.type == "Boolean":
        return variable.start in ("true", True, "1")
    return int(variable.start)


def _get(fmu, variable):
    vr = [variable.valueReference]
    if variable.type == "Real":
        return fmu.slave.getReal(vr)[0]
    if variable.type == "Boolean":
        return bool(fmu.slave.getBoolean(vr)[0])
    return fmu.slave.getInteger(vr)[0]
