"""One FMU instance with name-based access, for parameters, tests and single values; the
master's inner loop uses `refs` and fmpy's ctypes functions instead."""

import itertools
import weakref
from ctypes import byref

from fmpy import calloc, extract, free, read_model_description
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2ValueReference, printLogMessage)
from fmpy.logging import addLoggerProxy

_extracted = {}

# fmpy's native proxy, which formats the FMU's "%s" messages, holds one logger for the whole
# process: the last one it was given, for every instance (fmpy's printing ones too). A logger
# per instance would send each one's messages to the newest instance and, once that one is
# collected, call a freed callback. So there is one logger, made once and never freed; it
# finds the instance by the environment pointer the instance was created with and prints, as
# fmpy does, for instances that keep nothing.
_keeping = weakref.WeakValueDictionary()
_environments = itertools.count(1)


def _log(environment, instance_name, status, category, message):
    keeper = _keeping.get(environment)
    if keeper is None:
        printLogMessage(environment, instance_name, status, category, message)
    elif status > 1:  # above fmi2Warning
        keeper.messages.append(message.decode(errors="replace"))


_LOGGER = fmi2CallbackLoggerTYPE(_log)


def unpacked(path):
    """(model description, directory) of an FMU, extracted once per process."""
    if path not in _extracted:
        _extracted[path] = (read_model_description(str(path)), extract(str(path)))
    return _extracted[path]


class Slave:
    """An instantiated FMU. With `keep_messages`, what its logger receives above
    fmi2Warning is kept in `messages` (a master reports it with the failure) instead of
    fmpy's default printing."""

    def __init__(self, path, name, logging_on=False, keep_messages=False):
        md, directory = unpacked(path)
        self.variables = {v.name: v for v in md.modelVariables}
        self.messages = []
        # the ctypes callbacks must live as long as the instance (None: fmpy's printing ones)
        self.callbacks = callbacks = self._keeping_callbacks() if keep_messages else None
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=directory,
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate(callbacks=callbacks, loggingOn=logging_on)

    def _keeping_callbacks(self):
        environment = next(_environments)
        _keeping[environment] = self
        callbacks = fmi2CallbackFunctions()
        callbacks.logger = _LOGGER
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        callbacks.componentEnvironment = environment
        addLoggerProxy(byref(callbacks))
        return callbacks

    def refs(self, *names):
        """The value references of `names` as a ctypes array, for fmpy's fmi2GetReal etc."""
        return (fmi2ValueReference * len(names))(*(self.variables[n].valueReference for n in names))

    def set(self, **values):
        """Sets each variable as its type says: a String (fmi2SetString, e.g. `waypoints`)
        from its text, an Integer or a Real from a number."""
        for name, value in values.items():
            v = self.variables[name]
            if v.type == "String":
                self.fmu.setString([v.valueReference], [str(value)])
            elif v.type == "Integer":
                self.fmu.setInteger([v.valueReference], [int(value)])
            else:
                self.fmu.setReal([v.valueReference], [float(value)])

    def get(self, *names):
        """The values of `names`: a String's text (decoded), a number otherwise."""
        out = []
        for name in names:
            v = self.variables[name]
            if v.type == "String":
                out.append(self.fmu.getString([v.valueReference])[0].decode())
                continue
            get = self.fmu.getInteger if v.type == "Integer" else self.fmu.getReal
            out.append(get([v.valueReference])[0])
        return out

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
