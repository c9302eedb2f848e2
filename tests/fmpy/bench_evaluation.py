"""Run: .venv/bin/python tests/fmpy/bench_evaluation.py fmu-build/JournalBearing.fmu

Cost of one JournalBearing evaluation through fmpy (FMU2Slave): set the 5 inputs, read F_x,
F_y; Dynamic vs Finite (adaptive, default accuracy), along a slowly moving state, interleaved."""
import time, math, sys
import numpy as np
from fmpy import read_model_description, extract
from fmpy.fmi2 import FMU2Slave

path = sys.argv[1]
md = read_model_description(path)
vr = {v.name: v.valueReference for v in md.modelVariables}
unz = extract(path)

def make(model):
    s = FMU2Slave(guid=md.guid, unzipDirectory=unz, modelIdentifier=md.coSimulation.modelIdentifier, instanceName=f"b{model}")
    s.instantiate(); s.setupExperiment(startTime=0.0); s.enterInitializationMode()
    s.setInteger([vr["model"]], [model]); s.setReal([vr["L"]], [0.004])  # L/D 0.2
    s.exitInitializationMode()
    return s

ins = [vr[n] for n in ("e_x", "e_y", "v_x", "v_y", "omega")]
outs = [vr["F_x"], vr["F_y"]]
c = 20e-6
def states(n, k0):
    for k in range(k0, k0 + n):
        a = 1e-3 * k
        eps = 0.5 + 0.45 * math.sin(0.37 * a)
        yield [eps * c * math.cos(a), eps * c * math.sin(a), 1e-3 * math.cos(a), -1e-3 * math.sin(a), 100.0 + 50 * math.sin(a)]

def run(s, n, k0):
    t = time.perf_counter()
    for x in states(n, k0):
        s.setReal(ins, x); s.getReal(outs)
    return (time.perf_counter() - t) / n

dyn, fin = make(3), make(4)
run(dyn, 200, 0); run(fin, 200, 0)
rows = []
for r in range(7):
    rows.append((run(dyn, 2000, 2000 * r), run(fin, 2000, 2000 * r)))
d = np.median([a for a, _ in rows]); f = np.median([b for _, b in rows])
print(f"through fmpy, median of 7 interleaved rounds of 2000 states (L/D 0.2): dynamic {d*1e6:.1f} us, finite adaptive {f*1e6:.1f} us, ratio {f/d:.2f}")
