"""What another co-simulation engine needs to run a scenario (`attitude-fmu export`).

- "ssp": <OUT>/<scenario>.ssp, the scenario's folder with the FMUs (ssp_archive.pack), which
  OMSimulator, libcosim, Ecos, fmpy's SSP reader and this project's master load as it is.
- "maestro": <OUT>/<scenario>/ holding the FMUs and mm.json, an INTO-CPS Maestro
  multi-model with the FMUs' absolute paths, the connections, every parameter of the
  scenario, every output of the FMUs logged, the fixed step and the stop time.

Both carry the FMUs' integer-enumerations flavour (orchestration.fmus): libcosim and Ecos
ignore Enumeration variables and Maestro 3.1.1 aborts on them; the binary is the same.
"""

import json
import shutil
from pathlib import Path

from fmpy import read_model_description

from .fmus import MODELS, fmu_path
from .scenario import SSD_FILE, load_scenario, scenario_folder, scenario_names
from .ssp_archive import pack

FORMATS = ("ssp", "maestro")

MULTI_MODEL = "mm.json"


def export(scenario, format, out="."):
    """Write what `format` (one of FORMATS) needs for `scenario` (a shipped scenario's name
    or an SSP folder) into the folder `out`; returns the path written."""
    if format not in FORMATS:
        raise ValueError(f"format {format!r} is not one of {', '.join(FORMATS)}.")
    folder = Path(scenario)
    if not (folder / SSD_FILE).is_file():
        folder = scenario_folder(str(scenario))
    if format == "ssp":
        return pack(folder, _fmu_folder(), Path(out) / f"{folder.name}.ssp")
    return write_multi_model(folder, Path(out) / folder.name)


def export_all(format, out="."):
    """export() of every shipped scenario; returns the paths written."""
    return [export(name, format, out) for name in scenario_names()]


def _fmu_folder():
    """The folder of the integer-enumerations flavour of the models."""
    folders = {fmu_path(model, integer_enumerations=True).parent for model in MODELS}
    if len(folders) > 1:
        raise FileNotFoundError("The integer-enumerations FMUs are not in one folder: "
                                + ", ".join(sorted(map(str, folders))) + ".")
    return folders.pop()


def write_multi_model(folder, target):
    """Maestro's multi-model of the scenario `folder` in the folder `target`, with copies
    of its FMUs; returns the path of mm.json.

    Maestro accumulates its time (t += H) and steps while t + H <= endTime, so endTime is
    the stop time plus half a step: the run has exactly the scenario's number of steps.
    """
    scenario = load_scenario(folder)
    if scenario.step_size is None or scenario.stop_time is None:
        raise ValueError(f"{folder}: the scenario gives no step size or stop time.")
    target = Path(target)
    target.mkdir(parents=True, exist_ok=True)
    fmus, keys, outputs = {}, {}, {}
    for component in scenario.components:
        model = Path(component.source).stem
        if model not in MODELS:
            raise ValueError(f"{folder}: {component.name} is made of {component.source}, "
                             f"not one of the project's models ({', '.join(MODELS)}).")
        copy = target / f"{model}.fmu"
        shutil.copyfile(fmu_path(model, integer_enumerations=True), copy)
        keys[component.name] = "{" + model + "}"
        fmus[keys[component.name]] = str(copy.resolve())
        outputs[component.name] = [v.name for v in read_model_description(str(copy)).modelVariables
                                   if v.causality == "output"]

    def qualified(component, variable):
        return f"{keys[component]}.{component}.{variable}"

    connections = {}
    for c in scenario.connections:
        connections.setdefault(qualified(c.start_element, c.start_connector), []).append(
            qualified(c.end_element, c.end_connector))
    multi_model = {
        "fmus": fmus,
        "connections": connections,
        "parameters": {qualified(component.name, name): _json_value(parameter)
                       for component in scenario.components
                       for name, parameter in component.parameters.items()},
        "logVariables": {f"{keys[name]}.{name}": names for name, names in outputs.items()},
        "algorithm": {"type": "fixed-step", "size": scenario.step_size},
        "startTime": scenario.start_time,
        "endTime": scenario.stop_time + scenario.step_size / 2,
    }
    path = target / MULTI_MODEL
    path.write_text(json.dumps(multi_model, indent=1) + "\n", encoding="utf-8")
    return path


def _json_value(parameter):
    """An .ssv value as the JSON value Maestro sets: a number or true/false."""
    if parameter.type == "Real":
        return float(parameter.value)
    if parameter.type == "Integer":
        return int(parameter.value)
    if parameter.type == "Boolean":
        return parameter.value.strip().lower() in ("true", "1")
    raise ValueError(f"an ssv:{parameter.type} parameter cannot be given to Maestro "
                     "(Integer, Real and Boolean can).")
