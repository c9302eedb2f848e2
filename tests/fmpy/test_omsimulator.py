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
