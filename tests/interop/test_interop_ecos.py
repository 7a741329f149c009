"""Ecos through ecospy 0.7.2 (its Python API, its SSP loader and its `ecos` CLI).

Install: scripts/install-engines.sh (pip install ecospy==0.7.2; Debian libtbb12; run bit
of the bundled `ecos`/`proxyfmu` executables). Ecos ignores Enumeration variables (it
warns "No variable named 'x' of type int registered" and does not apply the value), so the
FMUs are loaded as copies whose Enumerations are declared Integer.
"""

from __future__ import annotations

import os
import re
import subprocess
from pathlib import Path

import numpy as np

import interop_common as ic

ecospy = ic.import_engine("ecospy", "ecospy not installed (or its libtbb12 missing): "
                                   "run scripts/install-engines.sh")
from ecospy import EcosLib, EcosSimulation, EcosSimulationStructure  # noqa: E402

from orchestration.scenario import PARAMETER_SET as SCENARIO_SET, load_scenario  # noqa: E402

ENGINE = "ecos"
EXPECTED_ORDERING = "jacobi"
PARAMETER_SET = SCENARIO_SET   # the set of the exported .ssp files, applied by name

EcosLib.set_log_level("warn")


def _record(sim, record: dict, rows: dict):
    for inst, names in record.items():
        rows[inst].append([sim.get_real(f"{inst}::{n}") for n in names])


def _simulate(sim, record: dict, steps: int, parameter_set) -> dict:
    assert sim.init(parameter_set=parameter_set), f"ecos init failed: {EcosLib.get_last_error()}"
    rows = {inst: [] for inst in record}
    times = [sim.get_time()]
    _record(sim, record, rows)
    for _ in range(steps):
        times.append(sim.step())
        _record(sim, record, rows)
    sim.terminate()
    out = {}
    for inst, names in record.items():
        data = np.array(rows[inst], dtype=float)
        traj = {"time": np.array(times, dtype=float)}
        traj.update({n: data[:, j] for j, n in enumerate(names)})
        out[inst] = traj
    return out


def run(instances: dict, connections: list, record: dict, steps: int, step: float = ic.H) -> dict:
    """Ecos simulation built with EcosSimulationStructure (same arguments as
    test_interop_libcosim.run). Parameters and input values are one parameter set applied at init."""
    tmp = ic.scratch_dir("ecos")
    with EcosSimulationStructure() as structure:
        values = {}
        for name, (path, vals) in instances.items():
            structure.add_model(name, str(ic.enumerations_as_integers(path, tmp / name)))
            values.update({f"{name}::{k}": v for k, v in ic.typed(path, vals).items()})
        for a, av, b, bv in connections:
            structure.make_real_connection(f"{a}::{av}", f"{b}::{bv}")
        if values:
            structure.add_parameter_set(PARAMETER_SET, values)
        with EcosSimulation(structure=structure, step_size=step) as sim:
            return _simulate(sim, record, steps, PARAMETER_SET if values else None)


def run_ssp(ssp_path, record: dict, steps: int, step: float = ic.H) -> dict:
    with EcosSimulation(ssp_path=str(ssp_path), step_size=step) as sim:
        return _simulate(sim, record, steps, PARAMETER_SET)


def run_archive(archive, parameters: dict, steps: int) -> tuple[dict, dict]:
    """Ecos simulation of the .ssp `archive` as it is, its parameter set PARAMETER_SET
    applied at init, `steps` steps of the scenario's step (Ecos reads no step from an SSP:
    it is given, as `ecos simulate --stepSize` is).

    parameters: {instance: {variable: SSV type}} to read back after init. Returns
    ({instance: {name: value}}, trajectory of every Real output, "controller." before a
    controller output whose name the plant has). For ic.isolated.
    """
    getters = {"Real": "get_real", "Integer": "get_integer", "Boolean": "get_bool"}
    with EcosSimulation(ssp_path=str(archive), step_size=load_scenario(archive).step_size) as sim:
        assert sim.init(parameter_set=PARAMETER_SET), f"ecos init failed: {EcosLib.get_last_error()}"
        read_back = {inst: {name: getattr(sim, getters[kind])(f"{inst}::{name}")
                            for name, kind in names.items()}
                     for inst, names in parameters.items()}
        plant, ctrl = ic.outputs_of(ic.fmu(ic.PLANT)), ic.outputs_of(ic.fmu(ic.CONTROLLER))
        columns = [("plant", n, n) for n in plant] + [
            ("controller", n, f"controller.{n}" if n in plant else n) for n in ctrl]
        rows, times = [], [sim.get_time()]
        rows.append([sim.get_real(f"{inst}::{n}") for inst, n, _ in columns])
        for _ in range(steps):
            times.append(sim.step())
            rows.append([sim.get_real(f"{inst}::{n}") for inst, n, _ in columns])
        sim.terminate()
    data = np.array(rows, dtype=float)
    traj = {"time": np.array(times, dtype=float)}
    traj.update({key: data[:, j] for j, (_, _, key) in enumerate(columns)})
    return read_back, traj


def _merge(res: dict, plant_outputs) -> dict:
    traj = dict(res["plant"])
    for n, v in res["controller"].items():
        if n != "time":
            traj[f"controller.{n}" if n in plant_outputs else n] = v
    return traj


def closed_loop(steps: int = ic.CLOSED_LOOP_STEPS, step: float = ic.H) -> dict:
    """The closed-loop scenario in Ecos: one trajectory (as test_interop_libcosim.closed_loop)."""
    plant, ctrl = ic.fmu(ic.PLANT), ic.fmu(ic.CONTROLLER)
    res = run({"plant": (plant, ic.PLANT_CLOSED_LOOP), "controller": (ctrl, ic.CONTROLLER_CLOSED_LOOP)},
              ic.closed_loop_connections(),
              {"plant": ic.outputs_of(plant), "controller": ic.outputs_of(ctrl)}, steps, step)
    return _merge(res, ic.outputs_of(plant))


def closed_loop_ssp(tmp: Path, steps: int = ic.CLOSED_LOOP_STEPS) -> Path:
    """The closed loop's .ssp (ic.closed_loop_export)."""
    return ic.closed_loop_export("ssp", tmp, steps)


def closed_loop_from_ssp(steps: int = ic.CLOSED_LOOP_STEPS, step: float = ic.H) -> dict:
    plant, ctrl = ic.fmu(ic.PLANT), ic.fmu(ic.CONTROLLER)
    path = closed_loop_ssp(ic.scratch_dir("ecos-ssp"), steps)
    res = run_ssp(path, {"plant": ic.outputs_of(plant), "controller": ic.outputs_of(ctrl)}, steps, step)
    return _merge(res, ic.outputs_of(plant))


def ecos_cli() -> Path:
    exe = Path(ecospy.__file__).parent / "binaries" / "ecos"
    ic.require_engine(exe.is_file() and os.access(exe, os.X_OK),
                      f"{exe} missing or not executable: run scripts/install-engines.sh")
    return exe


def read_ecos_csv(path: Path) -> dict:
    """The CSV the ecos CLI writes: "iterations, time, <instance>::<variable>[REAL], ..."
    separated by ", " (a variable name such as J[1,2] holds a bare comma) and values
    printed with six decimals ("%f")."""
    lines = [ln for ln in path.read_text().splitlines() if ln.strip()]
    header = [h.strip() for h in lines[0].split(", ")]
    header = [re.sub(r"\[(REAL|INT|INTEGER|BOOL|BOOLEAN|STRING)\]$", "", h) for h in header]
    data = np.array([[float(x) for x in ln.split(",")] for ln in lines[1:]], dtype=float)
    assert data.shape[1] == len(header), f"{path}: {len(header)} names for {data.shape[1]} columns"
    return {h: data[:, j] for j, h in enumerate(header)}


# ------------------------------------------------------------------ tests





def test_closed_loop_from_ssp_equals_api():
    ic.assert_matches(closed_loop_from_ssp(steps=50), closed_loop(steps=50), what=f"{ENGINE} SSP vs API")


def test_cli_runs_the_ssp(tmp_path):
    exe = ecos_cli()
    ssp = closed_loop_ssp(tmp_path, steps=50)
    steps = 50
    proc = subprocess.run([str(exe), "simulate", "--path", str(ssp), "--stepSize", str(ic.H),
                           "--stopTime", str(steps * ic.H), "--parameterSet", PARAMETER_SET,
                           "--logLevel", "warn"], cwd=tmp_path, capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, f"ecos simulate failed ({proc.returncode}): {proc.stderr}{proc.stdout}"
    csvs = sorted(tmp_path.glob("*.csv"))
    assert csvs, f"ecos simulate wrote no CSV in {tmp_path}: {proc.stdout}"
    table = read_ecos_csv(csvs[0])
    traj = {"time": table["time"]}
    traj.update({k.split("::", 1)[1]: v for k, v in table.items() if k.startswith("plant::")})
    # the CLI's CSV carries six decimals only: compared to 1e-6, not TOL
    ic.assert_matches(traj, closed_loop(steps=steps), names=ic.CONNECTED, tol=1e-6,
                      what="ecos CLI (CSV, 6 decimals) vs API")
