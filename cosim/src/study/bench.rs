//! `cosim bench`: wall time of each case co-simulated through the FMUs and monolithic, measured
//! side by side (rounds interleaved, so a busy machine slows every case alike), with the FMI
//! overhead (co-simulation / monolithic) and the Finite/Dynamic ratio.

use std::fmt::Write as _;

use super::{run_case, Case, CaseCoupling, ModelChoice};
use crate::master::{Coupling, MasterError};
use lubejoint::physics::BearingGeometry;

/// What to measure.
#[derive(Debug, Clone)]
pub struct BenchOptions {
    /// FMU paths, revolutions, sampling and tolerances of every case.
    pub template: Case,
    pub models: Vec<ModelChoice>,
    pub ratios: Vec<f64>,
    /// Runs of each case; the table reports the median.
    pub rounds: usize,
}

/// One case's timings over the rounds.
#[derive(Debug, Clone)]
pub struct BenchRow {
    pub model: ModelChoice,
    pub ld: f64,
    pub coupling: &'static str,
    pub wall_s: Vec<f64>,
    pub steps: usize,
    pub force_evaluations: usize,
}

impl BenchRow {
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

/// Runs every case `rounds` times, interleaved; `on_round` hears of each round's start.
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
                let row = BenchRow {
                    model,
                    ld,
                    coupling: name,
                    wall_s: Vec::new(),
                    steps: 0,
                    force_evaluations: 0,
                };
                rows.push((case, row));
            }
        }
    }
    for round in 0..options.rounds {
        on_round(round);
        for (case, row) in &mut rows {
            let result = run_case(case, &mut |_| {})?;
            row.wall_s.push(result.wall_s);
            row.steps = result.steps;
            row.force_evaluations = result.force_evaluations;
        }
    }
    Ok(rows.into_iter().map(|(_, row)| row).collect())
}

fn find<'a>(
    rows: &'a [BenchRow],
    model: ModelChoice,
    ld: f64,
    coupling: &str,
) -> Option<&'a BenchRow> {
    rows.iter()
        .find(|r| r.model == model && r.ld == ld && r.coupling == coupling)
}

/// The table: median wall time per case, the FMI overhead and the ratio to the Dynamic model.
pub fn markdown(rows: &[BenchRow]) -> String {
    let mut out = String::new();
    writeln!(
        out,
        "| model | L/D | coupling | median wall [s] | min [s] | steps | force evaluations | FMI overhead (÷ monolithic) | ratio to dynamic |"
    )
    .unwrap();
    writeln!(out, "|---|---|---|---|---|---|---|---|---|").unwrap();
    for r in rows {
        let overhead = (r.coupling != "monolithic")
            .then(|| find(rows, r.model, r.ld, "monolithic"))
            .flatten()
            .map_or("–".into(), |m| {
                format!("{:.2}", r.median_s() / m.median_s())
            });
        let to_dynamic = find(rows, ModelChoice::Dynamic, r.ld, r.coupling)
            .map_or("–".into(), |d| {
                format!("{:.1}", r.median_s() / d.median_s())
            });
        let min = r.wall_s.iter().copied().fold(f64::INFINITY, f64::min);
        writeln!(
            out,
            "| {} | {} | {} | {:.4} | {:.4} | {} | {} | {} | {} |",
            r.model.name(),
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

/// `bench.csv`: `ld,model,coupling,median_wall_s,min_wall_s,rounds,steps,force_evaluations`.
pub fn csv(rows: &[BenchRow]) -> String {
    let mut out =
        String::from("ld,model,coupling,median_wall_s,min_wall_s,rounds,steps,force_evaluations\n");
    for r in rows {
        let min = r.wall_s.iter().copied().fold(f64::INFINITY, f64::min);
        writeln!(
            out,
            "{},{},{},{:.5},{:.5},{},{},{}",
            r.ld,
            r.model.name(),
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

    #[test]
    fn median_of_odd_and_even_counts() {
        let row = |wall_s: Vec<f64>| BenchRow {
            model: ModelChoice::Dynamic,
            ld: 0.5,
            coupling: "monolithic",
            wall_s,
            steps: 0,
            force_evaluations: 0,
        };
        assert_eq!(row(vec![3.0, 1.0, 2.0]).median_s(), 2.0);
        assert_eq!(row(vec![4.0, 1.0, 2.0, 3.0]).median_s(), 2.5);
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
