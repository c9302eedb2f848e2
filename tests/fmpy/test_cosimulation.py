"""The two FMUs coupled by a master written in Python (master.py, over fmpy's FMU2Slave),
compared with the Rust master's `cosim run` output for the paper's case: Dynamic model,
L/D = 0.5, five crank revolutions, free crank from 250 rad/s.

Agreement measure (master.relative_rms): over the Rust samples of the 5th revolution
(8 pi <= q <= 10 pi, 360 per revolution at uniform crank angle), the Python run is interpolated
at the same crank angles and

    rel RMS = sqrt( sum_i |e_py(q_i) - e_rust(q_i)|^2 / sum_i |e_rust(q_i)|^2 ),  e = (e_x, e_y).
"""

import math

import numpy as np
import pytest

import master

# The communication step of the Python master's zero-order-hold Gauss-Seidel. Held-force
# coupling is explicit in the squeeze-film damping (docs/theory.md section 4). Tried, against the
# Rust master's linearised coupling (5th revolution, rel RMS in e): 1e-6 s: 11 %, 5e-7: 7.2 %,
# 3e-7: 4.2 %, 2e-7: 2.3 %, 1.75e-7: 1.8 %, 1.5e-7: 1.4 %, 1.25e-7: 0.74 %, 1e-7: 0.19 %
# (large steps stay bounded but the journal never comes as close to the wall: max eps 0.86 at
# 1e-6 s against 0.936). 1.25e-7 s is the largest of these within 1 %.
STEP_S = 1.25e-7
REVOLUTIONS = 5
CASE = ("--model", "dynamic", "--ld", "0.5", "--revolutions", str(REVOLUTIONS))


@pytest.fixture(scope="module")
def python_run(bearing, crank, harness_report):
    run = master.gauss_seidel(bearing, crank, STEP_S, REVOLUTIONS)
    harness_report(
        f"python master: zoh Gauss-Seidel, H = {STEP_S:g} s, {run.steps} steps, "
        f"{run.wall_s:.1f} s wall ({1e6 * run.wall_s / run.steps:.1f} us/step)")
    return run


def fifth_revolution(columns):
    q = columns["q"]
    keep = (q >= 2 * math.pi * (REVOLUTIONS - 1)) & (q <= 2 * math.pi * REVOLUTIONS)
    return q[keep], (columns["e_x"][keep], columns["e_y"][keep]), columns["eps"][keep]


def compare(python_run, rust):
    q_ref, e_ref, _ = fifth_revolution(rust.data)
    run = python_run.columns
    return master.relative_rms(q_ref, e_ref, run["q"], (run["e_x"], run["e_y"]))


def test_python_master_runs_five_revolutions_inside_the_clearance(python_run):
    run = python_run.columns
    assert run["q"][-1] >= 2 * math.pi * REVOLUTIONS
    assert np.all(np.isfinite(run["F_x"])) and np.all(np.isfinite(run["F_y"]))
    # eps is the bearing's output; |e|/c from the crank's outputs must agree with it.
    eps = np.hypot(run["e_x"], run["e_y"]) / master.PAPER_BEARING["c"]
    np.testing.assert_allclose(run["eps"], eps, rtol=1e-12, atol=1e-15)
    assert eps.max() < 1.0
    # The paper's orbit: the pin comes close to the wall each revolution.
    _, _, eps5 = fifth_revolution(run)
    assert eps5.max() > 0.9


def test_python_master_matches_the_rust_linearised_master(python_run, run_cosim,
                                                          harness_report):
    """An independent algorithm (adaptive linearised coupling with step rejection) against
    the plain Python Gauss-Seidel: agreement within 1 % relative RMS in e."""
    rust = run_cosim(*CASE, "--coupling", "linearized")
    rms = compare(python_run, rust)
    harness_report(f"python zoh (H = {STEP_S:g} s) vs rust linearized: "
                   f"rel RMS in e over revolution 5 = {rms:.3e}")
    assert rms < 0.01
    # The journal's closest approach agrees too.
    _, _, eps_py = fifth_revolution(python_run.columns)
    _, _, eps_rust = fifth_revolution(rust.data)
    assert eps_py.max() == pytest.approx(eps_rust.max(), rel=0.01)


def test_python_master_reproduces_the_rust_zoh_master(python_run, run_cosim, harness_report):
    """The same scheme at the same step through another importer (rust-fmi vs fmpy): the
    runs are the same arithmetic, so they agree to the resampling error (the Rust CSV is
    resampled at uniform crank angle with Hermite cubics, the Python run linearly here)."""
    # STEP_S is above the hold's stability limit for this case (the force oscillates while the
    # film is thin, docs/cases.md), which cosim refuses unless asked: both masters run it.
    rust = run_cosim(*CASE, "--coupling", "zoh", "--step", repr(STEP_S),
                     "--set", "run.allow_unstable_step=true")
    rms = compare(python_run, rust)
    harness_report(f"python zoh vs rust zoh, both H = {STEP_S:g} s: "
                   f"rel RMS in e over revolution 5 = {rms:.3e}")
    assert rms < 1e-5
    # Same stop rule (the crank angle reaches 10 pi), same number of communication steps.
    assert python_run.steps == rust.steps
