"""The shipped SSP and each FMU in OMSimulator, OpenModelica's FMI/SSP tool, as a second
importer. CI has no OMSimulator, so these tests skip unless LUBEJOINT_OMSIMULATOR names its
executable (`LUBEJOINT_OMSIMULATOR=/path/to/bin/OMSimulator cargo xtask fmpy`); docs/fmus.md
says how to run the system there.

What OMSimulator's fixed-step master "oms-ma" does with the coupling (read from its
SystemWC.cpp): each step every component steps to the next communication point, then the
connections are applied in dependency order. The bearing's force depends directly on its
inputs (ModelStructure), so it is read after the new kinematics reached it: the crank holds
the force of the current state over the next step, one step less lag than fmpy's Jacobi
master. Connectors start at the FMUs' start values, and the result file has a row per
loggingInterval of the SSD's annotation, labelled with the time the values belong to.
"""

import csv
import os
import pathlib
import subprocess

import numpy as np
import pytest

import ssp_tools


@pytest.fixture(scope="session")
def omsimulator():
    path = os.environ.get("LUBEJOINT_OMSIMULATOR")
    if not path:
        pytest.skip("LUBEJOINT_OMSIMULATOR is not set (no OMSimulator to run)")
    if not pathlib.Path(path).is_file():
        pytest.fail(f"LUBEJOINT_OMSIMULATOR={path} does not exist", pytrace=False)
    return path


def run(omsimulator, model, cwd, *options):
    """Runs `OMSimulator model options` in cwd; fails on a non-zero exit or on any line
    OMSimulator prints as a warning or an error (it reports our FMUs' fmi2Warning log lines
    that way too). Returns its output."""
    done = subprocess.run([omsimulator, str(model), f"--tempDir={cwd}", *options], cwd=cwd,
                          capture_output=True, text=True, timeout=600)
    output = done.stdout + done.stderr
    assert done.returncode == 0, output
    complaints = [line for line in output.splitlines()
                  if line.startswith(("warning:", "error:"))]
    assert complaints == [], output
    return output


def read_result(path):
    """OMSimulator's CSV as {signal without the model/system prefix: column}; of rows with the
    same time (it records before and after event handling) the last is kept."""
    with open(path) as file:
        header = next(csv.reader(file))
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    keep = np.append(np.diff(data[:, 0]) > 0, True)
    return {".".join(name.split(".")[-2:]) if "." in name else name: data[keep, i]
            for i, name in enumerate(header)}


@pytest.mark.parametrize("fmu", ["bearing_fmu", "crank_fmu"])
def test_each_fmu_alone_runs_without_a_warning(omsimulator, fmu, request, tmp_path):
    # OMSimulator passes the resources as file:////<dir>/resources, a spelling the FMUs must
    # accept without a warning.
    run(omsimulator, request.getfixturevalue(fmu), tmp_path, "--stopTime=0.01")


@pytest.fixture(scope="module")
def revolution(omsimulator, ssp_file, tmp_path_factory):
    """One revolution of the shipped SSP in OMSimulator (its result columns)."""
    cwd = tmp_path_factory.mktemp("omsimulator")
    run(omsimulator, ssp_file, cwd, f"--stopTime={ssp_tools.ONE_REVOLUTION_S}",
        "--resultFile=run.csv")
    return read_result(cwd / "run.csv")


def test_the_ssp_runs_a_revolution_close_to_the_linearised_master(revolution, ssp_file,
                                                                   run_cosim, harness_report):
    result = revolution
    assert result["crank.q"][-1] >= 2 * np.pi
    assert result["bearing.eps"].max() < 1.0
    rust = run_cosim(*ssp_tools.RUST_LINEARIZED).data
    rms, inside = ssp_tools.rms_against(rust, result["time"], result["crank.e_x"],
                                        result["crank.e_y"])
    harness_report(f"OMSimulator oms-ma, H = {ssp_tools.oms_step_size(ssp_file):g} s: rel RMS "
                   f"in e against rust linearized over the first revolution = {rms:.3e}; max "
                   f"eps {result['bearing.eps'].max():.4f} vs {rust['eps'][inside].max():.4f}")
    # Measured 1.07e-4 (the limit of the zero-order hold: 3.1e-8 s gives 1.08e-4); 1.25e-7 s
    # gives 5.2e-3, 2.5e-7 s 2.5e-2.
    assert rms < 1e-3


def test_a_changed_ssv_value_reaches_the_fmus(omsimulator, ssp_file, crank, tmp_path):
    """OMSimulator applies the SSD's parameter binding by itself: with the SSV's crank driven
    at 100 rad/s, q = 100 t exactly (the constant-speed drive prescribes it), where the
    shipped SSV's free crank from 250 rad/s would give q = 250 t to first order."""
    ssp = ssp_tools.with_ssv(ssp_file, tmp_path / "ConstantSpeed.ssp",
                             ssp_tools.constant_speed_ssv(100, crank))
    run(omsimulator, ssp, tmp_path, "--stopTime=0.001", "--resultFile=run.csv")
    result = read_result(tmp_path / "run.csv")
    np.testing.assert_allclose(result["crank.q"], 100.0 * result["time"], rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(result["crank.q_dot"], 100.0, rtol=1e-12)


def test_omsimulator_couples_like_the_rust_zero_order_hold_master(revolution, ssp_file,
                                                                   run_cosim, harness_report):
    """The second method: our own fixed-step master (Gauss-Seidel, force held) at the SSD's
    step through the same FMUs. If oms-ma reads the force after the new kinematics, as the
    module's docstring says, the two runs are the same up to the interpolation of
    OMSimulator's 1e-6 s result rows (measured 3.9e-7)."""
    step = ssp_tools.oms_step_size(ssp_file)
    rust = run_cosim("--model", "dynamic", "--ld", "0.5", "--revolutions", "1",
                     "--coupling", "zoh", "--step", f"{step!r}",
                     # The SSD's step is at the hold's stability limit for this case
                     # (docs/cases.md): run it as OMSimulator does.
                     "--set", "run.allow_unstable_step=true").data
    rms, _ = ssp_tools.rms_against(rust, revolution["time"], revolution["crank.e_x"],
                                   revolution["crank.e_y"])
    harness_report(f"OMSimulator oms-ma vs rust zoh, both H = {step:g} s: rel RMS in e over "
                   f"the first revolution = {rms:.3e}")
    assert rms < 1e-5


# The mass-conserving system (fmu-build/SliderCrankBearingMassConserving.ssp): the same SSD
# and FMUs, its SSV selecting the finite film with cavitation = mass_conserving, fed at 0.1 MPa
# on the max-film line, so that the bearing carries its film content from step to step.
# OMSimulator applies the SSD's binding itself. A revolution is 440 000 of the SSD's steps of
# a finite-film solve each (about 7 min here), so the run is 0.1 revolution, in which the pin
# goes from the centre to eps 0.92 and 44 % of the film cavitates.
MASS_CONSERVING_STEPS = 40_000
RUST_MASS_CONSERVING = ("--model", "finite", "--ld", "0.5", "--cavitation", "mass-conserving",
                        "--set", 'bearing.supply="max_film_line"',
                        "--set", "bearing.supply_pressure=1e5",
                        "--revolutions", "0.1", "--points-per-rev", "3600")


def on_grid_stop_time(step, steps):
    """The time oms-ma reaches after `steps` steps. It adds the step to its time in doubles
    and cuts the step that would pass the stop time down to it, so any other stop time (1e-4 s
    at 6.25e-8 s, say) ends the run with one step of the rounding's size (2.2e-18 s there)."""
    t = 0.0
    for _ in range(steps):
        t += step
    return t


@pytest.fixture(scope="module")
def mass_conserving_run(omsimulator, mass_conserving_ssp, tmp_path_factory):
    """MASS_CONSERVING_STEPS of the mass-conserving SSP in OMSimulator, with the parameters in
    the result file (read back from the FMUs)."""
    cwd = tmp_path_factory.mktemp("omsimulator-mass-conserving")
    stop = on_grid_stop_time(ssp_tools.oms_step_size(mass_conserving_ssp), MASS_CONSERVING_STEPS)
    run(omsimulator, mass_conserving_ssp, cwd, f"--stopTime={stop!r}", "--resultFile=run.csv",
        "--addParametersToCSV=true")
    return stop, read_result(cwd / "run.csv")


def test_the_mass_conserving_ssp_runs_the_stateful_film(mass_conserving_run, bearing):
    stop, result = mass_conserving_run
    assert result["time"][-1] == pytest.approx(stop, rel=1e-12)
    # The SSV's values as the bearing FMU reports them.
    assert np.all(result["bearing.model"] == bearing.enum_value("model", "finite"))
    assert np.all(result["bearing.cavitation"] == bearing.enum_value("cavitation",
                                                                     "mass_conserving"))
    assert np.all(result["bearing.supply"] == bearing.enum_value("supply", "max_film_line"))
    assert np.all(result["bearing.supply_pressure"] == 1e5)
    for name, column in result.items():
        assert np.all(np.isfinite(column)), name
    volume, cavitated = result["bearing.film_volume"], result["bearing.cavitated_area_fraction"]
    full = np.pi * 0.02 * 0.01 * 2e-5  # pi D L c of the SSV's bearing
    # initial_fill = 1; OMSimulator's CSV has 12 significant digits.
    assert volume[0] == pytest.approx(full, rel=1e-11)
    assert np.all((volume > 0.5 * full) & (volume <= full * (1 + 1e-11)))
    assert np.all((cavitated >= 0.0) & (cavitated <= 1.0))
    assert cavitated.max() > 0.3, "the film cavitated (the content is a state worth carrying)"
    assert result["bearing.eps"].max() < 1.0


def test_the_mass_conserving_ssp_couples_like_the_rust_zero_order_hold_master(
        mass_conserving_run, mass_conserving_ssp, run_cosim, harness_report):
    """Our Gauss-Seidel master with the force held, at the SSD's step, through the same FMUs
    and the same parameters: the same run up to the interpolation of OMSimulator's 1e-6 s rows
    (measured 2.1e-6 in e; film_volume within 6e-6 of the full film)."""
    _, result = mass_conserving_run
    step = ssp_tools.oms_step_size(mass_conserving_ssp)
    rust = run_cosim(*RUST_MASS_CONSERVING, "--coupling", "zoh", "--step", f"{step!r}").data
    rms, inside = ssp_tools.rms_against(rust, result["time"], result["crank.e_x"],
                                        result["crank.e_y"])
    volume = np.interp(rust["time"][inside], result["time"], result["bearing.film_volume"])
    volume_error = np.abs(volume - rust["film_volume"][inside]).max() / rust["film_volume"][0]
    harness_report(f"OMSimulator oms-ma, mass-conserving SSP vs rust zoh, both H = {step:g} s: "
                   f"rel RMS in e over {result['time'][-1]:g} s = {rms:.3e}; film_volume within "
                   f"{volume_error:.1e} of the full film")
    assert rms < 1e-5
    assert volume_error < 1e-4


def test_the_mass_conserving_ssp_is_close_to_the_monolithic_and_linearised_runs(
        mass_conserving_run, run_cosim, harness_report):
    """The physical references on the same case: the monolithic run (one ODE with the film
    inside, no FMI) and the linearised, adaptive master (measured 3.0e-5 in e against each).
    Over a whole revolution (by hand, 13 min) oms-ma stays within 1.3e-3 of the monolithic run
    while the linearised master drifts to 1.3e-2, from where it accepts steps of 1e-12 s that
    miss its tolerance (t = 6.6 ms and 22 ms)."""
    _, result = mass_conserving_run
    for coupling in ("monolithic", "linearized"):
        rust = run_cosim(*RUST_MASS_CONSERVING, "--coupling", coupling).data
        rms, inside = ssp_tools.rms_against(rust, result["time"], result["crank.e_x"],
                                            result["crank.e_y"])
        harness_report(f"OMSimulator oms-ma, mass-conserving SSP vs rust {coupling}: rel RMS in "
                       f"e over {result['time'][-1]:g} s = {rms:.3e}; max eps "
                       f"{result['bearing.eps'].max():.4f} vs {rust['eps'][inside].max():.4f}")
        assert rms < 1e-3, coupling


def test_an_off_grid_stop_time_keeps_the_mass_conserving_force(omsimulator, mass_conserving_ssp,
                                                                tmp_path):
    """oms-ma cuts its last step to the stop time, so 1e-4 s ends on a step of 2.2e-18 s. The
    film content sits at e + v h of the step before; the new input e differs from it by O(h^2),
    and a bearing that closed that gap within the tiny step took it as a squeeze of ~1e6 m/s
    (F_x 4537 N -> 0.043 N in the last row). It closes the gap at the rate of the step that
    left it, so the last row's force follows the row before (the expected value: continuity;
    over a regular 1e-6 s row the force changes by about 0.3 %)."""
    run(omsimulator, mass_conserving_ssp, tmp_path, "--stopTime=0.0001", "--resultFile=run.csv")
    result = read_result(tmp_path / "run.csv")
    force = np.hypot(result["bearing.F_x"], result["bearing.F_y"])
    assert np.all(np.isfinite(force))
    assert force[-1] == pytest.approx(force[-2], rel=0.02)
