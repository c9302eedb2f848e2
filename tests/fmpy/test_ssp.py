"""The coupled system's SSP as `cargo xtask fmu` ships it (fmu-build/SliderCrankBearing.ssp:
modelDescription/SliderCrankBearing.ssd and .ssv with the built FMUs), run by fmpy.ssp.simulate_ssp.

What fmpy 0.3.32's SSP master does (read from fmpy/ssp/simulation.py; see README.md):
  * fixed step only; each step every component gets its inputs from the connectors, steps
    and publishes its outputs, and only then are the connections applied (Jacobi): a value
    crosses one connection per step, so the crank sees the force of the kinematics of the
    step before (one step more lag than the Gauss-Seidel masters), and the held-force
    coupling needs about half the Gauss-Seidel step;
  * connectors start at 0 whatever the FMUs' start values; no stop condition but time;
  * a row of the result is labelled with the step's start time but holds the values after
    the step;
  * the SSD's ParameterBindings are parsed but not applied: simulate_ssp applies only the
    ParameterSet passed to it (numbers through int()/float()). The harness passes the SSD's
    own binding; enumerations are bound as ssv:Integer so that it needs no translation;
  * DefaultExperiment, units, connection transformations and vendor annotations (the SSD's
    OMSimulator annotation) are not used; the harness takes the step from that annotation so
    that both tools run the file at the same step.
"""

import math
import time
import zipfile

import numpy as np
import pytest
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd

import master
import ssp_tools
from ssp_tools import SSD_ENTRY, SSV_ENTRY, constant_speed_ssv, oms_step_size, with_ssv

# One revolution, not the SSD's five (DefaultExperiment): fmpy's Python loop takes ~20 s each.
SSP_STOP = ssp_tools.ONE_REVOLUTION_S


def bound_parameters(ssp):
    """The SSD system's ParameterBinding (the parameter set read from the SSP), for
    simulate_ssp, which does not apply it by itself."""
    ssd = read_ssd(str(ssp))
    [binding] = ssd.system.parameterBindings
    [parameter_set] = binding.parameterValues
    return parameter_set


def test_archive_holds_the_ssd_the_ssv_and_the_fmus_just_built(ssp_file, bearing_fmu,
                                                                 crank_fmu):
    with zipfile.ZipFile(ssp_file) as archive:
        assert sorted(archive.namelist()) == sorted(
            [SSD_ENTRY, SSV_ENTRY, "resources/JournalBearing.fmu", "resources/SliderCrank.fmu"])
        assert archive.read("resources/JournalBearing.fmu") == bearing_fmu.read_bytes()
        assert archive.read("resources/SliderCrank.fmu") == crank_fmu.read_bytes()
        assert archive.read(SSD_ENTRY) == ssp_tools.SOURCE_SSD.read_bytes()
        assert archive.read(SSV_ENTRY) == ssp_tools.SOURCE_SSV.read_bytes()


def test_ssd_is_valid_and_describes_the_coupling(ssp_file, bearing, crank):
    ssd = read_ssd(str(ssp_file))  # validates against the SSP 1.0 schema
    components = {c.name: c.source for c in ssd.system.elements}
    assert components == {"crank": "resources/SliderCrank.fmu",
                          "bearing": "resources/JournalBearing.fmu"}
    connections = {(c.startElement, c.startConnector, c.endElement, c.endConnector)
                   for c in ssd.system.connections}
    # The Rust master's wiring: kinematics crank -> bearing, force bearing -> crank.
    expected = {("crank", n, "bearing", n) for n in master.KINEMATICS} | \
               {("bearing", n, "crank", n) for n in master.FORCE}
    assert connections == expected
    fmus = {"bearing": bearing, "crank": crank}
    for element in ssd.system.elements:
        for connector in element.connectors:
            variable = fmus[element.name].variables[connector.name]
            assert variable.causality == connector.kind, (element.name, connector.name)


def test_parameter_set_is_the_papers_case(ssp_file, bearing, crank):
    """The SSV holds the case the Python and the Rust masters run (master.PAPER_*), with each
    enumeration item as its value in the FMU's model description."""
    parameters = {p.name: p for p in bound_parameters(ssp_file).parameters}
    expected = {**{f"bearing.{k}": v for k, v in master.PAPER_BEARING.items()},
                **{f"crank.{k}": v for k, v in master.PAPER_CRANK.items()}}
    fmus = {"bearing": bearing, "crank": crank}
    assert set(parameters) == set(expected)
    for name, value in expected.items():
        if isinstance(value, str):
            component, variable = name.split(".", 1)
            assert parameters[name].type == "Integer", name
            assert int(parameters[name].value) == fmus[component].enum_value(variable, value), name
        else:
            assert parameters[name].type == "Real", name
            assert float(parameters[name].value) == pytest.approx(value, rel=1e-15), name


@pytest.fixture(scope="module")
def ssp_run(ssp_file, harness_report):
    # The step OMSimulator runs the file at. fmpy's Jacobi master, one step more lag, is off by
    # 0.49 % there against the linearised master (1e-7 s: 1.9 %, 5e-8 s: 0.15 %).
    step = oms_step_size(ssp_file)
    started = time.perf_counter()
    result = simulate_ssp(str(ssp_file), stop_time=SSP_STOP, step_size=step,
                          parameter_set=bound_parameters(ssp_file))
    wall = time.perf_counter() - started
    harness_report(f"fmpy simulate_ssp: H = {step:g} s (the SSD's) to t = {SSP_STOP} s, "
                   f"{len(result)} steps, {wall:.1f} s wall")
    return result, step


def test_simulate_ssp_applies_the_connections(ssp_run):
    ssp_run, _ = ssp_run
    for name in master.KINEMATICS:
        np.testing.assert_array_equal(ssp_run[f"bearing.{name}"], ssp_run[f"crank.{name}"])
    for name in master.FORCE:
        np.testing.assert_array_equal(ssp_run[f"crank.{name}"], ssp_run[f"bearing.{name}"])


def test_simulate_ssp_runs_a_revolution_inside_the_clearance(ssp_run, run_cosim,
                                                             harness_report):
    ssp_run, step = ssp_run
    eps = ssp_run["bearing.eps"]
    assert np.all(eps < 1.0)
    assert eps.max() > 0.9  # the pin does come close to the wall
    assert ssp_run["crank.q"][-1] >= 2 * math.pi
    # Against the Rust master's linearised run (a row holds the values at its label + one
    # step).
    rust = run_cosim(*ssp_tools.RUST_LINEARIZED).data
    t = ssp_run["time"] + step
    rms, inside = ssp_tools.rms_against(rust, t, ssp_run["crank.e_x"], ssp_run["crank.e_y"])
    harness_report(f"fmpy simulate_ssp vs rust linearized: rel RMS in e over the first "
                   f"revolution = {rms:.3e}; max eps {eps.max():.4f} vs "
                   f"{rust['eps'][inside].max():.4f}")
    assert rms < 0.01


def test_a_changed_ssv_value_reaches_the_fmus_only_when_passed(ssp_file, tmp_path, crank):
    """With the crank driven at 100 rad/s by the SSV (an enumeration and a real changed):
    applied (as the harness passes it), q = 100 t exactly as the constant-speed drive
    prescribes; left to simulate_ssp alone, the FMUs run on their start values (free crank
    from 250 rad/s, q = 250 t to first order over 0.2 ms): fmpy does not apply the SSD's
    ParameterBindings."""
    ssp = with_ssv(ssp_file, tmp_path / "ConstantSpeed.ssp", constant_speed_ssv(100, crank))
    steps, h = 200, 1e-6
    bound = simulate_ssp(str(ssp), stop_time=steps * h, step_size=h,
                         parameter_set=bound_parameters(ssp))
    t = bound["time"] + h
    np.testing.assert_allclose(bound["crank.q"], 100.0 * t, rtol=1e-9)
    unbound = simulate_ssp(str(ssp), stop_time=steps * h, step_size=h)
    speed = unbound["crank.q"][-1] / (unbound["time"][-1] + h)
    assert speed == pytest.approx(250.0, rel=1e-3)
