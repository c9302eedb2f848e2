"""The finite model's oil supply through fmpy, the way users import the FMU: set by item
name, the Raimondi-Boyd table reproduced, the steady flow balance, a bad width refused."""

import math

import pytest
from fmpy.fmi1 import FMICallException

from fmu_tools import LogCapture

OMEGA = 250.0


def bearing_at(bearing, name, eps, **parameters):
    """A finite-model bearing of L/D = 1 (the paper's D, c, mu) with the journal at eps along
    +X, turning steadily."""
    slave = bearing.instance(name, LogCapture())
    slave.initialize(model="finite", L=0.020, **parameters)
    slave.set(e_x=eps * 20e-6, e_y=0.0, v_x=0.0, v_y=0.0, omega=OMEGA)
    return slave


def test_max_film_line_reproduces_raimondi_boyd(bearing, harness_report):
    """Raimondi & Boyd, ASLE Trans. 1 (1958), full bearing, L/D = 1, eps = 0.6: S = 0.121,
    attitude 50.58 deg, Q_s/(R c N L) = 4.33 * 0.680 (flow variable times side-flow ratio).
    Their boundary condition is p = 0 on the axial line through the maximum film."""
    slave = bearing_at(bearing, "raimondi-boyd", 0.6, supply="max_film_line",
                       n_theta=180, n_z=60)
    f_x, f_y, side, supply = slave.get("F_x", "F_y", "side_flow", "supply_flow")
    r, c, mu, length = 0.010, 20e-6, 0.0117, 0.020
    n_rev_s = OMEGA / (2 * math.pi)
    load = math.hypot(f_x, f_y)
    s = (r / c) ** 2 * mu * n_rev_s / (load / (length * 2 * r))
    # Load W = -F; the attitude is the angle from W to e (along +X).
    attitude = math.degrees(abs(math.atan2(f_y, -f_x)))
    qs = side / (r * c * n_rev_s * length)
    harness_report(f"supply: Raimondi-Boyd L/D=1 eps=0.6 S {s:.4f} (0.121), attitude "
                   f"{attitude:.2f} (50.58), Qs/(RcNL) {qs:.3f} ({4.33 * 0.680:.3f})")
    assert s == pytest.approx(0.121, rel=0.02)
    assert attitude == pytest.approx(50.58, abs=0.7)
    assert qs == pytest.approx(4.33 * 0.680, rel=0.01)
    assert supply == pytest.approx(side, rel=1e-8)
    slave.fmu.terminate()
    slave.fmu.freeInstance()


def test_grooves_balance_their_flows(bearing):
    """Two grooves with a supply pressure, steady: the oil delivered leaves through the ends."""
    slave = bearing_at(bearing, "grooves", 0.7, supply="axial_grooves", supply_pressure=2e5,
                       groove_count=2, groove_angle=math.pi / 2)
    side, supply = slave.get("side_flow", "supply_flow")
    assert side > 0.0
    assert supply == pytest.approx(side, rel=1e-8)
    slave.fmu.terminate()
    slave.fmu.freeInstance()


def test_overlapping_grooves_are_refused(bearing):
    capture = LogCapture()
    slave = bearing.instance("overlap", capture)
    slave.fmu.setupExperiment(startTime=0.0)
    slave.fmu.enterInitializationMode()
    slave.set(model="finite", supply="axial_grooves", groove_count=4, groove_width=2.0)
    with pytest.raises(FMICallException):
        slave.fmu.exitInitializationMode()
    assert any("groove_width = 2" in record.message for record in capture.records)
    slave.fmu.freeInstance()
