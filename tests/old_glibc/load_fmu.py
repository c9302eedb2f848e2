"""Loads an FMU binary with ctypes and runs a short co-simulation life cycle (no fmpy: this
runs inside an old distribution's root, with nothing but its python3). Prints the glibc it ran
on, then `name=repr(value)` lines for the outputs read after each step.

usage: python3 load_fmu.py <binary.so> <guid> JournalBearing|SliderCrank <vr>=<name>...
"""

import ctypes
import sys

binary, guid, model = sys.argv[1], sys.argv[2], sys.argv[3]
variables = dict(arg.split("=", 1)[::-1] for arg in sys.argv[4:])  # name -> vr

libc = ctypes.CDLL(None)
libc.gnu_get_libc_version.restype = ctypes.c_char_p
print("glibc=" + libc.gnu_get_libc_version().decode())

fmu = ctypes.CDLL(binary)
LOGGER = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int,
                          ctypes.c_char_p, ctypes.c_char_p, ctypes.c_char_p)


@LOGGER
def logger(env, instance, status, category, message, argument):
    print("log: " + (argument or message).decode(), file=sys.stderr)


class Callbacks(ctypes.Structure):
    _fields_ = [("logger", LOGGER), ("allocateMemory", ctypes.c_void_p),
                ("freeMemory", ctypes.c_void_p), ("stepFinished", ctypes.c_void_p),
                ("componentEnvironment", ctypes.c_void_p)]


callbacks = Callbacks(logger, None, None, None, None)
fmu.fmi2GetVersion.restype = ctypes.c_char_p
assert fmu.fmi2GetVersion() == b"2.0"
fmu.fmi2Instantiate.restype = ctypes.c_void_p
fmu.fmi2Instantiate.argtypes = [ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p,
                                ctypes.c_char_p, ctypes.POINTER(Callbacks), ctypes.c_int,
                                ctypes.c_int]
c = ctypes.c_void_p(fmu.fmi2Instantiate(b"old", 1, guid.encode(), None,
                                        ctypes.byref(callbacks), 0, 0))
assert c.value, "fmi2Instantiate returned NULL"


def check(status, what):
    assert status == 0, "%s returned %d" % (what, status)


real = ctypes.c_double
fmu.fmi2SetupExperiment.argtypes = [ctypes.c_void_p, ctypes.c_int, real, real, ctypes.c_int,
                                    real]
fmu.fmi2DoStep.argtypes = [ctypes.c_void_p, real, real, ctypes.c_int]
check(fmu.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), "fmi2SetupExperiment")
check(fmu.fmi2EnterInitializationMode(c), "fmi2EnterInitializationMode")
check(fmu.fmi2ExitInitializationMode(c), "fmi2ExitInitializationMode")


def set_real(name, value):
    vr = ctypes.c_uint(int(variables[name]))
    check(fmu.fmi2SetReal(c, ctypes.byref(vr), ctypes.c_size_t(1), ctypes.byref(real(value))),
          "fmi2SetReal " + name)


def get_real(name):
    vr = ctypes.c_uint(int(variables[name]))
    value = real()
    check(fmu.fmi2GetReal(c, ctypes.byref(vr), ctypes.c_size_t(1), ctypes.byref(value)),
          "fmi2GetReal " + name)
    return value.value


if model == "JournalBearing":
    set_real("e_x", 10e-6)
    set_real("e_y", -5e-6)
    set_real("v_x", 1e-3)
    set_real("omega", 250.0)
    check(fmu.fmi2DoStep(c, 0.0, 1e-4, 1), "fmi2DoStep")
    outputs = ["F_x", "F_y", "K_xx", "C_yy"]
else:
    for t in range(100):
        check(fmu.fmi2DoStep(c, t * 1e-5, 1e-5, 1), "fmi2DoStep")
    outputs = ["q", "e_x", "mechanical_energy"]
for name in outputs:
    print("%s=%r" % (name, get_real(name)))
check(fmu.fmi2Terminate(c), "fmi2Terminate")
fmu.fmi2FreeInstance(c)
