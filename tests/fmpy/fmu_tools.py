"""Loading our FMUs with fmpy the way an importing tool does: the model description, an
extracted copy, FMU2Slave instances with a logger callback that records every message."""

import ctypes
from dataclasses import dataclass

from fmpy import calloc, extract, free, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.logging import addLoggerProxy

# fmi2Status values (FMI 2.0 standard, fmi2FunctionTypes.h).
OK, WARNING, DISCARD, ERROR, FATAL = range(5)


@dataclass(frozen=True)
class LogRecord:
    instance: str
    status: int
    category: str
    message: str


class LogCapture:
    """fmi2CallbackFunctions whose logger records (instance, status, category, message).

    The FMU's logger is printf-style variadic, which ctypes cannot receive; fmpy's native
    logger proxy formats the message and passes the result to the Python callback."""

    def __init__(self):
        self.records = []
        # Keep references: the FMU holds raw pointers to these for the instance's lifetime.
        self._logger = fmi2CallbackLoggerTYPE(self._log)
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = self._logger
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(ctypes.byref(self.callbacks))

    def _log(self, _environment, instance, status, category, message):
        def text(value):
            return value.decode("utf-8", "replace") if value is not None else None

        self.records.append(LogRecord(text(instance), status, text(category), text(message)))

    def find(self, status=None, contains=""):
        """Records with this status whose message contains `contains`."""
        return [r for r in self.records
                if (status is None or r.status == status) and contains in r.message]

    def clear(self):
        self.records.clear()


class Fmu:
    """A .fmu: its model description (read and validated by fmpy) and an extracted copy."""

    def __init__(self, path, unzipdir):
        self.path = path
        self.description = read_model_description(str(path), validate=True)
        self.unzipdir = str(extract(str(path), unzipdir=unzipdir))
        self.variables = {v.name: v for v in self.description.modelVariables}
        self.categories = {c.name for c in self.description.logCategories}

    def vr(self, name):
        return self.variables[name].valueReference

    def enum_value(self, variable, item):
        """The value of enumeration item `item` of `variable`'s declared type."""
        items = self.variables[variable].declaredType.items
        return int(next(i.value for i in items if i.name == item))

    def instance(self, name, capture=None, guid=None, logging_on=False):
        """A new instantiated FMU2Slave (instantiate() done, nothing else)."""
        slave = Slave(self, name, guid or self.description.guid)
        slave.fmu.instantiate(callbacks=capture.callbacks if capture else None,
                              loggingOn=logging_on)
        return slave


class Slave:
    """An FMU2Slave with by-name access."""

    def __init__(self, fmu, name, guid):
        self.owner = fmu
        self.fmu = FMU2Slave(guid=guid, unzipDirectory=fmu.unzipdir,
                             modelIdentifier=fmu.description.coSimulation.modelIdentifier,
                             instanceName=name)

    def _is_real(self, name):
        return self.owner.variables[name].type == "Real"

    def set(self, **values):
        for name, value in values.items():
            vr = [self.owner.vr(name)]
            if isinstance(value, str):
                value = self.owner.enum_value(name, value)
            if self._is_real(name):
                self.fmu.setReal(vr, [float(value)])
            else:
                self.fmu.setInteger(vr, [int(value)])

    def get(self, *names):
        values = []
        for name in names:
            vr = [self.owner.vr(name)]
            if self._is_real(name):
                values.append(self.fmu.getReal(vr)[0])
            else:
                values.append(self.fmu.getInteger(vr)[0])
        return values if len(values) != 1 else values[0]

    def initialize(self, start=0.0, stop=None, **parameters):
        """setupExperiment, then the parameters in initialization mode, then exit."""
        self.fmu.setupExperiment(startTime=start, stopTime=stop)
        self.fmu.enterInitializationMode()
        self.set(**parameters)
        self.fmu.exitInitializationMode()
