"""JournalBearing.fmu alone, driven by fmpy.simulate_fmu with input signals, against the
independent Python reference of short_bearing.py (the short-bearing pressure of docs/theory.md
section 2 integrated numerically over each model's film zone).

Tolerances. The reference is converged to rounding level (its quadrature matches the paper's
closed forms to ~1e-14, test_reference_matches_the_papers_closed_forms); the FMU evaluates
closed-form antiderivatives. Both are double precision; the antiderivatives lose a few digits
to cancellation near eps -> 1 (terms like 1 - eps^2 and atan of nearly equal arguments), so
forces are compared at 1e-9 relative. K and C are compared with central differences of the
reference, whose truncation and rounding errors are ~1e-8 relative: 1e-6.
"""

import math

import fmpy
import numpy as np
import pytest

import short_bearing as sb

MODELS = ("sommerfeld", "gumbel", "dynamic")
INPUTS = ("e_x", "e_y", "v_x", "v_y", "omega")
OUTPUTS = ("F_x", "F_y", "eps", "h_min", "p_max", "theta_1", "theta_2", "K_xx", "K_xy",
           "K_yx", "K_yy", "C_xx", "C_xy", "C_yx", "C_yy", "friction_torque", "power_loss")
BEARING = sb.PAPER_BEARING  # the FMU's start values are the paper's bearing at L/D = 0.5
DT = 1e-3  # spacing of the input signal's rows [s]; the bearing is algebraic


def kinematics_table():
    """Rows (e_x, e_y, v_x, v_y, omega): the centred journal, then eccentricities up to 0.98
    at random attitudes with steady rotation, pure squeeze, zero net spin (2 phi_dot = omega)
    and random velocities of both signs."""
    c = BEARING.c
    rng = np.random.default_rng(2016)
    rows = [(0.0, 0.0, 0.0, 0.0, 100.0),       # centred, spinning: no force
            (0.0, 0.0, 1e-3, -2e-3, -62.5),    # centred, squeezing
            (0.0, 0.0, -4e-3, 0.0, 0.0)]       # centred, pure squeeze
    for eps in (0.05, 0.2, 0.4, 0.6, 0.8, 0.9, 0.95, 0.98):
        for kind in ("steady", "squeeze", "no spin", "random", "random", "random"):
            phi = rng.uniform(-math.pi, math.pi)
            e = eps * c * np.array([math.cos(phi), math.sin(phi)])
            radial = np.array([math.cos(phi), math.sin(phi)])
            tangential = np.array([-math.sin(phi), math.cos(phi)])
            omega = rng.uniform(-300.0, 300.0)
            if kind == "steady":
                v = np.zeros(2)
            elif kind == "squeeze":
                v, omega = rng.uniform(-5e-3, 5e-3) * radial, 0.0
            elif kind == "no spin":  # phi_dot = omega / 2, plus a radial squeeze
                v = 0.5 * omega * eps * c * tangential + rng.uniform(-1e-3, 1e-3) * radial
            else:
                v = rng.uniform(-5e-3, 5e-3, 2)
            rows.append((*e, *v, omega))
    return np.array(rows)


def input_signals(table):
    """The structured array fmpy's Input expects, one row per DT. The last row is repeated:
    fmpy applies the input at the start of each step and records after it, so the final
    row would otherwise never be evaluated."""
    table = np.vstack([table, table[-1]])
    dtype = [("time", np.float64)] + [(name, np.float64) for name in INPUTS]
    signals = np.zeros(len(table), dtype=dtype)
    signals["time"] = DT * np.arange(len(table))
    for i, name in enumerate(INPUTS):
        signals[name] = table[:, i]
    return signals


@pytest.fixture(scope="module")
def table():
    return kinematics_table()


def simulate(bearing, model, table, outputs):
    """simulate_fmu of JournalBearing with `model` over the table's rows; returns the result
    and, for each result row, the table row it was computed from."""
    signals = input_signals(table)
    result = fmpy.simulate_fmu(
        str(bearing.path), start_values={"model": bearing.enum_value("model", model)},
        input=signals, output=list(outputs), stop_time=signals["time"][-1],
        output_interval=DT)
    # Row k > 0 holds the outputs after the step from t_{k-1}, i.e. at the inputs of row k-1.
    source = np.concatenate([[0], np.arange(len(result) - 1)])
    return result, table[source]


@pytest.fixture(scope="module", params=MODELS)
def simulated(request, bearing, table):
    """(model, result rows, the table row each result row was computed from)."""
    return (request.param, *simulate(bearing, request.param, table, INPUTS + OUTPUTS))


def reference(table, function, model):
    return np.array([function(model, BEARING, row[0:2], row[2:4], row[4]) for row in table])


def test_reference_matches_the_papers_closed_forms():
    """The reference's quadrature against Eqs. 8-11 (the Sommerfeld and Guembel closed forms
    of docs/theory.md section 2), at 300 random points: validates the reference itself."""
    rng = np.random.default_rng(8)
    worst = {}
    for model in ("sommerfeld", "gumbel"):
        errors = []
        for _ in range(150):
            eps, phi = rng.uniform(0.01, 0.98), rng.uniform(-math.pi, math.pi)
            e = eps * BEARING.c * np.array([math.cos(phi), math.sin(phi)])
            v, omega = rng.uniform(-5e-3, 5e-3, 2), rng.uniform(-300, 300)
            exact = sb.closed_form_force(model, BEARING, e, v, omega)
            quadrature = sb.force(model, BEARING, e, v, omega)
            errors.append(np.linalg.norm(quadrature - exact) / np.linalg.norm(exact))
        worst[model] = max(errors)
    assert max(worst.values()) < 1e-12, worst


def test_dynamic_zone_is_guembels_in_steady_rotation():
    """docs/theory.md: steady rotation (eps_dot = phi_dot = 0) gives psi1 = 0, i.e. Guembel."""
    for phi in np.linspace(-3.0, 3.0, 7):
        e = 0.7 * BEARING.c * np.array([math.cos(phi), math.sin(phi)])
        for omega in (250.0, 80.0):
            dynamic = sb.force("dynamic", BEARING, e, (0.0, 0.0), omega)
            gumbel = sb.force("gumbel", BEARING, e, (0.0, 0.0), omega)
            np.testing.assert_allclose(dynamic, gumbel, rtol=1e-12)


def test_inputs_reach_the_fmu(simulated):
    """The recorded inputs are the signal's rows, one step behind (fmpy's sampling)."""
    _, result, source = simulated
    for i, name in enumerate(INPUTS):
        np.testing.assert_array_equal(result[name], source[:, i])


def test_force_matches_the_short_bearing_reference(simulated, harness_report):
    model, result, source = simulated
    expected = reference(source, sb.force, model)
    got = np.column_stack([result["F_x"], result["F_y"]])
    scale = np.linalg.norm(expected, axis=1)
    error = np.linalg.norm(got - expected, axis=1)
    # Where the reference force is zero (centred journal, no squeeze) the FMU's must be too.
    zero = scale == 0.0
    assert np.all(error[zero] == 0.0)
    relative = error[~zero] / scale[~zero]
    harness_report(f"JournalBearing {model}: {len(result)} inputs via simulate_fmu, force max "
                   f"rel error vs Python short-bearing reference = {relative.max():.2e}")
    assert relative.max() < 1e-9
    assert scale.max() > 1e3  # the table does reach large forces


def test_eccentricity_outputs(simulated):
    _, result, source = simulated
    eps = np.hypot(source[:, 0], source[:, 1]) / BEARING.c
    np.testing.assert_allclose(result["eps"], eps, rtol=1e-14, atol=1e-16)
    np.testing.assert_allclose(result["h_min"], BEARING.c * (1.0 - eps), rtol=1e-12,
                               atol=1e-20)


def test_peak_pressure(simulated):
    model, result, source = simulated
    expected = reference(source, sb.max_pressure, model)
    np.testing.assert_allclose(result["p_max"], expected, rtol=1e-8,
                               atol=1e-9 * expected.max())


def wrapped_difference(a, b):
    return np.abs((np.asarray(a) - np.asarray(b) + math.pi) % (2 * math.pi) - math.pi)


@pytest.mark.parametrize("model", ["gumbel", "dynamic"])
def test_film_zone_angles(bearing, table, model):
    """theta_1, theta_2 bound the half film: for Guembel opposite the minimum film, for the
    Dynamic model where the pressure is positive (both counter-clockwise from +X)."""
    result, source = simulate(bearing, model, table, ("theta_1", "theta_2"))
    zones = np.array([sb.zone(model, BEARING, r[0:2], r[2:4], r[4]) for r in source])
    # The Dynamic zone is undefined where G = 0 everywhere (no rotation, no squeeze).
    defined = np.array([np.hypot(*sb.squeeze_coefficients(BEARING, r[0:2], r[2:4], r[4])) > 0
                        for r in source])
    assert wrapped_difference(result["theta_1"][defined], zones[defined, 0]).max() < 1e-9
    assert wrapped_difference(result["theta_2"][defined], zones[defined, 1]).max() < 1e-9


def test_stiffness_and_damping_are_the_force_derivatives(simulated):
    """K = -dF/de, C = -dF/dv (docs/theory.md section 1) against central differences of the
    reference, away from e = 0 (where the Guembel line of centres is not differentiable)."""
    model, result, source = simulated
    checked = 0
    for k, row in enumerate(source):
        if math.hypot(row[0], row[1]) < 0.05 * BEARING.c:
            continue
        stiffness, damping = sb.coefficients(model, BEARING, row[0:2], row[2:4], row[4])
        got_k = np.array([[result["K_xx"][k], result["K_xy"][k]],
                          [result["K_yx"][k], result["K_yy"][k]]])
        got_c = np.array([[result["C_xx"][k], result["C_xy"][k]],
                          [result["C_yx"][k], result["C_yy"][k]]])
        assert np.abs(got_k - stiffness).max() <= 1e-6 * np.abs(stiffness).max(), (k, row)
        assert np.abs(got_c - damping).max() <= 1e-6 * np.abs(damping).max(), (k, row)
        checked += 1
    assert checked > 40


def test_friction_torque_and_power_loss(simulated):
    """The film's torque on the journal and its dissipation: against the shear-stress
    integrals of the reference; Petroff's T = -2 pi mu R^3 L omega / c for the centred
    journal; and the power balance: dissipation = power fed in = -T omega - F . v."""
    model, result, source = simulated
    torque = reference(source, sb.friction_torque, model)
    power = reference(source, sb.power_loss, model)
    np.testing.assert_allclose(result["friction_torque"], torque, rtol=1e-9,
                               atol=1e-12 * np.abs(torque).max())
    np.testing.assert_allclose(result["power_loss"], power, rtol=1e-9,
                               atol=1e-12 * power.max())
    centred = (source[:, 0] == 0.0) & (source[:, 1] == 0.0)
    R, L, c, mu = BEARING.R, BEARING.L, BEARING.c, BEARING.mu
    petroff = -2 * math.pi * mu * R**3 * L * source[centred, 4] / c
    np.testing.assert_allclose(result["friction_torque"][centred], petroff, rtol=1e-12)
    fed_in = (-result["friction_torque"] * source[:, 4]
              - result["F_x"] * source[:, 2] - result["F_y"] * source[:, 3])
    np.testing.assert_allclose(result["power_loss"], fed_in, rtol=1e-8,
                               atol=1e-12 * power.max())


def test_directional_derivatives_are_minus_k_and_c(bearing):
    """fmi2GetDirectionalDerivative: dF/de = -K, dF/dv = -C at the current inputs."""
    slave = bearing.instance("derivatives")
    slave.initialize()
    e, v, omega = (0.5e-5, -1.2e-5), (2e-3, 1e-3), 120.0
    slave.set(e_x=e[0], e_y=e[1], v_x=v[0], v_y=v[1], omega=omega)
    fmu, vr = slave.fmu, bearing.vr
    stiffness, damping = sb.coefficients("dynamic", BEARING, e, v, omega)
    for j, (e_name, v_name) in enumerate((("e_x", "v_x"), ("e_y", "v_y"))):
        d_de = fmu.getDirectionalDerivative([vr("F_x"), vr("F_y")], [vr(e_name)], [1.0])
        d_dv = fmu.getDirectionalDerivative([vr("F_x"), vr("F_y")], [vr(v_name)], [1.0])
        np.testing.assert_allclose(d_de, -stiffness[:, j], rtol=1e-6)
        np.testing.assert_allclose(d_dv, -damping[:, j], rtol=1e-6)
    fmu.terminate()
    fmu.freeInstance()


@pytest.mark.parametrize("model, quadrature, cavitation", [
    ("sommerfeld", "exact", "reynolds"), ("gumbel", "exact", "reynolds"),
    ("dynamic", "exact", "reynolds"), ("dynamic", "rectangle", "reynolds"),
    ("finite", "exact", "reynolds"), ("finite", "exact", "clip"),
])
def test_the_whole_output_jacobian_is_answered(bearing, model, quadrature, cavitation):
    """What a generic master does: fmpy asks fmi2GetDirectionalDerivative for every output
    and input of ModelStructure. Every call answers fmi2OK with finite numbers, zero for the
    pairs ModelStructure leaves out, dF = -K de - C dv (K, C read with fmi2GetReal), dF/domega
    within 1e-5 of a central difference of F, and the outputs read afterwards are unchanged."""
    slave = bearing.instance("jacobian")
    slave.initialize(model=model, quadrature=quadrature, cavitation=cavitation)
    slave.set(e_x=9e-6, e_y=-7e-6, v_x=2e-3, v_y=-1e-3, omega=180.0)
    fmu, description = slave.fmu, bearing.description
    inputs = [v for v in description.modelVariables if v.causality == "input"]
    outputs = [u.variable for u in description.outputs]
    declared = {u.variable.name: {d.name for d in u.dependencies} for u in description.outputs}
    output_vrs = [v.valueReference for v in outputs]
    before = fmu.getReal(output_vrs)
    jacobian = np.array([fmu.getDirectionalDerivative(output_vrs, [i.valueReference], [1.0])
                         for i in inputs]).T
    assert np.all(np.isfinite(jacobian))
    assert fmu.getReal(output_vrs) == before
    for row, variable in zip(jacobian, outputs):
        for value, known in zip(row, inputs):
            if known.name not in declared[variable.name]:
                assert value == 0.0, (variable.name, known.name)
    k = np.array(slave.get("K_xx", "K_xy", "K_yx", "K_yy")).reshape(2, 2)
    c = np.array(slave.get("C_xx", "C_xy", "C_yx", "C_yy")).reshape(2, 2)
    names = [v.name for v in outputs]
    force = jacobian[[names.index("F_x"), names.index("F_y")]]
    np.testing.assert_allclose(force[:, :2], -k, rtol=1e-12)
    np.testing.assert_allclose(force[:, 2:4], -c, rtol=1e-12)
    h = 1e-3
    forces = []
    for omega in (180.0 + h, 180.0 - h):
        slave.set(omega=omega)
        forces.append(np.array(slave.get("F_x", "F_y")))
    np.testing.assert_allclose(force[:, 4], (forces[0] - forces[1]) / (2 * h), rtol=1e-5)
    fmu.terminate()
    fmu.freeInstance()
