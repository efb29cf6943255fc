"""One FMU instance with name-based access, for parameters, tests and single values; the
master's inner loop uses `refs` and fmpy's ctypes functions instead."""

from ctypes import byref

from fmpy import calloc, extract, free, read_model_description
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2ValueReference)
from fmpy.logging import addLoggerProxy

_extracted = {}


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
        def logger(env, instance, status, category, message):
            if status > 1:  # above fmi2Warning
                self.messages.append(message.decode(errors="replace"))

        callbacks = fmi2CallbackFunctions()
        callbacks.logger = fmi2CallbackLoggerTYPE(logger)
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(callbacks))  # formats the FMU's "%s" messages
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
