//! The JournalBearing variable table (docs/fmus.md): names, value references, units,
//! start values. The start values are the paper's bearing (Table 2) with L/D = 0.5.

use crate::fmi2::{DefaultExperiment, EnumItem, EnumType, ModelInfo, ValueRef, Variable, POSITIVE};
use crate::fmus::declare::*;
use crate::physics::{MAX_ACCURACY, MIN_ACCURACY};

// Parameters.
pub const D: ValueRef = 1;
pub const L: ValueRef = 2;
pub const C: ValueRef = 3;
pub const MU: ValueRef = 4;
pub const MODEL: ValueRef = 5;
pub const QUADRATURE: ValueRef = 6;
pub const QUADRATURE_POINTS: ValueRef = 7;
pub const N_THETA: ValueRef = 8;
pub const N_Z: ValueRef = 9;
pub const CAVITATION: ValueRef = 10;
pub const MESH: ValueRef = 11;
pub const ACCURACY: ValueRef = 12;
pub const SUPPLY: ValueRef = 13;
pub const SUPPLY_PRESSURE: ValueRef = 14;
pub const GROOVE_COUNT: ValueRef = 15;
pub const GROOVE_ANGLE: ValueRef = 16;
pub const GROOVE_WIDTH: ValueRef = 17;
pub const AMBIENT_PRESSURE: ValueRef = 18;
pub const INITIAL_FILL: ValueRef = 19;
// Inputs.
pub const E_X: ValueRef = 20;
pub const E_Y: ValueRef = 21;
pub const V_X: ValueRef = 22;
pub const V_Y: ValueRef = 23;
pub const OMEGA: ValueRef = 24;
pub const INPUTS: &[ValueRef] = &[E_X, E_Y, V_X, V_Y, OMEGA];
// Outputs.
pub const F_X: ValueRef = 40;
pub const F_Y: ValueRef = 41;
pub const EPS: ValueRef = 42;
pub const H_MIN: ValueRef = 43;
pub const P_MAX: ValueRef = 44;
pub const THETA_1: ValueRef = 45;
pub const THETA_2: ValueRef = 46;
pub const K_XX: ValueRef = 47;
pub const K_XY: ValueRef = 48;
pub const K_YX: ValueRef = 49;
pub const K_YY: ValueRef = 50;
pub const C_XX: ValueRef = 51;
pub const C_XY: ValueRef = 52;
pub const C_YX: ValueRef = 53;
pub const C_YY: ValueRef = 54;
pub const FRICTION_TORQUE: ValueRef = 55;
pub const POWER_LOSS: ValueRef = 56;
pub const SIDE_FLOW: ValueRef = 57;
pub const SUPPLY_FLOW: ValueRef = 58;
pub const FILM_VOLUME: ValueRef = 59;
pub const CAVITATED_AREA_FRACTION: ValueRef = 60;
pub const P_MAX_ANGLE: ValueRef = 61;

// Enumeration values (FMI enumeration items start at 1).
pub const MODEL_SOMMERFELD: i32 = 1;
pub const MODEL_GUMBEL: i32 = 2;
pub const MODEL_DYNAMIC: i32 = 3;
pub const MODEL_FINITE: i32 = 4;
pub const QUADRATURE_EXACT: i32 = 1;
pub const QUADRATURE_RECTANGLE: i32 = 2;
pub const CAVITATION_REYNOLDS: i32 = 1;
pub const CAVITATION_CLIP: i32 = 2;
pub const CAVITATION_MASS_CONSERVING: i32 = 3;
pub const MESH_ADAPTIVE: i32 = 1;
pub const MESH_UNIFORM: i32 = 2;
pub const MESH_PAPER: i32 = 3;
pub const SUPPLY_NONE: i32 = 1;
pub const SUPPLY_MAX_FILM_LINE: i32 = 2;
pub const SUPPLY_AXIAL_GROOVES: i32 = 3;
/// 20°, the usual width of an axial groove.
pub const GROOVE_WIDTH_DEFAULT_RAD: f64 = 0.3490658503988659;

const FILM_MODEL: EnumType = EnumType {
    name: "FilmModel",
    description: "Film-force model: three short-bearing closed forms or the finite-volume Reynolds solution (see the documentation)",
    items: &[
        EnumItem {
            name: "sommerfeld",
            value: MODEL_SOMMERFELD,
            description: "Short bearing, full film",
        },
        EnumItem {
            name: "gumbel",
            value: MODEL_GUMBEL,
            description: "Short bearing, half film fixed opposite the minimum film",
        },
        EnumItem {
            name: "dynamic",
            value: MODEL_DYNAMIC,
            description:
                "Short bearing, half film where the pressure is positive (the paper's model)",
        },
        EnumItem {
            name: "finite",
            value: MODEL_FINITE,
            description: "Finite-volume solution of the Reynolds equation",
        },
    ],
};
const QUADRATURE_TYPE: EnumType = EnumType {
    name: "Quadrature",
    description: "How the dynamic model integrates over the positive-pressure zone",
    items: &[
        EnumItem {
            name: "exact",
            value: QUADRATURE_EXACT,
            description: "Closed-form integrals",
        },
        EnumItem {
            name: "rectangle",
            value: QUADRATURE_RECTANGLE,
            description: "Rectangle rule with quadrature_points points (the paper's method)",
        },
    ],
};
const CAVITATION_TYPE: EnumType = EnumType {
    name: "Cavitation",
    description: "Cavitation treatment of the finite model",
    items: &[
        EnumItem {
            name: "reynolds",
            value: CAVITATION_REYNOLDS,
            description: "p >= 0 complementarity (Swift-Stieber / Reynolds condition)",
        },
        EnumItem {
            name: "clip",
            value: CAVITATION_CLIP,
            description: "Linear solve, then negative pressures set to zero",
        },
        EnumItem {
            name: "mass_conserving",
            value: CAVITATION_MASS_CONSERVING,
            description: "Jakobsson-Floberg-Olsson film: p >= 0 and a film fraction 0 <= theta <= 1 per cell with p (1 - theta) = 0; the film content is a state that fmi2DoStep advances, so the outputs depend on the step history; K and C are the linearisation at fixed film content (model = finite only)",
        },
    ],
};

const MESH_TYPE: EnumType = EnumType {
    name: "Mesh",
    description: "Cell layout of the finite model",
    items: &[
        EnumItem {
            name: "adaptive",
            value: MESH_ADAPTIVE,
            description: "Chosen by the model so that the force is within accuracy of the mesh-converged one (eps <= 0.99, L/D 0.1 to 2): cell counts fixed from accuracy and L/D at initialization, cells graded toward the minimum film as eps grows and toward the bearing ends",
        },
        EnumItem {
            name: "uniform",
            value: MESH_UNIFORM,
            description: "n_theta x n_z uniform cells turning with the line of centres",
        },
        EnumItem {
            name: "paper",
            value: MESH_PAPER,
            description: "n_theta x n_z uniform cells fixed in the bearing, first cell face at +X (the paper's mesh)",
        },
    ],
};

const SUPPLY_TYPE: EnumType = EnumType {
    name: "Supply",
    description: "Where the finite model is fed with oil (the short-bearing models have no supply)",
    items: &[
        EnumItem {
            name: "none",
            value: SUPPLY_NONE,
            description: "No supply: periodic film, p >= 0",
        },
        EnumItem {
            name: "max_film_line",
            value: SUPPLY_MAX_FILM_LINE,
            description: "p = supply_pressure on the axial line through the maximum film (the published tables' assumption)",
        },
        EnumItem {
            name: "axial_grooves",
            value: SUPPLY_AXIAL_GROOVES,
            description: "groove_count equally spaced full-length axial grooves fixed in the bearing, p = supply_pressure over them",
        },
    ],
};

const E_ONLY: &[ValueRef] = &[E_X, E_Y];

/// Largest `quadrature_points`: the rectangle rule costs one pass over them per evaluation
/// (the paper uses 100), so a huge count would stall every step.
pub const MAX_QUADRATURE_POINTS: i32 = 100_000;
/// Fewest cells of the finite model in either direction.
pub const MIN_CELLS: i32 = 4;
/// Most axial cells (the finite model's axial eigenproblem is dense in ⌈n_z/2⌉ ≤ 1024); the
/// product with n_theta is limited too (the message says so), which a range cannot express.
pub const MAX_N_Z: i32 = 2048;
pub const MAX_GROOVES: i32 = 8;
/// Typical input magnitudes (FMI `nominal`, for a master's error scaling): e of the order of
/// the default clearance, v of the order of c·omega, omega the paper's crank speed.
const E_NOMINAL_M: f64 = 20e-6;
const OMEGA_NOMINAL_RAD_S: f64 = 250.0;
const V_NOMINAL_M_S: f64 = E_NOMINAL_M * OMEGA_NOMINAL_RAD_S;

pub const VARIABLES: &[Variable] = &[
    real_parameter("D", D, Some(&M), 0.020, "Journal diameter")
    .real_range(Some(POSITIVE), None),
    real_parameter("L", L, Some(&M), 0.010, "Bearing length")
    .real_range(Some(POSITIVE), None),
    real_parameter("c", C, Some(&M), 20e-6, "Radial clearance")
    .real_range(Some(POSITIVE), None),
    real_parameter(
        "mu",
        MU,
        Some(&PA_S),
        0.0117,
        "Dynamic viscosity of the lubricant",
    )
    .real_range(Some(POSITIVE), None),
    enum_parameter(
        "model",
        MODEL,
        &FILM_MODEL,
        MODEL_DYNAMIC,
        "Film-force model",
    ),
    enum_parameter(
        "quadrature",
        QUADRATURE,
        &QUADRATURE_TYPE,
        QUADRATURE_EXACT,
        "Integration of the dynamic model",
    ),
    integer_parameter(
        "quadrature_points",
        QUADRATURE_POINTS,
        100,
        "Points of the rectangle rule (quadrature = rectangle)",
    )
    .integer_range(Some(1), Some(MAX_QUADRATURE_POINTS)),
    integer_parameter(
        "n_theta",
        N_THETA,
        30,
        "Finite model, mesh = uniform or paper: cells around the circumference",
    )
    .integer_range(Some(MIN_CELLS), None),
    integer_parameter(
        "n_z",
        N_Z,
        30,
        "Finite model, mesh = uniform or paper: cells along the axis",
    )
    .integer_range(Some(MIN_CELLS), Some(MAX_N_Z)),
    enum_parameter(
        "cavitation",
        CAVITATION,
        &CAVITATION_TYPE,
        CAVITATION_REYNOLDS,
        "Finite model: cavitation treatment",
    ),
    enum_parameter(
        "mesh",
        MESH,
        &MESH_TYPE,
        MESH_ADAPTIVE,
        "Finite model: cell layout (n_theta and n_z apply to uniform and paper only)",
    ),
    real_parameter(
        "accuracy",
        ACCURACY,
        None,
        0.01,
        "Finite model, mesh = adaptive: target relative error of the film force against the mesh-converged solution, 1e-4 to 0.1; K and C converge more slowly (at 0.01: K within about 1.4 %, C within 5 % for the plain film; use 1e-3 for analyses built on K and C, see docs/fmus.md)",
    )
    .real_range(Some(MIN_ACCURACY), Some(MAX_ACCURACY)),
    enum_parameter(
        "supply",
        SUPPLY,
        &SUPPLY_TYPE,
        SUPPLY_NONE,
        "Finite model: oil supply (ignored by the short-bearing models)",
    ),
    real_parameter(
        "supply_pressure",
        SUPPLY_PRESSURE,
        Some(&PA),
        0.0,
        "Finite model: gauge pressure of the oil supply, >= 0 (ignored by the short-bearing models)",
    )
    .real_range(Some(0.0), None),
    integer_parameter(
        "groove_count",
        GROOVE_COUNT,
        2,
        "Finite model, supply = axial_grooves: number of equally spaced grooves, 1..8 (ignored by the short-bearing models)",
    )
    .integer_range(Some(1), Some(MAX_GROOVES)),
    real_parameter(
        "groove_angle",
        GROOVE_ANGLE,
        Some(&RAD),
        0.0,
        "Finite model, supply = axial_grooves: centre of the first groove, counter-clockwise from +X (ignored by the short-bearing models)",
    ),
    real_parameter(
        "groove_width",
        GROOVE_WIDTH,
        Some(&RAD),
        GROOVE_WIDTH_DEFAULT_RAD,
        "Finite model, supply = axial_grooves: angular width of each groove, > 0, grooves may not overlap (ignored by the short-bearing models)",
    )
    .real_range(Some(POSITIVE), None),
    real_parameter(
        "ambient_pressure",
        AMBIENT_PRESSURE,
        Some(&PA),
        0.0,
        "Finite model, every cavitation option: pressure at both ends of the bearing, gauge above the cavitation pressure, >= 0 (0: ends at the cavitation pressure; about 1e5 for ends open to the atmosphere); the force, p_max, the flows, K and C (and the mass-conserving film content) are computed with the ends at this pressure, and oil enters through the ends where the film is below it; must be 0 with the short-bearing models, which hold the ends at the cavitation pressure",
    )
    .real_range(Some(0.0), None),
    real_parameter(
        "initial_fill",
        INITIAL_FILL,
        None,
        1.0,
        "Finite model, cavitation = mass_conserving: film fraction of every cell at the start and after fmi2Reset, 0 to 1 (1: a full film)",
    )
    .real_range(Some(0.0), Some(1.0)),
    input(
        "e_x",
        E_X,
        &M,
        "Journal centre minus bearing centre, X (bearing frame)",
    )
    .nominal(E_NOMINAL_M),
    input(
        "e_y",
        E_Y,
        &M,
        "Journal centre minus bearing centre, Y (bearing frame)",
    )
    .nominal(E_NOMINAL_M),
    input("v_x", V_X, &M_PER_S, "de_x/dt")
    .nominal(V_NOMINAL_M_S),
    input("v_y", V_Y, &M_PER_S, "de_y/dt")
    .nominal(V_NOMINAL_M_S),
    input(
        "omega",
        OMEGA,
        &RAD_PER_S,
        "Journal angular velocity relative to the bearing, counter-clockwise positive",
    )
    .nominal(OMEGA_NOMINAL_RAD_S),
    output(
        "F_x",
        F_X,
        Some(&N),
        INPUTS,
        "Force of the film on the journal, X",
    ),
    output(
        "F_y",
        F_Y,
        Some(&N),
        INPUTS,
        "Force of the film on the journal, Y",
    ),
    output("eps", EPS, None, E_ONLY, "Eccentricity ratio |e|/c"),
    output(
        "h_min",
        H_MIN,
        Some(&M),
        E_ONLY,
        "Minimum film thickness c(1 - eps)",
    ),
    output(
        "p_max",
        P_MAX,
        Some(&PA),
        INPUTS,
        "Largest film pressure (gauge)",
    ),
    output(
        "theta_1",
        THETA_1,
        Some(&RAD),
        INPUTS,
        "Start of the positive-pressure zone, counter-clockwise from +X",
    ),
    output(
        "theta_2",
        THETA_2,
        Some(&RAD),
        INPUTS,
        "End of the positive-pressure zone, counter-clockwise from +X",
    ),
    output("K_xx", K_XX, Some(&N_PER_M), INPUTS, "Stiffness -dF_x/de_x"),
    output("K_xy", K_XY, Some(&N_PER_M), INPUTS, "Stiffness -dF_x/de_y"),
    output("K_yx", K_YX, Some(&N_PER_M), INPUTS, "Stiffness -dF_y/de_x"),
    output("K_yy", K_YY, Some(&N_PER_M), INPUTS, "Stiffness -dF_y/de_y"),
    output("C_xx", C_XX, Some(&N_S_PER_M), INPUTS, "Damping -dF_x/dv_x"),
    output("C_xy", C_XY, Some(&N_S_PER_M), INPUTS, "Damping -dF_x/dv_y"),
    output("C_yx", C_YX, Some(&N_S_PER_M), INPUTS, "Damping -dF_y/dv_x"),
    output("C_yy", C_YY, Some(&N_S_PER_M), INPUTS, "Damping -dF_y/dv_y"),
    output(
        "friction_torque",
        FRICTION_TORQUE,
        Some(&N_M),
        INPUTS,
        "Viscous torque of the film on the journal about its axis",
    ),
    output(
        "power_loss",
        POWER_LOSS,
        Some(&W),
        INPUTS,
        "Power dissipated in the film by shear",
    ),
    output(
        "side_flow",
        SIDE_FLOW,
        Some(&M3_PER_S),
        INPUTS,
        "Oil flow leaving the film through both ends (net; the short-bearing models through their pressure zone)",
    ),
    output(
        "supply_flow",
        SUPPLY_FLOW,
        Some(&M3_PER_S),
        INPUTS,
        "Finite model: oil flow entering through the supply; equals side_flow in a steady state (0 with supply = none and for the short-bearing models)",
    ),
    output(
        "film_volume",
        FILM_VOLUME,
        Some(&M3),
        INPUTS,
        "Oil volume in the clearance: mass_conserving, the film content carried by the steps (its change over a step is (supply_flow - side_flow) times the step); reynolds and clip, the cells with p > 0 counted full and the cavitated ones empty; short-bearing models, the full clearance",
    ),
    output(
        "cavitated_area_fraction",
        CAVITATED_AREA_FRACTION,
        None,
        INPUTS,
        "Fraction of the bearing surface that is cavitated: mass_conserving, the cells with film fraction < 1; reynolds and clip, the cells with p = 0; 0 for sommerfeld, 0.5 for gumbel and dynamic",
    ),
    output(
        "p_max_angle",
        P_MAX_ANGLE,
        Some(&RAD),
        INPUTS,
        "Where the film pressure is largest (p_max), counter-clockwise from +X",
    ),
];

const DOCUMENTATION: &str = r#"<h2>Conventions</h2>
<ul>
<li>SI units. Bearing frame X-Y with the bearing centre at the origin; all inputs are in the
bearing's own frame.</li>
<li><code>e = (e_x, e_y)</code> = journal centre minus bearing centre, <code>v = de/dt</code>,
<code>omega</code> = angular velocity of the journal relative to the bearing, counter-clockwise
positive.</li>
<li>Angles theta are measured counter-clockwise from +X; the film thickness is
<code>h(theta) = c - e_x cos(theta) - e_y sin(theta)</code>.</li>
<li><code>F</code> is the force exerted <em>by the film on the journal</em>.</li>
<li>Dynamic coefficients use the rotordynamics convention <code>K_ij = -dF_i/de_j</code>,
<code>C_ij = -dF_i/dv_j</code> at fixed omega.</li>
</ul>
<h2>Behaviour</h2>
<ul>
<li>With every cavitation option but mass_conserving the bearing is algebraic: outputs are a
direct function of the inputs (declared in ModelStructure). They are evaluated lazily when an
output is read after an input changed, and in fmi2DoStep; K and C only when one of them or a
directional derivative is asked for.</li>
<li>With <code>cavitation = mass_conserving</code> (model = finite only; refused by
fmi2ExitInitializationMode otherwise) the film content (a film fraction per cell) is a state:
it starts at <code>initial_fill</code>, and fmi2DoStep(t, h) advances it over the step from the
inputs set before the call, the inputs at t (e extrapolated with v over the step, v and omega
held). The outputs at a communication point are those of the current content with the current
inputs, so they depend on the step history as well as on the inputs ModelStructure lists.
film_volume changes over a step by (supply_flow - side_flow) times the step. K and C are the
linearisation of the force at fixed film content (the content does not respond within an
instant). fmi2GetFMUstate/fmi2SetFMUstate and the serialized state carry the content;
fmi2Reset puts it back to initial_fill.</li>
<li>A film collapse (eps &gt;= 1) or a non-finite input makes fmi2DoStep return fmi2Discard;
the log message names the value. The instance then keeps the last accepted point: its inputs
(those of the last completed fmi2DoStep, or the initial ones before the first) and the outputs
they give, which fmi2GetReal answers with fmi2Warning saying so. fmi2GetRealStatus
(fmi2LastSuccessfulTime), fmi2GetBooleanStatus and fmi2Terminate answer fmi2OK. Restore an
earlier FMU state (fmi2SetFMUstate) or reset to continue.</li>
<li>Cells not graded toward h_min (mesh = paper, an ungraded uniform mesh, and every mesh of
mass_conserving) are too coarse for the pressure peak of a thin film: where a cell is wider than
half the angle over which h doubles, sqrt(2 (1 - eps)/eps), the first such fmi2GetReal answers
fmi2Warning with a message giving the n_theta that resolves it, and a later read again each
time the film, thinning, needs half as many cells again; the force there can be far too
small.</li>
<li>Parameters are fixed; bad values are rejected by fmi2ExitInitializationMode with a message.</li>
<li>Oil supply (finite model only; the short-bearing models ignore it): <code>supply</code> =
none (periodic film), max_film_line (p = supply_pressure on the axial line through the maximum
film) or axial_grooves (groove_count grooves fixed in the bearing, the first centred at
groove_angle, each groove_width wide, the full length, p = supply_pressure over them).
side_flow is the flow out of both ends of the film, supply_flow the flow delivered by the
supply (the two are equal in a steady state with the reynolds cavitation).</li>
<li>fmi2GetDirectionalDerivative answers every output/input pair of ModelStructure: exactly for
F (dF/de = -K, dF/dv = -C, dF/domega), eps and h_min (0 at e = 0, where |e| has a corner), and by
an internal central difference of the model for every other output. It never changes the cached
outputs or the finite model's warm start.</li>
</ul>
<p>Reference: Daniel, Machado &amp; Cavalca, Mech. Mach. Theory 99 (2016) 19-36.</p>
"#;

pub const INFO: ModelInfo = ModelInfo {
    model_name: "JournalBearing",
    model_identifier: "JournalBearing",
    guid: "{3f9c1b7a-2e64-4d58-b0a3-7c15e9d2f461}",
    description: "Hydrodynamic journal bearing: film force, dynamic coefficients and losses from the journal's motion (with cavitation = mass_conserving the film content is a state carried by the steps)",
    units: &[
        &M, &M_PER_S, &RAD, &RAD_PER_S, &N, &N_PER_M, &N_S_PER_M, &PA, &PA_S, &W, &N_M, &M3,
        &M3_PER_S,
    ],
    enum_types: &[&FILM_MODEL, &QUADRATURE_TYPE, &CAVITATION_TYPE, &MESH_TYPE, &SUPPLY_TYPE],
    variables: VARIABLES,
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 0.1,
        tolerance: 1e-6,
        step_size: 1e-5,
    },
    provides_directional_derivative: true,
    documentation_html: DOCUMENTATION,
};
