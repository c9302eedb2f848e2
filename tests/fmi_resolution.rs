//! JournalBearing warns, through the packaged FMU's C ABI, when θ cells not graded toward
//! h_min are too wide for the pressure peak: fmi2GetReal then answers fmi2Warning, with a
//! message naming the cell count and the count needed, the first time and again each time the
//! count needed has grown by half since (a film that keeps thinning outgrows the first advice).
//!
//! The expected threshold is the gap's own closed form: h = c (1 − ε cos ψ) ≈ c (1 − ε +
//! ε ψ²/2) doubles within ψ = √(2 (1 − ε)/ε) of h_min, and a cell wider than half that misses
//! the peak, so n uniform cells around (2π/n each) warn above ε* = 1 / (1 + 8π²/n²).

mod common;

use common::raw::status_name;
use common::session::Session;
use common::*;
use fmi::fmi2::binding::*;

const C_M: f64 = 20e-6;
const MESH_ADAPTIVE: i32 = 1;
const MESH_PAPER: i32 = 3;

/// A `reynolds` Finite bearing on `mesh` with `n_theta` cells around (the FMU's default
/// bearing otherwise), in steady rotation at ω = 250 rad/s.
fn bearing(mesh: i32, n_theta: i32) -> Session {
    let s = Session::new(FMU);
    s.initialize(|s| {
        for (name, value) in [
            ("model", 4),
            ("mesh", mesh),
            ("n_theta", n_theta),
            ("n_z", 8),
        ] {
            s.set_integer(name, value);
        }
    });
    s.set_real("omega", 250.0);
    s
}

/// ε* of `n` uniform cells (module comment).
fn threshold(n: f64) -> f64 {
    let pi = std::f64::consts::PI;
    1.0 / (1.0 + 8.0 * pi * pi / (n * n))
}

fn read_at(s: &Session, eps: f64) -> fmi2Status {
    s.set_real("e_x", eps * C_M);
    s.try_reals(&["F_x", "F_y"]).0
}

/// The count a warning asks for.
fn needed_in(warning: &str) -> f64 {
    warning
        .split("n_theta >= ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .and_then(|count| count.parse().ok())
        .expect("the message names a count")
}

/// The fewest uniform cells that resolve the peak at `eps` (the threshold's inverse).
fn needed_at(eps: f64) -> f64 {
    (1..).map(f64::from).find(|&n| threshold(n) >= eps).unwrap()
}

#[test]
fn too_wide_uniform_cells_warn_and_warn_again_when_the_need_grows_by_half() {
    let n = 30;
    let eps_star = threshold(n as f64);
    let s = bearing(MESH_PAPER, n);
    assert_eq!(status_name(read_at(&s, eps_star - 0.01)), "fmi2OK");
    assert_eq!(status_name(read_at(&s, eps_star + 0.01)), "fmi2Warning");
    let warnings = s.messages(fmi2Status_fmi2Warning);
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(
        warnings[0].contains("the 30 uniform θ cells") && warnings[0].contains("n_theta >="),
        "{}",
        warnings[0]
    );
    // The count it asks for is what moves the threshold past this ε.
    let first = needed_in(&warnings[0]);
    assert_eq!(first, needed_at(eps_star + 0.01));
    // A thinner film that needs less than 1.5 times that reads fmi2OK (the forces are still
    // computed): 44 cells at ε 0.96 against 33.
    assert!(needed_at(0.96) < 1.5 * first);
    assert_eq!(status_name(read_at(&s, 0.96)), "fmi2OK");
    assert!(s.real("F_x").is_finite());
    // At ε 0.99 it needs 89: warned again, with that count; then not again until 134.
    assert!(needed_at(0.99) >= 1.5 * first);
    assert_eq!(status_name(read_at(&s, 0.99)), "fmi2Warning");
    let warnings = s.messages(fmi2Status_fmi2Warning);
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert_eq!(needed_in(&warnings[1]), needed_at(0.99));
    assert!(needed_at(0.992) < 1.5 * needed_at(0.99));
    assert_eq!(status_name(read_at(&s, 0.992)), "fmi2OK");
    assert_eq!(s.messages(fmi2Status_fmi2Warning).len(), 2);
}

/// What the instance has logged is not undone by fmi2SetFMUstate: a master that redoes a
/// rejected trial step from a saved state must not get the warning twice. A state restored by
/// deserialization (or fmi2Reset) is a fresh record and warns again.
#[test]
fn a_restored_state_does_not_repeat_the_warning() {
    let s = bearing(MESH_PAPER, 30);
    let eps = threshold(30.0) + 0.01;
    assert_eq!(status_name(read_at(&s, 0.5)), "fmi2OK");
    let saved = s.get_state();
    let bytes = s.serialize();
    assert_eq!(status_name(read_at(&s, eps)), "fmi2Warning");
    s.set_state(saved);
    assert_eq!(status_name(read_at(&s, eps)), "fmi2OK");
    assert_eq!(s.messages(fmi2Status_fmi2Warning).len(), 1);
    s.free_state(saved);
    let (status, _) = s.restore(&bytes);
    assert_eq!(status_name(status), "fmi2OK");
    assert_eq!(status_name(read_at(&s, eps)), "fmi2Warning");
    assert_eq!(s.messages(fmi2Status_fmi2Warning).len(), 2);
}

#[test]
fn a_graded_mesh_does_not_warn() {
    let s = bearing(MESH_ADAPTIVE, 30);
    for eps in [0.5, 0.95, 0.99] {
        assert_eq!(status_name(read_at(&s, eps)), "fmi2OK", "eps {eps}");
    }
    assert!(s.messages(fmi2Status_fmi2Warning).is_empty());
}
