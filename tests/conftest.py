"""What every test needs from the process it runs in.

fmpy forwards the log messages of every FMI 2.0 FMU instantiated with its default
callbacks to one logger per process, the last one given to fmpy.logging.addLoggerProxy.
fmpy.simulate_fmu registers the logger of its run there and drops it when the run ends,
so an FMU of a later test that logs (a warning while initializing) would call freed
memory and crash the whole run (a bus error, seen in CI). Before each test the proxy is
pointed at a logger that lives as long as the process.
"""

from ctypes import byref

import pytest
from fmpy import calloc, free
from fmpy.fmi1 import printLogMessage
from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions,
                       fmi2CallbackLoggerTYPE)
from fmpy.logging import addLoggerProxy

_LOGGER = fmi2CallbackLoggerTYPE(printLogMessage)     # the process's logger, never freed
_REGISTERED = []                                        # the callbacks given to the proxy, kept


@pytest.fixture(autouse=True)
def _fmpy_logger_that_outlives_the_test():
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = _LOGGER
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(byref(callbacks))    # a new struct each time: the proxy replaces its logger
    _REGISTERED.append(callbacks)
