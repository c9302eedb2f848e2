//! `cosim bench`: wall time of each case co-simulated through the FMUs and monolithic, measured
//! side by side (rounds interleaved, so a busy machine slows every case alike), with the FMI
//! overhead (co-simulation / monolithic) and the Finite/Dynamic ratio; optionally also the
//! study's fed films (the Finite model with the pin feed on the study's cells), through the
//! FMUs only.

use std::fmt::Write as _;

use super::case::cavitation_name;
use super::{csv_field, run_case, Case, CaseCoupling, ModelChoice};
use crate::master::{Coupling, MasterError};
use lubejoint::physics::{BearingGeometry, Cavitation};

/// What to measure.
#[derive(Debug, Clone)]
pub struct BenchOptions {
    /// FMU paths, revolutions, sampling and tolerances of every case.
    pub template: Case,
    pub models: Vec<ModelChoice>,
    pub ratios: Vec<f64>,
    /// Runs of each case; the table reports the median.
    pub rounds: usize,
    /// Also, at each L/D, the study's fed films ([`Case::fed_pin_on_study_cells`], Reynolds and
    /// mass-conserving) through the FMUs, linearised (their monolithic runs take minutes).
    pub fed: bool,
}

/// The cavitations of the fed films measured with [`BenchOptions::fed`].
const FED_CAVITATIONS: [Cavitation; 2] = [Cavitation::Reynolds, Cavitation::MassConserving];

/// The film of a fed case: the Finite model with the pin feed on fixed cells.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FedFilm {
    pub cavitation: Cavitation,
    /// (n_θ, n_z).
    pub cells: (usize, usize),
}

/// One case's timings over the rounds.
#[derive(Debug, Clone)]
pub struct BenchRow {
    pub model: ModelChoice,
    /// The fed film of a fed case (None for the models as the template runs them).
    pub fed: Option<FedFilm>,
    pub ld: f64,
    pub coupling: &'static str,
    pub wall_s: Vec<f64>,
    pub steps: usize,
    pub force_evaluations: usize,
    /// Why the case stopped (its journal reached the clearance), if it did: it is not run in
    /// the later rounds, and the table says so in place of its times.
    pub failure: Option<String>,
}

impl BenchRow {
    fn new(model: ModelChoice, fed: Option<FedFilm>, ld: f64, coupling: &'static str) -> Self {
        Self {
            model,
            fed,
            ld,
            coupling,
            wall_s: Vec::new(),
            steps: 0,
            force_evaluations: 0,
            failure: None,
        }
    }

    /// The model column: the model's name, and for a fed case its cavitation and cells, e.g.
    /// `finite (fed, mass_conserving, 90 × 20)`.
    pub fn label(&self) -> String {
        match self.fed {
            None => self.model.name().to_string(),
            Some(FedFilm {
                cavitation,
                cells: (n_theta, n_z),
            }) => format!(
                "{} (fed, {}, {n_theta} × {n_z})",
                self.model.name(),
                cavitation_name(cavitation)
            ),
        }
    }

    pub fn median_s(&self) -> f64 {
        let mut sorted = self.wall_s.clone();
        sorted.sort_by(f64::total_cmp);
        let n = sorted.len();
        if n % 2 == 1 {
            sorted[n / 2]
        } else {
            0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
        }
    }
}

/// The couplings measured: through the FMUs, and the monolithic reference.
fn couplings() -> [(&'static str, CaseCoupling); 2] {
    [
        (
            "linearized",
            CaseCoupling::Fmi(Coupling::linearized_default()),
        ),
        ("monolithic", CaseCoupling::Monolithic),
    ]
}

/// Runs every case `rounds` times, interleaved; `on_round` hears of each round's start. A case
/// whose film collapses (the journal reaches the clearance, as a fed film too thin for its
/// cells can) is recorded as failed and the others go on; any other error ends the bench.
pub fn benchmark(
    options: &BenchOptions,
    on_round: &mut dyn FnMut(usize),
) -> Result<Vec<BenchRow>, MasterError> {
    if options.rounds == 0 {
        return Err(MasterError::InvalidSetting {
            name: "rounds",
            value: "0".into(),
            reason: "must be at least 1",
        });
    }
    let mut rows: Vec<(Case, BenchRow)> = Vec::new();
    for &ld in &options.ratios {
        for &model in &options.models {
            for (name, coupling) in couplings() {
                let mut case = options.template.clone();
                case.model = model;
                case.geometry = BearingGeometry::paper(ld);
                case.coupling = coupling;
                rows.push((case, BenchRow::new(model, None, ld, name)));
            }
        }
        if options.fed {
            let (name, coupling) = couplings()[0];
            for cavitation in FED_CAVITATIONS {
                let mut case = options.template.clone();
                case.geometry = BearingGeometry::paper(ld);
                case.coupling = coupling;
                let case = case.with_fed_pin_on_study_cells(cavitation);
                let fed = FedFilm {
                    cavitation,
                    cells: (case.finite.n_theta, case.finite.n_z),
                };
                rows.push((
                    case,
                    BenchRow::new(ModelChoice::Finite, Some(fed), ld, name),
                ));
            }
        }
    }
    for round in 0..options.rounds {
        on_round(round);
        for (case, row) in rows.iter_mut().filter(|(_, row)| row.failure.is_none()) {
            match run_case(case, &mut |_| {}) {
                Ok(result) => {
                    row.wall_s.push(result.wall_s);
                    row.steps = result.steps;
                    row.force_evaluations = result.force_evaluations;
                }
                Err(error @ MasterError::FilmCollapse { .. }) => {
                    log::warn!("{} at L/D {}: {error}", row.label(), row.ld);
                    row.failure = Some(error.to_string());
                }
                Err(error) => return Err(error),
            }
        }
    }
    Ok(rows.into_iter().map(|(_, row)| row).collect())
}

/// The completed row of this case, if any.
fn find<'a>(
    rows: &'a [BenchRow],
    model: ModelChoice,
    fed: Option<FedFilm>,
    ld: f64,
    coupling: &str,
) -> Option<&'a BenchRow> {
    rows.iter().find(|r| {
        r.model == model
            && r.fed == fed
            && r.ld == ld
            && r.coupling == coupling
            && r.failure.is_none()
    })
}

/// The table: median wall time per case, the FMI overhead and the ratio to the Dynamic model
/// with the same coupling at the same L/D (a fed case has no monolithic run, so no overhead).
pub fn markdown(rows: &[BenchRow]) -> String {
    let mut out = String::new();
    writeln!(
        out,
        "| model | L/D | coupling | median wall [s] | min [s] | steps | force evaluations | FMI overhead (÷ monolithic) | ratio to dynamic |"
    )
    .unwrap();
    writeln!(out, "|---|---|---|---|---|---|---|---|---|").unwrap();
    for r in rows {
        if r.failure.is_some() {
            writeln!(
                out,
                "| {} | {} | {} | failed: the journal reached the clearance | – | – | – | – | – |",
                r.label(),
                r.ld,
                r.coupling
            )
            .unwrap();
            continue;
        }
        let overhead = (r.coupling != "monolithic")
            .then(|| find(rows, r.model, r.fed, r.ld, "monolithic"))
            .flatten()
            .map_or("–".into(), |m| {
                format!("{:.2}", r.median_s() / m.median_s())
            });
        let to_dynamic = find(rows, ModelChoice::Dynamic, None, r.ld, r.coupling)
            .map_or("–".into(), |d| {
                format!("{:.1}", r.median_s() / d.median_s())
            });
        let min = r.wall_s.iter().copied().fold(f64::INFINITY, f64::min);
        writeln!(
            out,
            "| {} | {} | {} | {:.4} | {:.4} | {} | {} | {} | {} |",
            r.label(),
            r.ld,
            r.coupling,
            r.median_s(),
            min,
            r.steps,
            r.force_evaluations,
            overhead,
            to_dynamic
        )
        .unwrap();
    }
    out
}

/// `bench.csv`: `ld,model,coupling,median_wall_s,min_wall_s,rounds,steps,force_evaluations`,
/// `model` being [`BenchRow::label`] (quoted when it holds a comma, as a fed case's does); a
/// failed case has `rounds` 0 and its other numbers empty.
pub fn csv(rows: &[BenchRow]) -> String {
    let mut out =
        String::from("ld,model,coupling,median_wall_s,min_wall_s,rounds,steps,force_evaluations\n");
    for r in rows {
        if r.failure.is_some() {
            writeln!(
                out,
                "{},{},{},,,0,,",
                r.ld,
                csv_field(&r.label()),
                r.coupling
            )
            .unwrap();
            continue;
        }
        let min = r.wall_s.iter().copied().fold(f64::INFINITY, f64::min);
        writeln!(
            out,
            "{},{},{},{:.5},{:.5},{},{},{}",
            r.ld,
            csv_field(&r.label()),
            r.coupling,
            r.median_s(),
            min,
            r.wall_s.len(),
            r.steps,
            r.force_evaluations
        )
        .unwrap();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(
        model: ModelChoice,
        fed: Option<FedFilm>,
        ld: f64,
        coupling: &'static str,
        wall_s: Vec<f64>,
    ) -> BenchRow {
        BenchRow {
            wall_s,
            ..BenchRow::new(model, fed, ld, coupling)
        }
    }

    #[test]
    fn median_of_odd_and_even_counts() {
        let row = |wall_s| row(ModelChoice::Dynamic, None, 0.5, "monolithic", wall_s);
        assert_eq!(row(vec![3.0, 1.0, 2.0]).median_s(), 2.0);
        assert_eq!(row(vec![4.0, 1.0, 2.0, 3.0]).median_s(), 2.5);
    }

    /// The model, overhead and ratio columns of the table's row for `label` at `ld`.
    fn columns(table: &str, label: &str, ld: &str) -> (String, String) {
        let line = table
            .lines()
            .find(|line| line.starts_with(&format!("| {label} | {ld} |")))
            .unwrap_or_else(|| panic!("no row {label} at L/D {ld} in\n{table}"));
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        (cells[8].to_string(), cells[9].to_string())
    }

    #[test]
    fn a_failed_case_is_reported_and_compared_with_nothing() {
        use ModelChoice::{Dynamic, Finite};
        let fed = Some(FedFilm {
            cavitation: Cavitation::MassConserving,
            cells: (90, 20),
        });
        let mut failed_dynamic = row(Dynamic, None, 0.5, "linearized", vec![]);
        failed_dynamic.failure = Some("the journal reached the clearance".into());
        let rows = vec![
            failed_dynamic,
            row(Finite, fed, 0.5, "linearized", vec![3.0]),
        ];
        let table = markdown(&rows);
        assert!(
            table.contains(
                "| dynamic | 0.5 | linearized | failed: the journal reached the clearance |"
            ),
            "{table}"
        );
        // No ratio against a case that did not finish.
        assert_eq!(
            columns(&table, "finite (fed, mass_conserving, 90 × 20)", "0.5"),
            ("–".into(), "–".into())
        );
        let csv = csv(&rows);
        assert!(csv.contains("\n0.5,dynamic,linearized,,,0,,\n"), "{csv}");
    }

    #[test]
    fn fed_rows_are_labelled_and_compared_with_the_dynamic_linearized_row_of_their_ld() {
        use ModelChoice::{Dynamic, Finite};
        let fed = |cavitation, n_theta| {
            Some(FedFilm {
                cavitation,
                cells: (n_theta, 20),
            })
        };
        let mass_conserving = Cavitation::MassConserving;
        let rows = vec![
            row(Dynamic, None, 0.2, "linearized", vec![2.0]),
            row(Dynamic, None, 0.2, "monolithic", vec![1.0]),
            row(
                Finite,
                fed(mass_conserving, 360),
                0.2,
                "linearized",
                vec![600.0],
            ),
            row(Dynamic, None, 0.5, "linearized", vec![0.5, 0.4, 0.6]),
            row(Dynamic, None, 0.5, "monolithic", vec![0.25]),
            row(Finite, None, 0.5, "linearized", vec![2.0]),
            row(Finite, None, 0.5, "monolithic", vec![20.0]),
            row(
                Finite,
                fed(Cavitation::Reynolds, 90),
                0.5,
                "linearized",
                vec![5.0],
            ),
            row(
                Finite,
                fed(mass_conserving, 90),
                0.5,
                "linearized",
                vec![12.0],
            ),
        ];
        let table = markdown(&rows);
        assert_eq!(table.lines().count(), 2 + rows.len());
        // The ratio is to the Dynamic linearised row of the same L/D (0.5 s at 0.5, 2 s at
        // 0.2), not to the monolithic one nor to another L/D's.
        assert_eq!(
            columns(&table, "finite (fed, mass_conserving, 90 × 20)", "0.5"),
            ("–".into(), "24.0".into())
        );
        assert_eq!(
            columns(&table, "finite (fed, reynolds, 90 × 20)", "0.5"),
            ("–".into(), "10.0".into())
        );
        assert_eq!(
            columns(&table, "finite (fed, mass_conserving, 360 × 20)", "0.2"),
            ("–".into(), "300.0".into())
        );
        // The rows without a feed are unchanged: the Finite linearised row's overhead is
        // against the unfed Finite monolithic row.
        let finite = table
            .lines()
            .find(|line| line.starts_with("| finite | 0.5 | linearized |"))
            .unwrap();
        assert!(finite.ends_with("| 0.10 | 4.0 |"), "{finite}");
        assert!(table.contains("| dynamic | 0.5 | linearized | 0.5000 | 0.4000 |"));

        let csv = csv(&rows);
        assert!(csv.starts_with(
            "ld,model,coupling,median_wall_s,min_wall_s,rounds,steps,force_evaluations\n"
        ));
        assert!(csv.contains("\n0.5,finite,linearized,2.00000,"));
        assert!(csv.contains("\n0.5,\"finite (fed, reynolds, 90 × 20)\",linearized,5.00000,"));
    }
}

const TABLE_BEGIN: &str = "<!-- begin cosim bench table -->";
const TABLE_END: &str = "<!-- end cosim bench table -->";

/// `page` with the text between its table markers replaced by `table` (a page without them
/// gets them, and the table, at its top).
pub fn with_table(page: &str, table: &str) -> String {
    let marked = format!("{TABLE_BEGIN}\n{}\n{TABLE_END}", table.trim_end());
    match (page.find(TABLE_BEGIN), page.find(TABLE_END)) {
        (Some(begin), Some(end)) if begin < end => format!(
            "{}{marked}{}",
            &page[..begin],
            &page[end + TABLE_END.len()..]
        ),
        _ => format!("{marked}\n\n{page}"),
    }
}

#[cfg(test)]
mod page_tests {
    use super::with_table;

    #[test]
    fn the_table_is_replaced_and_the_notes_around_it_kept() {
        let first = with_table("Notes below.\n", "| a |\n");
        assert!(first.starts_with("<!-- begin cosim bench table -->\n| a |\n<!-- end"));
        assert!(first.ends_with("Notes below.\n"));
        let second = with_table(&first, "| b |");
        assert_eq!(second, first.replace("| a |", "| b |"));
    }
}
