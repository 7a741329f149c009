"""Write the scenario catalog: one unpacked SSP folder per scenario.

    python orchestration/scenarios/make_scenarios.py      (needs the built FMUs)

Each folder gets SystemStructure.ssd, resources/plant.ssv, resources/controller.ssv and
README.md: the layout of an .ssp archive without its FMUs (orchestration/ssp_archive.py
adds them). The eight scenarios share the system structure and most parameters, so they
are written from the catalog below instead of being kept as eight hand-edited copies; the
generated files are committed and are the data the tools read. Values in the catalog are
in human units (degrees); the .ssv files hold SI units (radians, rad/s, s, kg·m², m, m³/s²).

The files are written so that other SSP tools load them as they are:
- the SSD's name is the scenario's name as an identifier (problem1_euler): OMSimulator
  makes it a model name;
- an enumeration parameter is an ssv:Integer holding its item's value, the item named in
  the parameter's description: libcosim aborts and Ecos refuses the file on an
  ssv:Enumeration, and OMSimulator drops it; the archive carries the FMUs' flavour whose
  Enumerations are declared Integer (libcosim and Ecos ignore Enumeration variables);
- both parameter files are one parameter set, PARAMETER_SET (Ecos applies one set by name);
- ssd:System carries OMSimulator's annotation (a co-simulation system, its fixed-step
  master and step), DefaultExperiment libcosim's (its fixed-step algorithm and step)
  and this project's master's (step, ordering, record interval).
"""

import math
import sys
from dataclasses import dataclass
from pathlib import Path
from xml.sax.saxutils import escape, quoteattr

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1]))

from fmpy import read_model_description  # noqa: E402

from orchestration.fmus import fmu_path  # noqa: E402
from orchestration.scenario import PARAMETER_SET, ssd_name  # noqa: E402
from orchestration.ssp_archive import RESOURCES  # noqa: E402

# the constants shared by the catalog
ORBIT_RADIUS = 6.878137e6                       # m (500 km altitude)
EARTH_MU = 3.986004418e14                       # m³/s²
SPACECRAFT_INERTIA = ((1500.0, 30.0, -20.0),    # kg·m², body axes
                      (30.0, 1200.0, 15.0),
                      (-20.0, 15.0, 900.0))
UNIT_INERTIA = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
AXIS = (1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0)        # e = (1, 2, 2)/3, a unit vector

PLANT_OUTPUTS = [("Phi", 3), ("Lambda", 4), ("q", 3), ("sigma", 3), ("omega", 3)]
CONTROLLER_OUTPUTS = [("M_c", 3)]


@dataclass
class Value:
    """A parameter value: `si` as written to the .ssv file, `text` in human units."""
    si: object
    text: str


@dataclass
class Array:
    """An array parameter: the scalars NAME[subscript] with the values `si`."""
    si: list
    text: str
    subscripts: list


def deg(angle):
    """An angle given in degrees."""
    return Value(math.radians(angle), f"{angle:g}°")


def real(value, unit=""):
    """A Real value in SI units."""
    return Value(float(value), f"{value:.10g} {unit}".strip())


def flag(value):
    """A Boolean."""
    return Value(bool(value), "true" if value else "false")


def item(name):
    """An enumeration item, by name."""
    return Value(name, name)


def angles(*degrees, note=""):
    """A vector of angles NAME[1..n] given in degrees."""
    return vector([deg(a) for a in degrees], "", note)


def reals(*values, unit="", note=""):
    """A vector of Real values NAME[1..n] in SI units."""
    return vector([Value(float(v), f"{v:.6g}") for v in values], unit, note)


def vector(values, unit, note):
    """A vector parameter NAME[1..n] of Values."""
    text = "(" + ", ".join(v.text for v in values) + ")" + (f" {unit}" if unit else "")
    return Array([v.si for v in values], text + (f" — {note}" if note else ""),
                  [str(i) for i in range(1, len(values) + 1)])


def matrix(rows, unit):
    """A 3×3 matrix parameter NAME[i,j]."""
    text = "[" + "; ".join(" ".join(f"{v:g}" for v in row) for row in rows) + f"] {unit}"
    return Array([v for row in rows for v in row], text,
                 [f"{i},{j}" for i in (1, 2, 3) for j in (1, 2, 3)])


def scaled(values, factor):
    """The vector `values` times `factor`."""
    return tuple(factor * v for v in values)


# parameters of both FMUs in every scenario
ORBIT = {"mu": real(EARTH_MU, "m³/s²"), "R": real(ORBIT_RADIUS, "m")}

PAPER_PLANT = {
    "parameterization": item("EulerKrylov312"),
    **ORBIT,
    "referenceFrame": item("inertial"),
    "gravityGradient": flag(False),
    "J": matrix(UNIT_INERTIA, "kg·m²"),
    "Phi_start": angles(0, 0, 0),
    "omega_start": reals(0, 0, 0, unit="rad/s"),
}

PAPER_CONTROLLER = {
    "law": item("EulerKrylov312"),
    **ORBIT,
    "tau": real(0.5, "s"),
    "feedforward": flag(False),
    "compensateGravityGradient": flag(False),
    "J": matrix(UNIT_INERTIA, "kg·m²"),
    "referenceFrame": item("inertial"),
    "program": flag(True),
    "Phi_target": angles(5, 0, 0),
    "Phi_amplitude": angles(0, 25, 15),
    "Phi_period": reals(200, 200, 100, unit="s"),
    "Phi_phase": angles(0, 90, 0),
}

PROBLEM_PLANT = {
    **ORBIT,
    "referenceFrame": item("orbital"),
    "gravityGradient": flag(True),
    "J": matrix(SPACECRAFT_INERTIA, "kg·m²"),
    "omega_start": reals(0, 0, 0, unit="rad/s"),
}

PROBLEM_CONTROLLER = {
    **ORBIT,
    "tau": real(20, "s"),
    "feedforward": flag(True),
    "compensateGravityGradient": flag(True),
    "J": matrix(SPACECRAFT_INERTIA, "kg·m²"),
    "referenceFrame": item("orbital"),
}

GIMBAL_PLANT = {
    "parameterization": item("Quaternion"),
    **ORBIT,
    "referenceFrame": item("inertial"),
    "gravityGradient": flag(False),
    "J": matrix(SPACECRAFT_INERTIA, "kg·m²"),
    "Lambda_start": reals(1, 0, 0, 0, note="no rotation"),
    "omega_start": reals(0, 0, 0, unit="rad/s"),
}

GIMBAL_CONTROLLER = {
    **ORBIT,
    "tau": real(10, "s"),
    "feedforward": flag(True),
    "compensateGravityGradient": flag(False),
    "J": matrix(SPACECRAFT_INERTIA, "kg·m²"),
    "referenceFrame": item("inertial"),
}

HALF_TURN = math.radians(80.0)   # half of the 160° rotation about e of Problem 2

CATALOG = {
    "paper-tracking": dict(
        description="The paper's experiment: Euler-angle program tracking with the "
                    "simplified law (no feed-forward), J = I, inertial frame.",
        shows="The appendix of the paper: the program Φ_S(t) is tracked from rest with the "
              "simplified law (ω̇_C = 0), τ = 0.5 s. This run gives analogues of Figs. 4–5 "
              "(Φ against Φ_S, the initial transient), which are not in the paper's text; "
              "the program, τ, J = I, the inertial frame and the zero start are the "
              "paper's, the co-simulation with H = 0.01 s, the plant's RK4, the 400 s and "
              "the 3 s of the transient figure are our choices (docs/MODEL.md). The "
              "simplified law's steady lag is 2τ²Ω²A per angle: 0.0296° for θ, 0.0123° for ψ.",
        plant=PAPER_PLANT, controller=PAPER_CONTROLLER,
        step_size=0.01, stop_time=400.0, record_interval=5),
    "paper-tracking-full": dict(
        description="The paper's tracking experiment with the full feed-forward law (П.8).",
        shows="The same program as paper-tracking, with the full law: the feed-forward "
              "ω̇_C of (П.8) removes the lag of the simplified law.",
        plant=PAPER_PLANT, controller={**PAPER_CONTROLLER, "feedforward": flag(True)},
        step_size=0.01, stop_time=400.0, record_interval=5),
    "problem1-euler": dict(
        description="Problem 1: stabilisation in the orbital frame with the Euler-angle "
                    "law, gravity gradient on.",
        shows="Problem 1 of the paper: from a large initial attitude and rate, the "
              "Euler-angle law (31), (35), (37) brings the spacecraft to the orbital frame "
              "(Φ_S = 0) against the gravity-gradient torque, which it compensates.",
        plant={"parameterization": item("EulerKrylov312"), **PROBLEM_PLANT,
               "Phi_start": angles(30, -40, 60),
               "omega_start": reals(0.01, -0.005, 0.008, unit="rad/s")},
        controller={"law": item("EulerKrylov312"), **PROBLEM_CONTROLLER,
                    "Phi_target": angles(0, 0, 0)},
        step_size=0.1, stop_time=2000.0, record_interval=10),
    "problem2-rodrigues": dict(
        description="Problem 2: a 160° slew to the orbital frame with the classical "
                    "Rodrigues law.",
        shows="Problem 2 of the paper: a rotation of 160° about e = (1, 2, 2)/3 is removed "
              "by the Rodrigues-parameter law (41), (45), (47) in the orbital frame.",
        plant={"parameterization": item("Rodrigues"), **PROBLEM_PLANT,
               "q_start": reals(*scaled(AXIS, math.tan(HALF_TURN)),
                                  note="e·tan 80°, a rotation of 160° about e")},
        controller={"law": item("Rodrigues"), **PROBLEM_CONTROLLER,
                    "q_target": reals(0, 0, 0)},
        step_size=0.1, stop_time=2000.0, record_interval=10),
    "problem2-quaternion": dict(
        description="Problem 2 with the quaternion law: the same 160° slew.",
        shows="The slew of problem2-rodrigues with the plant integrating the quaternion "
              "and the decomposition law written for the quaternion (this project's "
              "extension: the paper derives the angle and Rodrigues laws only).",
        plant={"parameterization": item("Quaternion"), **PROBLEM_PLANT,
               "Lambda_start": reals(*(math.cos(HALF_TURN),) + scaled(AXIS, math.sin(HALF_TURN)),
                                       note="(cos 80°, e·sin 80°), 160° about e")},
        controller={"law": item("Quaternion"), **PROBLEM_CONTROLLER,
                    "Lambda_target": reals(1, 0, 0, 0)},
        step_size=0.1, stop_time=2000.0, record_interval=10),
    "problem2-mrp": dict(
        description="Problem 2 with the modified Rodrigues parameters: the same 160° slew.",
        shows="The slew of problem2-rodrigues with the plant integrating the modified "
              "Rodrigues parameters and the law written for them (this project's "
              "extension: the paper derives the angle and Rodrigues laws only).",
        plant={"parameterization": item("ModifiedRodrigues"), **PROBLEM_PLANT,
               "sigma_start": reals(*scaled(AXIS, math.tan(HALF_TURN / 2)),
                                      note="e·tan 40°, 160° about e")},
        controller={"law": item("ModifiedRodrigues"), **PROBLEM_CONTROLLER,
                    "sigma_target": reals(0, 0, 0)},
        step_size=0.1, stop_time=2000.0, record_interval=10),
    "gimbal-lock-euler": dict(
        description="A 100° roll commanded in Euler angles: stops with fmi2Discard at "
                    "|γ| > 89°.",
        shows="The singularity of the Euler–Krylov angles: the target γ = 100° lies beyond "
              "γ = 90°, where B(Φ) is singular. The controller refuses the measured "
              "attitude once |γ| > gammaMax = 89° and its step returns fmi2Discard; the "
              "master stops there and keeps the result up to that point.",
        plant=GIMBAL_PLANT,
        controller={"law": item("EulerKrylov312"), **GIMBAL_CONTROLLER,
                    "Phi_target": angles(100, 0, 0)},
        step_size=0.1, stop_time=200.0, record_interval=1),
    "gimbal-lock-quaternion": dict(
        description="The same 100° roll commanded as a quaternion: no singularity.",
        shows="The manoeuvre of gimbal-lock-euler with the quaternion law: the rotation "
              "of 100° about x passes γ = 90° without trouble.",
        plant=GIMBAL_PLANT,
        controller={"law": item("Quaternion"), **GIMBAL_CONTROLLER,
                    "Lambda_target": reals(*(math.cos(math.radians(50)),
                                              math.sin(math.radians(50)), 0, 0),
                                             note="(cos 50°, sin 50°, 0, 0), 100° about x")},
        step_size=0.1, stop_time=200.0, record_interval=1),
}

COMPONENTS = [("plant", "SpacecraftPlant"), ("controller", "AttitudeController")]

# every prefix is declared on the root: OMSimulator and Ecos match the prefixes literally,
# and libcosim reads an attribute of an annotation's element as a child of it
NAMESPACES = ('xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"\n'
              '    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"\n'
              '    xmlns:oms="https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"\n'
              '    xmlns:osp="http://opensimulationplatform.com/SSP/OSPAnnotations"\n'
              '    xmlns:master="urn:attitude-fmu:master"')


def enumeration_items(model):
    """{variable: {item name: value}} of the Enumeration variables of the built FMU `model`:
    the values the variable table in src/ gives the items."""
    description = read_model_description(str(fmu_path(model)))
    return {v.name: {item.name: int(item.value) for item in v.declaredType.items}
            for v in description.modelVariables if v.type == "Enumeration"}


def scalars(name, width):
    """The scalar names NAME[1..width]."""
    return [f"{name}[{i}]" for i in range(1, width + 1)]


def expand(parameters):
    """The parameters as (scalar name, SI value) pairs: arrays become NAME[subscript]."""
    pairs = []
    for name, value in parameters.items():
        if isinstance(value, Value):
            pairs.append((name, value.si))
        else:
            pairs += [(f"{name}[{s}]", v) for s, v in zip(value.subscripts, value.si)]
    return pairs


def ssv_parameter(name, value, items):
    """The ssv:Parameter of a value: Boolean, Real, or an enumeration item (a str) as the
    Integer of its value in `items`, {variable: {item: value}}."""
    if isinstance(value, bool):
        entry = f'<ssv:Boolean value="{"true" if value else "false"}"/>'
    elif isinstance(value, str):
        return (f'<ssv:Parameter name="{name}" description={quoteattr("item " + value)}>'
                f'<ssv:Integer value="{items[name][value]}"/></ssv:Parameter>')
    else:
        entry = f'<ssv:Real value="{value!r}"/>'
    return f'<ssv:Parameter name="{name}">{entry}</ssv:Parameter>'


def parameter_set(parameters, items):
    """The text of an .ssv file; `items` as in ssv_parameter."""
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             '<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"'
             f' version="1.0" name="{PARAMETER_SET}">',
             "  <ssv:Parameters>"]
    for scalar, value in expand(parameters):
        lines.append("    " + ssv_parameter(scalar, value, items))
    lines += ["  </ssv:Parameters>", "</ssv:ParameterSet>", ""]
    return "\n".join(lines)


def connectors(inputs, outputs):
    """The Connector lines of a component with these input and output ports."""
    lines = []
    for kind, ports in (("input", inputs), ("output", outputs)):
        for name, width in ports:
            for scalar in scalars(name, width):
                lines.append(f'          <ssd:Connector name="{scalar}" kind="{kind}">'
                             "<ssc:Real/></ssd:Connector>")
    return lines


def system_structure(name, scenario):
    """The text of SystemStructure.ssd."""
    step = scenario["step_size"]
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             f"<ssd:SystemStructureDescription {NAMESPACES}",
             f'    version="1.0" name="{ssd_name(name)}"',
             f"    description={quoteattr(scenario['description'])}>",
             '  <ssd:System name="system">',
             "    <ssd:Elements>"]
    ports = {"plant": (CONTROLLER_OUTPUTS, PLANT_OUTPUTS),
             "controller": (PLANT_OUTPUTS, CONTROLLER_OUTPUTS)}
    for component, model in COMPONENTS:
        inputs, outputs = ports[component]
        lines += [f'      <ssd:Component name="{component}" type="application/x-fmu-sharedlibrary"'
                  f' source="resources/{model}.fmu" implementation="CoSimulation">',
                  "        <ssd:Connectors>",
                  *connectors(inputs, outputs),
                  "        </ssd:Connectors>",
                  "        <ssd:ParameterBindings>",
                  f'          <ssd:ParameterBinding source="{RESOURCES}/{component}.ssv"/>',
                  "        </ssd:ParameterBindings>",
                  "      </ssd:Component>"]
    lines += ["    </ssd:Elements>", "    <ssd:Connections>"]
    for start, end, ports_ in (("plant", "controller", PLANT_OUTPUTS),
                               ("controller", "plant", CONTROLLER_OUTPUTS)):
        for port, width in ports_:
            for scalar in scalars(port, width):
                lines.append(f'      <ssd:Connection startElement="{start}" startConnector="{scalar}"'
                             f' endElement="{end}" endConnector="{scalar}"/>')
    lines += ["    </ssd:Connections>",
              "    <ssd:Annotations>",
              '      <ssc:Annotation type="org.openmodelica">',
              "        <oms:Annotations>",
              "          <oms:SimulationInformation>",
              f'            <oms:FixedStepMaster description="oms-ma" stepSize="{step!r}"/>',
              "          </oms:SimulationInformation>",
              "        </oms:Annotations>",
              "      </ssc:Annotation>",
              "    </ssd:Annotations>",
              "  </ssd:System>",
              f'  <ssd:DefaultExperiment startTime="0" stopTime="{scenario["stop_time"]!r}">',
              "    <ssd:Annotations>",
              '      <ssc:Annotation type="com.opensimulationplatform">',
              f'        <osp:Algorithm><osp:FixedStepAlgorithm baseStepSize="{step!r}"/></osp:Algorithm>',
              "      </ssc:Annotation>",
              '      <ssc:Annotation type="org.attitude-fmu.master">',
              f'        <master:Master stepSize="{step!r}" ordering="gauss-seidel"'
              f' recordInterval="{scenario["record_interval"]}"/>',
              "      </ssc:Annotation>",
              "    </ssd:Annotations>",
              "  </ssd:DefaultExperiment>",
              "</ssd:SystemStructureDescription>",
              ""]
    return "\n".join(lines)


def readme(name, scenario):
    """The text of README.md: what the scenario shows and every parameter in human units."""
    def table(parameters):
        rows = ["| parameter | value |", "|---|---|"]
        for key, value in parameters.items():
            rows.append(f"| `{key}` | {escape(value.text)} |")
        return "\n".join(rows)

    interval = scenario["record_interval"]
    recorded = ("every communication point is recorded" if interval == 1
                else f"every {interval}th communication point is recorded")
    return "\n".join([
        f"# {name}",
        "",
        scenario["shows"],
        "",
        f"Communication step H = {scenario['step_size']:g} s, stop time "
        f"{scenario['stop_time']:g} s, Gauss–Seidel ordering; " + recorded + ".",
        "",
        "    attitude-fmu run " + name,
        "",
        "## plant (SpacecraftPlant)",
        "",
        table(scenario["plant"]),
        "",
        "## controller (AttitudeController)",
        "",
        table(scenario["controller"]),
        "",
        "Parameters not listed keep the FMU's default. The .ssv files (resources/) hold the "
        "same values in SI units (angles in radians; an enumeration item as its value). "
        "Generated by `make_scenarios.py`.",
        ""])


def write_scenario(target, name, scenario, items):
    """Write the scenario `name`, a dict of the form of CATALOG's entries, into the folder
    `target`; items: {component: enumeration_items(its model)}."""
    target = Path(target)
    (target / RESOURCES).mkdir(parents=True, exist_ok=True)
    (target / "SystemStructure.ssd").write_text(system_structure(name, scenario), encoding="utf-8")
    for component, _ in COMPONENTS:
        (target / RESOURCES / f"{component}.ssv").write_text(
            parameter_set(scenario[component], items[component]), encoding="utf-8")
    (target / "README.md").write_text(readme(name, scenario), encoding="utf-8")


def main(folder=HERE):
    """Write every scenario of the catalog into `folder` (default: beside this script)."""
    items = {component: enumeration_items(model) for component, model in COMPONENTS}
    for name, scenario in CATALOG.items():
        write_scenario(Path(folder) / name, name, scenario, items)


if __name__ == "__main__":
    main()
