"""Both FMUs through fmpy's validator and model-description reader, against the contract of
docs/fmus.md (variables, causality, units) with the start values of sections 2-3 (the
paper's Tables 1-2; L/D = 0.5)."""

import zipfile

import pytest
from fmpy.validation import validate_fmu

# Units are checked by their SI base-unit exponents (kg, m, s, rad), not by their names.
LENGTH = dict(m=1)
VELOCITY = dict(m=1, s=-1)
ACCELERATION = dict(m=1, s=-2)
ANGLE = dict(rad=1)
ANGULAR_VELOCITY = dict(rad=1, s=-1)
FORCE = dict(kg=1, m=1, s=-2)
STIFFNESS = dict(kg=1, s=-2)  # N/m
DAMPING = dict(kg=1, s=-1)  # N s/m
PRESSURE = dict(kg=1, m=-1, s=-2)
VISCOSITY = dict(kg=1, m=-1, s=-1)
FLOW = dict(m=3, s=-1)
VOLUME = dict(m=3)
POWER = dict(kg=1, m=2, s=-3)
TORQUE = dict(kg=1, m=2, s=-2)
MASS = dict(kg=1)
INERTIA = dict(kg=1, m=2)
NONE = dict()

COEFFICIENTS = [(f"K_{ij}", STIFFNESS) for ij in ("xx", "xy", "yx", "yy")] + \
               [(f"C_{ij}", DAMPING) for ij in ("xx", "xy", "yx", "yy")]

# name: (causality, unit dimension, start value or None, enumeration items or None)
BEARING = {
    "D": ("parameter", LENGTH, 0.020, None),
    "L": ("parameter", LENGTH, 0.5 * 0.020, None),
    "c": ("parameter", LENGTH, 20e-6, None),
    "mu": ("parameter", VISCOSITY, 0.0117, None),
    "model": ("parameter", None, "dynamic", {"sommerfeld", "gumbel", "dynamic", "finite"}),
    # Exact integrals by default; the paper's 100-point rectangle rule as the option.
    "quadrature": ("parameter", None, "exact", {"exact", "rectangle"}),
    "quadrature_points": ("parameter", None, 100, None),
    # The paper's 30 x 30 finite-volume mesh; Reynolds cavitation by default.
    "n_theta": ("parameter", None, 30, None),
    "n_z": ("parameter", None, 30, None),
    "cavitation": ("parameter", None, "reynolds", {"reynolds", "clip", "mass_conserving"}),
    # No oil supply by default (the periodic film); two 20-degree grooves when asked for.
    "supply": ("parameter", None, "none", {"none", "max_film_line", "axial_grooves"}),
    "supply_pressure": ("parameter", PRESSURE, 0.0, None),
    "groove_count": ("parameter", None, 2, None),
    "groove_angle": ("parameter", ANGLE, 0.0, None),
    "groove_width": ("parameter", ANGLE, 0.3490658503988659, None),
    # Bearing ends at the cavitation pressure (gauge 0) and a full initial film by default.
    "ambient_pressure": ("parameter", PRESSURE, 0.0, None),
    "initial_fill": ("parameter", NONE, 1.0, None),
    # The simulation starts with the journal centred and at rest.
    "e_x": ("input", LENGTH, 0.0, None),
    "e_y": ("input", LENGTH, 0.0, None),
    "v_x": ("input", VELOCITY, 0.0, None),
    "v_y": ("input", VELOCITY, 0.0, None),
    "omega": ("input", ANGULAR_VELOCITY, 0.0, None),
    "F_x": ("output", FORCE, None, None),
    "F_y": ("output", FORCE, None, None),
    "eps": ("output", NONE, None, None),
    "h_min": ("output", LENGTH, None, None),
    "p_max": ("output", PRESSURE, None, None),
    "theta_1": ("output", ANGLE, None, None),
    "theta_2": ("output", ANGLE, None, None),
    **{name: ("output", unit, None, None) for name, unit in COEFFICIENTS},
    "friction_torque": ("output", TORQUE, None, None),
    "power_loss": ("output", POWER, None, None),
    "side_flow": ("output", FLOW, None, None),
    "supply_flow": ("output", FLOW, None, None),
    "film_volume": ("output", VOLUME, None, None),
    "cavitated_area_fraction": ("output", NONE, None, None),
    "p_max_angle": ("output", ANGLE, None, None),
}

CRANK = {
    "crank_length": ("parameter", LENGTH, 0.0508, None),
    "rod_length": ("parameter", LENGTH, 0.2032, None),
    "rod_com": ("parameter", LENGTH, 0.0508, None),
    "crank_inertia": ("parameter", INERTIA, 0.006, None),
    "rod_inertia": ("parameter", INERTIA, 0.010, None),
    "crank_mass": ("parameter", MASS, 0.80, None),
    "rod_mass": ("parameter", MASS, 1.36, None),
    "slider_mass": ("parameter", MASS, 0.91, None),
    "g": ("parameter", ACCELERATION, 9.81, None),
    # Gravity along +X, the slider axis (the paper's Eq. 25); options -Y or off.
    "gravity_direction": ("parameter", None, "along_x", {"along_x", "minus_y", "off"}),
    "drive": ("parameter", None, "free", {"free", "constant_speed"}),
    "crank_speed_0": ("parameter", ANGULAR_VELOCITY, 250.0, None),
    "tolerance": ("parameter", NONE, None, None),
    "F_x": ("input", FORCE, 0.0, None),
    "F_y": ("input", FORCE, 0.0, None),
    # Zero linearisation by default: the force is held over a step (zero-order hold).
    **{name: ("input", unit, 0.0, None) for name, unit in COEFFICIENTS},
    "e_x_ref": ("input", LENGTH, 0.0, None),
    "e_y_ref": ("input", LENGTH, 0.0, None),
    "v_x_ref": ("input", VELOCITY, 0.0, None),
    "v_y_ref": ("input", VELOCITY, 0.0, None),
    "e_x": ("output", LENGTH, None, None),
    "e_y": ("output", LENGTH, None, None),
    "v_x": ("output", VELOCITY, None, None),
    "v_y": ("output", VELOCITY, None, None),
    "omega": ("output", ANGULAR_VELOCITY, None, None),
    "q": ("output", ANGLE, None, None),
    "q_dot": ("output", ANGULAR_VELOCITY, None, None),
    "A": ("output", ANGLE, None, None),
    "A_dot": ("output", ANGULAR_VELOCITY, None, None),
    "X": ("output", LENGTH, None, None),
    "X_dot": ("output", VELOCITY, None, None),
    "crank_torque": ("output", TORQUE, None, None),
}


@pytest.fixture(params=["bearing", "crank"])
def fmu_and_contract(request, bearing, crank):
    return {"bearing": (bearing, BEARING), "crank": (crank, CRANK)}[request.param]


def test_validate_fmu_finds_no_problems(bearing_fmu, crank_fmu):
    assert validate_fmu(str(bearing_fmu)) == []
    assert validate_fmu(str(crank_fmu)) == []


def test_binary_is_named_after_the_model_identifier(fmu_and_contract):
    fmu, _ = fmu_and_contract
    identifier = fmu.description.coSimulation.modelIdentifier
    assert identifier == fmu.description.modelName
    with zipfile.ZipFile(fmu.path) as archive:
        assert f"binaries/linux64/{identifier}.so" in archive.namelist()


def test_co_simulation_capabilities(fmu_and_contract):
    fmu, contract = fmu_and_contract
    cs = fmu.description.coSimulation
    assert fmu.description.fmiVersion == "2.0"
    assert cs.canHandleVariableCommunicationStepSize
    assert cs.canGetAndSetFMUstate
    assert cs.canSerializeFMUstate
    assert not cs.canBeInstantiatedOnlyOncePerProcess
    assert not cs.needsExecutionTool
    # Only the bearing offers fmi2GetDirectionalDerivative.
    assert cs.providesDirectionalDerivative == (contract is BEARING)
    assert fmu.description.modelExchange is None


def dimension(fmu, variable):
    if variable.unit is None:
        return NONE
    unit = next(u for u in fmu.description.unitDefinitions if u.name == variable.unit)
    base = unit.baseUnit
    assert base.factor == 1.0 and base.offset == 0.0, f"{variable.name}: not SI"
    exponents = dict(kg=base.kg, m=base.m, s=base.s, A=base.A, K=base.K, mol=base.mol,
                     cd=base.cd, rad=base.rad)
    return {k: v for k, v in exponents.items() if v != 0}


def test_variables_causality_units_and_start_values(fmu_and_contract):
    fmu, contract = fmu_and_contract
    missing = set(contract) - set(fmu.variables)
    assert not missing, f"{fmu.path.name} lacks {sorted(missing)}"
    for name, (causality, unit, start, items) in contract.items():
        variable = fmu.variables[name]
        assert variable.causality == causality, name
        if causality == "parameter":
            assert variable.variability in ("fixed", "tunable"), name
        else:
            assert variable.type == "Real" and variable.variability == "continuous", name
        if items is not None:
            assert variable.type == "Enumeration", name
            declared = {item.name: int(item.value) for item in variable.declaredType.items}
            assert set(declared) == items, name
            assert int(variable.start) == declared[start], name
            continue
        if unit is not None:
            assert dimension(fmu, variable) == unit, name
        if causality == "output":
            assert variable.start is None and variable.initial in (None, "calculated"), name
        elif start is None:
            assert variable.start is not None, name
        elif isinstance(start, int) and not isinstance(start, bool):
            assert variable.type == "Integer" and int(variable.start) == start, name
        else:
            assert variable.type == "Real", name
            assert float(variable.start) == pytest.approx(start, rel=1e-12), name


def test_solver_tolerance_is_a_small_positive_number(crank):
    assert 0.0 < float(crank.variables["tolerance"].start) < 1e-3


def test_model_structure(fmu_and_contract):
    """The bearing's outputs depend on its inputs (the force is a direct function of e, v,
    omega); the crank's outputs on its state only."""
    fmu, contract = fmu_and_contract
    outputs = {u.variable.name: {d.name for d in (u.dependencies or [])}
               for u in fmu.description.outputs}
    declared_outputs = {v.name for v in fmu.description.modelVariables
                        if v.causality == "output"}
    assert set(outputs) == declared_outputs
    inputs = {v.name for v in fmu.description.modelVariables if v.causality == "input"}
    if contract is BEARING:
        for name in ("F_x", "F_y"):
            assert outputs[name] == {"e_x", "e_y", "v_x", "v_y", "omega"}
        for name, dependencies in outputs.items():
            assert dependencies and dependencies <= inputs, name
        assert {"e_x", "e_y"} <= outputs["eps"] <= {"e_x", "e_y"}
    else:
        for name, dependencies in outputs.items():
            assert dependencies == set(), name


def test_log_categories_are_declared(fmu_and_contract):
    fmu, _ = fmu_and_contract
    assert fmu.categories, "no LogCategories"
    assert all(name for name in fmu.categories)


def test_declared_ranges(bearing):
    """The ranges the FMU checks at initialization are declared for tools to show (min/max),
    and the small inputs carry a nominal of their scale (e ~ c)."""
    variables = bearing.variables
    for name in ("D", "L", "c", "mu", "groove_width"):
        assert 0.0 < float(variables[name].min) < 1e-300, name
    for name, (low, high) in {"accuracy": (1e-4, 0.1), "initial_fill": (0.0, 1.0)}.items():
        assert (float(variables[name].min), float(variables[name].max)) == (low, high), name
    for name in ("supply_pressure", "ambient_pressure"):
        assert float(variables[name].min) == 0.0 and variables[name].max is None, name
    assert (int(variables["groove_count"].min), int(variables["groove_count"].max)) == (1, 8)
    for name in ("e_x", "e_y"):
        assert float(variables[name].nominal) == float(variables["c"].start), name
    for name in ("v_x", "v_y", "omega"):
        assert float(variables[name].nominal) > 0.0, name
