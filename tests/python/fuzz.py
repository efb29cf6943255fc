"""A seeded fuzzer of the packed FMUs' C entry points, through ctypes: random sequences of
FMI calls (any function, in any state, with random and extreme arguments, random and
mutated bytes for fmi2DeSerializeFMUstate, FMU states of other instances and of another
FMU, made-up state pointers). After every call it checks that

- the process is alive and the call returned within PER_CALL seconds (a hang detector;
  speed itself is a benchmark's business);
- the status agrees with the FMI 2.0 co-simulation state table, transcribed here
  independently of the layer: a call the table forbids returns fmi2Error, none returns
  fmi2Fatal, and the instance's state follows the table's transitions;
- every fmi2Error comes with a log message of that status, and so does every fmi2Warning
  and fmi2Discard while the master has not changed the log categories;
- no Real value comes back non-finite with fmi2OK or fmi2Warning.

    python fuzz.py [--calls N] [--seed S]    (prints a JSON summary; exit 1 on a violation)
"""

import argparse
import ctypes
import json
import math
import pathlib
import random
import sys
import time

from fmpy import extract, read_model_description

from posereg.paths import FMUS

OK, WARNING, DISCARD, ERROR, FATAL = range(5)
PER_CALL = 1.0

# the FMI 2.0 co-simulation state table (section 4.2.4) for the states a synchronous FMU
# has: instantiated, initializationMode, stepComplete, terminated, error
I, N, S, T, E = "inst", "init", "step", "term", "error"
TABLE = {
    "fmi2SetDebugLogging": {I, N, S, T, E},
    "fmi2SetupExperiment": {I},
    "fmi2EnterInitializationMode": {I},
    "fmi2ExitInitializationMode": {N},
    "fmi2Terminate": {S},
    "fmi2Reset": {I, N, S, T, E},
    "fmi2GetReal": {N, S, T, E}, "fmi2GetInteger": {N, S, T, E},
    "fmi2GetBoolean": {N, S, T, E}, "fmi2GetString": {N, S, T, E},
    "fmi2SetReal": {I, N, S}, "fmi2SetInteger": {I, N, S}, "fmi2SetBoolean": {I, N, S}, "fmi2SetString": {I, N, S},
    "fmi2GetFMUstate": {I, N, S, T, E}, "fmi2SetFMUstate": {I, N, S, T, E}, "fmi2FreeFMUstate": {I, N, S, T, E},
    "fmi2SerializedFMUstateSize": {I, N, S, T, E}, "fmi2SerializeFMUstate": {I, N, S, T, E},
    "fmi2DeSerializeFMUstate": {I, N, S, T, E},
    "fmi2GetDirectionalDerivative": {N, S, T, E},
    "fmi2SetRealInputDerivatives": {I, N, S},
    "fmi2GetRealOutputDerivatives": {S, T, E},
    "fmi2DoStep": {S},
    "fmi2CancelStep": set(),
    "fmi2GetStatus": {S, T}, "fmi2GetRealStatus": {S, T}, "fmi2GetIntegerStatus": {S, T},
    "fmi2GetBooleanStatus": {S, T}, "fmi2GetStringStatus": {S, T},
}
NEXT = {"fmi2EnterInitializationMode": N, "fmi2ExitInitializationMode": S, "fmi2Terminate": T, "fmi2Reset": I}

LOGGER = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p,
                          ctypes.c_char_p)


class Callbacks(ctypes.Structure):
    _fields_ = [("logger", LOGGER), ("allocateMemory", ctypes.c_void_p), ("freeMemory", ctypes.c_void_p),
                ("stepFinished", ctypes.c_void_p), ("componentEnvironment", ctypes.c_void_p)]


LOG = []


@LOGGER
def record(env, name, status, category, fmt, message):
    # the layer always logs ("%s", message); on x86-64 the variadic argument is the 6th
    LOG.append((status, message.decode(errors="replace") if message else ""))


CALLBACKS = Callbacks(record, None, None, None, None)

REALS = [0.0, -0.0, 1.0, -1.0, 0.5, 3.0, 1e-308, -1e-308, 5e-324, 1e6, -1e6, 1e154, 1e305, 1e308, -1e308,
         math.inf, -math.inf, math.nan, 0.1, 0.01, 1e-4, 2.0, 30.0, math.pi, -math.pi, 1e3]
STEPS = [0.01, 0.01, 0.01, 0.001, 0.5, 1.0, 1e5, 1e300, 0.0, -0.01, math.inf, math.nan, 1e-300]
INTEGERS = [-2, -1, 0, 1, 2, 3, 4, 5, 2 ** 31 - 1, -2 ** 31]
# texts for the String parameters (waypoints, obstacles) and anything else: good, bad, null, not UTF-8
TEXTS = [None, b"", b"1,2,90,10", b" 1,2,90,10; 3,0,0,20;", b"1,2,x,5", b"1,1,0.2", b"1,1,0", b"nan,1,1,1",
         b"\xff\xfe", b"1,2,3,4; " * 50]


class Violation(Exception):
    pass


class Fmu:
    """One FMU's library and description, with its own instance and states."""

    def __init__(self, path, rng):
        md = read_model_description(str(path))
        directory = pathlib.Path(extract(str(path)))
        self.name = md.coSimulation.modelIdentifier
        self.lib = ctypes.CDLL(str(directory / "binaries" / "linux64" / f"{self.name}.so"))
        self.guid = md.guid.encode()
        self.reals = [v.valueReference for v in md.modelVariables if v.type == "Real"]
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        # inputs that let PoseRegulator plan (the paper's start) and the plant move
        self.plausible = [(self.vr[n], x) for n, x in (("x", 3.0), ("y", 2.0), ("theta", math.pi), ("v", 0.2),
                                                        ("omega", 0.1)) if n in self.vr]
        self.count = len(md.modelVariables)
        self.rng = rng
        self.c = None
        self.state = None
        self.time = 0.0
        self.states = []      # handed out by the current instance, not freed
        self.dead = []        # freed, or of a freed instance
        self.blobs = []       # serialized states
        self.known = {}       # state pointer -> (instance state, time) when it was saved
        self.last_state = None
        self.functions = {}
        for name in TABLE:
            f = getattr(self.lib, name)
            f.restype = ctypes.c_int
            self.functions[name] = f
        self.lib.fmi2Instantiate.restype = ctypes.c_void_p
        self.lib.fmi2Instantiate.argtypes = [ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p,
                                             ctypes.POINTER(Callbacks), ctypes.c_int, ctypes.c_int]
        self.lib.fmi2FreeInstance.argtypes = [ctypes.c_void_p]

    def instantiate(self):
        rng = self.rng
        bad = rng.random() < 0.2
        name, kind, guid = b"fuzz", 1, self.guid
        if bad:
            name, kind, guid = rng.choice([(None, 1, guid), (b"", 1, guid), (b"fuzz", 0, guid), (b"fuzz", 1, b"{x}"),
                                           (b"fuzz", 1, None)])
        c = self.lib.fmi2Instantiate(name, kind, guid, None, ctypes.byref(CALLBACKS), 0, rng.random() < 0.5)
        if bad:
            if c:
                raise Violation(f"{self.name}: fmi2Instantiate accepted {name, kind, guid}")
            return
        if not c:
            raise Violation(f"{self.name}: fmi2Instantiate refused valid arguments")
        self.c, self.state, self.time, self.logging_changed = c, I, 0.0, False

    def free(self):
        self.lib.fmi2FreeInstance(ctypes.c_void_p(self.c))
        self.dead += self.states
        self.c, self.states, self.known = None, [], {}

    def vrs(self, n):
        rng = self.rng
        pool = list(range(self.count)) * 3 + [self.count, self.count + 7, 2 ** 32 - 1]
        return (ctypes.c_uint * max(n, 1))(*[rng.choice(pool) for _ in range(max(n, 1))])

    def state_pointer(self, other):
        rng = self.rng
        pool = self.states * 4 + self.dead[-3:] + other.states[-2:] + [0x1000, 0xdeadbeef0]
        return ctypes.c_void_p(rng.choice(pool)) if pool else ctypes.c_void_p(None)

    def bytes_for(self, other):
        rng = self.rng
        if not self.blobs or rng.random() < 0.1:
            return bytes(rng.randrange(256) for _ in range(rng.randrange(0, 200)))
        blob = bytearray(rng.choice(self.blobs + other.blobs[-1:]))
        kind = rng.random()
        if kind < 0.3:
            return bytes(blob)
        if kind < 0.8 and blob:
            for _ in range(rng.randint(1, 3)):
                i = rng.randrange(len(blob))
                blob[i] = rng.randrange(256)
            return bytes(blob)
        return bytes(blob[:rng.randrange(len(blob) + 1)]) if rng.random() < 0.5 else bytes(blob) + b"\0"

    def guided(self):
        """A call that moves a run along (so that every state is visited often), or None."""
        c, f = ctypes.c_void_p(self.c), self.functions
        if self.state == I:
            return "fmi2EnterInitializationMode", f["fmi2EnterInitializationMode"](c)
        if self.state == N:
            if self.rng.random() < 0.5:
                vrs, values = zip(*self.plausible)
                n = len(vrs)
                return "fmi2SetReal", f["fmi2SetReal"](c, (ctypes.c_uint * n)(*vrs), n, (ctypes.c_double * n)(*values))
            return "fmi2ExitInitializationMode", f["fmi2ExitInitializationMode"](c)
        if self.state == S:
            status = f["fmi2DoStep"](c, ctypes.c_double(self.time), ctypes.c_double(0.01), 1)
            if status <= WARNING:
                self.time += 0.01
            return "fmi2DoStep", status
        if self.state in (E, T, None):
            return "fmi2Reset", f["fmi2Reset"](c)
        return None

    def call(self, other):
        """One random call on the current instance; returns (function, status)."""
        rng, c, f = self.rng, ctypes.c_void_p(self.c), self.functions
        if rng.random() < 0.35:
            name, status = self.guided()
            return name, status, False, None
        name = rng.choice(list(TABLE))
        n = rng.choice([0, 1, 1, 2, 3])
        if rng.random() < 0.01:
            c = ctypes.c_void_p(None)
        reals = None
        if name == "fmi2SetDebugLogging":
            cats = [rng.choice([b"logEvents", b"logAll", b"logStatusError", b"logNothing"]) for _ in range(n)]
            status = f[name](c, rng.randrange(2), n, (ctypes.c_char_p * max(n, 1))(*cats))
            self.logging_changed = True
        elif name == "fmi2SetupExperiment":
            start, stop = rng.choice([0.0, 0.0, 1.0, -5.0, math.nan, math.inf]), rng.choice([32.0, 1e9, 0.0, math.inf])
            status = f[name](c, 0, ctypes.c_double(0.0), ctypes.c_double(start), rng.randrange(2), ctypes.c_double(stop))
            if status <= WARNING and c:
                self.time = start
        elif name in ("fmi2GetReal", "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString"):
            values = {"fmi2GetReal": ctypes.c_double, "fmi2GetInteger": ctypes.c_int}.get(name, ctypes.c_void_p)
            out = (values * max(n, 1))()
            status = f[name](c, self.vrs(n), n, out)
            if name == "fmi2GetReal":
                reals = list(out)[:n]
        elif name == "fmi2SetReal":
            status = f[name](c, self.vrs(n), n, (ctypes.c_double * max(n, 1))(*[rng.choice(REALS) for _ in range(max(n, 1))]))
        elif name == "fmi2SetInteger":
            status = f[name](c, self.vrs(n), n, (ctypes.c_int * max(n, 1))(*[rng.choice(INTEGERS) for _ in range(max(n, 1))]))
        elif name == "fmi2SetString":
            status = f[name](c, self.vrs(n), n, (ctypes.c_char_p * max(n, 1))(*[rng.choice(TEXTS) for _ in range(max(n, 1))]))
        elif name == "fmi2SetBoolean":
            status = f[name](c, self.vrs(n), n, (ctypes.c_void_p * max(n, 1))())
        elif name == "fmi2GetFMUstate":
            slot = ctypes.c_void_p(rng.choice([None, None, *self.states[-1:], 0x2000]))
            before = slot.value
            status = f[name](c, ctypes.byref(slot))
            if status <= WARNING and c:
                if before is None:
                    self.states.append(slot.value)
                else:  # overwritten in place: make it the latest
                    self.states.remove(before)
                    self.states.append(before)
        elif name == "fmi2SetFMUstate":
            state = self.state_pointer(other)
            self.last_state = state.value
            status = f[name](c, state)
        elif name == "fmi2FreeFMUstate":
            slot = self.state_pointer(other)
            before = slot.value
            status = f[name](c, ctypes.byref(slot))
            if status <= WARNING and c and before in self.states:
                self.states.remove(before)
                self.known.pop(before, None)
                self.dead.append(before)
        elif name in ("fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate"):
            state = self.state_pointer(other)
            size = ctypes.c_size_t(0)
            status = f["fmi2SerializedFMUstateSize"](c, state, ctypes.byref(size))
            if name == "fmi2SerializeFMUstate":
                wanted = size.value if rng.random() < 0.8 else rng.randrange(0, 64)
                buffer = (ctypes.c_char * max(wanted, 1))()
                status = f[name](c, state, buffer, wanted)
                if status <= WARNING and c:
                    self.blobs = (self.blobs + [bytes(buffer[:wanted])])[-8:]
        elif name == "fmi2DeSerializeFMUstate":
            data = self.bytes_for(other)
            slot = ctypes.c_void_p(None)
            status = f[name](c, ctypes.create_string_buffer(data, max(len(data), 1)), len(data), ctypes.byref(slot))
            if status <= WARNING and c:
                self.states.append(slot.value)
        elif name == "fmi2GetDirectionalDerivative":
            status = f[name](c, None, 0, None, 0, None, None)
        elif name in ("fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives"):
            status = f[name](c, None, 0, None, None)
        elif name == "fmi2DoStep":
            t = self.time if rng.random() < 0.9 else rng.choice(REALS)
            h = rng.choice(STEPS)
            status = f[name](c, ctypes.c_double(t), ctypes.c_double(h), 1)
            if status <= WARNING and c:
                self.time = t + h
        elif name.endswith("Status"):
            value = (ctypes.c_double * 2)()
            status = f[name](c, rng.randrange(5), value)
            if name == "fmi2GetRealStatus" and status == OK:
                reals = [value[0]]
        else:
            status = f[name](c)
        return name, status, c.value is None, reals

    def check(self, name, status, null, reals, log):
        if null:
            if status != ERROR:
                raise Violation(f"{self.name}: {name} on a null instance returned {status}")
            return
        if status == FATAL or status > FATAL or status < OK:
            raise Violation(f"{self.name}: {name} in state {self.state} returned {status}: {log}")
        if self.state is not None and self.state not in TABLE[name] and status != ERROR:
            raise Violation(f"{self.name}: {name} is not allowed in state {self.state} but returned {status}")
        # errors are always logged; warnings and discards unless the master turned them off
        quiet = status in (WARNING, DISCARD) and self.logging_changed
        if status != OK and not quiet and not any(s == status for s, _ in log):
            raise Violation(f"{self.name}: {name} returned {status} without a log message of that status: {log}")
        if status in (OK, WARNING) and reals and not all(math.isfinite(x) for x in reals):
            raise Violation(f"{self.name}: {name} returned {reals} with status {status}")
        if status == ERROR:
            self.state = E
        elif status in (OK, WARNING):
            self.state = NEXT.get(name, self.state)
            if name == "fmi2Reset":
                self.time = 0.0
            if name == "fmi2GetFMUstate" and self.states:
                self.known[self.states[-1]] = (self.state, self.time)
            if name == "fmi2SetFMUstate":
                # a state this instance saved restores what it recorded; any other is unknown
                # until a transition or a refusal tells
                self.state, self.time = self.known.get(self.last_state, (None, self.time))

def fuzz(calls, seed):
    rng = random.Random(seed)
    fmus = [Fmu(path, rng) for path in FMUS]
    for fmu in fmus:
        fmu.instantiate()
        while fmu.c is None:
            fmu.instantiate()
    counts, slowest = {}, 0.0
    for k in range(calls):
        fmu = fmus[k % len(fmus)]
        other = fmus[(k + 1) % len(fmus)]
        if rng.random() < 0.002:
            fmu.free()
            while fmu.c is None:
                fmu.instantiate()
            continue
        LOG.clear()
        started = time.perf_counter()
        name, status, null, reals = fmu.call(other)
        took = time.perf_counter() - started
        slowest = max(slowest, took)
        if took > PER_CALL:
            raise Violation(f"{fmu.name}: {name} took {took:.3f} s")
        fmu.check(name, status, null, reals, list(LOG))
        counts[status] = counts.get(status, 0) + 1
    for fmu in fmus:
        fmu.free()
    return {"calls": calls, "seed": seed, "statuses": {str(k): v for k, v in sorted(counts.items())},
            "slowest_call_s": slowest}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--calls", type=int, default=100_000)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    try:
        print(json.dumps(fuzz(args.calls, args.seed)))
    except Violation as v:
        print(f"violation (seed {args.seed}): {v}", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
