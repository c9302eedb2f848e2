//! Writes the committed reference outputs of both FMUs, `tests/reference/<Model>/`:
//! `<Model>_in.csv` (every input), `<Model>_ref.csv` (at most 10 outputs) and `<Model>_ref.opt`,
//! in the FMI Cross-Check formats. `cargo xtask cross-check` packs them beside the FMUs, and
//! `tests/reference_outputs.rs` checks the FMUs against them.
//!
//!     cargo run --release --example reference_outputs
//!
//! They come from the physics and mechanism code directly, without the FMI layer (the READMEs
//! beside them describe the scenarios for importers):
//! * JournalBearing (default parameters: the paper's bearing at L/D = 0.5, dynamic model):
//!   a journal spiralling out from ε = 0.05 to 0.9 while it whirls at 0.3·omega, its outputs
//!   at every input row;
//! * SliderCrank (default parameters: free crank at 250 rad/s): the journal held by a constant
//!   linear spring-damper (the linearised-force inputs: K = 2e7 N/m, C = 400 N·s/m on the
//!   diagonal, F0 = 0), integrated in one run with tolerances 1e4 times tighter than the FMU's
//!   default, so the FMU's answer is compared with a converged one.

use lubejoint::mechanism::{LinearizedForce, MechanismIntegrator, Parameters, Tolerances};
use lubejoint::physics::{BearingGeometry, Film, FilmModel, FilmSpec, Kinematics, Quadrature};
use nalgebra::{Matrix2, Vector2};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A table in the cross-check CSV form: quoted names, then one row per time.
fn csv(names: &[&str], rows: &[Vec<f64>]) -> String {
    let mut text = String::new();
    let header: Vec<String> = std::iter::once("time")
        .chain(names.iter().copied())
        .map(|n| format!("\"{n}\""))
        .collect();
    writeln!(text, "{}", header.join(",")).unwrap();
    for row in rows {
        // `{:e}` is Rust's shortest round-trip form, a C floating literal.
        let cells: Vec<String> = row.iter().map(|x| format!("{x:e}")).collect();
        writeln!(text, "{}", cells.join(",")).unwrap();
    }
    text
}

fn options(step_s: f64, stop_s: f64, rel_tol: f64) -> String {
    format!("StartTime,0\nStopTime,{stop_s}\nStepSize,{step_s}\nRelTol,{rel_tol}\n")
}

fn write(dir: &Path, name: &str, text: &str) {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    eprintln!("wrote {} ({} bytes)", path.display(), text.len());
}

fn times(step_s: f64, stop_s: f64) -> Vec<f64> {
    let n = (stop_s / step_s).round() as usize;
    (0..=n).map(|k| k as f64 * step_s).collect()
}

fn journal_bearing(dir: &Path) {
    const STEP_S: f64 = 5e-5;
    const STOP_S: f64 = 0.05;
    const OMEGA_RAD_S: f64 = 250.0;
    let geometry = BearingGeometry::paper(0.5);
    let c = geometry.clearance_m;
    let mut film = Film::new(
        geometry,
        &FilmSpec::Dynamic {
            quadrature: Quadrature::Exact,
        },
    )
    .expect("the paper's bearing");
    let (mut inputs, mut outputs) = (Vec::new(), Vec::new());
    for t in times(STEP_S, STOP_S) {
        // ε = 0.05 → 0.9 along a half cosine; the attitude turns at 0.3·omega.
        let s = std::f64::consts::PI * t / STOP_S;
        let eps = 0.05 + 0.85 * 0.5 * (1.0 - s.cos());
        let eps_dot = 0.85 * 0.5 * s.sin() * std::f64::consts::PI / STOP_S;
        let phi_dot = 0.3 * OMEGA_RAD_S;
        let phi = phi_dot * t;
        let (sin, cos) = phi.sin_cos();
        let e = [c * eps * cos, c * eps * sin];
        let v = [
            c * (eps_dot * cos - eps * phi_dot * sin),
            c * (eps_dot * sin + eps * phi_dot * cos),
        ];
        let o = film
            .evaluate(&Kinematics::new(e, v, OMEGA_RAD_S))
            .expect("a film below ε = 0.9");
        inputs.push(vec![t, e[0], e[1], v[0], v[1], OMEGA_RAD_S]);
        outputs.push(vec![
            t,
            o.force_n.x,
            o.force_n.y,
            o.eps,
            o.h_min_m,
            o.p_max_pa,
            o.friction_torque_n_m,
            o.power_loss_w,
        ]);
    }
    let names = [
        "F_x",
        "F_y",
        "eps",
        "h_min",
        "p_max",
        "friction_torque",
        "power_loss",
    ];
    write(
        dir,
        "JournalBearing_in.csv",
        &csv(&["e_x", "e_y", "v_x", "v_y", "omega"], &inputs),
    );
    write(dir, "JournalBearing_ref.csv", &csv(&names, &outputs));
    write(
        dir,
        "JournalBearing_ref.opt",
        &options(STEP_S, STOP_S, 1e-6),
    );
}

/// The SliderCrank inputs in the variable table's order, with their constant values.
fn crank_inputs() -> Vec<(&'static str, f64)> {
    vec![
        ("F_x", 0.0),
        ("F_y", 0.0),
        ("K_xx", 2e7),
        ("K_xy", 0.0),
        ("K_yx", 0.0),
        ("K_yy", 2e7),
        ("C_xx", 400.0),
        ("C_xy", 0.0),
        ("C_yx", 0.0),
        ("C_yy", 400.0),
        ("e_x_ref", 0.0),
        ("e_y_ref", 0.0),
        ("v_x_ref", 0.0),
        ("v_y_ref", 0.0),
        ("dF_x_domega", 0.0),
        ("dF_y_domega", 0.0),
        ("omega_ref", 0.0),
    ]
}

fn slider_crank(dir: &Path) {
    const STEP_S: f64 = 1e-4;
    const STOP_S: f64 = 0.05;
    let value = |name: &str| {
        crank_inputs()
            .into_iter()
            .find(|(n, _)| *n == name)
            .expect("an input")
            .1
    };
    let mut joint = LinearizedForce {
        f0_n: Vector2::new(value("F_x"), value("F_y")),
        stiffness_n_m: Matrix2::new(value("K_xx"), value("K_xy"), value("K_yx"), value("K_yy")),
        damping_n_s_m: Matrix2::new(value("C_xx"), value("C_xy"), value("C_yx"), value("C_yy")),
        force_per_omega_n_s: Vector2::new(value("dF_x_domega"), value("dF_y_domega")),
        e_ref_m: Vector2::new(value("e_x_ref"), value("e_y_ref")),
        v_ref_m_s: Vector2::new(value("v_x_ref"), value("v_y_ref")),
        omega_ref_rad_s: value("omega_ref"),
    };
    let defaults = Tolerances::default();
    let tight = Tolerances {
        rtol: 1e-4 * defaults.rtol,
        atol_e_m: 1e-4 * defaults.atol_e_m,
        atol_v_m_s: 1e-4 * defaults.atol_v_m_s,
        ..defaults
    };
    let mut integrator =
        MechanismIntegrator::new(Parameters::default(), tight).expect("the paper's mechanism");
    let mut outputs = Vec::new();
    for t in times(STEP_S, STOP_S) {
        if t > 0.0 {
            integrator.advance_to(&mut joint, t).expect("a smooth run");
        }
        let m = integrator.motion().expect("a valid state");
        outputs.push(vec![
            t,
            m.q_rad,
            m.q_dot_rad_s,
            m.slider_x_m,
            m.slider_x_dot_m_s,
            m.e_m.x,
            m.e_m.y,
            m.v_m_s.x,
            m.v_m_s.y,
            integrator.mechanical_energy_j().expect("a valid state"),
            integrator.film_work_j(),
        ]);
    }
    let inputs = crank_inputs();
    let names: Vec<&str> = inputs.iter().map(|(n, _)| *n).collect();
    let row = |t: f64| {
        std::iter::once(t)
            .chain(inputs.iter().map(|(_, v)| *v))
            .collect::<Vec<_>>()
    };
    let outputs_names = [
        "q",
        "q_dot",
        "X",
        "X_dot",
        "e_x",
        "e_y",
        "v_x",
        "v_y",
        "mechanical_energy",
        "film_work",
    ];
    write(
        dir,
        "SliderCrank_in.csv",
        &csv(&names, &[row(0.0), row(STOP_S)]),
    );
    write(dir, "SliderCrank_ref.csv", &csv(&outputs_names, &outputs));
    write(dir, "SliderCrank_ref.opt", &options(STEP_S, STOP_S, 1e-6));
}

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/reference");
    for (model, generate) in [
        ("JournalBearing", journal_bearing as fn(&Path)),
        ("SliderCrank", slider_crank),
    ] {
        let dir = root.join(model);
        std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
        generate(&dir);
    }
}
