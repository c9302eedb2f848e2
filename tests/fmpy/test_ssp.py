"""The coupled system as an SSP (tests/fmpy/ssp/SliderCrankBearing.ssd with its parameter set
SliderCrankBearing.ssv), packed with the built FMUs and run by fmpy.ssp.simulate_ssp.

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
    ParameterSet passed to it, and only numeric values (an ssv:Enumeration item name goes
    through int()). The harness therefore reads the SSD's own binding and maps item names to
    their values from the FMUs' model descriptions;
  * DefaultExperiment, units and connection transformations are not used.
"""

import copy
import math
import pathlib
import time
import zipfile

import numpy as np
import pytest
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd

import master

HERE = pathlib.Path(__file__).resolve().parent

SSD = HERE / "ssp" / "SliderCrankBearing.ssd"
SSV = HERE / "ssp" / "SliderCrankBearing.ssv"
SSV_RESOURCE = "resources/SliderCrankBearing.ssv"

# One crank revolution (the free crank slows down: q = 2 pi near t = 0.02746 s), with the
# largest step tried whose result stays within 1 % of the Rust master: relative RMS of e
# against the linearised Rust run over the revolution 1e-7 s: 1.9 %, 6.25e-8 s: 0.49 %,
# 5e-8 s: 0.15 %. 440 000 steps of fmpy's Python loop take about 20 s.
SSP_STEP = 6.25e-8
SSP_STOP = 0.0275


def pack(path, bearing_fmu, crank_fmu, ssv_text=None):
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as ssp:
        ssp.write(SSD, "SystemStructure.ssd")
        if ssv_text is None:
            ssp.write(SSV, SSV_RESOURCE)
        else:
            ssp.writestr(SSV_RESOURCE, ssv_text)
        ssp.write(bearing_fmu, "resources/JournalBearing.fmu")
        ssp.write(crank_fmu, "resources/SliderCrank.fmu")
    return path


@pytest.fixture(scope="module")
def ssp_file(tmp_path_factory, bearing_fmu, crank_fmu):
    return pack(tmp_path_factory.mktemp("ssp") / "SliderCrankBearing.ssp", bearing_fmu,
                crank_fmu)


def bound_parameters(ssp, fmus):
    """The SSD system's ParameterBinding as the ParameterSet simulate_ssp accepts: the
    parameter set read from the SSP, enumeration item names replaced by their values."""
    ssd = read_ssd(str(ssp))
    [binding] = ssd.system.parameterBindings
    [parameter_set] = binding.parameterValues
    parameter_set = copy.deepcopy(parameter_set)
    for parameter in parameter_set.parameters:
        if parameter.type == "Enumeration":
            component, variable = parameter.name.split(".", 1)
            parameter.value = fmus[component].enum_value(variable, parameter.value)
    return parameter_set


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
    """The SSV holds the case the Python and the Rust masters run (master.PAPER_*)."""
    parameters = {p.name: p.value for p in
                  bound_parameters(ssp_file, {"bearing": bearing, "crank": crank}).parameters}
    expected = {**{f"bearing.{k}": v for k, v in master.PAPER_BEARING.items()},
                **{f"crank.{k}": v for k, v in master.PAPER_CRANK.items()}}
    fmus = {"bearing": bearing, "crank": crank}
    assert set(parameters) == set(expected)
    for name, value in expected.items():
        if isinstance(value, str):
            component, variable = name.split(".", 1)
            assert parameters[name] == fmus[component].enum_value(variable, value), name
        else:
            assert float(parameters[name]) == pytest.approx(value, rel=1e-15), name


@pytest.fixture(scope="module")
def ssp_run(ssp_file, bearing, crank, harness_report):
    parameters = bound_parameters(ssp_file, {"bearing": bearing, "crank": crank})
    started = time.perf_counter()
    result = simulate_ssp(str(ssp_file), stop_time=SSP_STOP, step_size=SSP_STEP,
                          parameter_set=parameters)
    wall = time.perf_counter() - started
    harness_report(f"fmpy simulate_ssp: H = {SSP_STEP:g} s to t = {SSP_STOP} s, "
                   f"{len(result)} steps, {wall:.1f} s wall")
    return result


def test_simulate_ssp_applies_the_connections(ssp_run):
    for name in master.KINEMATICS:
        np.testing.assert_array_equal(ssp_run[f"bearing.{name}"], ssp_run[f"crank.{name}"])
    for name in master.FORCE:
        np.testing.assert_array_equal(ssp_run[f"crank.{name}"], ssp_run[f"bearing.{name}"])


def test_simulate_ssp_runs_a_revolution_inside_the_clearance(ssp_run, run_cosim,
                                                             harness_report):
    eps = ssp_run["bearing.eps"]
    assert np.all(eps < 1.0)
    assert eps.max() > 0.9  # the pin does come close to the wall
    assert ssp_run["crank.q"][-1] >= 2 * math.pi
    # Against the Rust master's linearised run, by time (a row holds the values at its
    # label + one step), relative RMS of e = (e_x, e_y) over the Rust samples in the run.
    rust = run_cosim("--model", "dynamic", "--ld", "0.5", "--revolutions", "5",
                     "--coupling", "linearized").data
    t = ssp_run["time"] + SSP_STEP
    inside = rust["time"] <= t[-1]
    e_ref = (rust["e_x"][inside], rust["e_y"][inside])
    rms = master.relative_rms(rust["time"][inside], e_ref, t,
                              (ssp_run["crank.e_x"], ssp_run["crank.e_y"]))
    harness_report(f"fmpy simulate_ssp vs rust linearized: rel RMS in e over the first "
                   f"revolution = {rms:.3e}; max eps {eps.max():.4f} vs "
                   f"{rust['eps'][inside].max():.4f}")
    assert rms < 0.01


def constant_speed_ssv(speed):
    """The SSV with the crank driven at `speed` instead of free from 250 rad/s."""
    text = SSV.read_text()
    for old, new in (('name="crank.drive"><ssv:Enumeration value="free"',
                      'name="crank.drive"><ssv:Enumeration value="constant_speed"'),
                     ('<ssv:Real value="250" unit="rad/s"/>',
                      f'<ssv:Real value="{speed}" unit="rad/s"/>')):
        assert old in text
        text = text.replace(old, new)
    return text


def test_parameter_binding_reaches_the_fmus_only_when_passed(tmp_path, bearing_fmu,
                                                             crank_fmu, bearing, crank):
    """With the crank driven at 100 rad/s by the SSV: applied (as the harness passes it),
    q = 100 t; left to simulate_ssp alone, the FMUs run on their start values (free crank
    from 250 rad/s): fmpy does not apply the SSD's ParameterBindings."""
    ssp = pack(tmp_path / "ConstantSpeed.ssp", bearing_fmu, crank_fmu, constant_speed_ssv(100))
    steps, h = 200, 1e-6
    bound = simulate_ssp(str(ssp), stop_time=steps * h, step_size=h,
                         parameter_set=bound_parameters(ssp, {"bearing": bearing,
                                                              "crank": crank}))
    t = bound["time"] + h
    np.testing.assert_allclose(bound["crank.q"], 100.0 * t, rtol=1e-9)
    unbound = simulate_ssp(str(ssp), stop_time=steps * h, step_size=h)
    speed = unbound["crank.q"][-1] / (unbound["time"][-1] + h)
    assert speed == pytest.approx(250.0, rel=1e-3)
