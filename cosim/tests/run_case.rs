//! `cosim run --case` end to end through the real FMUs: the time series' columns and units,
//! the cycle summary recomputed from the time series it summarises, a reversed crank against
//! the mirror image of the forward run, and a bad value refused before anything runs.
//! Needs fmu-build/*.fmu packaged from the current source (`cargo xtask fmu`).

mod support;

use std::path::Path;
use std::process::{Command, Output};

use support::{fmu, root, scratch};

use serde_json::Value;

/// `cosim run --case CASE --out OUT` with the packaged FMUs and `sets` as --set overrides.
fn cosim_run(case: &Path, out: &Path, sets: &[&str]) -> Output {
    let (bearing, crank) = (fmu("JournalBearing"), fmu("SliderCrank"));
    let mut command = Command::new(env!("CARGO_BIN_EXE_cosim"));
    command
        .arg("run")
        .arg("--case")
        .arg(case)
        .arg("--out")
        .arg(out);
    command
        .arg("--bearing-fmu")
        .arg(bearing)
        .arg("--crank-fmu")
        .arg(crank);
    for set in sets {
        command.arg("--set").arg(set);
    }
    command.output().unwrap()
}

/// The CSV's header, units line and columns.
struct Series {
    names: Vec<String>,
    units: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Series {
    fn read(path: &Path) -> Self {
        let text = std::fs::read_to_string(path).unwrap();
        let mut lines = text.lines();
        let names = lines.next().unwrap().split(',').map(String::from).collect();
        let units_line = lines.next().unwrap();
        let units = units_line
            .strip_prefix("# ")
            .expect("a units line under the header")
            .split(',')
            .map(String::from)
            .collect();
        let rows = lines
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        Series { names, units, rows }
    }

    fn column(&self, name: &str) -> Vec<f64> {
        let i = self
            .names
            .iter()
            .position(|n| n == name)
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.names));
        self.rows.iter().map(|r| r[i]).collect()
    }

    fn unit(&self, name: &str) -> &str {
        let i = self.names.iter().position(|n| n == name).unwrap();
        &self.units[i]
    }
}

fn summary(out: &Path) -> Value {
    let path = out.with_extension("summary.json");
    serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap()
}

#[test]
fn a_case_file_runs_and_its_summary_is_that_of_its_time_series() {
    let dir = scratch("run_case_summary");
    let out = dir.join("run.csv");
    let case = root().join("examples/cases/paper_dynamic_ld0.5.toml");
    let run = cosim_run(
        &case,
        &out,
        &["run.revolutions=2", "run.outputs=[\"K\", \"C\"]"],
    );
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let series = Series::read(&out);
    for (name, unit) in [
        ("time", "s"),
        ("q", "rad"),
        ("e_x", "m"),
        ("F_y", "N"),
        ("h_min", "m"),
        ("eps", "1"),
        ("attitude", "deg"),
        ("p_max", "Pa"),
        ("friction_torque", "N.m"),
        ("power_loss", "W"),
        ("side_flow", "m3/s"),
        ("supply_flow", "m3/s"),
        ("K_xy", "N/m"),
        ("C_yy", "N.s/m"),
    ] {
        assert_eq!(series.unit(name), unit, "{name}");
    }
    // 360 samples per revolution and the start.
    assert_eq!(series.rows.len(), 2 * 360 + 1);
    // h_min = c (1 − ε) for a rigid aligned journal (the film thickness c (1 + ε cos θ)).
    let c = 20e-6;
    for (h, eps) in series.column("h_min").iter().zip(series.column("eps")) {
        assert!(
            (h - c * (1.0 - eps)).abs() < 1e-12 * c.max(1.0),
            "h_min {h} at eps {eps}"
        );
    }

    let summary = summary(&out);
    let revolutions = summary["revolutions"].as_array().unwrap();
    assert_eq!(revolutions.len(), 2);
    // Recomputed here from the CSV: revolution k spans the samples 360 (k − 1) ..= 360 k.
    let t = series.column("time");
    let q = series.column("q");
    let h_min = series.column("h_min");
    let p_max = series.column("p_max");
    let p_max_angle = series.column("p_max_angle");
    let power = series.column("power_loss");
    let side = series.column("side_flow");
    let supply = series.column("supply_flow");
    let eps = series.column("eps");
    let close = |a: f64, b: f64, what: &str| {
        assert!(
            (a - b).abs() <= 1e-9 * a.abs().max(b.abs()),
            "{what}: {a} vs {b}"
        );
    };
    for (k, revolution) in revolutions.iter().enumerate() {
        let range = 360 * k..=360 * (k + 1);
        let get = |key: &str| {
            revolution[key]
                .as_f64()
                .unwrap_or_else(|| panic!("{key} in {revolution}"))
        };
        assert_eq!(revolution["revolution"].as_u64(), Some(k as u64 + 1));
        let thinnest = range
            .clone()
            .min_by(|&a, &b| h_min[a].total_cmp(&h_min[b]))
            .unwrap();
        close(get("min_h_min"), h_min[thinnest], "min_h_min");
        let angle = q[thinnest].rem_euclid(std::f64::consts::TAU).to_degrees();
        close(get("min_h_min_crank_angle"), angle, "min_h_min_crank_angle");
        let peak = range
            .clone()
            .max_by(|&a, &b| p_max[a].total_cmp(&p_max[b]))
            .unwrap();
        close(get("max_p_max"), p_max[peak], "max_p_max");
        close(
            get("max_p_max_angle"),
            p_max_angle[peak].to_degrees(),
            "max_p_max_angle",
        );
        let mean = |y: &[f64]| {
            let integral: f64 = range
                .clone()
                .skip(1)
                .map(|i| 0.5 * (y[i] + y[i - 1]) * (t[i] - t[i - 1]))
                .sum();
            integral / (t[*range.end()] - t[*range.start()])
        };
        close(get("mean_power_loss"), mean(&power), "mean_power_loss");
        let peak_power = range.clone().map(|i| power[i]).fold(f64::MIN, f64::max);
        close(get("peak_power_loss"), peak_power, "peak_power_loss");
        close(get("mean_side_flow"), mean(&side), "mean_side_flow");
        // No supply in the paper's bearing: nothing is fed.
        assert_eq!(get("mean_supply_flow"), mean(&supply));
        let max_eps = range.clone().map(|i| eps[i]).fold(f64::MIN, f64::max);
        close(get("max_eps"), max_eps, "max_eps");
        assert!(get("mean_power_loss") > 0.0);
    }
}

#[test]
fn a_reversed_crank_runs_the_mirror_image_of_the_forward_one() {
    // With gravity along the slider's axis X, turning the crank the other way mirrors the
    // whole system in X: e_y, v_y and F_y change sign, e_x, F_x, h_min and the losses do not.
    let dir = scratch("run_case_mirror");
    let case = root().join("examples/cases/paper_dynamic_ld0.5.toml");
    let forward_out = dir.join("forward.csv");
    let reversed_out = dir.join("reversed.csv");
    let sets = ["run.revolutions=1", "run.samples_per_revolution=72"];
    let forward = cosim_run(&case, &forward_out, &sets);
    assert!(
        forward.status.success(),
        "{}",
        String::from_utf8_lossy(&forward.stderr)
    );
    let reversed = cosim_run(
        &case,
        &reversed_out,
        &[sets[0], sets[1], "mechanism.crank_speed_0=-250"],
    );
    assert!(
        reversed.status.success(),
        "{}",
        String::from_utf8_lossy(&reversed.stderr)
    );
    let (a, b) = (Series::read(&forward_out), Series::read(&reversed_out));
    assert_eq!(a.rows.len(), 73);
    assert_eq!(b.rows.len(), a.rows.len());
    for (name, sign) in [
        ("q", -1.0),
        ("e_x", 1.0),
        ("e_y", -1.0),
        ("F_x", 1.0),
        ("F_y", -1.0),
        ("h_min", 1.0),
        ("power_loss", 1.0),
    ] {
        let (x, y) = (a.column(name), b.column(name));
        let scale = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (i, (x, y)) in x.iter().zip(&y).enumerate() {
            assert!(
                (x - sign * y).abs() <= 1e-3 * scale,
                "{name} at sample {i}: forward {x}, reversed {y}"
            );
        }
    }
}

#[test]
fn a_bad_value_is_refused_before_anything_runs_and_leaves_no_files() {
    let dir = scratch("run_case_refused");
    let out = dir.join("run.csv");
    let case = root().join("examples/cases/paper_dynamic_ld0.5.toml");
    let run = cosim_run(&case, &out, &["bearing.c=-2e-5"]);
    assert!(!run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("bearing.c = -0.00002"), "{stderr}");
    assert!(stderr.contains("> 0"), "{stderr}");
    assert!(!out.exists());
    assert!(!out.with_extension("summary.json").exists());
}

#[test]
fn new_case_writes_the_papers_case_and_refuses_to_overwrite() {
    let dir = scratch("new_case");
    let file = dir.join("case.toml");
    let new_case = |extra: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_cosim"))
            .arg("new-case")
            .arg(&file)
            .args(extra)
            .output()
            .unwrap()
    };
    assert!(new_case(&[]).status.success());
    let written = std::fs::read_to_string(&file).unwrap();
    assert_eq!(
        written,
        std::fs::read_to_string(root().join("examples/cases/paper_dynamic_ld0.5.toml")).unwrap()
    );
    let again = new_case(&[]);
    assert!(!again.status.success());
    assert!(String::from_utf8_lossy(&again.stderr).contains("--force"));
    assert!(new_case(&["--force", "--model", "finite", "--ld", "0.2"])
        .status
        .success());
    assert_eq!(
        std::fs::read_to_string(&file).unwrap(),
        std::fs::read_to_string(root().join("examples/cases/paper_finite_ld0.2.toml")).unwrap()
    );
}

#[test]
fn plots_writes_the_figures_and_the_pressure_map_is_the_films_field() {
    let dir = scratch("run_case_plots");
    let out = dir.join("run.csv");
    let case = root().join("examples/cases/paper_finite_ld0.5.toml");
    let mut command = Command::new(env!("CARGO_BIN_EXE_cosim"));
    command
        .arg("run")
        .arg("--case")
        .arg(&case)
        .arg("--out")
        .arg(&out)
        .arg("--plots")
        .arg("--bearing-fmu")
        .arg(fmu("JournalBearing"))
        .arg("--crank-fmu")
        .arg(fmu("SliderCrank"))
        .args(["--set", "run.revolutions=1"]);
    let run = command.output().unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    for name in [
        "h_min",
        "p_max",
        "power_loss",
        "pressure_at_max_p_max",
        "pressure_at_min_h_min",
    ] {
        let path = dir.join(format!("run_{name}.png"));
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(
            bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
            "{name} is not a PNG"
        );
    }

    // The map is drawn from the finite-volume field at the sample of the largest p_max; for a
    // Finite case on the same mesh its peak is the FMU's own p_max there, reached by another
    // path (the library's solver in this process, not the FMU's).
    let overrides = vec![
        "run.revolutions=1".to_string(),
        format!(
            "run.bearing_fmu={:?}",
            fmu("JournalBearing").display().to_string()
        ),
        format!(
            "run.crank_fmu={:?}",
            fmu("SliderCrank").display().to_string()
        ),
    ];
    let case = lubejoint_cosim::case_file::load(&case, &overrides)
        .unwrap()
        .1;
    let result = lubejoint_cosim::study::run_case(&case, &mut |_| {}).unwrap();
    let peak = result
        .samples
        .iter()
        .max_by(|a, b| a.film.p_max_pa.total_cmp(&b.film.p_max_pa))
        .unwrap();
    let field = lubejoint_cosim::study::pressure_map::pressure_field_at(&case, peak).unwrap();
    let field_peak = field.pressure_pa.iter().fold(0.0f64, |m, p| m.max(*p));
    println!("p_max {} field peak {field_peak}", peak.film.p_max_pa);
    // The sample is interpolated between communication points (p_max linearly, the state
    // too), so the two agree to the interpolation error, not to rounding.
    assert!(
        (field_peak / peak.film.p_max_pa - 1.0).abs() < 0.02,
        "field peak {field_peak} vs p_max {}",
        peak.film.p_max_pa
    );
}
