//! `cosim operating-point` through the real JournalBearing FMU: the static equilibrium under a
//! steady load against Ocvirk's closed form (short bearing), Raimondi & Boyd's table (finite
//! bearing fed on the max-film line) and Lund & Thomsen's (two axial grooves, with the
//! dimensionless K and C), and the loads it must refuse.
//! Needs fmu-build/*.fmu packaged from the current source (`cargo xtask fmu`).

mod support;

use std::f64::consts::{PI, TAU};
use std::process::Command;

use lubejoint_cosim::case_file::{self, paper_case_text, FilmModelName};
use lubejoint_cosim::master::{operating_points, OperatingPoint, OperatingPointError};
use lubejoint_cosim::study::{self, Case};
use nalgebra::{Matrix2, Vector2};

use support::{fmu, root, scratch};

/// The paper's case at `ld` with `sets` applied and the packaged bearing FMU.
fn case(model: FilmModelName, ld: f64, sets: &[&str]) -> Case {
    let mut overrides: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    overrides.push(format!(
        "run.bearing_fmu={:?}",
        fmu("JournalBearing").display().to_string()
    ));
    case_file::parse(&paper_case_text(model, ld), &overrides)
        .unwrap()
        .1
}

fn solve(case: &Case, load_n: Vector2<f64>, speeds: &[f64]) -> Vec<OperatingPoint> {
    operating_points(&study::operating_point_setup(case), load_n, speeds).unwrap()
}

/// S = (R/c)² μ N L D / W with N in rev/s: the load W at which a table's S holds.
fn load_for_sommerfeld(case: &Case, speed_rad_s: f64, sommerfeld: f64) -> f64 {
    let g = case.geometry;
    (g.radius_m() / g.clearance_m).powi(2)
        * g.viscosity_pa_s
        * (speed_rad_s.abs() / TAU)
        * g.length_m
        * g.diameter_m
        / sommerfeld
}

#[test]
fn the_short_bearing_settles_where_ocvirks_load_formula_puts_it() {
    // Ocvirk's steady short bearing (half film): W = μωRL³ε√(16ε² + π²(1−ε²)) / (4c²(1−ε²)²),
    // the line of centres at tan φ = π√(1−ε²)/(4ε) from the load, turned with the rotation.
    // The Dynamic model at v = 0 is that film.
    let case = case(FilmModelName::Dynamic, 0.5, &[]);
    let g = case.geometry;
    let direction = 0.7f64;
    for eps in [0.1, 0.5, 0.9, 0.99] {
        for speed in [250.0, -400.0] {
            let s2 = 1.0 - eps * eps;
            let w = g.viscosity_pa_s
                * f64::abs(speed)
                * g.radius_m()
                * g.length_m.powi(3)
                * eps
                * (16.0 * eps * eps + PI * PI * s2).sqrt()
                / (4.0 * g.clearance_m.powi(2) * s2 * s2);
            let load = Vector2::new(direction.cos(), direction.sin()) * w;
            let point = solve(&case, load, &[speed])[0];
            let phi = (PI * s2.sqrt() / (4.0 * eps)).atan();
            println!(
                "eps {eps} speed {speed}: eps {:.9}, attitude {:.6}° ({:.6}°), {} iterations",
                point.eps,
                point.attitude_rad.to_degrees(),
                f64::signum(speed) * phi.to_degrees(),
                point.iterations
            );
            assert!((point.eps - eps).abs() < 1e-7, "eps {eps}: {}", point.eps);
            assert!(
                (point.attitude_rad - f64::signum(speed) * phi).abs() < 1e-6,
                "eps {eps} speed {speed}: attitude {}",
                point.attitude_rad
            );
            // The film balances the load, and h_min = c (1 − ε) of an aligned journal.
            assert!((point.force_n + load).norm() <= 1e-8 * w);
            assert!((point.h_min_m - g.clearance_m * (1.0 - point.eps)).abs() < 1e-15);
        }
    }
}

#[test]
fn a_bearing_fed_on_the_max_film_line_settles_as_in_raimondi_and_boyd() {
    // Raimondi & Boyd, ASLE Trans. 1 (1958), the full bearing at L/D = 1 (the rows the
    // library's own finite-supply test checks at given ε; as reprinted in Shigley's
    // Mechanical Engineering Design): (S, ε, φ [deg], Q/(R c N L), Q_s/Q). Their boundary
    // conditions are supply = max_film_line at zero gauge pressure with the Reynolds
    // condition, on the 180 × 60 mesh that test uses.
    let case = case(
        FilmModelName::Finite,
        1.0,
        &[
            "bearing.supply=max_film_line",
            "bearing.supply_pressure=0.0",
            "bearing.cavitation=reynolds",
            "bearing.mesh=uniform",
            "bearing.n_theta=180",
            "bearing.n_z=60",
        ],
    );
    let g = case.geometry;
    let speed = 250.0;
    for (s_table, eps_table, phi_table, q_table, qs_ratio_table) in [
        (0.264, 0.4, 63.10, 3.99, 0.497),
        (0.121, 0.6, 50.58, 4.33, 0.680),
        (0.0446, 0.8, 36.24, 4.62, 0.842),
    ] {
        let w = load_for_sommerfeld(&case, speed, s_table);
        let point = solve(&case, Vector2::new(0.0, -w), &[speed])[0];
        let phi = point.attitude_rad.to_degrees();
        let n_rev_s = speed / TAU;
        let qs = point.film.side_flow_m3_s / (g.radius_m() * g.clearance_m * n_rev_s * g.length_m);
        let qs_table = q_table * qs_ratio_table;
        println!(
            "S {s_table}: eps {:.4} ({eps_table}), phi {phi:.2} ({phi_table}), Qs/(RcNL) {qs:.3} \
             ({qs_table:.3}), S back {:.4}",
            point.eps, point.sommerfeld
        );
        assert!((point.sommerfeld / s_table - 1.0).abs() < 1e-6);
        // The library reproduces S within 2 % at the table's ε; S falls by 4-5 % per 0.01 of ε
        // here, so ε is within 0.005, φ (its slope about 65°/unit ε) within 0.7° + 0.35°, and
        // Q_s (slope about 5/unit ε) within 1 % + 1 %.
        assert!(
            (point.eps - eps_table).abs() < 0.005,
            "S {s_table}: eps {}",
            point.eps
        );
        assert!((phi - phi_table).abs() < 1.05, "S {s_table}: phi {phi}");
        assert!((qs / qs_table - 1.0).abs() < 0.02, "S {s_table}: Qs {qs}");
        // In a steady state the oil fed in leaves through the ends.
        assert!(
            (point.film.supply_flow_m3_s / point.film.side_flow_m3_s - 1.0).abs() < 1e-6,
            "supply {} side {}",
            point.film.supply_flow_m3_s,
            point.film.side_flow_m3_s
        );
    }
}

#[test]
fn a_two_axial_groove_bearing_has_lund_and_thomsens_coefficients() {
    // Lund & Thomsen (ASME 1978), the two-axial-groove bearing at L/D = 0.5 (the rows the
    // library's finite-supply test checks at given ε): two 20° grooves at the horizontal split,
    // load vertical between them, Swift–Stieber condition. Rows: (S, ε, φ [deg], K̄xx, K̄xy,
    // K̄yx, K̄yy, B̄xx, B̄xy, B̄yy) with K̄ = K c/W, B̄ = C c ω/W in their frame x along the load,
    // y horizontal, rotating from x to y: (x, y) = (−Y, X) for a load along −Y and ω > 0.
    let case = case(
        FilmModelName::Finite,
        0.5,
        &[
            "bearing.mesh=adaptive",
            "bearing.accuracy=1e-3",
            "bearing.supply=axial_grooves",
            "bearing.supply_pressure=0.0",
            "bearing.groove_count=2",
            "bearing.groove_angle=0.0",
            "bearing.groove_width=0.3490658503988659",
        ],
    );
    let speed = 250.0;
    let turn = Matrix2::new(0.0, -1.0, 1.0, 0.0);
    let rows: [[f64; 10]; 3] = [
        [
            1.656, 0.244, 65.85, 1.69, 5.06, -2.20, 1.95, 9.93, 2.15, 4.80,
        ],
        [
            0.580, 0.477, 51.01, 2.67, 3.70, -0.78, 1.75, 6.96, 1.94, 2.40,
        ],
        [
            0.244, 0.655, 40.25, 4.21, 3.74, -0.13, 1.64, 6.87, 1.82, 1.54,
        ],
    ];
    for [s_table, eps_table, phi_table, coefficients @ ..] in rows {
        let w = load_for_sommerfeld(&case, speed, s_table);
        let point = solve(&case, Vector2::new(0.0, -w), &[speed])[0];
        let k = turn * point.stiffness_bar * turn.transpose();
        let b = turn * point.damping_bar * turn.transpose();
        let got = [
            k[(0, 0)],
            k[(0, 1)],
            k[(1, 0)],
            k[(1, 1)],
            b[(0, 0)],
            b[(0, 1)],
            b[(1, 1)],
        ];
        let phi = point.attitude_rad.to_degrees();
        println!(
            "S {s_table}: eps {:.4} ({eps_table}), phi {phi:.2} ({phi_table}), K, B {got:.2?} \
             (table {coefficients:.2?})",
            point.eps
        );
        // The library reproduces S within 1 % and φ within 0.25° at the table's ε, and the
        // table prints ε to three figures.
        assert!(
            (point.eps - eps_table).abs() < 0.004,
            "S {s_table}: eps {}",
            point.eps
        );
        assert!((phi - phi_table).abs() < 0.6, "S {s_table}: phi {phi}");
        // The library's tolerance at the table's ε (0.06 + 6 %), widened by what ε's 0.004
        // moves the coefficients (at most about 5/unit ε between the rows: 0.02).
        for (name, (value, expected)) in ["Kxx", "Kxy", "Kyx", "Kyy", "Bxx", "Bxy", "Byy"]
            .iter()
            .zip(got.iter().zip(coefficients))
        {
            assert!(
                (value - expected).abs() <= 0.08 + 0.06 * expected.abs(),
                "S {s_table}: {name} {value} vs {expected}"
            );
        }
    }
}

#[test]
fn a_load_the_film_cannot_carry_is_an_error_naming_it() {
    let case = case(FilmModelName::Dynamic, 0.5, &[]);
    let setup = study::operating_point_setup(&case);
    match operating_points(&setup, Vector2::new(0.0, -1e9), &[250.0]) {
        Err(OperatingPointError::Unreachable {
            load_n, carried_n, ..
        }) => {
            assert_eq!(load_n, 1e9);
            assert!(carried_n < load_n);
        }
        other => panic!("{other:?}"),
    }
    let refused = |load: Vector2<f64>, speed: f64| {
        operating_points(&setup, load, &[250.0, speed])
            .unwrap_err()
            .to_string()
    };
    assert!(refused(Vector2::zeros(), 250.0).contains("--load 0,0"));
    assert!(refused(Vector2::new(f64::NAN, 1.0), 250.0).contains("finite"));
    assert!(refused(Vector2::new(0.0, -100.0), 0.0).contains("--speed 0"));
    let mass_conserving =
        case_with(&["bearing.model=finite", "bearing.cavitation=mass_conserving"]);
    let message = operating_points(
        &study::operating_point_setup(&mass_conserving),
        Vector2::new(0.0, -100.0),
        &[250.0],
    )
    .unwrap_err()
    .to_string();
    assert!(message.contains("mass_conserving"), "{message}");
}

fn case_with(sets: &[&str]) -> Case {
    case(FilmModelName::Dynamic, 0.5, sets)
}

#[test]
fn the_command_prints_the_table_and_writes_one_row_per_speed() {
    let dir = scratch("operating_point_cli");
    let out = dir.join("op.csv");
    let run = |load: &str, extra: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_cosim"))
            .arg("operating-point")
            .arg("--case")
            .arg(root().join("examples/cases/paper_dynamic_ld0.5.toml"))
            .arg("--bearing-fmu")
            .arg(fmu("JournalBearing"))
            .arg(format!("--load={load}"))
            .args(extra)
            .output()
            .unwrap()
    };
    let output = run(
        "30,-200",
        &["--speed", "100,-250", "--out", out.to_str().unwrap()],
    );
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let table = String::from_utf8_lossy(&output.stdout);
    assert_eq!(table.lines().count(), 3, "{table}");
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    let names: Vec<&str> = lines.next().unwrap().split(',').collect();
    let units: Vec<&str> = lines
        .next()
        .unwrap()
        .trim_start_matches("# ")
        .split(',')
        .collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 2);
    let column = |name: &str| {
        let i = names
            .iter()
            .position(|n| *n == name)
            .unwrap_or_else(|| panic!("no column {name} in {names:?}"));
        (units[i], rows.iter().map(|r| r[i]).collect::<Vec<f64>>())
    };
    let expected = [
        ("speed", "rad/s"),
        ("e_x", "m"),
        ("e_y", "m"),
        ("eps", "1"),
        ("attitude", "deg"),
        ("h_min", "m"),
        ("p_max", "Pa"),
        ("friction_torque", "N.m"),
        ("power_loss", "W"),
        ("side_flow", "m3/s"),
        ("supply_flow", "m3/s"),
        ("K_xx", "N/m"),
        ("K_yy", "N/m"),
        ("C_xy", "N.s/m"),
        ("S", "1"),
        ("K_xy_bar", "1"),
        ("C_yx_bar", "1"),
    ];
    for (name, unit) in expected {
        assert_eq!(column(name).0, unit, "{name}");
    }
    assert_eq!(column("speed").1, vec![100.0, -250.0]);
    // The dimensionless coefficients are K c/W and C c |ω|/W of the dimensional ones, and S
    // is (R/c)² μ N L D / W of the case's bearing (paper, L/D 0.5).
    let (c, w) = (20e-6, f64::hypot(30.0, -200.0));
    for i in 0..2 {
        let speed = column("speed").1[i];
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs());
        assert!(close(column("K_xy_bar").1[i], column("K_xy").1[i] * c / w));
        assert!(close(
            column("C_yx_bar").1[i],
            column("C_yx").1[i] * c * speed.abs() / w
        ));
        let s = 500.0f64.powi(2) * 0.0117 * speed.abs() / TAU * 0.010 * 0.020 / w;
        assert!(close(column("S").1[i], s));
    }

    // Too heavy a load: an error naming the limit, and no file.
    let heavy = dir.join("heavy.csv");
    let output = run(
        "0,-1e9",
        &["--speed", "250", "--out", heavy.to_str().unwrap()],
    );
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("eps = 0.999"), "{stderr}");
    assert!(!heavy.exists());
    let output = run("200", &["--speed", "250"]);
    assert!(!output.status.success());
    assert!(String::from_utf8_lossy(&output.stderr).contains("FX,FY"));
}
