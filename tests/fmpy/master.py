"""A co-simulation master in Python over fmpy's FMU2Slave: fixed-step Gauss-Seidel with the
film force held over each step (zero-order hold), the plain scheme of docs/theory.md section 4.

It couples the FMUs by variable name exactly as the Rust master does (src/master/coupling.rs):
at a communication point t the crank's e, v, omega go to the bearing, whose F goes to the
crank; then the crank steps t -> t + H with F held (its linearisation inputs K, C stay at their
start value 0), then the bearing steps, and the new kinematics are read. The run stops when the
crank angle reaches the end angle.
"""

import math
import time
from dataclasses import dataclass

import numpy as np
from fmpy.fmi2 import fmi2Real, fmi2ValueReference

# The paper's case (docs/theory.md sections 2-3; the paper's Tables 1-2): Dynamic model, L/D = 0.5,
# free crank from 250 rad/s, gravity along +X, mechanism integrator tolerance 1e-8.
PAPER_BEARING = dict(D=0.020, L=0.5 * 0.020, c=20e-6, mu=0.0117, model="dynamic",
                     quadrature="exact")
PAPER_CRANK = dict(crank_length=0.0508, rod_length=0.2032, rod_com=0.0508,
                   crank_inertia=0.006, rod_inertia=0.010, crank_mass=0.80, rod_mass=1.36,
                   slider_mass=0.91, g=9.81, gravity_direction="along_x", drive="free",
                   crank_speed_0=250.0, tolerance=1e-8)
NOMINAL_SPEED = PAPER_CRANK["crank_speed_0"]

KINEMATICS = ("e_x", "e_y", "v_x", "v_y", "omega")
FORCE = ("F_x", "F_y")
# Columns of a run: time, then the crank's outputs, then the bearing's.
CRANK_OUT = KINEMATICS + ("q", "q_dot")
BEARING_OUT = FORCE + ("eps",)
COLUMNS = ("time",) + CRANK_OUT + BEARING_OUT


@dataclass
class Run:
    columns: dict  # name -> NumPy array, one entry per communication point
    steps: int
    wall_s: float


def _refs(fmu, names):
    return (fmi2ValueReference * len(names))(*(fmu.vr(n) for n in names))


def end_time(revolutions):
    """The Rust master's bound: twice the nominal time (a free crank slows down under load);
    the run really ends on the crank angle."""
    return 2.0 * revolutions * 2.0 * math.pi / NOMINAL_SPEED


class CoupledPair:
    """One SliderCrank and one JournalBearing instance (fmu_tools.Fmu), initialised with
    their parameters and wired by name; `kin` and `film` hold the exchanged values."""

    def __init__(self, bearing, crank, stop_s, bearing_parameters=None,
                 crank_parameters=None, name=""):
        crank_slave = crank.instance("crank" + name)
        crank_slave.initialize(stop=stop_s, **(crank_parameters or PAPER_CRANK))
        bearing_slave = bearing.instance("bearing" + name)
        bearing_slave.initialize(stop=stop_s, **(bearing_parameters or PAPER_BEARING))
        self.crank, self.bearing = crank_slave.fmu, bearing_slave.fmu
        self._crank_out, self._crank_in = _refs(crank, CRANK_OUT), _refs(crank, FORCE)
        self._bearing_in = _refs(bearing, KINEMATICS)
        self._bearing_out = _refs(bearing, BEARING_OUT)
        self.kin = (fmi2Real * len(CRANK_OUT))()
        self.film = (fmi2Real * len(BEARING_OUT))()
        self.exchange()

    def exchange(self):
        """Crank outputs -> bearing inputs; bearing outputs read (direct feed-through)."""
        c, b = self.crank, self.bearing
        c.fmi2GetReal(c.component, self._crank_out, len(CRANK_OUT), self.kin)
        b.fmi2SetReal(b.component, self._bearing_in, len(KINEMATICS), self.kin)
        b.fmi2GetReal(b.component, self._bearing_out, len(BEARING_OUT), self.film)

    def step(self, t, h):
        """One Gauss-Seidel step t -> t + h with the force held, then the exchange."""
        c, b = self.crank, self.bearing
        c.fmi2SetReal(c.component, self._crank_in, len(FORCE), self.film)  # F leads `film`
        c.fmi2DoStep(c.component, t, h, 1)
        b.fmi2DoStep(b.component, t, h, 1)
        self.exchange()

    def row(self, t):
        return (t, *self.kin, *self.film)

    def close(self):
        for slave in (self.crank, self.bearing):
            slave.terminate()
            slave.freeInstance()


def gauss_seidel(bearing, crank, step, revolutions, bearing_parameters=None,
                 crank_parameters=None):
    """Runs the coupled system until q = 2 pi * revolutions; returns every communication
    point. `bearing`, `crank` are fmu_tools.Fmu."""
    end_s = end_time(revolutions)
    end_q = revolutions * 2.0 * math.pi
    pair = CoupledPair(bearing, crank, end_s, bearing_parameters, crank_parameters)
    q_index = CRANK_OUT.index("q")
    started = time.perf_counter()
    t = 0.0
    rows = [pair.row(t)]
    steps = math.ceil(end_s / step)
    for n in range(steps):
        if pair.kin[q_index] >= end_q:
            break
        h = min(step, end_s - t)
        pair.step(t, h)
        t = end_s if n + 1 == steps else t + h
        rows.append(pair.row(t))
    wall = time.perf_counter() - started
    pair.close()
    data = np.array(rows)
    return Run({name: data[:, i] for i, name in enumerate(COLUMNS)}, len(rows) - 1, wall)


def relative_rms(q_ref, e_ref, q, e):
    """sqrt(sum |e(q_i) - e_ref,i|^2 / sum |e_ref,i|^2) over the reference samples, with the
    run (q, e = (e_x, e_y)) interpolated linearly in the crank angle at q_ref."""
    ex = np.interp(q_ref, q, e[0])
    ey = np.interp(q_ref, q, e[1])
    diff = (ex - e_ref[0]) ** 2 + (ey - e_ref[1]) ** 2
    return math.sqrt(np.sum(diff) / np.sum(e_ref[0] ** 2 + e_ref[1] ** 2))
