//! `reproduce`: the paper's study end to end through the FMUs — every model at every L/D,
//! the global errors of Tables 3–8, the run times of Table 9, the figures and a report.

use std::collections::BTreeMap;
use std::f64::consts::TAU;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::errors::{Basis, Reading};
use super::fidelity::{self, FidelityRow};
use super::{
    case::fed_cells, csv_field, errors, paper, plots, run_case, Case, CaseCoupling, CaseResult,
    ModelChoice,
};
use crate::master::{CommunicationPoint, Coupling, MasterError};
use lubejoint::physics::{BearingGeometry, Cavitation, FiniteMesh};

/// What to run.
#[derive(Debug, Clone)]
pub struct StudyOptions {
    pub out_dir: PathBuf,
    pub ratios: Vec<f64>,
    pub models: Vec<ModelChoice>,
    /// A template for every case (FMU paths, revolutions, sampling, tolerances).
    pub template: Case,
    /// Also compare the couplings with the monolithic run (Dynamic and Finite at L/D 0.2 and
    /// 0.5, with a `zoh` step scan): about a minute more.
    pub fidelity: bool,
}

/// The `zoh` steps scanned for the fidelity section [s], largest first.
const ZOH_STEPS_S: [f64; 11] = [
    2e-5, 1e-5, 5e-6, 2e-6, 1e-6, 5e-7, 2e-7, 1e-7, 5e-8, 2e-8, 1e-8,
];

/// Longest `zoh` run of the scan, in communication steps: a Finite step costs ~150 µs, a
/// Dynamic one ~4 µs. The Finite scan stops early: at each step it tracks the Dynamic scan
/// closely (the instability is the squeeze damping's, which both models share).
fn zoh_step_budget(model: ModelChoice) -> usize {
    match model {
        ModelChoice::Finite => 80_000,
        _ => 15_000_000,
    }
}

/// The Finite solutions the other models are compared with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Reference {
    /// The paper's own reference: 30 × 30 uniform cells fixed in the bearing frame.
    PaperMesh,
    /// The mesh-converged solution: the adaptive mesh at accuracy 1e-3.
    Converged,
    /// The Reynolds film fed as the mass-conserving one is ([`PIN_FEED`](super::PIN_FEED)), on
    /// its mesh.
    FedReynolds,
    /// The mass-conserving (JFO) film, fed ([`PIN_FEED`](super::PIN_FEED)).
    MassConserving,
}

impl Reference {
    /// The references of the paper's tables (and of Table 8's short-bearing equation).
    const ALL: [Reference; 2] = [Reference::PaperMesh, Reference::Converged];
    /// Every Finite run of the study at each L/D.
    const RUNS: [Reference; 4] = [
        Reference::PaperMesh,
        Reference::Converged,
        Reference::FedReynolds,
        Reference::MassConserving,
    ];

    fn name(self) -> &'static str {
        match self {
            Reference::PaperMesh => "paper_mesh",
            Reference::Converged => "converged",
            Reference::FedReynolds => "fed_reynolds",
            Reference::MassConserving => "mass_conserving",
        }
    }

    fn label(self) -> &'static str {
        match self {
            Reference::PaperMesh => "finite (paper mesh)",
            Reference::Converged => "finite (converged)",
            Reference::FedReynolds => "finite, fed (reynolds)",
            Reference::MassConserving => "finite, fed (mass-conserving)",
        }
    }

    /// The Finite case of this reference at `length_to_diameter`, from the template's (FMUs,
    /// revolutions, coupling, cavitation and tolerance; the fed films' as
    /// [`Case::with_fed_pin_on_study_cells`] sets them).
    fn case(self, template: &Case, length_to_diameter: f64) -> Case {
        let mut case = template.clone();
        case.model = ModelChoice::Finite;
        case.geometry = BearingGeometry::paper(length_to_diameter);
        match self {
            Reference::PaperMesh => {
                case.finite.mesh = FiniteMesh::Paper;
                case.finite.n_theta = 30;
                case.finite.n_z = 30;
            }
            Reference::Converged => {
                case.finite.mesh = FiniteMesh::Adaptive;
                case.finite.accuracy = 1e-3;
            }
            Reference::FedReynolds => {
                return case.with_fed_pin_on_study_cells(Cavitation::Reynolds);
            }
            Reference::MassConserving => {
                return case.with_fed_pin_on_study_cells(Cavitation::MassConserving);
            }
        }
        case
    }
}

/// The reading and basis of Eq. 26 in REPORT.md's main tables (the CSV has all four): the
/// paper sums over points in time, and the ratio of RMS values is the usual relative error.
const MAIN_READING: Reading = Reading::RmsRatio;
const MAIN_BASIS: Basis = Basis::Time;

/// One finished run of the study.
struct Run {
    ld: f64,
    label: String,
    model: ModelChoice,
    /// Which reference a Finite run is (None for the other models).
    reference: Option<Reference>,
    /// The FVM without circumferential flow: Table 8's reference, not in Tables 3-7 or 9.
    short_bearing_equation: bool,
    coupling: &'static str,
    result: CaseResult,
}

/// The last whole revolution (the paper runs 5 and compares the 5th): crank angle in
/// [2π(n − 1), 2πn].
fn compared_window(case: &Case) -> (f64, f64) {
    let last = case.revolutions.floor().max(1.0);
    (TAU * (last - 1.0), TAU * last)
}

/// Runs the study and writes `results/`: CSV tables, figures and REPORT.md.
pub fn reproduce(
    options: &StudyOptions,
    on_case: &mut dyn FnMut(&str),
    progress: &mut dyn FnMut(f64),
) -> Result<PathBuf, MasterError> {
    let out = &options.out_dir;
    std::fs::create_dir_all(out).map_err(|source| MasterError::Output {
        path: out.clone(),
        source,
    })?;
    let mut runs: Vec<Run> = Vec::new();
    let mut failed: Vec<(f64, String, String)> = Vec::new();
    for &ld in &options.ratios {
        for &model in &options.models {
            let references: Vec<Option<Reference>> = if model == ModelChoice::Finite {
                Reference::RUNS.map(Some).to_vec()
            } else {
                vec![None]
            };
            for reference in references {
                let (case, label) = match reference {
                    Some(reference) => (
                        reference.case(&options.template, ld),
                        reference.label().to_string(),
                    ),
                    None => {
                        let mut case = options.template.clone();
                        case.model = model;
                        case.geometry = BearingGeometry::paper(ld);
                        (case, model.name().to_string())
                    }
                };
                on_case(&format!("{label} at L/D = {ld}"));
                let result = match run_case(&case, progress) {
                    Ok(result) => result,
                    // A fed film that cannot carry the load is a result of the study (the
                    // journal reaches the clearance), not a reason to lose the others.
                    Err(error @ MasterError::FilmCollapse { .. })
                        if matches!(
                            reference,
                            Some(Reference::FedReynolds | Reference::MassConserving)
                        ) =>
                    {
                        failed.push((ld, label, error.to_string()));
                        continue;
                    }
                    Err(error) => return Err(error),
                };
                runs.push(Run {
                    ld,
                    label,
                    model,
                    reference,
                    short_bearing_equation: false,
                    coupling: coupling_name(&case.coupling),
                    result,
                });
            }
        }
        // Table 8: the Dynamic model against the FVM solution of the short-bearing equation.
        if (ld - 0.2).abs() < 1e-9 && options.models.contains(&ModelChoice::Dynamic) {
            for reference in Reference::ALL {
                let mut case = reference.case(&options.template, ld);
                case.finite.circumferential_flow = false;
                // The FMU does not expose this research option, so these runs are monolithic.
                case.coupling = CaseCoupling::Monolithic;
                on_case(&format!(
                    "short-bearing FVM ({}) at L/D = {ld}",
                    reference.name()
                ));
                let result = run_case(&case, progress)?;
                runs.push(Run {
                    ld,
                    label: format!("finite, short-bearing equation ({})", reference.name()),
                    model: ModelChoice::Finite,
                    reference: Some(reference),
                    short_bearing_equation: true,
                    coupling: coupling_name(&case.coupling),
                    result,
                });
            }
        }
    }
    let window = compared_window(&options.template);
    let mut fidelity_rows = Vec::new();
    if options.fidelity {
        for model in [ModelChoice::Dynamic, ModelChoice::Finite] {
            for ld in [0.2, 0.5] {
                on_case(&format!(
                    "coupling fidelity of {} at L/D = {ld}",
                    model.name()
                ));
                fidelity_rows.extend(fidelity::compare_couplings(
                    &options.template,
                    model,
                    ld,
                    window,
                    &ZOH_STEPS_S,
                    zoh_step_budget(model),
                    progress,
                )?);
            }
        }
    }
    let report = write_outputs(out, options, &runs, &failed, &fidelity_rows, window)?;
    Ok(report)
}

/// "the 5th revolution", for the window [8π, 10π].
fn revolution_name(window: (f64, f64)) -> String {
    let n = (window.1 / TAU).round() as u64;
    let suffix = match (n % 10, n % 100) {
        (1, 11) | (2, 12) | (3, 13) => "th",
        (1, _) => "st",
        (2, _) => "nd",
        (3, _) => "rd",
        _ => "th",
    };
    format!("the {n}{suffix} revolution")
}

fn coupling_name(coupling: &CaseCoupling) -> &'static str {
    match coupling {
        CaseCoupling::Fmi(Coupling::ZeroOrderHold { .. }) => "zoh",
        CaseCoupling::Fmi(Coupling::Linearized { .. }) => "linearized",
        CaseCoupling::Monolithic => "monolithic",
    }
}

fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> MasterError + '_ {
    move |source| MasterError::Output {
        path: path.to_path_buf(),
        source,
    }
}

fn write_outputs(
    out: &Path,
    options: &StudyOptions,
    runs: &[Run],
    failed: &[(f64, String, String)],
    fidelity_rows: &[FidelityRow],
    window: (f64, f64),
) -> Result<PathBuf, MasterError> {
    let mut errors_csv =
        String::from("ld,model,reference,reference_equation,reading,basis,eps_x,eps_y,F_x,F_y\n");
    let mut timings_csv = String::from("ld,model,coupling,wall_s,steps,force_evaluations\n");
    let mut report = String::new();
    writeln!(
        report,
        "# Reproduction of Daniel, Machado & Cavalca (2016)\n"
    )
    .unwrap();
    writeln!(report, "{}", settings_text(options, window)).unwrap();

    // Grouped by the exact L/D (in millionths: 0.2 and 0.25 are two groups), in order.
    let by_ratio: BTreeMap<i64, Vec<&Run>> = runs.iter().fold(BTreeMap::new(), |mut m, r| {
        m.entry((r.ld * 1e6).round() as i64).or_default().push(r);
        m
    });
    writeln!(
        report,
        "## Global errors (Eq. 26) against the Finite model, %\n"
    )
    .unwrap();
    writeln!(report, "{}", EQ_26_TEXT).unwrap();
    for ratio_runs in by_ratio.values() {
        let ld = ratio_runs[0].ld;
        let reference_run = |reference: Reference, short_bearing_equation: bool| {
            ratio_runs.iter().find(|r| {
                r.reference == Some(reference) && r.short_bearing_equation == short_bearing_equation
            })
        };
        // Every reading and basis into the CSV, the main one into the report.
        let mut errors_of = |run: &Run, reference: Reference, short: bool| -> Option<[f64; 4]> {
            let reference_run = reference_run(reference, short)?;
            let mut main = None;
            for reading in Reading::ALL {
                for basis in Basis::ALL {
                    if let Some(e) = errors::global_errors_percent(
                        &run.result.samples,
                        &reference_run.result.samples,
                        window,
                        reading,
                        basis,
                    ) {
                        writeln!(
                            errors_csv,
                            "{ld},{},{},{},{},{},{:.3},{:.3},{:.3},{:.3}",
                            csv_field(&run.label),
                            reference.name(),
                            // Table 8's references solve the short-bearing equation.
                            if short { "short_bearing" } else { "reynolds" },
                            reading.name(),
                            basis.name(),
                            e[0],
                            e[1],
                            e[2],
                            e[3]
                        )
                        .unwrap();
                        if (reading, basis) == (MAIN_READING, MAIN_BASIS) {
                            main = Some(e);
                        }
                    }
                }
            }
            main
        };
        writeln!(report, "### L/D = {ld}\n").unwrap();
        writeln!(report, "{TABLE_HEAD}").unwrap();
        for run in ratio_runs.iter().filter(|r| r.model != ModelChoice::Finite) {
            let paper_mesh = errors_of(run, Reference::PaperMesh, false);
            let converged = errors_of(run, Reference::Converged, false);
            let paper_row = paper::global_error_percent(run.model, ld);
            writeln!(
                report,
                "| {} | {} | {} | {} |",
                run.label,
                cells(paper_mesh),
                cells(converged),
                cells(paper_row)
            )
            .unwrap();
        }
        // The paper's reference against the converged one: its own discretisation error.
        if let Some(paper_mesh) = reference_run(Reference::PaperMesh, false) {
            let own = errors_of(paper_mesh, Reference::Converged, false);
            writeln!(
                report,
                "| {} | – | – | – | – | {} | – | – | – | – |",
                paper_mesh.label,
                cells(own)
            )
            .unwrap();
        }
        writeln!(report).unwrap();
        if let Some(dynamic) = ratio_runs.iter().find(|r| r.model == ModelChoice::Dynamic) {
            if reference_run(Reference::PaperMesh, true).is_some() {
                let paper_mesh = errors_of(dynamic, Reference::PaperMesh, true);
                let converged = errors_of(dynamic, Reference::Converged, true);
                writeln!(report, "Table 8 (Dynamic against the FVM solution of the short-bearing equation, L/D = {ld}):\n").unwrap();
                writeln!(report, "{TABLE_HEAD}").unwrap();
                writeln!(
                    report,
                    "| dynamic | {} | {} | {} |\n",
                    cells(paper_mesh),
                    cells(converged),
                    cells(Some(paper::SHORT_BEARING_ERROR_PERCENT))
                )
                .unwrap();
            }
        }
        if let Some(mass_conserving) = reference_run(Reference::MassConserving, false) {
            let (n_theta, n_z) = fed_cells(ld);
            writeln!(
                report,
                "Against the mass-conserving film (fed pin, L/D = {ld}, both fed films on \
                 {n_theta} × {n_z} cells fixed in the bearing), %:\n\n\
                 | model | εx | εy | Fx | Fy |\n|---|---|---|---|---|"
            )
            .unwrap();
            for run in ratio_runs.iter().filter(|r| {
                r.reference != Some(Reference::MassConserving) && !r.short_bearing_equation
            }) {
                let e = errors_of(run, Reference::MassConserving, false);
                writeln!(report, "| {} | {} |", run.label, cells(e)).unwrap();
            }
            if let Some(fed) = reference_run(Reference::FedReynolds, false) {
                writeln!(
                    report,
                    "\n{}",
                    film_history_text(fed, mass_conserving, window)
                )
                .unwrap();
            }
            writeln!(report).unwrap();
        }
    }

    if !failed.is_empty() {
        writeln!(report, "## Runs that did not complete\n").unwrap();
        for (ld, label, error) in failed {
            writeln!(report, "- {label} at L/D = {ld}: {error}").unwrap();
        }
        writeln!(report).unwrap();
    }

    writeln!(
        report,
        "## Engineering outputs ({})\n\n| L/D | model | min h_min [µm] | at crank angle [°] | \
         max p_max [MPa] | mean power loss [W] | peak power loss [W] | mean side flow [mm³/s] |\n\
         |---|---|---|---|---|---|---|---|",
        revolution_name(window)
    )
    .unwrap();
    for run in by_ratio.values().flatten() {
        let samples = errors::window(&run.result.samples, window);
        let Some((h_min, at_deg, _)) = thinnest_film(&run.result.samples, window) else {
            continue;
        };
        let count = samples.len() as f64;
        let p_max = samples.iter().map(|p| p.film.p_max_pa).fold(0.0, f64::max);
        let mean_loss = samples.iter().map(|p| p.film.power_loss_w).sum::<f64>() / count;
        let peak_loss = samples
            .iter()
            .map(|p| p.film.power_loss_w)
            .fold(0.0, f64::max);
        let mean_side = samples.iter().map(|p| p.film.side_flow_m3_s).sum::<f64>() / count;
        writeln!(
            report,
            "| {} | {} | {:.3} | {at_deg:.0} | {:.1} | {mean_loss:.2} | {peak_loss:.1} | {:.1} |",
            run.ld,
            run.label,
            1e6 * h_min,
            1e-6 * p_max,
            1e9 * mean_side
        )
        .unwrap();
    }
    writeln!(
        report,
        "\n(Means over the samples, uniform in crank angle.)\n"
    )
    .unwrap();

    writeln!(report, "## Run time (Table 9)\n").unwrap();
    writeln!(report, "| L/D | model | coupling | wall [s] | ratio to dynamic | paper [s] | paper ratio | steps | force evaluations |").unwrap();
    writeln!(report, "|---|---|---|---|---|---|---|---|---|").unwrap();
    for ratio_runs in by_ratio.values() {
        let dynamic = ratio_runs.iter().find(|r| r.model == ModelChoice::Dynamic);
        for run in ratio_runs {
            let r = &run.result;
            writeln!(
                timings_csv,
                "{},{},{},{:.4},{},{}",
                run.ld,
                csv_field(&run.label),
                run.coupling,
                r.wall_s,
                r.steps,
                r.force_evaluations
            )
            .unwrap();
            let ratio = dynamic.map(|d| r.wall_s / d.result.wall_s);
            let paper_time = (!run.short_bearing_equation)
                .then(|| paper::run_time_s(run.model, run.ld))
                .flatten();
            let paper_ratio = paper_time
                .zip(paper::run_time_s(ModelChoice::Dynamic, run.ld))
                .map(|(a, b)| a / b);
            writeln!(
                report,
                "| {} | {} | {} | {:.3} | {} | {} | {} | {} | {} |",
                run.ld,
                run.label,
                run.coupling,
                r.wall_s,
                opt(ratio, 1),
                opt(paper_time, 1),
                opt(paper_ratio, 1),
                r.steps,
                r.force_evaluations
            )
            .unwrap();
        }
    }
    writeln!(report).unwrap();

    if !fidelity_rows.is_empty() {
        writeln!(report, "## Co-simulation fidelity\n").unwrap();
        writeln!(report, "{}", fidelity::markdown(fidelity_rows)).unwrap();
    }

    writeln!(report, "## Figures ({})\n", revolution_name(window)).unwrap();
    for ratio_runs in by_ratio.values() {
        let windows: Vec<(String, Vec<CommunicationPoint>)> = ratio_runs
            .iter()
            .map(|r| (r.label.clone(), errors::window(&r.result.samples, window)))
            .collect();
        let curves: Vec<plots::Curve> = windows
            .iter()
            .map(|(label, samples)| plots::Curve { label, samples })
            .collect();
        let clearance = BearingGeometry::paper(ratio_runs[0].ld).clearance_m;
        let paths = plots::figures_for_ratio(out, ratio_runs[0].ld, clearance, &curves)
            .map_err(MasterError::Protocol)?;
        writeln!(report, "### L/D = {}\n", ratio_runs[0].ld).unwrap();
        for path in paths {
            let name = path.file_name().unwrap().to_string_lossy();
            writeln!(report, "![{name}]({name})").unwrap();
        }
        writeln!(report).unwrap();
    }

    let write = |name: &str, text: &str| -> Result<(), MasterError> {
        let path = out.join(name);
        std::fs::write(&path, text).map_err(io_error(&path))
    };
    write("global_errors.csv", &errors_csv)?;
    write("timings.csv", &timings_csv)?;
    if !fidelity_rows.is_empty() {
        write("fidelity.csv", &fidelity::csv(fidelity_rows))?;
    }
    write("REPORT.md", &report)?;
    Ok(out.join("REPORT.md"))
}

/// The thinnest film of a run over `window`: (h_min [m], crank angle in the revolution [deg],
/// direction of the line of centres [deg from +X]).
fn thinnest_film(samples: &[CommunicationPoint], window: (f64, f64)) -> Option<(f64, f64, f64)> {
    errors::window(samples, window)
        .iter()
        .min_by(|a, b| a.h_min_m.total_cmp(&b.h_min_m))
        .map(|p| {
            (
                p.h_min_m,
                (p.q_rad.to_degrees()).rem_euclid(360.0),
                p.e_m.y.atan2(p.e_m.x).to_degrees(),
            )
        })
}

/// What the film history changes at the pin, in words, from the two fed runs.
fn film_history_text(reynolds: &Run, mass_conserving: &Run, window: (f64, f64)) -> String {
    let (Some(r), Some(m)) = (
        thinnest_film(&reynolds.result.samples, window),
        thinnest_film(&mass_conserving.result.samples, window),
    ) else {
        return String::new();
    };
    let change = 100.0 * (m.0 / r.0 - 1.0);
    let thinner = if change < 0.0 { "thinner" } else { "thicker" };
    let peak = |run: &Run| {
        errors::window(&run.result.samples, window)
            .iter()
            .filter_map(|p| p.film.cavitated_area_fraction)
            .fold(0.0_f64, f64::max)
    };
    format!(
        "With its film history the mass-conserving film is thinnest at {:.2} µm, at crank \
         angle {:.0}° with the line of centres at {:.0}° from +X; the Reynolds film with the \
         same feed, which refills the moment its pressure would turn positive, at {:.2} µm, \
         {:.0}°, {:.0}°: {:.1} % {thinner}. Up to {:.0} % of the mass-conserving film's \
         surface is cavitated over the revolution, {:.0} % of the Reynolds film's.",
        1e6 * m.0,
        m.1,
        m.2,
        1e6 * r.0,
        r.1,
        r.2,
        change.abs(),
        100.0 * peak(mass_conserving),
        100.0 * peak(reynolds),
    )
}

/// The head of the global-error tables: ours against each reference, and the paper's.
const TABLE_HEAD: &str = "| model | εx vs paper mesh | εy | Fx | Fy | εx vs converged | εy | Fx | Fy | paper εx | paper εy | paper Fx | paper Fy |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|";

const EQ_26_TEXT: &str =
    "Each model is compared with two Finite references: `paper_mesh`, the paper's \
own set-up (30 × 30 uniform cells fixed in the bearing frame), the faithful reproduction of \
Tables 3–8; and `converged`, the adaptive mesh at accuracy 1e-3, the solution the paper's \
reference approximates. The row `finite (paper mesh)` is the paper's reference against the \
converged one: the reference's own discretisation error, which the paper does not report.\n\n\
Eq. 26 as printed can be read two ways: the square root over each whole sum (the ratio of RMS \
values) or over each term (Σ|Δ| / Σ|ref|). The paper sums over NP points in time; with a free \
crank that slows differently in each model, comparing at the same instants and at the same \
crank angles also differ. The tables below show the ratio of RMS values at the same instants \
(uniform in time over the reference's last revolution): it is the paper's stated basis and the \
usual relative RMS error. `global_errors.csv` lists all four combinations (columns `reading` = \
rms_ratio | abs_sum, `basis` = time | crank_angle; `reference_equation` = short_bearing for \
Table 8's references, which solve the short-bearing equation by the same FVM).\n";

fn cells(values: Option<[f64; 4]>) -> String {
    match values {
        Some(v) => format!("{:.1} | {:.1} | {:.1} | {:.1}", v[0], v[1], v[2], v[3]),
        None => "– | – | – | –".into(),
    }
}

fn opt(value: Option<f64>, digits: usize) -> String {
    value.map_or("–".into(), |v| format!("{v:.digits$}"))
}

fn settings_text(options: &StudyOptions, window: (f64, f64)) -> String {
    let case = &options.template;
    let machine = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    format!(
        "Settings: paper's mechanism (Table 1) and bearing (Table 2); free crank from 250 rad/s at \
top dead centre, gravity along +X; {} revolutions, compared over crank angle [{:.2}, {:.2}] rad \
({}) at {} samples per revolution; coupling `{}`; mechanism rtol {:e}; Dynamic \
quadrature {:?}; Finite cavitation {:?}. References for Eq. 26: our Finite model (FVM with \
p ≥ 0 complementarity) on the paper's mesh (30 × 30 cells fixed in the bearing) and on the \
adaptive mesh at accuracy 1e-3 (converged).\n\nMachine: {} ({} cores available to the \
process).\n",
        case.revolutions,
        window.0,
        window.1,
        revolution_name(window),
        case.points_per_revolution,
        coupling_name(&case.coupling),
        case.integrator_rtol,
        case.quadrature,
        case.finite.cavitation,
        machine,
        std::thread::available_parallelism().map_or(1, |n| n.get()),
    )
}
