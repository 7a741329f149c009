"""Raw ctypes access to the FMI 3.0 editions' binaries (fmus/fmi3/), for their
robustness tests: the raw status of every call and what it logged.

    fmu = Instance3("SpacecraftPlant")          # fmi3InstantiateCoSimulation, recording logger
    fmu.set({"J": [2, 0, 0, 0, 3, 0, 0, 0, 4]})  # by name: a whole array, the type from modelDescription.xml
    fmu.initialize()
    status, terminate, last = fmu.step(0.0, 0.1)
    fmu.get("Lambda") -> (status, [4 values])

Only the standard library is imported (the forked children of run_isolated stay light).
"""
import atexit
import ctypes
import functools
import math
import os
import shutil
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

from fmu_fixtures import REPOSITORY

fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal = range(5)
PLATFORM = "x86_64-linux"

_c, _P = ctypes, ctypes.POINTER
Instance3Handle = _c.c_void_p
_vrs = _P(_c.c_uint)
LOG_MESSAGE = _c.CFUNCTYPE(None, _c.c_void_p, _c.c_int, _c.c_char_p, _c.c_char_p)
# the C type of the values of each FMI 3.0 variable type the FMUs have, and its accessor suffix
VALUE_TYPES = {"Float64": (_c.c_double, "Float64"), "Int32": (_c.c_int32, "Int32"),
               "Enumeration": (_c.c_int64, "Int64"), "Boolean": (_c.c_bool, "Boolean")}

SIGNATURES = {
    "fmi3GetVersion": (_c.c_char_p, []),
    "fmi3InstantiateCoSimulation": (Instance3Handle, [_c.c_char_p, _c.c_char_p, _c.c_char_p, _c.c_bool, _c.c_bool,
                                                      _c.c_bool, _c.c_bool, _vrs, _c.c_size_t, _c.c_void_p,
                                                      LOG_MESSAGE, _c.c_void_p]),
    "fmi3InstantiateModelExchange": (Instance3Handle, [_c.c_char_p, _c.c_char_p, _c.c_char_p, _c.c_bool,
                                                       _c.c_bool, _c.c_void_p, LOG_MESSAGE]),
    "fmi3EnterInitializationMode": (_c.c_int, [Instance3Handle, _c.c_bool, _c.c_double, _c.c_double, _c.c_bool,
                                               _c.c_double]),
    "fmi3DoStep": (_c.c_int, [Instance3Handle, _c.c_double, _c.c_double, _c.c_bool, _P(_c.c_bool), _P(_c.c_bool),
                              _P(_c.c_bool), _P(_c.c_double)]),
    "fmi3SetTime": (_c.c_int, [Instance3Handle, _c.c_double]),
    "fmi3CompletedIntegratorStep": (_c.c_int, [Instance3Handle, _c.c_bool, _P(_c.c_bool), _P(_c.c_bool)]),
    "fmi3SerializeFMUState": (_c.c_int, [Instance3Handle, _c.c_void_p, _c.c_char_p, _c.c_size_t]),
    "fmi3DeserializeFMUState": (_c.c_int, [Instance3Handle, _c.c_char_p, _c.c_size_t, _P(_c.c_void_p)]),
    "fmi3SetFMUState": (_c.c_int, [Instance3Handle, _c.c_void_p]),
    "fmi3SerializedFMUStateSize": (_c.c_int, [Instance3Handle, _c.c_void_p, _P(_c.c_size_t)]),
    "fmi3ActivateModelPartition": (_c.c_int, [Instance3Handle, _c.c_uint, _c.c_double]),
}
for _type, (_ctype, _suffix) in VALUE_TYPES.items():
    SIGNATURES[f"fmi3Get{_suffix}"] = (_c.c_int, [Instance3Handle, _vrs, _c.c_size_t, _P(_ctype), _c.c_size_t])
    SIGNATURES[f"fmi3Set{_suffix}"] = (_c.c_int, [Instance3Handle, _vrs, _c.c_size_t, _P(_ctype), _c.c_size_t])
for _name in ("fmi3FreeInstance", "fmi3ExitInitializationMode", "fmi3EnterEventMode", "fmi3Terminate", "fmi3Reset",
              "fmi3EnterConfigurationMode", "fmi3ExitConfigurationMode", "fmi3EnterContinuousTimeMode",
              "fmi3EnterStepMode", "fmi3EvaluateDiscreteStates"):
    SIGNATURES[_name] = (None if _name == "fmi3FreeInstance" else _c.c_int, [Instance3Handle])
for _name in ("fmi3GetFMUState", "fmi3FreeFMUState"):
    SIGNATURES[_name] = (_c.c_int, [Instance3Handle, _P(_c.c_void_p)])
for _name in ("fmi3GetNumberOfEventIndicators", "fmi3GetNumberOfContinuousStates"):
    SIGNATURES[_name] = (_c.c_int, [Instance3Handle, _P(_c.c_size_t)])
SIGNATURES["fmi3SetDebugLogging"] = (_c.c_int, [Instance3Handle, _c.c_bool, _c.c_size_t, _P(_c.c_char_p)])
SIGNATURES["fmi3UpdateDiscreteStates"] = (_c.c_int, [Instance3Handle] + [_P(_c.c_bool)] * 5 + [_P(_c.c_double)])
for _name in ("fmi3GetInt8", "fmi3SetInt8", "fmi3GetString", "fmi3SetString", "fmi3GetOutputDerivatives",
              "fmi3GetDirectionalDerivative", "fmi3GetAdjointDerivative", "fmi3GetClock", "fmi3SetClock",
              "fmi3GetIntervalDecimal", "fmi3GetNumberOfVariableDependencies", "fmi3GetBinary", "fmi3SetBinary"):
    SIGNATURES[_name] = (_c.c_int, [Instance3Handle])  # further arguments are passed typed by the caller
for _name in ("fmi3GetContinuousStates", "fmi3SetContinuousStates", "fmi3GetContinuousStateDerivatives",
              "fmi3GetEventIndicators", "fmi3GetNominalsOfContinuousStates"):
    SIGNATURES[_name] = (_c.c_int, [Instance3Handle, _P(_c.c_double), _c.c_size_t])


def fmu3_file(model):
    import sys  # noqa: PLC0415
    if str(REPOSITORY) not in sys.path:
        sys.path.append(str(REPOSITORY))
    from orchestration.fmus import fmu_path  # noqa: PLC0415
    return Path(fmu_path(model, fmi_version=3))


_EXTRACTED = []


@functools.lru_cache(maxsize=None)
def unpacked3(model):
    folder = Path(tempfile.mkdtemp(prefix=f"fmi3-{model}-"))
    _EXTRACTED.append(folder)
    with zipfile.ZipFile(fmu3_file(model)) as archive:
        archive.extractall(folder)
    return folder


@atexit.register
def _remove_extracted():
    for folder in _EXTRACTED:
        shutil.rmtree(folder, ignore_errors=True)


class Variable3:
    def __init__(self, element):
        self.name = element.get("name")
        self.vr = int(element.get("valueReference"))
        self.type = element.tag
        self.causality = element.get("causality", "local")
        self.dimensions = [int(d.get("start")) for d in element.findall("Dimension")]
        self.size = math.prod(self.dimensions)
        self.start = element.get("start")

    def __repr__(self):
        return f"<{self.type} {self.causality} {self.name}[{self.size}] vr={self.vr}>"


class Description3:
    def __init__(self, folder):
        root = ET.parse(Path(folder) / "modelDescription.xml").getroot()
        self.token = root.get("instantiationToken")
        self.identifier = root.find("CoSimulation").get("modelIdentifier")
        self.variables = {v.name: v for v in map(Variable3, root.find("ModelVariables"))}
        structure = root.find("ModelStructure")
        by_vr = {v.vr: v for v in self.variables.values()}
        self.n_states = sum(by_vr[int(d.get("valueReference"))].size
                            for d in structure.findall("ContinuousStateDerivative"))
        self.n_event_indicators = sum(by_vr[int(e.get("valueReference"))].size
                                      for e in structure.findall("EventIndicator"))


@functools.lru_cache(maxsize=None)
def description3(model):
    return Description3(unpacked3(model))


@functools.lru_cache(maxsize=None)
def library3(model):
    binary = unpacked3(model) / "binaries" / PLATFORM / f"{description3(model).identifier}.so"
    dll = ctypes.CDLL(str(binary), mode=os.RTLD_NOW | os.RTLD_LOCAL)
    for name, (restype, argtypes) in SIGNATURES.items():
        getattr(dll, name).restype = restype
        getattr(dll, name).argtypes = argtypes
    return dll


def vr_array(vrs):
    return (ctypes.c_uint * len(vrs))(*vrs)


class Instance3:
    """One FMI 3.0 instance through the raw C API; self.messages holds (status, category, text)."""

    def __init__(self, model, model_exchange=False, name="fmi3", logging_on=True, token=None):
        self.model = model
        self.dll = library3(model)
        self.description = description3(model)
        self.variables = self.description.variables
        self.messages = []

        def log(env, status, category, message):
            self.messages.append((status, (category or b"").decode(), (message or b"").decode(errors="replace")))

        self._logger = LOG_MESSAGE(log)
        token = (token if token is not None else self.description.token).encode()
        name = name.encode() if name is not None else None
        if model_exchange:
            self.c = self.dll.fmi3InstantiateModelExchange(name, token, None, False, logging_on, None, self._logger)
        else:
            self.c = self.dll.fmi3InstantiateCoSimulation(name, token, None, False, logging_on, False, False, None, 0,
                                                          None, self._logger, None)

    def call(self, function, *args):
        return getattr(self.dll, function)(self.c, *args)

    def errors_since(self, mark):
        return [text for status, _, text in self.messages[mark:] if status >= fmi3Error]

    def enter(self, start=0.0, stop=None):
        return self.dll.fmi3EnterInitializationMode(self.c, False, 0.0, start, stop is not None,
                                                    0.0 if stop is None else stop)

    def initialize(self, parameters=None, start=0.0, stop=None):
        statuses = [self.enter(start, stop)]
        if parameters:
            statuses.append(self.set(parameters))
        statuses.append(self.call("fmi3ExitInitializationMode"))
        return max(statuses)

    def step(self, time, step):
        """fmi3DoStep: (status, terminateSimulation, lastSuccessfulTime); eventHandlingNeeded
        and earlyReturn, passed in true, must come back false from a step made."""
        event, terminate, early, last = ctypes.c_bool(True), ctypes.c_bool(), ctypes.c_bool(True), ctypes.c_double(-1)
        status = self.dll.fmi3DoStep(self.c, time, step, True, ctypes.byref(event), ctypes.byref(terminate),
                                     ctypes.byref(early), ctypes.byref(last))
        assert status == fmi3Error or not (event.value or early.value)
        return status, terminate.value, last.value

    def values(self, name, count=None, vr=None):
        """(accessor, ctypes array) for the variable `name` (or a raw vr with `count` values)."""
        v = self.variables[name]
        ctype, suffix = VALUE_TYPES[v.type]
        return suffix, (ctype * (v.size if count is None else count))(), v.vr if vr is None else vr

    def get(self, name, count=None):
        suffix, array, vr = self.values(name, count)
        status = self.call(f"fmi3Get{suffix}", vr_array([vr]), 1, array, len(array))
        return status, list(array)

    def set(self, values):
        """Sets {name: value or [values]} in one call per type: the worst status."""
        by_type = {}
        for name, value in values.items():
            by_type.setdefault(self.variables[name].type, []).append((name, value))
        worst = fmi3OK
        for type_, items in by_type.items():
            ctype, suffix = VALUE_TYPES[type_]
            flat = [x for _, value in items for x in (value if isinstance(value, (list, tuple)) else [value])]
            vrs = [self.variables[name].vr for name, _ in items]
            worst = max(worst, self.call(f"fmi3Set{suffix}", vr_array(vrs), len(vrs), (ctype * len(flat))(*flat),
                                         len(flat)))
        return worst

    def free(self):
        if self.c:
            self.dll.fmi3FreeInstance(self.c)
            self.c = None
