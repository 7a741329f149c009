"""The terminals and icons of the FMI 3.0 editions (terminalsAndIcons/ in fmus/fmi3/*.fmu).

The build writes terminalsAndIcons.xml from each model's terminal table, declared next to
its variable table (src/fmu/terminals.h, src/spacecraft/shared_terminals.h). Checked
here: the file is valid against the FMI 3.0 schema fmpy ships; every member is a
variable of the FMU's modelDescription.xml whose causality fits the terminal (the
plant gives the measurement and takes the torque, the controller the other way round,
parameter groups hold parameters); the plant's and the controller's shared terminals
have the same names, kinds, rules and member names, so that connecting the two by
member name gives exactly the connections of every shipped scenario's
SystemStructure.ssd, and propagating the shared parameter groups changes no shipped
scenario; AttitudeLoop's terminals are the two parts' on its plant.* and controller.*
variables; the icons are PNG images where the file says.
"""
import io
import struct
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import fmpy
import matplotlib.image
import pytest
from lxml import etree

from orchestration import load_scenario
from orchestration.fmus import FMUS, fmu_path
from orchestration.scenario import scenario_names

FOLDER = "terminalsAndIcons"
SCHEMA = Path(fmpy.__file__).parent / "schema" / "fmi3" / "fmi3TerminalsAndIcons.xsd"
PLUG = "plug"
KIND = "org.attitude-fmu."

# the causality of the members of each kind of terminal, per FMU; AttitudeLoop connects
# its parts' inputs inside, so it reports them as outputs
SIGNAL_CAUSALITY = {
    "SpacecraftPlant": {"AttitudeMeasurement": "output", "TorqueCommand": "input"},
    "AttitudeController": {"AttitudeMeasurement": "input", "TorqueCommand": "output"},
    "AttitudeLoop": {"AttitudeMeasurement": "output", "TorqueCommand": "output"},
}
PARAMETER_KINDS = {"Inertia", "Orbit", "InitialState", "ControlLaw", "Target", "LoopExchange"}


@dataclass
class Terminal:
    name: str
    kind: str
    rule: str
    members: dict                       # memberName -> variableName
    graphics: dict                      # TerminalGraphicalRepresentation's attributes, or {}
    nested: list = field(default_factory=list)

    def walk(self):
        yield self
        for terminal in self.nested:
            yield from terminal.walk()


def read_terminal(element):
    members = {}
    for member in element.findall("TerminalMemberVariable"):
        assert member.get("memberName") not in members, f"member {member.get('memberName')} twice"
        members[member.get("memberName")] = member.get("variableName")
    graphics = element.find("TerminalGraphicalRepresentation")
    return Terminal(element.get("name"), element.get("terminalKind", ""), element.get("matchingRule"), members,
                    {} if graphics is None else dict(graphics.attrib),
                    [read_terminal(e) for e in element.findall("Terminal")])


def archive_file(model, name):
    with zipfile.ZipFile(fmu_path(model, fmi_version=3)) as archive:
        return archive.read(f"{FOLDER}/{name}")


def terminals_root(model):
    return etree.fromstring(archive_file(model, "terminalsAndIcons.xml"))


def terminals(model):
    """The top-level terminals of the 3.0 FMU, by name."""
    found = [read_terminal(e) for e in terminals_root(model).find("Terminals").findall("Terminal")]
    assert len({t.name for t in found}) == len(found), "a terminal name twice"
    return {t.name: t for t in found}


def all_terminals(model):
    return [t for top in terminals(model).values() for t in top.walk()]


def variables(model):
    return {v.name: v for v in fmpy.read_model_description(str(fmu_path(model, fmi_version=3))).modelVariables}


@pytest.mark.parametrize("model", FMUS)
def test_the_file_is_valid_against_the_fmi3_schema(model):
    schema = etree.XMLSchema(etree.parse(str(SCHEMA)))
    root = terminals_root(model)
    assert schema.validate(etree.ElementTree(root)), schema.error_log
    # the spec: fmiVersion is modelDescription.xml's
    assert root.get("fmiVersion") == fmpy.read_model_description(str(fmu_path(model, fmi_version=3))).fmiVersion


@pytest.mark.parametrize("model", FMUS)
def test_every_member_is_a_variable_whose_causality_fits_its_terminal(model):
    table = variables(model)
    kinds = set()
    for terminal in all_terminals(model):
        if not terminal.members:
            continue        # AttitudeLoop's terminals plant and controller only hold the parts' terminals
        assert terminal.kind.startswith(KIND), terminal.name
        kind = terminal.kind[len(KIND):]
        kinds.add(kind)
        expected = SIGNAL_CAUSALITY[model].get(kind, "parameter" if kind in PARAMETER_KINDS else None)
        assert expected, f"{model}: terminal {terminal.name} of unknown kind {terminal.kind}"
        for member, name in terminal.members.items():
            assert name in table, f"{model}: member {member} of {terminal.name} names no variable {name}"
            assert table[name].causality == expected, f"{model}: {name} in {terminal.name} is {table[name].causality}"
            assert name.rsplit(".", 1)[-1] == member
    assert set(SIGNAL_CAUSALITY[model]) <= kinds, f"{model} lacks a signal terminal"


def shared_terminals(model):
    return {name: t for name, t in terminals(model).items() if t.rule == PLUG}


def test_the_controllers_terminals_match_the_plants():
    plant, controller = shared_terminals("SpacecraftPlant"), shared_terminals("AttitudeController")
    assert set(plant) == set(controller) == {"attitudeMeasurement", "torqueCommand", "inertia", "orbit"}
    for name, terminal in plant.items():
        other = controller[name]
        assert (terminal.kind, terminal.rule, set(terminal.members)) == (other.kind, other.rule, set(other.members))
    assert set(plant["attitudeMeasurement"].members) == {"Phi", "Lambda", "q", "sigma", "omega"}


def elements(variable):
    """The FMI 2.0 scalars NAME[i] (NAME[i,j]) of an FMI 3.0 variable, as the scenarios name them."""
    shape = variable.shape
    if not shape:
        return [variable.name]
    if len(shape) == 1:
        return [f"{variable.name}[{i + 1}]" for i in range(shape[0])]
    return [f"{variable.name}[{i + 1},{j + 1}]" for i in range(shape[0]) for j in range(shape[1])]


def terminal_connections(components):
    """Connecting the shared terminals of {component name: model} by member name, as
    "plug" says (only terminals whose members are all present on both sides): the
    connections (start element, start connector, end element, end connector) from each
    output to the input it matches, element by element; and the pairs of parameters
    the parameter groups would propagate."""
    (a, model_a), (b, model_b) = components.items()
    tables = {a: variables(model_a), b: variables(model_b)}
    sides = {a: shared_terminals(model_a), b: shared_terminals(model_b)}
    signals, parameters = set(), set()
    for name, terminal in sides[a].items():
        other = sides[b].get(name)
        if other is None or other.kind != terminal.kind or set(other.members) != set(terminal.members):
            continue
        for member, variable_a in terminal.members.items():
            ends = {a: tables[a][variable_a], b: tables[b][other.members[member]]}
            causalities = {element: v.causality for element, v in ends.items()}
            if set(causalities.values()) == {"parameter"}:
                parameters.update(zip(elements(ends[a]), elements(ends[b])))
                continue
            start, end = sorted(ends, key=lambda element: causalities[element] != "output")
            assert (causalities[start], causalities[end]) == ("output", "input"), (name, member, causalities)
            signals.update((start, s, end, e) for s, e in zip(elements(ends[start]), elements(ends[end])))
    return signals, parameters


def scenario_models(scenario):
    return {c.name: Path(c.source).stem for c in scenario.components}


@pytest.mark.parametrize("name", scenario_names())
def test_connecting_plant_and_controller_by_terminals_gives_the_scenarios_connections(name):
    scenario = load_scenario(name)
    models = scenario_models(scenario)
    assert sorted(models.values()) == ["AttitudeController", "SpacecraftPlant"]
    signals, _ = terminal_connections(models)
    shipped = {(c.start_element, c.start_connector, c.end_element, c.end_connector) for c in scenario.connections}
    assert signals == shipped


@pytest.mark.parametrize("name", scenario_names())
def test_propagating_the_shared_parameter_groups_changes_no_scenario(name):
    """Each scenario binds the same value to the plant's and the controller's J, mu, R and
    referenceFrame (or leaves both at their common default), as an importer propagating
    the inertia and orbit terminals would."""
    scenario = load_scenario(name)
    models = scenario_models(scenario)
    _, parameters = terminal_connections(models)
    assert len(parameters) == 9 + 3
    (a, model_a), (b, model_b) = models.items()
    starts = {a: variables(model_a), b: variables(model_b)}
    for element_a, element_b in parameters:
        values = []
        for component, element in ((a, element_a), (b, element_b)):
            bound = scenario.component(component).parameters.get(element)
            values.append(float(bound.value) if bound else start_value(starts[component], element))
        assert values[0] == values[1], (element_a, values)


def start_value(table, element):
    name, _, index = element.partition("[")
    starts = table[name].start.split()
    if not index:
        return float(starts[0])
    indices = [int(i) - 1 for i in index.rstrip("]").split(",")]
    flat = indices[0] * table[name].shape[-1] + indices[1] if len(indices) == 2 else indices[0]
    return float(starts[flat])


def renamed(terminal, prefix):
    return Terminal(terminal.name, terminal.kind, terminal.rule,
                    {member: prefix + name for member, name in terminal.members.items()}, {},
                    [renamed(t, prefix) for t in terminal.nested])


def without_graphics(terminal):
    return Terminal(terminal.name, terminal.kind, terminal.rule, terminal.members, {},
                    [without_graphics(t) for t in terminal.nested])


def test_the_loops_terminals_are_its_parts_on_its_variables():
    loop = terminals("AttitudeLoop")
    assert set(loop) == {"exchange", "plant", "controller"}
    for part, model in (("plant", "SpacecraftPlant"), ("controller", "AttitudeController")):
        assert loop[part].members == {}
        assert [without_graphics(t) for t in loop[part].nested] == \
            [renamed(t, f"{part}.") for t in terminals(model).values()]


def png_size(data):
    """(width, height) of a PNG file, after checking its signature and header chunk."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


@pytest.mark.parametrize("model", FMUS)
def test_the_icons_are_png_images_where_the_file_says(model):
    root = terminals_root(model)
    graphics = root.find("GraphicalRepresentation")
    system, icon = graphics.find("CoordinateSystem"), graphics.find("Icon")
    assert [float(system.get(a)) for a in ("x1", "y1", "x2", "y2")] == [-100, -100, 100, 100]
    assert [float(icon.get(a)) for a in ("x1", "y1", "x2", "y2")] == [-100, -100, 100, 100]
    icon_png = archive_file(model, "icon.png")
    assert png_size(icon_png) == (128, 128)
    assert matplotlib.image.imread(io.BytesIO(icon_png)).shape[:2] == (128, 128)   # it decodes
    table = variables(model)
    drawn = []
    for terminal in all_terminals(model):
        if not terminal.graphics:
            continue
        box = [float(terminal.graphics[a]) for a in ("x1", "y1", "x2", "y2")]
        causalities = {table[name].causality for name in terminal.members.values()}
        if causalities == {"input"}:
            assert box[2] <= -100, f"{terminal.name}, of inputs, is not left of the icon"
        else:
            assert causalities == {"output"} and box[0] >= 100, f"{terminal.name} is not a right-hand output"
        assert not any(box[1] < other[3] and other[1] < box[3] and box[0] == other[0] for other in drawn)
        drawn.append(box)
        png_size(archive_file(model, terminal.graphics["iconBaseName"] + ".png"))
    assert len(drawn) >= 2
    with zipfile.ZipFile(fmu_path(model, fmi_version=3)) as archive:
        pictures = {name for name in archive.namelist() if name.startswith(FOLDER) and name.endswith(".png")}
    named = {f"{FOLDER}/{t.graphics['iconBaseName']}.png" for t in all_terminals(model) if t.graphics}
    assert pictures == named | {f"{FOLDER}/icon.png"}, "a terminal icon that no terminal names, or one missing"
