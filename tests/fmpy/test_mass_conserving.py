"""JournalBearing with cavitation = mass_conserving driven by fmpy: the film content is a state
of the FMU that its steps carry.

* On a prescribed whirling and squeezing orbit, the change of film_volume over the run equals
  the oil that came in and went out, sum of h (supply_flow - side_flow), to round-off: after a
  step the flow outputs are that step's own (end-of-step) rates, whatever inputs are set next.
  The same balance for `reynolds`, which keeps no cavity content, is reported, not asserted.
* fmpy's getFMUstate/setFMUstate and serializeFMUstate/deSerializeFMUstate restore the film:
  the same steps from a restored state give the same outputs, bit for bit.
* The shipped mass-conserving SSP (fmu-build/SliderCrankBearingMassConserving.ssp) binds a
  parameter set that selects the option, and fmpy's SSP master runs it.
"""

import math
import zipfile

import numpy as np
import pytest
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd

from fmu_tools import LogCapture
from ssp_tools import SSV_ENTRY

D, L, C = 0.020, 0.010, 20e-6  # the FMU's default bearing [m]
STEP = 2e-6  # [s]
BIG_OMEGA = 125.0  # whirl speed, half the journal's: the half-frequency whirl [rad/s]
OMEGA = 250.0  # journal speed [rad/s]

# The finite model on the paper's mesh (fixed in the bearing; a coarse 24 x 8 for speed), fed
# at 0.1 MPa on the max-film line so that the film does not starve.
FED_BEARING = dict(model="finite", mesh="paper", n_theta=24, n_z=8, supply="max_film_line",
                   supply_pressure=1e5)


def orbit(t):
    """e, v and omega at t: a whirl of radius 0.5 c at BIG_OMEGA with a radial squeeze of
    0.2 c at 3 BIG_OMEGA."""
    radius = C * (0.5 + 0.2 * math.sin(3 * BIG_OMEGA * t))
    radius_dot = C * 0.2 * 3 * BIG_OMEGA * math.cos(3 * BIG_OMEGA * t)
    s, c = math.sin(BIG_OMEGA * t), math.cos(BIG_OMEGA * t)
    return dict(e_x=radius * c, e_y=radius * s,
                v_x=radius_dot * c - radius * BIG_OMEGA * s,
                v_y=radius_dot * s + radius * BIG_OMEGA * c, omega=OMEGA)


def stateful_bearing(bearing, name, cavitation="mass_conserving", initial_fill=1.0):
    slave = bearing.instance(name, LogCapture())
    slave.initialize(cavitation=cavitation, initial_fill=initial_fill, **FED_BEARING)
    return slave


MEASURED = ("film_volume", "supply_flow", "side_flow", "F_x", "F_y", "cavitated_area_fraction")


def march(slave, first, steps):
    """`steps` steps from step `first`, the inputs at t set before each step (as FMI orders
    them) and those at t + h after it; the MEASURED outputs at each new point."""
    rows = []
    for n in range(first, first + steps):
        t = n * STEP
        slave.set(**orbit(t))
        slave.fmu.doStep(t, STEP)
        slave.set(**orbit(t + STEP))
        rows.append(slave.get(*MEASURED))
    return np.array(rows)


def balance(slave, steps):
    """(change of film_volume, sum of h (supply - side), oil throughput sum of h |supply| +
    h |side|) over `steps` steps of the orbit."""
    slave.set(**orbit(0.0))
    v0 = slave.get("film_volume")
    rows = march(slave, 0, steps)
    volume, supply, side = rows[:, 0], rows[:, 1], rows[:, 2]
    return (volume[-1] - v0, STEP * np.sum(supply - side),
            STEP * np.sum(np.abs(supply) + np.abs(side)), rows)


def test_film_volume_balances_the_flows_over_the_steps(bearing, harness_report):
    steps = 1000  # 2 ms: a quarter of a whirl, three quarters of a squeeze period
    slave = stateful_bearing(bearing, "balance")
    change, net_inflow, throughput, rows = balance(slave, steps)
    error = abs(change - net_inflow)
    harness_report(f"mass_conserving film balance over {steps} steps of {STEP:g} s: "
                   f"dV = {change:.4e} m3, sum h(Q_supply - Q_side) = {net_inflow:.4e} m3, "
                   f"off by {error / throughput:.2e} of the throughput {throughput:.3e} m3")
    # The run must move oil, and cavitate, for the balance to mean anything.
    assert throughput > 1e-3 * math.pi * D * L * C
    assert np.max(rows[:, 5]) > 0.0, "the film cavitated somewhere on the orbit"
    assert np.all(np.isfinite(rows))
    # Every cell's balance is exact in the discrete scheme (a finite-volume step), so the only
    # error is round-off over 1000 steps.
    assert error <= 1e-9 * throughput

    reynolds = stateful_bearing(bearing, "balance-reynolds", cavitation="reynolds")
    change, net_inflow, throughput, _ = balance(reynolds, steps)
    harness_report(f"reynolds (no cavity content) over the same steps: dV = {change:.4e} m3 "
                   f"vs sum h(Q_supply - Q_side) = {net_inflow:.4e} m3, off by "
                   f"{abs(change - net_inflow) / throughput:.2e} of the throughput")


def test_fmu_state_round_trip_restores_the_film(bearing):
    slave = stateful_bearing(bearing, "states", initial_fill=0.9)
    march(slave, 0, 30)
    state = slave.fmu.getFMUstate()
    serialized = slave.fmu.serializeFMUstate(state)
    at_state = slave.get("film_volume")
    first = march(slave, 30, 30)
    assert first[-1, 0] != at_state, "the steps after the state moved the film"

    slave.fmu.setFMUstate(state)
    assert slave.get("film_volume") == at_state
    np.testing.assert_array_equal(march(slave, 30, 30), first)
    slave.fmu.freeFMUstate(state)

    fresh = stateful_bearing(bearing, "states-fresh", initial_fill=0.9)
    restored = fresh.fmu.deSerializeFMUstate(serialized)
    fresh.fmu.setFMUstate(restored)
    fresh.fmu.freeFMUstate(restored)
    assert fresh.get("film_volume") == at_state
    np.testing.assert_array_equal(march(fresh, 30, 30), first)


def bound_parameter_set(ssp):
    [binding] = read_ssd(str(ssp)).system.parameterBindings  # validates the SSD
    [parameter_set] = binding.parameterValues
    return parameter_set


def test_the_mass_conserving_ssp_selects_the_option(mass_conserving_ssp, ssp_file, bearing):
    with zipfile.ZipFile(mass_conserving_ssp) as variant, zipfile.ZipFile(ssp_file) as shipped:
        assert sorted(variant.namelist()) == sorted(shipped.namelist())
        for entry in variant.namelist():
            if entry != SSV_ENTRY:
                assert variant.read(entry) == shipped.read(entry), entry
    values = {p.name: p.value for p in bound_parameter_set(mass_conserving_ssp).parameters}
    assert int(values["bearing.model"]) == bearing.enum_value("model", "finite")
    assert int(values["bearing.cavitation"]) == bearing.enum_value("cavitation",
                                                                   "mass_conserving")
    # Fed: without a supply a mass-conserving film starves.
    assert int(values["bearing.supply"]) != bearing.enum_value("supply", "none")
    assert float(values["bearing.supply_pressure"]) > 0.0


def test_fmpy_runs_the_mass_conserving_ssp(mass_conserving_ssp):
    """A few of the SSD's steps (its 6.25e-8 s) through fmpy's SSP master: the stateful
    bearing gets its inputs, steps and answers a finite force."""
    step, steps = 6.25e-8, 40
    result = simulate_ssp(str(mass_conserving_ssp), stop_time=steps * step, step_size=step,
                          parameter_set=bound_parameter_set(mass_conserving_ssp))
    assert len(result) >= steps
    for name in ("bearing.F_x", "bearing.F_y", "bearing.eps"):
        assert np.all(np.isfinite(result[name])), name


def test_a_tiny_step_after_a_full_one_keeps_the_force(bearing):
    """Found running the mass-conserving SSP in OMSimulator, whose fixed-step master ends a run
    off its time grid with one step of about 1e-18 s (test_omsimulator.py has that run). The
    content after a step sits at e + v h of that step's inputs; the next inputs' e differs from
    it by O(h^2) (the orbit's curvature). A bearing that closed that gap within the next step
    took it, after a step of 2e-6 s, as a squeeze of about 1e3 m/s over a step of 1e-15 s: the
    cells it ruptured kept theta slightly below 1 and were held at p = 0, and |F| fell from 169
    N to 42 N. It closes the gap at the rate of the step that left it, so a tiny step changes
    the film, and the force, by O(its length): the expected value is continuity, the force
    before the step; the same step from inputs at the content's own e is the control."""
    def after_tiny_step(consistent):
        slave = stateful_bearing(bearing, f"tiny-step-{consistent}")
        march(slave, 0, 50)
        t = 50 * STEP
        inputs = orbit(t)
        if consistent:
            before = orbit(t - STEP)
            inputs.update(e_x=before["e_x"] + before["v_x"] * STEP,
                          e_y=before["e_y"] + before["v_y"] * STEP)
        slave.set(**inputs)
        force = math.hypot(*slave.get("F_x", "F_y"))
        slave.fmu.doStep(t, 1e-15)
        return force, math.hypot(*slave.get("F_x", "F_y"))

    before, after = after_tiny_step(consistent=True)
    assert after == pytest.approx(before, rel=1e-3)
    before, after = after_tiny_step(consistent=False)
    assert after == pytest.approx(before, rel=1e-3)
