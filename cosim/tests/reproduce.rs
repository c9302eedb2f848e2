//! `cosim reproduce` end to end on a small study (one revolution, L/D 0.5, the Dynamic and the
//! Finite model with all its references, the fed Reynolds and mass-conserving films among them)
//! through the real FMUs: the tables' headers and rows, the report's sections and the figures.

mod support;

use lubejoint_cosim::study::{reproduce, Case, ModelChoice, StudyOptions};
use support::{fmu, scratch};

#[test]
fn a_small_study_writes_its_tables_report_and_figures() {
    let out = scratch("reproduce");
    let mut template = Case::paper(ModelChoice::Dynamic, 0.5);
    template.revolutions = 1.0;
    template.points_per_revolution = 90;
    template.bearing_fmu = fmu("JournalBearing");
    template.crank_fmu = fmu("SliderCrank");
    let options = StudyOptions {
        out_dir: out.clone(),
        ratios: vec![0.5],
        models: vec![ModelChoice::Dynamic, ModelChoice::Finite],
        template,
        fidelity: false,
    };
    let report_path = reproduce(&options, &mut |_| {}, &mut |_| {}).expect("the study runs");
    let read = |name: &str| std::fs::read_to_string(out.join(name)).unwrap();

    let errors = read("global_errors.csv");
    let mut lines = errors.lines();
    assert_eq!(
        lines.next(),
        Some("ld,model,reference,reference_equation,reading,basis,eps_x,eps_y,F_x,F_y")
    );
    // The Dynamic model against each reference, the mass-conserving one included.
    for reference in ["paper_mesh", "converged", "mass_conserving"] {
        assert!(
            lines.clone().any(
                |l| l.starts_with(&format!("0.5,dynamic,{reference},reynolds,rms_ratio,time,"))
            ),
            "no dynamic row against {reference}:\n{errors}"
        );
    }
    let timings = read("timings.csv");
    assert!(timings.starts_with("ld,model,coupling,wall_s,steps,force_evaluations\n"));
    // dynamic + four Finite runs.
    assert_eq!(timings.lines().count(), 1 + 5, "{timings}");
    // Every row has the header's fields (the fed cases' labels hold commas, so are quoted).
    for table in [&errors, &timings] {
        let header_fields = csv_fields(table.lines().next().unwrap());
        for line in table.lines() {
            assert_eq!(csv_fields(line), header_fields, "{line}");
        }
    }
    assert!(
        timings.contains("\"finite, fed (mass-conserving)\""),
        "{timings}"
    );

    let report = std::fs::read_to_string(&report_path).unwrap();
    for section in [
        "## Global errors (Eq. 26) against the Finite model, %",
        "### L/D = 0.5",
        "Against the mass-conserving film (fed pin, L/D = 0.5, both fed films on 90 × 20 cells fixed in the bearing), %:",
        "With its film history the mass-conserving film is thinnest at",
        "## Engineering outputs (the 1st revolution)",
        "## Run time (Table 9)",
        "## Figures (the 1st revolution)",
    ] {
        assert!(
            report.contains(section),
            "REPORT.md lacks {section:?}:\n{report}"
        );
    }
    assert!(!report.contains("5th revolution"), "{report}");
    for figure in ["orbit", "h_min", "F_x", "F_y"] {
        let path = out.join(format!("ld0.5_{figure}.png"));
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(
            bytes.starts_with(b"\x89PNG"),
            "{} is not a PNG",
            path.display()
        );
        assert!(
            report.contains(&format!("(ld0.5_{figure}.png)")),
            "{figure} not in the report"
        );
    }
}

/// The number of fields of a CSV line (commas inside double quotes do not separate).
fn csv_fields(line: &str) -> usize {
    let mut quoted = false;
    1 + line
        .chars()
        .filter(|&c| {
            if c == '"' {
                quoted = !quoted;
            }
            c == ',' && !quoted
        })
        .count()
}
