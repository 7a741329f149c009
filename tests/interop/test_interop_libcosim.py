"""libcosim (Open Simulation Platform) through libcosimpy 0.0.6.

Install: scripts/install-engines.sh (pip install libcosimpy==0.0.6). Runs the FMUs in a
libcosim fixed-step execution built through the C API (add_local_slave, *_initial_value,
connect_real_variables) and from an SSP (CosimExecution.from_ssp_file), and compares
with fmpy. libcosim ignores Enumeration variables, so the FMUs are loaded as copies whose
Enumerations are declared Integer (interop_common.enumerations_as_integers).
"""

from __future__ import annotations

import numpy as np
import pytest

import interop_common as ic

ic.import_engine("libcosimpy.CosimExecution", "libcosimpy not installed: run scripts/install-engines.sh")
from libcosimpy.CosimEnums import CosimVariableCausality, CosimVariableType  # noqa: E402
from libcosimpy.CosimExecution import CosimExecution  # noqa: E402
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level  # noqa: E402
from libcosimpy.CosimObserver import CosimObserver  # noqa: E402
from libcosimpy.CosimSlave import CosimLocalSlave  # noqa: E402

ENGINE = "libcosim"
#: the ordering libcosim's fixed_step_algorithm was found to use (see docs/INTEROP.md)
EXPECTED_ORDERING = "jacobi"

log_output_level(CosimLogLevel.ERROR)


def _set_initial(execution, index, variable, value):
    vr = variable.reference
    kind = CosimVariableType(variable.type)
    if kind == CosimVariableType.REAL:
        ok = execution.real_initial_value(index, vr, float(value))
    elif kind == CosimVariableType.INTEGER:
        ok = execution.integer_initial_value(index, vr, int(value))
    elif kind == CosimVariableType.BOOLEAN:
        ok = execution.boolean_initial_value(index, vr, bool(value))
    else:
        ok = execution.string_initial_value(index, vr, str(value))
    assert ok, f"libcosim refused the initial value {variable.name.decode()} = {value!r}"


def _observe(execution, indices: dict, record: dict, steps: int, step: float) -> dict:
    """Step `execution` `steps` times and return {instance: trajectory of record[instance]}.

    Values at t_k (k >= 1) come from a last-value observer read after each step; t_0 from
    a time-series observer (step 0 is the sample taken after initialisation).
    NB libcosimpy 0.0.6's time_series_real_samples drops the last sample it is asked for
    (it trims by counting step numbers equal to 0, which step 0 itself is), so it is
    asked for two samples from step 0 and returns one.
    """
    last = CosimObserver.create_last_value()
    series = CosimObserver.create_time_series()
    assert execution.add_observer(last) and execution.add_observer(series)
    refs = {}
    for inst, names in record.items():
        by_name = {v.name.decode(): v for v in execution.slave_variables(indices[inst])}
        refs[inst] = [by_name[n].reference for n in names]
        for vr in refs[inst]:
            assert series.start_time_series(indices[inst], vr, CosimVariableType.REAL)
    rows = {inst: [] for inst in record}
    times = []
    for _ in range(steps):
        assert execution.step(), f"libcosim step failed: {execution.status()}"
        times.append(execution.status().current_time * 1e-9)
        for inst in record:
            rows[inst].append(last.last_real_values(indices[inst], refs[inst]))
    out = {}
    for inst, names in record.items():
        first = []
        for vr in refs[inst]:
            t, s, v = series.time_series_real_samples(indices[inst], vr, from_step=0, sample_count=2)
            assert s[:1] == [0] and t[:1] == [0], "no step-0 sample from the time-series observer"
            first.append(v[0])
        data = np.array([first] + rows[inst], dtype=float)
        traj = {"time": np.array([0.0] + times)}
        traj.update({n: data[:, j] for j, n in enumerate(names)})
        out[inst] = traj
    return out


def run(instances: dict, connections: list, record: dict, steps: int, step: float = ic.H) -> dict:
    """libcosim execution built through the API.

    instances: {name: (fmu_path, {variable: value})} (parameters and input values);
    connections: [(from_instance, output, to_instance, input)], Real;
    record: {instance: [Real variable names]}. Returns {instance: trajectory}.
    """
    execution, indices, _slaves = build(instances, connections, step)
    return _observe(execution, indices, record, steps, step)


def build(instances: dict, connections: list, step: float = ic.H):
    """The libcosim execution of `instances` and `connections` (as in run), not yet stepped:
    (execution, {instance: slave index}, the slaves, to keep alive as long as it)."""
    tmp = ic.scratch_dir("libcosim")
    execution = CosimExecution.from_step_size(step_size=int(round(step * 1e9)))
    indices, slaves = {}, []
    for name, (path, values) in instances.items():
        copy = ic.enumerations_as_integers(path, tmp / name)
        slave = CosimLocalSlave(fmu_path=str(copy), instance_name=name)
        slaves.append(slave)  # keep alive
        indices[name] = execution.add_local_slave(slave)
        assert indices[name] >= 0, f"libcosim could not load {copy}"
        by_name = {v.name.decode(): v for v in execution.slave_variables(indices[name])}
        for vname, value in ic.typed(path, values).items():
            _set_initial(execution, indices[name], by_name[vname], value)
    for a, av, b, bv in connections:
        va = {v.name.decode(): v for v in execution.slave_variables(indices[a])}[av]
        vb = {v.name.decode(): v for v in execution.slave_variables(indices[b])}[bv]
        rc = execution.connect_real_variables(indices[a], va.reference, indices[b], vb.reference)
        assert rc == 0, f"libcosim refused the connection {a}.{av} -> {b}.{bv}"
    return execution, indices, slaves


def run_ssp(ssp_path, record: dict, steps: int, step: float = ic.H) -> dict:
    """libcosim execution loaded from an SSP (folder or .ssp) with a fixed step."""
    execution = CosimExecution.from_ssp_file(ssp_path=str(ssp_path), step_size=int(round(step * 1e9)))
    indices = {inst: execution.slave_index_from_instance_name(inst) for inst in record}
    assert None not in indices.values(), f"instances {list(record)} not all in {ssp_path}"
    return _observe(execution, indices, record, steps, step)


def run_archive(archive, parameters: dict, steps: int) -> tuple[dict, dict]:
    """libcosim execution of the .ssp `archive` as it is (its step from its
    com.opensimulationplatform annotation): `steps` steps, stopping early when a step fails.

    parameters: {instance: {variable: SSV type}} to read back after the first step (the
    execution initializes on it). Returns ({instance: {name: value, or None when libcosim
    has no such variable}}, trajectory of every Real output with "controller." before a
    controller output whose name the plant has). For ic.isolated: a libcosim panic aborts
    its process.
    """
    execution = CosimExecution.from_ssp_file(ssp_path=str(archive))
    indices = {inst: execution.slave_index_from_instance_name(inst) for inst in parameters}
    variables = {inst: {v.name.decode(): v for v in execution.slave_variables(index)}
                 for inst, index in indices.items()}
    outputs = {inst: [name for name, v in found.items()
                      if CosimVariableCausality(v.causality) == CosimVariableCausality.OUTPUT
                      and CosimVariableType(v.type) == CosimVariableType.REAL]
               for inst, found in variables.items()}
    series = CosimObserver.create_time_series(buffer_size=steps + 10)
    last = CosimObserver.create_last_value()
    assert execution.add_observer(series) and execution.add_observer(last)
    for inst, names in outputs.items():
        for name in names:
            assert series.start_time_series(indices[inst], variables[inst][name].reference,
                                            CosimVariableType.REAL)
    first_step_done = execution.step(1)
    read_back = {inst: {name: _last_value(last, indices[inst], variables[inst].get(name))
                        for name in names} for inst, names in parameters.items()}
    if first_step_done and steps > 1:
        execution.step(steps - 1)
    # the time-series observer holds steps 0..k; libcosimpy 0.0.6 returns all but the last
    # of them (see _observe): the last-value observer gives that one, when it is later
    now = execution.status().current_time
    traj = {}
    for inst, names in outputs.items():
        for name in names:
            vr = variables[inst][name].reference
            times, _, values = series.time_series_real_samples(indices[inst], vr, from_step=0,
                                                               sample_count=steps + 1)
            times, values = list(times), list(values)
            if not times or now > times[-1]:
                times.append(now)
                values += last.last_real_values(indices[inst], [vr])
            key = f"controller.{name}" if inst == "controller" and name in outputs["plant"] else name
            traj[key] = np.array(values, dtype=float)
            traj["time"] = np.array(times, dtype=float) * 1e-9
    return read_back, traj


def _last_value(observer, index, variable):
    if variable is None:
        return None
    kind = CosimVariableType(variable.type)
    if kind == CosimVariableType.REAL:
        return observer.last_real_values(index, [variable.reference])[0]
    if kind == CosimVariableType.INTEGER:
        return observer.last_integer_values(index, [variable.reference])[0]
    if kind == CosimVariableType.BOOLEAN:
        return bool(observer.last_boolean_values(index, [variable.reference])[0])
    return observer.last_string_values(index, [variable.reference])[0]


def closed_loop(steps: int = ic.CLOSED_LOOP_STEPS, step: float = ic.H) -> dict:
    """The closed-loop scenario in libcosim: one trajectory (plant outputs, and the
    controller's outputs prefixed "controller." where the names clash)."""
    plant, ctrl = ic.fmu(ic.PLANT), ic.fmu(ic.CONTROLLER)
    res = run({"plant": (plant, ic.PLANT_CLOSED_LOOP), "controller": (ctrl, ic.CONTROLLER_CLOSED_LOOP)},
              ic.closed_loop_connections(),
              {"plant": ic.outputs_of(plant), "controller": ic.outputs_of(ctrl)}, steps, step)
    return _merge(res, ic.outputs_of(plant))


def closed_loop_from_ssp(steps: int = ic.CLOSED_LOOP_STEPS, step: float = ic.H, packed=True) -> dict:
    """The closed loop from its .ssp (ic.closed_loop_export), or that archive unpacked."""
    plant, ctrl = ic.fmu(ic.PLANT), ic.fmu(ic.CONTROLLER)
    tmp = ic.scratch_dir("libcosim-ssp")
    archive = ic.closed_loop_export("ssp", tmp, steps, step)
    path = archive if packed else ic.unpacked(archive, tmp / "unpacked")
    res = run_ssp(path, {"plant": ic.outputs_of(plant), "controller": ic.outputs_of(ctrl)}, steps, step)
    return _merge(res, ic.outputs_of(plant))


def _merge(res: dict, plant_outputs) -> dict:
    traj = dict(res["plant"])
    for n, v in res["controller"].items():
        if n == "time":
            continue
        traj[f"controller.{n}" if n in plant_outputs else n] = v
    return traj


# ------------------------------------------------------------------ tests





@pytest.mark.parametrize("packed", [True, False], ids=["ssp-archive", "ssp-folder"])
def test_closed_loop_from_ssp_equals_api(packed):
    api = closed_loop(steps=50)
    ssp = closed_loop_from_ssp(steps=50, packed=packed)
    ic.assert_matches(ssp, api, what=f"{ENGINE} from SSP vs API")
