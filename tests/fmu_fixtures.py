"""Raw ctypes access to the project's FMU binaries, for the robustness tests
(docs/ROBUSTNESS.md).

fmpy's wrappers raise on any status above fmi2Warning; the robustness tests
need the raw status of every call, NULL pointers, foreign pointers and the
log of each call, so they load the extracted binary themselves:

    fmu = Instance("SpacecraftPlant")       # fmi2Instantiate, recording logger
    fmu.set({"parameterization": 2})        # by name, the FMI type from modelDescription.xml
    fmu.initialize()                        # setupExperiment + enter + exit; returns the status
    status = fmu.step(0.0, 0.1)
    fmu.get(["Lambda[1]"]) ...

`run_isolated(function, *args)` runs a function in a forked child so that a
crash or a hang of the FMU is reported as a failure of one test instead of
killing pytest. Only the standard library is imported here (the forked
children and the helper processes stay light).
"""
import atexit
import ctypes
import functools
import math
import os
import pickle
import select
import shutil
import signal
import struct
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

REPOSITORY = Path(__file__).resolve().parents[1]
MODELS = ("SpacecraftPlant", "AttitudeController")
LOOP = "AttitudeLoop"
INTEGER_FLAVOUR = "integer-enumerations"
LOOPS = (LOOP, f"{LOOP}/{INTEGER_FLAVOUR}")
"""The closed loop as one FMU, in both flavours: here a model name "Model/integer-enumerations"
is the flavour whose Enumerations are declared Integer (fmus/integer-enumerations/, the same
binary). The loop names its parts' variables "plant.*" and "controller.*" and has no inputs."""
ALL_FMUS = MODELS + LOOPS


def is_loop(model):
    return model.partition("/")[0] == LOOP


def qualified(model, part, name):
    """The variable `name` of `part` ("plant" or "controller") as `model` names it."""
    return f"{part}.{name}" if is_loop(model) else name

fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending = range(6)
STATUS_NAMES = ("fmi2OK", "fmi2Warning", "fmi2Discard", "fmi2Error", "fmi2Fatal", "fmi2Pending")
fmi2ModelExchange, fmi2CoSimulation = 0, 1
fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime, fmi2Terminated = range(4)

# The FMU state blob of src/fmu/state_blob.c, format 1 (header then the model data):
# magic[8], uint32 version, uint32 data_size, char guid[64], double time,
# double stop_time, int32 state, int32 stop_time_defined, uint64 checksum.
BLOB_HEADER = struct.Struct("<8sII64sddiiQ")
BLOB_VERSION_OFFSET, BLOB_GUID_OFFSET, BLOB_TIME_OFFSET, BLOB_CHECKSUM_OFFSET = 8, 16, 80, 104


def blob_checksum(blob):
    """The FNV-1a checksum the FMU stores in a serialized state (over the data, then the header fields)."""
    data_size = struct.unpack_from("<I", blob, 12)[0]
    value = 14695981039346656037
    for byte in bytes(blob[BLOB_HEADER.size:BLOB_HEADER.size + data_size]) + bytes(blob[:BLOB_CHECKSUM_OFFSET]):
        value = ((value ^ byte) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return value


def with_checksum(blob):
    """The blob with its checksum recomputed (to forge one field and nothing else)."""
    blob = bytearray(blob)
    struct.pack_into("<Q", blob, BLOB_CHECKSUM_OFFSET, blob_checksum(blob))
    return bytes(blob)


# ---------------------------------------------------------------- the FMU files

def fmu_file(model):
    """The .fmu of `model` (of its flavour), where the orchestration package finds it
    ($ATTITUDE_FMU_DIR or fmus/)."""
    import sys  # noqa: PLC0415
    if str(REPOSITORY) not in sys.path:
        sys.path.append(str(REPOSITORY))
    from orchestration.fmus import fmu_path  # noqa: PLC0415 (keeps this module light for the children)
    name, _, flavour = model.partition("/")
    return Path(fmu_path(name, integer_enumerations=flavour == INTEGER_FLAVOUR))


_EXTRACTED = []


@atexit.register
def _remove_extracted():
    for folder in _EXTRACTED:
        shutil.rmtree(folder, ignore_errors=True)


@functools.lru_cache(maxsize=None)
def unpacked(model):
    """The folder of the extracted FMU of `model` (once per process)."""
    folder = Path(tempfile.mkdtemp(prefix=f"robustness-{model.replace('/', '-')}-"))
    _EXTRACTED.append(folder)
    with zipfile.ZipFile(fmu_file(model)) as archive:
        archive.extractall(folder)
    return folder


class Variable:
    def __init__(self, element):
        self.name = element.get("name")
        self.vr = int(element.get("valueReference"))
        self.causality = element.get("causality", "local")
        self.variability = element.get("variability", "continuous")
        child = element[0]
        self.type = child.tag  # Real, Integer, Enumeration, Boolean, String
        start = child.get("start")
        if start is None:
            self.start = None
        elif self.type == "Real":
            self.start = float(start)
        elif self.type == "Boolean":
            self.start = start == "true"
        else:
            self.start = int(start)

    def __repr__(self):
        return f"<{self.type} {self.causality} {self.name} vr={self.vr}>"


class Description:
    def __init__(self, folder):
        root = ET.parse(Path(folder) / "modelDescription.xml").getroot()
        self.guid = root.get("guid")
        self.identifier = root.find("CoSimulation").get("modelIdentifier")
        self.variables = {v.name: v for v in map(Variable, root.find("ModelVariables"))}
        derivatives = root.find("ModelStructure/Derivatives")
        self.n_states = 0 if derivatives is None else len(derivatives)
        self.n_event_indicators = int(root.get("numberOfEventIndicators", "0"))

    def of(self, causality=None, type_=None):
        return [v for v in self.variables.values()
                if (causality is None or v.causality == causality) and (type_ is None or v.type == type_)]


@functools.lru_cache(maxsize=None)
def description(model):
    return Description(unpacked(model))


# ---------------------------------------------------------------- ctypes

fmi2Component = ctypes.c_void_p
fmi2FMUstate = ctypes.c_void_p
_vr_array = ctypes.POINTER(ctypes.c_uint)
LOGGER = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p)
ALLOCATE = ctypes.CFUNCTYPE(ctypes.c_void_p, ctypes.c_size_t, ctypes.c_size_t)
FREE = ctypes.CFUNCTYPE(None, ctypes.c_void_p)


class CallbackFunctions(ctypes.Structure):
    _fields_ = [("logger", LOGGER), ("allocateMemory", ALLOCATE), ("freeMemory", FREE),
                ("stepFinished", ctypes.c_void_p), ("componentEnvironment", ctypes.c_void_p)]


_P = ctypes.POINTER
_c = ctypes
SIGNATURES = {
    "fmi2GetTypesPlatform": (_c.c_char_p, []),
    "fmi2GetVersion": (_c.c_char_p, []),
    "fmi2SetDebugLogging": (_c.c_int, [fmi2Component, _c.c_int, _c.c_size_t, _P(_c.c_char_p)]),
    "fmi2Instantiate": (fmi2Component, [_c.c_char_p, _c.c_int, _c.c_char_p, _c.c_char_p,
                                        _P(CallbackFunctions), _c.c_int, _c.c_int]),
    "fmi2FreeInstance": (None, [fmi2Component]),
    "fmi2SetupExperiment": (_c.c_int, [fmi2Component, _c.c_int, _c.c_double, _c.c_double, _c.c_int, _c.c_double]),
    "fmi2EnterInitializationMode": (_c.c_int, [fmi2Component]),
    "fmi2ExitInitializationMode": (_c.c_int, [fmi2Component]),
    "fmi2Terminate": (_c.c_int, [fmi2Component]),
    "fmi2Reset": (_c.c_int, [fmi2Component]),
    "fmi2GetReal": (_c.c_int, [fmi2Component, _vr_array, _c.c_size_t, _P(_c.c_double)]),
    "fmi2GetInteger": (_c.c_int, [fmi2Component, _vr_array, _c.c_size_t, _P(_c.c_int)]),
    "fmi2GetBoolean": (_c.c_int, [fmi2Component, _vr_array, _c.c_size_t, _P(_c.c_int)]),
    "fmi2GetString": (_c.c_int, [fmi2Component, _vr_array, _c.c_size_t, _P(_c.c_char_p)]),
    "fmi2SetReal": (_c.c_int, [fmi2Component, _vr_array, _c.c_size_t, _P(_c.c_double)]),
    "fmi2SetInteger": (_c.c_int, [fmi2Component, _vr_array, _c.c_size_t, _P(_c.c_int)]),
    "fmi2SetBoolean": (_c.c_int, [fmi2Component, _vr_array, _c.c_size_t, _P(_c.c_int)]),
    "fmi2SetString": (_c.c_int, [fmi2Component, _vr_array, _c.c_size_t, _P(_c.c_char_p)]),
    "fmi2GetFMUstate": (_c.c_int, [fmi2Component, _P(fmi2FMUstate)]),
    "fmi2SetFMUstate": (_c.c_int, [fmi2Component, fmi2FMUstate]),
    "fmi2FreeFMUstate": (_c.c_int, [fmi2Component, _P(fmi2FMUstate)]),
    "fmi2SerializedFMUstateSize": (_c.c_int, [fmi2Component, fmi2FMUstate, _P(_c.c_size_t)]),
    "fmi2SerializeFMUstate": (_c.c_int, [fmi2Component, fmi2FMUstate, _c.c_char_p, _c.c_size_t]),
    "fmi2DeSerializeFMUstate": (_c.c_int, [fmi2Component, _c.c_char_p, _c.c_size_t, _P(fmi2FMUstate)]),
    "fmi2GetDirectionalDerivative": (_c.c_int, [fmi2Component, _vr_array, _c.c_size_t, _vr_array, _c.c_size_t,
                                                _P(_c.c_double), _P(_c.c_double)]),
    "fmi2SetRealInputDerivatives": (_c.c_int, [fmi2Component, _vr_array, _c.c_size_t, _P(_c.c_int),
                                               _P(_c.c_double)]),
    "fmi2GetRealOutputDerivatives": (_c.c_int, [fmi2Component, _vr_array, _c.c_size_t, _P(_c.c_int),
                                                _P(_c.c_double)]),
    "fmi2DoStep": (_c.c_int, [fmi2Component, _c.c_double, _c.c_double, _c.c_int]),
    "fmi2CancelStep": (_c.c_int, [fmi2Component]),
    "fmi2GetStatus": (_c.c_int, [fmi2Component, _c.c_int, _P(_c.c_int)]),
    "fmi2GetRealStatus": (_c.c_int, [fmi2Component, _c.c_int, _P(_c.c_double)]),
    "fmi2GetIntegerStatus": (_c.c_int, [fmi2Component, _c.c_int, _P(_c.c_int)]),
    "fmi2GetBooleanStatus": (_c.c_int, [fmi2Component, _c.c_int, _P(_c.c_int)]),
    "fmi2GetStringStatus": (_c.c_int, [fmi2Component, _c.c_int, _P(_c.c_char_p)]),
}
FUNCTIONS = tuple(SIGNATURES)  # the 34 functions of FMI 2.0 for co-simulation


class EventInfo(ctypes.Structure):
    _fields_ = [("newDiscreteStatesNeeded", ctypes.c_int), ("terminateSimulation", ctypes.c_int),
                ("nominalsOfContinuousStatesChanged", ctypes.c_int), ("valuesOfContinuousStatesChanged", ctypes.c_int),
                ("nextEventTimeDefined", ctypes.c_int), ("nextEventTime", ctypes.c_double)]


# the 10 functions of FMI 2.0 for model exchange only
MODEL_EXCHANGE_SIGNATURES = {
    "fmi2EnterEventMode": (_c.c_int, [fmi2Component]),
    "fmi2NewDiscreteStates": (_c.c_int, [fmi2Component, _P(EventInfo)]),
    "fmi2EnterContinuousTimeMode": (_c.c_int, [fmi2Component]),
    "fmi2CompletedIntegratorStep": (_c.c_int, [fmi2Component, _c.c_int, _P(_c.c_int), _P(_c.c_int)]),
    "fmi2SetTime": (_c.c_int, [fmi2Component, _c.c_double]),
    "fmi2SetContinuousStates": (_c.c_int, [fmi2Component, _P(_c.c_double), _c.c_size_t]),
    "fmi2GetEventIndicators": (_c.c_int, [fmi2Component, _P(_c.c_double), _c.c_size_t]),
    "fmi2GetContinuousStates": (_c.c_int, [fmi2Component, _P(_c.c_double), _c.c_size_t]),
    "fmi2GetDerivatives": (_c.c_int, [fmi2Component, _P(_c.c_double), _c.c_size_t]),
    "fmi2GetNominalsOfContinuousStates": (_c.c_int, [fmi2Component, _P(_c.c_double), _c.c_size_t]),
}
MODEL_EXCHANGE_FUNCTIONS = tuple(MODEL_EXCHANGE_SIGNATURES)


@functools.lru_cache(maxsize=None)
def library(model):
    """The FMU binary of `model`, loaded RTLD_LOCAL, with every FMI function typed."""
    folder = unpacked(model)
    binary = folder / "binaries" / "linux64" / f"{description(model).identifier}.so"
    dll = ctypes.CDLL(str(binary), mode=os.RTLD_NOW | os.RTLD_LOCAL)
    for name, (restype, argtypes) in (SIGNATURES | MODEL_EXCHANGE_SIGNATURES).items():
        function = getattr(dll, name)
        function.restype = restype
        function.argtypes = argtypes
    return dll


def vr_array(vrs):
    return (ctypes.c_uint * len(vrs))(*vrs)


def _unescape(message):
    # the FMU hands the logger a printf format: every '%' of its text is doubled
    return message.decode(errors="replace").replace("%%", "%")


class Instance:
    """One FMU instance through the raw C API. Every method returns the raw
    fmi2Status (plus values); self.messages holds (status, category, text) of
    everything logged, self.messages_since(mark) those after a mark."""

    def __init__(self, model, name="robustness", logging_on=False, logger=True, environment=True,
                 guid=None, fmu_type=fmi2CoSimulation):
        self.model = model
        self.dll = library(model)
        self.description = description(model)
        self.variables = self.description.variables
        self.messages = []

        def log(env, instance_name, status, category, message):
            self.messages.append((status, (category or b"").decode(), _unescape(message or b"")))

        self._logger = LOGGER(log) if logger else LOGGER()
        self._callbacks = CallbackFunctions(self._logger, ALLOCATE(), FREE(), None,
                                            ctypes.c_void_p(id(self)) if environment else None)
        self.c = self.dll.fmi2Instantiate(name.encode() if name is not None else None, fmu_type,
                                          (guid if guid is not None else self.description.guid).encode(),
                                          f"file://{unpacked(model)}/resources".encode(),
                                          ctypes.byref(self._callbacks), 0, 1 if logging_on else 0)

    # -- helpers
    def vr(self, name):
        return self.variables[name].vr

    def mark(self):
        return len(self.messages)

    def messages_since(self, mark):
        return self.messages[mark:]

    def errors_since(self, mark):
        return [text for status, _, text in self.messages[mark:] if status >= fmi2Error]

    def call(self, function, *args):
        return getattr(self.dll, function)(self.c, *args)

    # -- life cycle
    def setup(self, start=0.0, stop=None):
        return self.dll.fmi2SetupExperiment(self.c, 0, 0.0, start, stop is not None,
                                            0.0 if stop is None else stop)

    def enter(self):
        return self.dll.fmi2EnterInitializationMode(self.c)

    def exit(self):
        return self.dll.fmi2ExitInitializationMode(self.c)

    def initialize(self, parameters=None, start=0.0, stop=None):
        """setupExperiment, enterInitializationMode, the parameters, exitInitializationMode: the worst status."""
        statuses = [self.setup(start, stop), self.enter()]
        if parameters:
            statuses.append(self.set(parameters))
        statuses.append(self.exit())
        return max(statuses)

    def step(self, time, step, no_prior=True):
        return self.dll.fmi2DoStep(self.c, time, step, 1 if no_prior else 0)

    def terminate(self):
        return self.dll.fmi2Terminate(self.c)

    def reset(self):
        return self.dll.fmi2Reset(self.c)

    def free(self):
        if self.c:
            self.dll.fmi2FreeInstance(self.c)
            self.c = None

    # -- values
    def set(self, values):
        """Set {name: value}, one call per variable: the worst status."""
        worst = fmi2OK
        for name, value in values.items():
            variable = self.variables[name]
            vrs = vr_array([variable.vr])
            if variable.type == "Real":
                status = self.dll.fmi2SetReal(self.c, vrs, 1, (ctypes.c_double * 1)(value))
            elif variable.type == "Boolean":
                status = self.dll.fmi2SetBoolean(self.c, vrs, 1, (ctypes.c_int * 1)(1 if value else 0))
            else:
                status = self.dll.fmi2SetInteger(self.c, vrs, 1, (ctypes.c_int * 1)(int(value)))
            worst = max(worst, status)
        return worst

    def set_reals(self, names, values):
        """One fmi2SetReal call for several variables."""
        return self.dll.fmi2SetReal(self.c, vr_array([self.vr(n) for n in names]), len(names),
                                    (ctypes.c_double * len(names))(*values))

    def get_reals(self, names):
        """(status, [values]) of one fmi2GetReal call."""
        values = (ctypes.c_double * len(names))()
        status = self.dll.fmi2GetReal(self.c, vr_array([self.vr(n) for n in names]), len(names), values)
        return status, list(values)

    def get(self, names):
        """The values; raises when fmi2GetReal returns more than fmi2Warning."""
        status, values = self.get_reals(names)
        if status > fmi2Warning:
            raise RuntimeError(f"fmi2GetReal returned {STATUS_NAMES[status]}: {self.messages[-3:]}")
        return values

    def get_integer(self, name):
        value = ctypes.c_int()
        status = self.dll.fmi2GetInteger(self.c, vr_array([self.vr(name)]), 1, ctypes.byref(value))
        return status, value.value

    # -- model exchange
    def states(self, count=None):
        """(status, [x]) of fmi2GetContinuousStates for `count` states (default: the FMU's)."""
        n = self.description.n_states if count is None else count
        x = (ctypes.c_double * max(n, 1))()
        status = self.dll.fmi2GetContinuousStates(self.c, x, n)
        return status, list(x)[:n]

    def set_states(self, x):
        return self.dll.fmi2SetContinuousStates(self.c, (ctypes.c_double * max(len(x), 1))(*x), len(x))

    def derivatives(self, count=None):
        n = self.description.n_states if count is None else count
        dx = (ctypes.c_double * max(n, 1))()
        status = self.dll.fmi2GetDerivatives(self.c, dx, n)
        return status, list(dx)[:n]

    def event_indicators(self, count=None):
        n = self.description.n_event_indicators if count is None else count
        z = (ctypes.c_double * max(n, 1))()
        status = self.dll.fmi2GetEventIndicators(self.c, z, n)
        return status, list(z)[:n]

    def new_discrete_states(self):
        """(status, EventInfo)."""
        info = EventInfo()
        status = self.dll.fmi2NewDiscreteStates(self.c, ctypes.byref(info))
        return status, info

    def set_time(self, time):
        return self.dll.fmi2SetTime(self.c, time)

    def real_status(self, kind=fmi2LastSuccessfulTime):
        value = ctypes.c_double(math.nan)
        status = self.dll.fmi2GetRealStatus(self.c, kind, ctypes.byref(value))
        return status, value.value

    def boolean_status(self, kind=fmi2Terminated):
        value = ctypes.c_int(-1)
        status = self.dll.fmi2GetBooleanStatus(self.c, kind, ctypes.byref(value))
        return status, value.value

    # -- FMU state
    def get_state(self, state=None):
        """(status, state); `state` (a c_void_p) is reused when given."""
        state = state if state is not None else fmi2FMUstate()
        status = self.dll.fmi2GetFMUstate(self.c, ctypes.byref(state))
        return status, state

    def set_state(self, state):
        return self.dll.fmi2SetFMUstate(self.c, state)

    def free_state(self, state):
        return self.dll.fmi2FreeFMUstate(self.c, ctypes.byref(state))

    def serialize(self, state):
        """(status, bytes)."""
        size = ctypes.c_size_t()
        status = self.dll.fmi2SerializedFMUstateSize(self.c, state, ctypes.byref(size))
        if status != fmi2OK:
            return status, b""
        buffer = ctypes.create_string_buffer(size.value)
        status = self.dll.fmi2SerializeFMUstate(self.c, state, buffer, size.value)
        return status, buffer.raw

    def deserialize(self, blob, size=None):
        """(status, state)."""
        state = fmi2FMUstate()
        status = self.dll.fmi2DeSerializeFMUstate(self.c, blob, len(blob) if size is None else size,
                                                  ctypes.byref(state))
        return status, state

    def snapshot(self):
        """The serialized form of the instance now (fmi2GetFMUstate + serialize + free): bytes."""
        status, state = self.get_state()
        assert status == fmi2OK, self.messages[-3:]
        status, blob = self.serialize(state)
        assert status == fmi2OK, self.messages[-3:]
        assert self.free_state(state) == fmi2OK
        return blob

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.free()


def vector(name, size):
    return [f"{name}[{i}]" for i in range(1, size + 1)]


def real_outputs(model):
    return [v.name for v in description(model).of("output", "Real")]


# ---------------------------------------------------------------- crash isolation

class IsolatedFailure(Exception):
    """The forked child crashed, hung or could not return its result."""


def run_isolated(function, *args, timeout=120, **kwargs):
    """function(*args, **kwargs) in a forked child: its return value (pickled
    back), its exception re-raised, or IsolatedFailure when the child dies
    (a signal, e.g. a segmentation fault) or exceeds `timeout` seconds."""
    read_end, write_end = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child
        os.close(read_end)
        code = 0
        try:
            signal.alarm(int(timeout) + 5)
            try:
                payload = pickle.dumps(("ok", function(*args, **kwargs)))
            except BaseException as error:  # noqa: BLE001 (handed back to the parent)
                code = 1
                try:
                    payload = pickle.dumps(("raise", error))
                except Exception:  # noqa: BLE001
                    payload = pickle.dumps(("raise", RuntimeError(repr(error))))
            with os.fdopen(write_end, "wb") as pipe:
                pipe.write(payload)
        finally:
            os._exit(code)
    os.close(write_end)
    chunks = []
    with os.fdopen(read_end, "rb") as pipe:
        while True:
            ready, _, _ = select.select([pipe], [], [], timeout)
            if not ready:
                os.kill(pid, signal.SIGKILL)
                os.waitpid(pid, 0)
                raise IsolatedFailure(f"{getattr(function, '__name__', function)} hung (> {timeout} s): killed")
            chunk = os.read(pipe.fileno(), 1 << 20)
            if not chunk:
                break
            chunks.append(chunk)
    _, wait_status = os.waitpid(pid, 0)
    if os.WIFSIGNALED(wait_status):
        name = signal.Signals(os.WTERMSIG(wait_status)).name
        raise IsolatedFailure(f"{getattr(function, '__name__', function)} crashed: killed by {name}")
    if not chunks:
        raise IsolatedFailure(f"{getattr(function, '__name__', function)} exited "
                              f"with status {os.WEXITSTATUS(wait_status)} and no result")
    kind, value = pickle.loads(b"".join(chunks))
    if kind == "raise":
        raise value
    return value


def isolated(function, *args, **kwargs):
    """run_isolated with the FMUs extracted and loaded first in this process
    (so that the children share them instead of extracting their own)."""
    for model in ALL_FMUS:
        library(model)
    return run_isolated(function, *args, **kwargs)


def blob_parts(blob):
    """(header fields as a dict, model data bytes) of a serialized state."""
    magic, version, data_size, guid, time, stop_time, state, stop_defined, checksum = BLOB_HEADER.unpack_from(blob)
    header = {"magic": magic, "version": version, "data_size": data_size, "guid": guid.rstrip(b"\0").decode(),
              "time": time, "stop_time": stop_time, "state": state, "stop_time_defined": stop_defined,
              "checksum": checksum}
    return header, bytes(blob[BLOB_HEADER.size:])


# ---------------------------------------------------------------- the C harnesses of tests/c

BUILD_VARIANTS = {
    # variant: (environment variable naming the build folder, default folder, extra CMake options)
    "plain": ("ATTITUDE_TEST_BUILD", "build-tests", ["-DCMAKE_BUILD_TYPE=RelWithDebInfo"]),
    "asan": ("ATTITUDE_ASAN_BUILD", "build-asan", ["-DCMAKE_BUILD_TYPE=RelWithDebInfo", "-DATTITUDE_SANITIZE=ON"]),
    "fuzz": ("ATTITUDE_FUZZ_BUILD", "build-fuzz", ["-DCMAKE_BUILD_TYPE=RelWithDebInfo", "-DATTITUDE_SANITIZE=ON",
                                                   "-DATTITUDE_FUZZ=ON", "-DCMAKE_C_COMPILER=clang"]),
}


def build_folder(variant):
    variable, default, _ = BUILD_VARIANTS[variant]
    return Path(os.environ.get(variable) or REPOSITORY / default)


def build_harnesses(variant, targets=("fmu_cycles", "fmu_me_cycles", "fmu_threads")):
    """Configures (once) and builds the tests/c targets of a build variant; the
    folder. The build is incremental: a no-op when nothing changed."""
    import subprocess  # noqa: PLC0415
    import sys  # noqa: PLC0415
    folder = build_folder(variant)
    _, _, options = BUILD_VARIANTS[variant]
    if not (folder / "CMakeCache.txt").is_file():
        # the harnesses load linux64 binaries only: no cross builds
        subprocess.run(["cmake", "-S", str(REPOSITORY), "-B", str(folder), f"-DPython3_EXECUTABLE={sys.executable}",
                        "-DATTITUDE_TESTS=ON", "-DATTITUDE_WIN64=OFF", "-DATTITUDE_AARCH64=OFF", f"-DFMU_OUTPUT_DIR={folder / 'fmus'}",
                        *options],
                       check=True, capture_output=True, text=True)
    subprocess.run(["cmake", "--build", str(folder), "-j2", "--target", *targets],
                   check=True, capture_output=True, text=True)
    return folder


def harness_path(folder, name):
    return Path(folder) / "tests" / "c" / name


def staged_fmu_folders(folder):
    """The unpacked FMUs a build folder stages (the binaries of that build), in the order of ALL_FMUS."""
    return [str(Path(folder) / model / "fmu") for model in MODELS + (LOOP,)] + [
        str(Path(folder) / LOOP / f"fmu-{INTEGER_FLAVOUR}")]
