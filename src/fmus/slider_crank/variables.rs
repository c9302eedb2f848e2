//! The SliderCrank variable table (docs/fmus.md). Start values are the paper's
//! mechanism (Table 1), free crank from 250 rad/s, gravity along the slider axis.

use crate::fmi2::{DefaultExperiment, EnumItem, EnumType, ModelInfo, ValueRef, Variable, POSITIVE};
use crate::fmus::declare::*;

// Parameters.
pub const CRANK_LENGTH: ValueRef = 1;
pub const ROD_LENGTH: ValueRef = 2;
pub const ROD_COM: ValueRef = 3;
pub const CRANK_INERTIA: ValueRef = 4;
pub const ROD_INERTIA: ValueRef = 5;
pub const CRANK_MASS: ValueRef = 6;
pub const ROD_MASS: ValueRef = 7;
pub const SLIDER_MASS: ValueRef = 8;
pub const G: ValueRef = 9;
pub const GRAVITY_DIRECTION: ValueRef = 10;
pub const DRIVE: ValueRef = 11;
pub const CRANK_SPEED_0: ValueRef = 12;
pub const TOLERANCE: ValueRef = 13;
pub const CLEARANCE: ValueRef = 14;
// Inputs: the film force and, for linearised coupling, its linearisation.
pub const F_X: ValueRef = 20;
pub const F_Y: ValueRef = 21;
pub const K_XX: ValueRef = 22;
pub const K_XY: ValueRef = 23;
pub const K_YX: ValueRef = 24;
pub const K_YY: ValueRef = 25;
pub const C_XX: ValueRef = 26;
pub const C_XY: ValueRef = 27;
pub const C_YX: ValueRef = 28;
pub const C_YY: ValueRef = 29;
pub const E_X_REF: ValueRef = 30;
pub const E_Y_REF: ValueRef = 31;
pub const V_X_REF: ValueRef = 32;
pub const V_Y_REF: ValueRef = 33;
pub const DF_X_DOMEGA: ValueRef = 34;
pub const DF_Y_DOMEGA: ValueRef = 35;
pub const OMEGA_REF: ValueRef = 36;
/// All inputs in value-reference order (they are contiguous).
pub const FIRST_INPUT: ValueRef = F_X;
pub const INPUT_COUNT: usize = 17;
// Outputs (functions of the state only).
pub const E_X: ValueRef = 40;
pub const E_Y: ValueRef = 41;
pub const V_X: ValueRef = 42;
pub const V_Y: ValueRef = 43;
pub const OMEGA: ValueRef = 44;
pub const Q: ValueRef = 45;
pub const Q_DOT: ValueRef = 46;
pub const A: ValueRef = 47;
pub const A_DOT: ValueRef = 48;
pub const X: ValueRef = 49;
pub const X_DOT: ValueRef = 50;
pub const CRANK_TORQUE: ValueRef = 51;
pub const MECHANICAL_ENERGY: ValueRef = 52;
pub const FILM_WORK: ValueRef = 53;

pub const GRAVITY_ALONG_X: i32 = 1;
pub const GRAVITY_MINUS_Y: i32 = 2;
pub const GRAVITY_OFF: i32 = 3;
pub const DRIVE_FREE: i32 = 1;
pub const DRIVE_CONSTANT_SPEED: i32 = 2;

const GRAVITY_TYPE: EnumType = EnumType {
    name: "GravityDirection",
    description: "Direction of gravity",
    items: &[
        EnumItem {
            name: "along_x",
            value: GRAVITY_ALONG_X,
            description: "Along +X, the slider axis (the paper's Eq. 25)",
        },
        EnumItem {
            name: "minus_y",
            value: GRAVITY_MINUS_Y,
            description: "Along -Y",
        },
        EnumItem {
            name: "off",
            value: GRAVITY_OFF,
            description: "No gravity",
        },
    ],
};

const DRIVE_TYPE: EnumType = EnumType {
    name: "CrankDrive",
    description: "How the crank is driven",
    items: &[
        EnumItem {
            name: "free",
            value: DRIVE_FREE,
            description: "No torque; the crank starts at crank_speed_0 (the paper)",
        },
        EnumItem {
            name: "constant_speed",
            value: DRIVE_CONSTANT_SPEED,
            description: "The crank turns at crank_speed_0; crank_torque is the torque needed",
        },
    ],
};

/// Outputs depend on the state only, never directly on an input.
const STATE_ONLY: &[ValueRef] = &[];

pub const VARIABLES: &[Variable] = &[
    real_parameter(
        "crank_length",
        CRANK_LENGTH,
        Some(&M),
        0.0508,
        "Crank length r",
    )
    .real_range(Some(POSITIVE), None),
    real_parameter(
        "rod_length",
        ROD_LENGTH,
        Some(&M),
        0.2032,
        "Connecting-rod length l",
    )
    .real_range(Some(POSITIVE), None),
    real_parameter(
        "rod_com",
        ROD_COM,
        Some(&M),
        0.0508,
        "Rod centre of mass from the crank pin",
    )
    .real_range(Some(0.0), None),
    real_parameter(
        "crank_inertia",
        CRANK_INERTIA,
        Some(&KG_M2),
        0.006,
        "Crank inertia about the pivot",
    )
    .real_range(Some(POSITIVE), None),
    real_parameter(
        "rod_inertia",
        ROD_INERTIA,
        Some(&KG_M2),
        0.010,
        "Rod inertia about its centre of mass",
    )
    .real_range(Some(POSITIVE), None),
    real_parameter(
        "crank_mass",
        CRANK_MASS,
        Some(&KG),
        0.80,
        "Crank mass (centre of mass at the pivot)",
    )
    .real_range(Some(POSITIVE), None),
    real_parameter("rod_mass", ROD_MASS, Some(&KG), 1.36, "Connecting-rod mass")
        .real_range(Some(POSITIVE), None),
    real_parameter("slider_mass", SLIDER_MASS, Some(&KG), 0.91, "Slider mass")
        .real_range(Some(POSITIVE), None),
    real_parameter("g", G, Some(&M_PER_S2), 9.81, "Gravitational acceleration")
        .real_range(Some(0.0), None),
    enum_parameter(
        "gravity_direction",
        GRAVITY_DIRECTION,
        &GRAVITY_TYPE,
        GRAVITY_ALONG_X,
        "Direction of gravity",
    ),
    enum_parameter("drive", DRIVE, &DRIVE_TYPE, DRIVE_FREE, "Crank drive"),
    real_parameter(
        "crank_speed_0",
        CRANK_SPEED_0,
        Some(&RAD_PER_S),
        250.0,
        "Initial (free) or constant crank speed",
    ),
    real_parameter(
        "tolerance",
        TOLERANCE,
        None,
        1e-8,
        "Relative tolerance of the internal stiff integrator (a tolerance given to \
         fmi2SetupExperiment with toleranceDefined replaces it)",
    )
    .real_range(Some(POSITIVE), None),
    real_parameter(
        "clearance",
        CLEARANCE,
        Some(&M),
        20e-6,
        "Radial clearance of the pin joint (set it to the bearing's c): the scale of the \
         integrator's absolute tolerances, tolerance*clearance on e and \
         tolerance*clearance*max(|crank_speed_0|, 1 rad/s) on v",
    )
    .real_range(Some(POSITIVE), None),
    input(
        "F_x",
        F_X,
        &N,
        "Force of the film on the journal (rod), X, at the step's start",
    ),
    input(
        "F_y",
        F_Y,
        &N,
        "Force of the film on the journal (rod), Y, at the step's start",
    ),
    input(
        "K_xx",
        K_XX,
        &N_PER_M,
        "Linearised coupling: -dF_x/de_x (0 = force held)",
    ),
    input("K_xy", K_XY, &N_PER_M, "Linearised coupling: -dF_x/de_y"),
    input("K_yx", K_YX, &N_PER_M, "Linearised coupling: -dF_y/de_x"),
    input("K_yy", K_YY, &N_PER_M, "Linearised coupling: -dF_y/de_y"),
    input("C_xx", C_XX, &N_S_PER_M, "Linearised coupling: -dF_x/dv_x"),
    input("C_xy", C_XY, &N_S_PER_M, "Linearised coupling: -dF_x/dv_y"),
    input("C_yx", C_YX, &N_S_PER_M, "Linearised coupling: -dF_y/dv_x"),
    input("C_yy", C_YY, &N_S_PER_M, "Linearised coupling: -dF_y/dv_y"),
    input(
        "e_x_ref",
        E_X_REF,
        &M,
        "Linearised coupling: e_x where F, K, C were evaluated",
    ),
    input(
        "e_y_ref",
        E_Y_REF,
        &M,
        "Linearised coupling: e_y where F, K, C were evaluated",
    ),
    input(
        "v_x_ref",
        V_X_REF,
        &M_PER_S,
        "Linearised coupling: v_x where F, K, C were evaluated",
    ),
    input(
        "v_y_ref",
        V_Y_REF,
        &M_PER_S,
        "Linearised coupling: v_y where F, K, C were evaluated",
    ),
    input(
        "dF_x_domega",
        DF_X_DOMEGA,
        &N_S_PER_RAD,
        "Linearised coupling: dF_x/domega",
    ),
    input(
        "dF_y_domega",
        DF_Y_DOMEGA,
        &N_S_PER_RAD,
        "Linearised coupling: dF_y/domega",
    ),
    input(
        "omega_ref",
        OMEGA_REF,
        &RAD_PER_S,
        "Linearised coupling: omega where F was evaluated",
    ),
    output(
        "e_x",
        E_X,
        Some(&M),
        STATE_ONLY,
        "Journal (pin) centre minus slider bearing centre, X",
    ),
    output(
        "e_y",
        E_Y,
        Some(&M),
        STATE_ONLY,
        "Journal (pin) centre minus slider bearing centre, Y",
    ),
    output("v_x", V_X, Some(&M_PER_S), STATE_ONLY, "de_x/dt"),
    output("v_y", V_Y, Some(&M_PER_S), STATE_ONLY, "de_y/dt"),
    output(
        "omega",
        OMEGA,
        Some(&RAD_PER_S),
        STATE_ONLY,
        "Rod angular velocity relative to the slider (= A_dot)",
    ),
    output(
        "q",
        Q,
        Some(&RAD),
        STATE_ONLY,
        "Crank angle, counter-clockwise from +X",
    ),
    output("q_dot", Q_DOT, Some(&RAD_PER_S), STATE_ONLY, "Crank speed"),
    output(
        "A",
        A,
        Some(&RAD),
        STATE_ONLY,
        "Rod angle, counter-clockwise from +X",
    ),
    output(
        "A_dot",
        A_DOT,
        Some(&RAD_PER_S),
        STATE_ONLY,
        "Rod angular velocity",
    ),
    output(
        "X",
        X,
        Some(&M),
        STATE_ONLY,
        "Slider bearing centre position along X",
    ),
    output(
        "X_dot",
        X_DOT,
        Some(&M_PER_S),
        STATE_ONLY,
        "Slider velocity",
    ),
    output(
        "crank_torque",
        CRANK_TORQUE,
        Some(&N_M),
        STATE_ONLY,
        "Drive torque on the crank (0 for a free crank), with the last step's force",
    ),
    output(
        "mechanical_energy",
        MECHANICAL_ENERGY,
        Some(&J),
        STATE_ONLY,
        "Kinetic plus gravitational potential energy",
    ),
    output(
        "film_work",
        FILM_WORK,
        Some(&J),
        STATE_ONLY,
        "Work of the film force on the mechanism since the start time",
    ),
];

const DOCUMENTATION: &str = r#"<h2>Conventions</h2>
<ul>
<li>SI units. Crank pivot at the origin, slider along X, its bearing centre at (X, 0). q and A
are counter-clockwise from +X (the paper measures A clockwise).</li>
<li>e = pin centre minus slider bearing centre; v = de/dt; omega = A_dot (the slider does not
rotate). These are the JournalBearing's inputs.</li>
<li>The inputs F_x, F_y are the force of the film on the journal (the rod at the pin); the
slider receives -F.</li>
</ul>
<h2>Coupling</h2>
<ul>
<li>Zero-order hold: set F only (K, C, dF/domega zero): F is held over the step.</li>
<li>Linearised: also set K, C (and optionally dF/domega) evaluated at e_ref, v_ref, omega_ref;
over the step the FMU integrates F0 - K(e - e_ref) - C(v - v_ref) + dF/domega (omega -
omega_ref) implicitly (Rosenbrock-W ROS34PW2 with the analytic Jacobian), so stiff film
damping does not limit the communication step.</li>
<li>Outputs depend on the state only. A step that cannot be completed (a non-finite input, a
force that drives the integrator below its smallest step) returns fmi2Discard with a logged
message; restore a saved FMU state and retry with a smaller step.</li>
</ul>
<p>Reference: Daniel, Machado &amp; Cavalca, Mech. Mach. Theory 99 (2016) 19-36, Section 2.5.</p>
"#;

pub const INFO: ModelInfo = ModelInfo {
    model_name: "SliderCrank",
    model_identifier: "SliderCrank",
    guid: "{3f7b1c92-6a04-4d8e-b2f5-91e0c47a6d18}",
    description: "Slider-crank mechanism whose piston pin runs in a lubricated clearance joint",
    units: &[
        &M,
        &M_PER_S,
        &M_PER_S2,
        &RAD,
        &RAD_PER_S,
        &KG,
        &KG_M2,
        &N,
        &N_PER_M,
        &N_S_PER_M,
        &N_S_PER_RAD,
        &N_M,
        &J,
    ],
    enum_types: &[&GRAVITY_TYPE, &DRIVE_TYPE],
    variables: VARIABLES,
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 0.12566370614359174,
        tolerance: 1e-8,
        step_size: 1e-5,
    },
    provides_directional_derivative: false,
    documentation_html: DOCUMENTATION,
};
