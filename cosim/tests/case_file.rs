//! The case file without running anything: the paper's case it describes, the round trip
//! through TOML, `--set` overrides, and one test per validation error (each names its key, the
//! value and what is accepted).

use lubejoint::mechanism::{CrankDrive, Parameters};
use lubejoint::physics::{BearingGeometry, FiniteMesh};
use lubejoint_cosim::case_file::{self, paper_case_text, CaseError, FilmModelName};
use lubejoint_cosim::master::Coupling;
use lubejoint_cosim::study::{Case, CaseCoupling, ModelChoice};

fn parse(text: &str, overrides: &[&str]) -> Result<Case, CaseError> {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    case_file::parse(text, &overrides).map(|(_, case)| case)
}

fn paper() -> String {
    paper_case_text(FilmModelName::Dynamic, 0.5)
}

/// The message of the error `overrides` on the paper's case give.
fn error(overrides: &[&str]) -> String {
    match parse(&paper(), overrides) {
        Ok(_) => panic!("{overrides:?} accepted"),
        Err(e) => e.to_string(),
    }
}

fn assert_mentions(message: &str, parts: &[&str]) {
    for part in parts {
        assert!(
            message.contains(part),
            "{message:?} does not mention {part:?}"
        );
    }
}

#[test]
fn the_new_case_template_is_the_papers_case() {
    // The paper's Tables 1 and 2: D = 20 mm, c = 20 µm, µ = 0.0117 Pa s, L = L/D · D, the
    // slider-crank of Table 1 (Parameters::default), a free crank from 250 rad/s.
    for ld in [0.2, 0.5, 1.0] {
        let case = parse(&paper_case_text(FilmModelName::Dynamic, ld), &[]).unwrap();
        let paper = BearingGeometry::paper(ld);
        assert_eq!(case.geometry.diameter_m, 0.020);
        assert_eq!(case.geometry.clearance_m, 20e-6);
        assert_eq!(case.geometry.viscosity_pa_s, 0.0117);
        assert!((case.geometry.length_m - paper.length_m).abs() < 1e-12);
        assert_eq!(case.mechanism, Parameters::default());
        assert_eq!(
            case.mechanism.drive,
            CrankDrive::Free {
                initial_speed_rad_s: 250.0
            }
        );
        assert_eq!(case.model, ModelChoice::Dynamic);
        assert_eq!(case.revolutions, 5.0);
        assert!(matches!(
            case.coupling,
            CaseCoupling::Fmi(Coupling::Linearized { .. })
        ));
    }
    let finite = parse(&paper_case_text(FilmModelName::Finite, 0.5), &[]).unwrap();
    assert_eq!(finite.model, ModelChoice::Finite);
    assert_eq!(finite.finite.mesh, FiniteMesh::Paper);
    assert_eq!((finite.finite.n_theta, finite.finite.n_z), (30, 30));
}

#[test]
fn a_case_file_survives_the_round_trip_through_toml() {
    let text = r#"
        [bearing]
        model = "finite"
        D = 0.03
        L = 0.012
        c = 25e-6
        mu = 0.02
        cavitation = "clip"
        mesh = "uniform"
        n_theta = 40
        n_z = 12
        supply = "axial_grooves"
        supply_pressure = 2e5
        groove_count = 2
        groove_angle = 1.5707963267948966
        groove_width = 0.3
        [mechanism]
        crank_length = 0.04
        rod_length = 0.15
        drive = "constant_speed"
        crank_speed_0 = -300.0
        gravity_direction = "minus_y"
        [run]
        end_time = 0.05
        coupling = "zoh"
        step = 2e-7
        samples_per_revolution = 90
        outputs = ["K", "C"]
    "#;
    let (file, case) = case_file::parse(text, &[]).unwrap();
    let written = case_file::to_toml(&file);
    let (again, case_again) = case_file::parse(&written, &[]).unwrap();
    assert_eq!(again, file, "{written}");
    assert_eq!(format!("{case_again:?}"), format!("{case:?}"));
    // And the values reached the case.
    assert_eq!(case.geometry.diameter_m, 0.03);
    assert_eq!(case.finite.n_theta, 40);
    assert_eq!(
        case.mechanism.drive,
        CrankDrive::ConstantSpeed {
            speed_rad_s: -300.0
        }
    );
    assert_eq!(case.end_time_s(), 0.05);
    // A clockwise crank ends on time: its end angle is −∞.
    assert_eq!(case.end_crank_angle_rad(), f64::NEG_INFINITY);
    assert!(case.output_stiffness && case.output_damping);
    assert!(matches!(
        case.coupling,
        CaseCoupling::Fmi(Coupling::ZeroOrderHold { step_s }) if step_s == 2e-7
    ));
}

#[test]
fn set_overrides_any_key_and_a_length_replaces_the_other() {
    let case = parse(
        &paper(),
        &[
            "bearing.c=2e-5",
            "bearing.model=finite",
            "run.end_time=0.01",
        ],
    )
    .unwrap();
    assert_eq!(case.geometry.clearance_m, 2e-5);
    assert_eq!(case.model, ModelChoice::Finite);
    assert_eq!(case.end_time_s(), 0.01);
    let case = parse(&paper(), &["run.end_time=0.01", "run.revolutions=1"]).unwrap();
    assert_eq!(case.revolutions, 1.0);
    assert_eq!(case.end_time_s, None);
    let reversed = parse(&paper(), &["mechanism.crank_speed_0=-250"]).unwrap();
    assert_eq!(reversed.end_crank_angle_rad(), -5.0 * std::f64::consts::TAU);
    assert_mentions(
        &error(&["bearing.c"]),
        &["--set bearing.c", "TABLE.KEY=VALUE"],
    );
    assert_mentions(&error(&["c=1e-5"]), &["--set c=1e-5", "TABLE"]);
}

#[test]
fn unknown_keys_are_refused_with_a_suggestion() {
    let cases: [(&[&str], &str, &str); 6] = [
        (
            &["bearing.diameter=0.02"],
            "bearing.diameter",
            "did you mean bearing.D?",
        ),
        (
            &["bearing.mue=0.01"],
            "bearing.mue",
            "did you mean bearing.mu?",
        ),
        (
            &["bearing.n_theat=30"],
            "bearing.n_theat",
            "did you mean bearing.n_theta?",
        ),
        (
            &["mechanism.clearance=2e-5"],
            "mechanism.clearance",
            "did you mean bearing.c",
        ),
        (
            &["run.revolution=2"],
            "run.revolution",
            "did you mean run.revolutions?",
        ),
        (
            &["bearing.crank_speed_0=100"],
            "bearing.crank_speed_0",
            "mechanism.crank_speed_0",
        ),
    ];
    for (overrides, key, suggestion) in cases {
        assert_mentions(
            &error(overrides),
            &["unknown key", key, suggestion, "accepted"],
        );
    }
    let table = parse(&format!("{}\n[bering]\nD = 0.02\n", paper()), &[])
        .unwrap_err()
        .to_string();
    assert_mentions(&table, &["[bering]", "did you mean [bearing]?"]);
}

#[test]
fn type_and_syntax_errors_name_the_key() {
    assert_mentions(
        &error(&["bearing.c=\"small\""]),
        &["bearing.c", "expected a number"],
    );
    assert_mentions(
        &error(&["bearing.model=\"fluid\""]),
        &["bearing.model", "fluid", "finite"],
    );
    assert_mentions(&error(&["bearing.n_theta=3.5"]), &["bearing.n_theta"]);
    assert_mentions(
        &error(&["mechanism.gravity_direction=up"]),
        &[
            "mechanism.gravity_direction",
            "up",
            "along_x",
            "minus_y",
            "off",
        ],
    );
    assert_mentions(
        &error(&["run.outputs=[\"K\", \"X\"]"]),
        &["run.outputs", "X", "K", "C"],
    );
    let syntax = parse("[bearing\nD = 0.02", &[]).unwrap_err();
    assert!(matches!(syntax, CaseError::Syntax(_)), "{syntax}");
    assert!(!syntax.to_string().contains('\n'));
}

#[test]
fn every_range_error_names_the_key_the_value_and_the_accepted_range() {
    // The accepted ranges are the FMUs' own (docs/fmus.md) and the paper bearing's geometry.
    let cases: &[(&[&str], &[&str])] = &[
        (&["bearing.D=0"], &["bearing.D = 0", "> 0"]),
        (&["bearing.L=-0.01"], &["bearing.L = -0.01", "> 0"]),
        (&["bearing.c=0.02"], &["bearing.c = 0.02", "radius", "0.01"]),
        (&["bearing.mu=nan"], &["bearing.mu = NaN", "finite"]),
        (&["bearing.n_theta=3"], &["bearing.n_theta = 3", ">= 4"]),
        (&["bearing.n_z=-2"], &["bearing.n_z = -2", ">= 4"]),
        (
            &["bearing.accuracy=0.5"],
            &["bearing.accuracy = 0.5", "[1e-4, 0.1]"],
        ),
        (
            &["bearing.quadrature_points=0"],
            &["bearing.quadrature_points = 0", "1..=100000"],
        ),
        (
            &["bearing.groove_count=9"],
            &["bearing.groove_count = 9", "1..=8"],
        ),
        (
            &["bearing.groove_width=4"],
            &["bearing.groove_width = 4", "2π/groove_count"],
        ),
        (
            &["bearing.supply_pressure=-1"],
            &["bearing.supply_pressure = -1", ">= 0"],
        ),
        (
            &["bearing.initial_fill=1.5"],
            &["bearing.initial_fill = 1.5", "[0, 1]"],
        ),
        (
            &["bearing.ambient_pressure=-3"],
            &["bearing.ambient_pressure = -3", ">= 0"],
        ),
        (
            &["mechanism.rod_length=0.01"],
            &["mechanism.rod_length = 0.01"],
        ),
        (&["mechanism.crank_mass=-1"], &["mechanism.crank_mass = -1"]),
        (
            &["mechanism.rod_com=0.5"],
            &["mechanism.rod_com = 0.5", "0 <= a <= l"],
        ),
        (
            &["mechanism.crank_inertia=0"],
            &["mechanism.crank_inertia = 0", "> 0"],
        ),
        (
            &["mechanism.rod_inertia=-1"],
            &["mechanism.rod_inertia = -1", "> 0"],
        ),
        (
            &["mechanism.rod_mass=0"],
            &["mechanism.rod_mass = 0", "> 0"],
        ),
        (
            &["mechanism.slider_mass=-2"],
            &["mechanism.slider_mass = -2", "> 0"],
        ),
        (&["mechanism.g=-9.81"], &["mechanism.g = -9.81", ">= 0"]),
        (&["bearing.D=inf"], &["bearing.D = inf", "finite"]),
        (
            &["bearing.groove_angle=nan"],
            &["bearing.groove_angle = NaN", "finite"],
        ),
        (&["run.end_time=-1"], &["run.end_time = -1", "> 0"]),
        (&["run.max_step=0"], &["run.max_step = 0", "> 0"]),
        (
            &["run.coupling=zoh", "run.step=-1"],
            &["run.step = -1", "> 0"],
        ),
        (
            &["mechanism.crank_speed_0=0"],
            &["mechanism.crank_speed_0 = 0", "nonzero"],
        ),
        (
            &["mechanism.tolerance=1"],
            &["mechanism.tolerance = 1", "(0, 1)"],
        ),
        (&["run.revolutions=0"], &["run.revolutions = 0", "> 0"]),
        (&["run.rtol=2"], &["run.rtol = 2", "(0, 1)"]),
        (&["run.atol=-1"], &["run.atol = -1", ">= 0"]),
        (
            &["run.min_step=1e-2"],
            &["run.min_step = 0.01", "run.max_step"],
        ),
        (
            &["run.initial_step=1"],
            &["run.initial_step = 1", "[run.min_step, run.max_step]"],
        ),
        (
            &["run.samples_per_revolution=0"],
            &["run.samples_per_revolution = 0", "1..=100000"],
        ),
        (
            &["run.coupling=zoh", "run.step=1e-12"],
            &["run.step = 0.000000000001", "1e10"],
        ),
    ];
    for (overrides, parts) in cases {
        assert_mentions(&error(overrides), parts);
    }
}

#[test]
fn combinations_that_cannot_run_are_refused() {
    assert_mentions(
        &error(&["run.coupling=zoh", "run.rtol=1e-4"]),
        &["run.rtol", "linearized", "zoh"],
    );
    assert_mentions(&error(&["run.step=1e-7"]), &["run.step", "zoh"]);
    assert_mentions(
        &error(&["run.allow_unstable_step=true"]),
        &["run.allow_unstable_step", "zoh", "linearized"],
    );
    assert_mentions(
        &error(&["run.coupling=monolithic", "mechanism.crank_speed_0=-100"]),
        &["mechanism.crank_speed_0 = -100", "monolithic"],
    );
    // The monolithic run models the mass-conserving film too (it advances the film content at
    // each accepted integrator step) ...
    let monolithic_film = parse(
        &paper(),
        &[
            "run.coupling=monolithic",
            "bearing.model=finite",
            "bearing.cavitation=mass_conserving",
            "bearing.initial_fill=0.5",
            "bearing.ambient_pressure=1e5",
        ],
    );
    assert!(monolithic_film.is_ok(), "{:?}", monolithic_film.err());
    // Every finite film holds its ends at ambient_pressure ...
    for cavitation in ["reynolds", "clip"] {
        let open_ends = parse(
            &paper(),
            &[
                "bearing.model=finite",
                &format!("bearing.cavitation={cavitation}"),
                "bearing.ambient_pressure=1e5",
            ],
        );
        assert!(open_ends.is_ok(), "{:?}", open_ends.err());
    }
    // ... while the short-bearing models hold them at the cavitation pressure.
    assert_mentions(
        &error(&["bearing.model=gumbel", "bearing.ambient_pressure=1e5"]),
        &["bearing.ambient_pressure", "100000", "model = finite"],
    );
    let both = format!("{}\nend_time = 0.1\n", paper());
    assert_mentions(
        &parse(&both, &[]).unwrap_err().to_string(),
        &["run.revolutions", "run.end_time", "exactly one"],
    );
    let neither = paper().replace("revolutions = 5.0", "");
    assert_mentions(
        &parse(&neither, &[]).unwrap_err().to_string(),
        &["neither", "exactly one"],
    );
}

#[test]
fn the_example_cases_are_the_templates() {
    // examples/cases/ holds what `cosim new-case` writes for the paper's cases (Table 2).
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/cases");
    let mut seen = 0;
    for (model, name) in [
        (FilmModelName::Dynamic, "dynamic"),
        (FilmModelName::Finite, "finite"),
    ] {
        for ld in lubejoint_cosim::study::paper::LENGTH_TO_DIAMETER {
            let path = dir.join(format!("paper_{name}_ld{ld:.1}.toml"));
            let text = std::fs::read_to_string(&path)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert_eq!(text, paper_case_text(model, ld), "{}", path.display());
            let case = case_file::load(&path, &[]).unwrap().1;
            assert!((case.length_to_diameter() - ld).abs() < 1e-12);
            seen += 1;
        }
    }
    assert_eq!(seen, 10);
}
