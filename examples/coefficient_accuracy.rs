//! How accurate the adaptive Finite mesh's stiffness K and damping C are, against a much finer
//! mesh, at the `accuracy` settings a user would pick:
//!
//!     cargo run --release --example coefficient_accuracy            # accuracy 0.01, 3e-3, 1e-3
//!     cargo run --release --example coefficient_accuracy -- 0.005   # any list of settings
//!
//! The grid: ε 0.1 … 0.99, L/D 0.1 … 2, steady rotation and a mixed motion (radial and
//! tangential velocity with rotation), for the plain periodic film and for two 20° axial grooves
//! at ±X at zero gauge pressure (Lund & Thomsen's two-groove bearing) with the minimum film at
//! two angles between the grooves. The reference is a uniform 320 × 96 mesh turning with the
//! line of centres, graded toward h_min at 0.95 ε (6× the adaptive θ count and 4× its axial
//! count at the default; its force error is about 0.05 %, see tests/finite_accuracy.rs).
//!
//! The error of a 2 × 2 coefficient matrix is ‖M − M_ref‖_F / ‖M_ref‖_F, the matrix analogue
//! of the force's |F − F_ref| / |F_ref|; a single entry can be off by more than that relative to
//! itself when it is small against the others (the cross-coupling terms near ε = 0.2 are).
//! The example prints the worst error per setting and, per setting, the largest error of one
//! entry measured against the matrix's norm.

use lubejoint::physics::{
    BearingGeometry, FilmCoefficients, FilmModel, Finite, FiniteMesh, FiniteOptions, Kinematics,
    Supply,
};
use nalgebra::{Matrix2, Vector2};
use std::f64::consts::FRAC_PI_2;

const L_OVER_D: [f64; 5] = [0.1, 0.25, 0.5, 1.0, 2.0];
const EPS: [f64; 8] = [0.1, 0.25, 0.5, 0.8, 0.9, 0.95, 0.98, 0.99];

fn grooves() -> Supply {
    Supply::AxialGrooves {
        pressure_pa: 0.0,
        count: 2,
        angle_rad: 0.0,
        width_rad: 20f64.to_radians(),
    }
}

/// A bearing case: the supply and the direction of the line of centres.
struct Case {
    name: &'static str,
    supply: Supply,
    attitude_rad: f64,
}

fn cases() -> [Case; 3] {
    [
        Case {
            name: "plain",
            supply: Supply::None,
            attitude_rad: 0.7,
        },
        // Load along −Y as in Lund & Thomsen's table; the minimum film 50° and 20° past it in
        // the direction of rotation, i.e. 40° and 70° from the groove at 0.
        Case {
            name: "grooved@-40",
            supply: grooves(),
            attitude_rad: -FRAC_PI_2 + 50f64.to_radians(),
        },
        Case {
            name: "grooved@-70",
            supply: grooves(),
            attitude_rad: -FRAC_PI_2 + 20f64.to_radians(),
        },
    ]
}

fn motions(g: &BearingGeometry, eps: f64, attitude_rad: f64) -> [(&'static str, Kinematics); 2] {
    let c = g.clearance_m;
    let (s, co) = attitude_rad.sin_cos();
    let e = [eps * c * co, eps * c * s];
    let omega = 250.0;
    let v = 0.05 * c * omega;
    let along = |r: f64, t: f64| [v * (r * co - t * s), v * (r * s + t * co)];
    [
        ("rotation", Kinematics::new(e, [0.0, 0.0], omega)),
        ("mixed", Kinematics::new(e, along(1.0, 0.3), omega)),
    ]
}

fn reference(supply: Supply) -> FiniteOptions {
    FiniteOptions {
        mesh: FiniteMesh::Uniform,
        n_theta: 320,
        n_z: 96,
        theta_grading: 0.95,
        supply,
        ..FiniteOptions::default()
    }
}

fn adaptive(supply: Supply, accuracy: f64) -> FiniteOptions {
    FiniteOptions {
        accuracy,
        supply,
        ..FiniteOptions::default()
    }
}

fn solve(g: BearingGeometry, o: FiniteOptions, k: &Kinematics) -> (Vector2<f64>, FilmCoefficients) {
    let (out, linear) = Finite::new(g, o)
        .expect("valid options")
        .evaluate_linearized(k)
        .expect("a film that exists");
    (out.force_n, linear)
}

/// K and C of the reference mesh as central differences of its force. With grooves fixed in
/// the bushing the discrete force has a kink wherever a groove edge crosses a cell centre of
/// the turning mesh, so its exact slope at one point jitters from mesh to mesh by several
/// per cent at low ε; a difference over a step that spans a few such kinks is the slope of the
/// mesh-converged force (differences on 320, 640 and 1280 θ cells agree within 0.7 % where
/// the exact slopes differ by up to 21 %). The step, 2e-3 of the distance to the wall, keeps
/// the truncation error below 1e-4 relative.
fn reference_by_differences(
    g: BearingGeometry,
    o: FiniteOptions,
    k: &Kinematics,
) -> (Matrix2<f64>, Matrix2<f64>) {
    let mut model = Finite::new(g, o).expect("valid options");
    let wall_m = g.clearance_m * (1.0 - k.eccentricity_m.norm() / g.clearance_m);
    let step_e = 2e-3 * wall_m;
    let step_v = step_e * k.omega_rad_s.abs().max(1.0);
    let mut force = |e: Vector2<f64>, v: Vector2<f64>| {
        model
            .evaluate(&Kinematics::new([e.x, e.y], [v.x, v.y], k.omega_rad_s))
            .expect("a film that exists")
            .force_n
    };
    let (e, v) = (k.eccentricity_m, k.velocity_m_s);
    let mut stiffness = Matrix2::zeros();
    let mut damping = Matrix2::zeros();
    for j in 0..2 {
        let de = Vector2::ith(j, step_e);
        let dv = Vector2::ith(j, step_v);
        stiffness.set_column(
            j,
            &(-(force(e + de, v) - force(e - de, v)) / (2.0 * step_e)),
        );
        damping.set_column(
            j,
            &(-(force(e, v + dv) - force(e, v - dv)) / (2.0 * step_v)),
        );
    }
    (stiffness, damping)
}

fn relative(m: &Matrix2<f64>, reference: &Matrix2<f64>) -> (f64, f64) {
    let norm = reference.norm();
    let difference = m - reference;
    (difference.norm() / norm, difference.amax() / norm)
}

/// Worst errors of one accuracy setting, with where they occur.
#[derive(Default)]
struct Worst {
    force: f64,
    stiffness: (f64, String),
    damping: (f64, String),
    entry: f64,
}

fn main() {
    let settings: Vec<f64> = {
        let given: Vec<f64> = std::env::args()
            .skip(1)
            .map(|a| a.parse().expect("an accuracy such as 0.003"))
            .collect();
        if given.is_empty() {
            vec![0.01, 3e-3, 1e-3]
        } else {
            given
        }
    };
    let mut worst: Vec<Worst> = settings.iter().map(|_| Worst::default()).collect();
    let mut per_case: Vec<Vec<(f64, f64)>> = settings.iter().map(|_| vec![(0.0, 0.0); 3]).collect();
    let mut reference_spread = [0.0_f64; 3];
    println!(
        "errors of F, K, C (%) against the 320 × 96 reference, per accuracy {settings:?}; \
         ref = the reference's exact K, C against its differences (%)"
    );
    for l_over_d in L_OVER_D {
        let g = BearingGeometry::paper(l_over_d);
        for (ci, case) in cases().iter().enumerate() {
            for eps in EPS {
                for (motion, k) in motions(&g, eps, case.attitude_rad) {
                    let (f_ref, exact_ref) = solve(g, reference(case.supply), &k);
                    let (k_ref, c_ref) = reference_by_differences(g, reference(case.supply), &k);
                    // How far the reference's own exact slope is from its differences.
                    let spread = relative(&exact_ref.stiffness_n_m, &k_ref)
                        .0
                        .max(relative(&exact_ref.damping_n_s_m, &c_ref).0);
                    reference_spread[ci] = reference_spread[ci].max(spread);
                    let mut row = format!(
                        "L/D {l_over_d:4} {:11} eps {eps:4} {motion:8} ref {:6.3}",
                        case.name,
                        100.0 * spread
                    );
                    for (si, &accuracy) in settings.iter().enumerate() {
                        let (f, c) = solve(g, adaptive(case.supply, accuracy), &k);
                        let force = (f - f_ref).norm() / f_ref.norm();
                        let (stiffness, k_entry) = relative(&c.stiffness_n_m, &k_ref);
                        let (damping, c_entry) = relative(&c.damping_n_s_m, &c_ref);
                        let w = &mut worst[si];
                        let place = format!("L/D {l_over_d} {} eps {eps} {motion}", case.name);
                        w.force = w.force.max(force);
                        if stiffness > w.stiffness.0 {
                            w.stiffness = (stiffness, place.clone());
                        }
                        if damping > w.damping.0 {
                            w.damping = (damping, place);
                        }
                        w.entry = w.entry.max(k_entry).max(c_entry);
                        let p = &mut per_case[si][ci];
                        *p = (p.0.max(stiffness), p.1.max(damping));
                        row += &format!(
                            " | {:.3} {:.3} {:.3}",
                            100.0 * force,
                            100.0 * stiffness,
                            100.0 * damping
                        );
                    }
                    println!("{row}");
                }
            }
        }
    }
    println!();
    for (ci, case) in cases().iter().enumerate() {
        println!(
            "reference {}: exact K, C against their differences, worst {:.2} %",
            case.name,
            100.0 * reference_spread[ci]
        );
    }
    for (si, accuracy) in settings.iter().enumerate() {
        let w = &worst[si];
        println!(
            "accuracy {accuracy}: worst F {:.2} %, K {:.2} % ({}), C {:.2} % ({}), one entry \
             against its matrix's norm {:.2} %",
            100.0 * w.force,
            100.0 * w.stiffness.0,
            w.stiffness.1,
            100.0 * w.damping.0,
            w.damping.1,
            100.0 * w.entry
        );
        for (ci, case) in cases().iter().enumerate() {
            let (k, c) = per_case[si][ci];
            println!(
                "    {:11}: K {:.2} %, C {:.2} %",
                case.name,
                100.0 * k,
                100.0 * c
            );
        }
    }
}
