"""FMI 3.0 FMUs under the project's master (orchestration/master.py): their arrays under
the FMI 2.0 scalar names, and the instance whose C functions the master's loop calls.

The 3.0 editions declare a vector or the inertia tensor as one array (`J`: Float64 with
two <Dimension>s of 3; `M_c`: one of 3) where 2.0 declares scalars (`J[1,1]` …
`J[3,3]`, `M_c[1]` …). scalar_variables() offers every element of a 3.0 array as the
2.0 scalar of the same name, X[i] or X[i,j] (row-major, 1-based), so that one .ssd and
its .ssv files serve both editions: the parameters, the connections and the result's
columns keep their 2.0 names. An element is found once, before the loop, as its array's
value reference and its offset in the array's values (Element).

In the loop, fmi3GetFloat64 and fmi3SetFloat64 move whole arrays: straight into or from
the link's buffer when a link moves whole arrays in their order (the shipped scenarios),
else through a staging buffer of the arrays' values that one NumPy call gathers from or
scatters into (`take` and `put` with `out`, no array allocated), the staging of a set
filled from the FMU when it enters initialization mode, so that an element no
connection sets keeps its value. fmi3DoStep gets its flags (terminateSimulation,
lastSuccessfulTime …) as ctypes objects made once.
"""

import itertools
import math
from ctypes import byref, c_bool, c_double, c_size_t
from dataclasses import dataclass

import numpy as np
from attrs import evolve
from fmpy.fmi3 import FMU3Slave, fmi3ValueReference

from .master import (LogMessage, ParameterError, SetupError, _boolean, _Instance, _log_of, buffer_pointer,
                     fmi2Error)

TYPES = {"Float64": "Real", "Int32": "Integer", "Int64": "Integer", "Enumeration": "Enumeration",
         "Boolean": "Boolean"}
"""The FMI 3.0 variable types of the project's FMUs, as FMI 2.0 names them."""

SETTERS = {"Float64": "setFloat64", "Int32": "setInt32", "Int64": "setInt64", "Enumeration": "setInt64",
           "Boolean": "setBoolean"}
GETTERS = {name: "get" + setter[3:] for name, setter in SETTERS.items()}


@dataclass(frozen=True)
class Element:
    """Where a 2.0 scalar lies in a 3.0 variable: the variable (its valueReference, type,
    start) and the offset of the element in its values, row-major (0 for a scalar)."""
    array: object       # fmpy's ModelVariable
    offset: int
    size: int           # the number of values of the array
    starts: tuple       # the start values of the whole array, as the description writes them


def scalar_variables(description):
    """({name: variable}, {name: Element}) of an FMI 3.0 model description: every variable
    of a type of TYPES, an array as its elements X[i] / X[i,j], each a copy of the array's
    variable with the element's name, start value and the 2.0 type name."""
    variables, elements = {}, {}
    for variable in description.modelVariables:
        if variable.type not in TYPES:
            continue
        shape = tuple(variable.shape or ())
        size = math.prod(shape)
        starts = tuple(variable.start.split() if shape and variable.start is not None else [variable.start] * size)
        for offset, index in enumerate(itertools.product(*(range(1, n + 1) for n in shape))):
            name = f"{variable.name}[{','.join(map(str, index))}]" if shape else variable.name
            variables[name] = evolve(variable, name=name, type=TYPES[variable.type], start=starts[offset],
                                     shape=(), dimensions=[])
            elements[name] = Element(variable, offset, size, starts)
    return variables, elements


class Instance3(_Instance):
    """One FMI 3.0 instance, kept for the Master's life: the _Instance of an FMU3Slave
    (FMU3Model for model exchange), its log straight to the instance's message list (FMI
    3.0's logger gets formatted messages), parameters set as whole arrays, the experiment
    given to fmi3EnterInitializationMode."""

    standard = "fmi3"

    def __init__(self, name, model, fmu_class=FMU3Slave):
        super().__init__(name, model, fmu_class)

    def _prepare(self):
        """The logger and the loop's functions (see _Instance._prepare)."""
        self.instantiate_arguments = {"logMessage": self._log}
        self.experiment = None      # (tolerance, start time, stop time) of the run
        self.seeds = []             # the calls that fill the loop's set stagings from the FMU
        dll = self.slave.dll
        self.get_float64, self.set_float64, self.do_step = (
            dll[function] for function in ("fmi3GetFloat64", "fmi3SetFloat64", "fmi3DoStep"))
        # fmi3DoStep's outputs, read by nobody in the loop: a failed step is its status
        self.flags = [c_bool() for _ in range(3)]       # eventHandlingNeeded, terminateSimulation, earlyReturn
        self.last_successful_time = c_double()

    def _log(self, environment, status, category, message):
        self.messages.append(LogMessage(
            instance=self.name, status=status,
            category=category.decode(errors="replace") if category else "",
            message=message.decode(errors="replace") if message else "", standard=self.standard))

    def setup(self, start_time, stop_time, parameters, tolerance=None):
        """Keep the experiment for fmi3EnterInitializationMode and set the parameters
        [(scalar name, value)], each array whole (its other elements at their start
        values), one call per array. Should the FMU refuse one, the instance is reset and
        the arrays set one at a time, which names the refused one in a ParameterError."""
        self.experiment = (tolerance, start_time, stop_time)
        arrays = {}
        for name, value in parameters:
            element = self.model.elements[name]
            array = element.array
            if array.name not in arrays:
                arrays[array.name] = (array, list(element.starts))
            arrays[array.name][1][element.offset] = value
        try:
            for array, values in arrays.values():
                self._set(array, values)
        except SetupError:
            self._reset()
            for array, values in arrays.values():
                try:
                    self._set(array, values)
                except SetupError as refused:
                    raise ParameterError(f"{self.name}.{array.name} = {values!r} refused: {refused}") from None

    def _set(self, array, values):
        as_type = {"Float64": float, "Boolean": _boolean}.get(array.type, int)   # a value or a start text
        self.call(SETTERS[array.type], [array.valueReference], [as_type(v) for v in values])

    def enter_initialization_mode(self):
        """fmi3EnterInitializationMode with the experiment of setup(), then the loop's set
        stagings filled from the FMU."""
        tolerance, start_time, stop_time = self.experiment
        self.call("enterInitializationMode", tolerance, start_time, stop_time)
        for function, arguments, _ in self.seeds:
            status = function(*arguments)
            if status >= fmi2Error:
                self.worst_status = max(self.worst_status, status)
                raise SetupError(f"{self.name}: fmi3GetFloat64 of its inputs returned status {status}"
                                 + _log_of(self.name, self.messages))

    def value(self, variable):
        element = self.model.elements[variable.name]
        values = self.call(GETTERS[element.array.type], [element.array.valueReference], element.size)
        return values[element.offset]

    def get_calls(self, variables, buffer, offset):
        """fmi3GetFloat64 of the arrays of `variables` (Real elements), into buffer[offset:]."""
        return self._moves(self.get_float64, variables, buffer, offset, getting=True)

    def set_calls(self, variables, buffer, offset):
        """fmi3SetFloat64 of the arrays of `variables` (Real elements), from buffer[offset:]."""
        return self._moves(self.set_float64, variables, buffer, offset, getting=False)

    def step_call(self, time, step_size):
        """The loop's fmi3DoStep from `time` over `step_size` (the loop's c_doubles)."""
        return (self.do_step, (self.component, time, step_size, c_bool(True),
                               *(byref(flag) for flag in self.flags), byref(self.last_successful_time)), self)

    def _moves(self, function, variables, buffer, offset, getting):
        """The calls that move `variables` between the FMU and buffer[offset:]: `function`
        on their arrays (whole, in the order they first appear), straight on the buffer when
        that is where the elements lie, else on a staging buffer gathered from or
        scattered into."""
        elements = [self.model.elements[v.name] for v in variables]
        arrays = list({e.array.name: e for e in elements}.values())     # an Element of each array
        starts = dict(zip((e.array.name for e in arrays),
                          itertools.accumulate([0] + [e.size for e in arrays])))
        positions = [starts[e.array.name] + e.offset for e in elements]
        total = sum(e.size for e in arrays)
        references = (fmi3ValueReference * len(arrays))(*[e.array.valueReference for e in arrays])

        def call(function, pointer):
            return function, (self.component, references, c_size_t(len(arrays)), pointer, c_size_t(total)), self

        if positions == list(range(total)):
            return [call(function, buffer_pointer(buffer, offset))]
        staging = np.zeros(total)
        move = call(function, buffer_pointer(staging, 0))
        transfer = _Transfer(staging, np.array(positions, dtype=np.intp), buffer[offset:offset + len(variables)])
        if getting:
            return [move, (transfer.gather, (), None)]
        self.seeds.append(call(self.get_float64, buffer_pointer(staging, 0)))
        return [(transfer.scatter, (), None), move]


class _Transfer:
    """The loop's calls that copy between a staging buffer and a link's elements, which
    lie at staging[index] (views made once)."""

    def __init__(self, staging, index, elements):
        self.staging, self.index, self.elements = staging, index, elements

    def gather(self):
        """staging[index] into the elements; returns fmi3OK, as the FMI calls of the loop do."""
        np.take(self.staging, self.index, out=self.elements, mode="clip")
        return 0

    def scatter(self):
        """The elements into staging[index]; returns fmi3OK."""
        self.staging.put(self.index, self.elements, mode="clip")
        return 0
