//! What the coupling costs in accuracy: each coupling through the FMUs against the monolithic
//! run of the same models (one ODE, no FMI), relative RMS of the eccentricity vector over the
//! compared revolution; and, for `zoh`, a scan of the communication step.

use std::fmt::Write as _;

use super::{errors, run_case, Case, CaseCoupling, CaseResult, ModelChoice};
use crate::master::{Coupling, MasterError};
use lubejoint::physics::BearingGeometry;

/// The accuracy the study asks of a coupling: 0.5 % relative RMS in e.
pub const REQUIRED_ORBIT_ERROR: f64 = 5e-3;

/// A run counts as stable when fewer than this fraction of its communication steps reverse the
/// force increment. Measured: stable runs reverse at well under 0.1 % of their steps, `zoh`
/// beyond its limit at 20–85 % (the film's thin phases oscillate from step to step).
pub const STABLE_REVERSAL_FRACTION: f64 = 0.01;

/// One coupled run compared with the monolithic reference.
#[derive(Debug, Clone)]
pub struct FidelityRow {
    pub model: ModelChoice,
    pub ld: f64,
    pub coupling: &'static str,
    /// The fixed communication step of `zoh` [s]; `None` for the adaptive coupling.
    pub step_s: Option<f64>,
    /// Relative RMS in e over the compared revolution, or why there is none.
    pub orbit_error: Result<f64, String>,
    pub steps: usize,
    pub force_reversals: usize,
    pub wall_s: f64,
}

impl FidelityRow {
    /// Completed without the step-to-step force oscillation of an unstable coupling.
    pub fn stable(&self) -> bool {
        self.orbit_error.is_ok()
            && (self.force_reversals as f64) < STABLE_REVERSAL_FRACTION * self.steps as f64
    }

    fn accurate(&self) -> bool {
        self.stable() && matches!(self.orbit_error, Ok(e) if e < REQUIRED_ORBIT_ERROR)
    }
}

/// Compares the linearised coupling and `zoh` at each of `zoh_steps_s` (largest first; the
/// scan stops at the first stable step that meets [`REQUIRED_ORBIT_ERROR`], or before a step
/// that would need more than `max_zoh_steps` communication steps) with the monolithic run.
pub fn compare_couplings(
    template: &Case,
    model: ModelChoice,
    ld: f64,
    window_rad: (f64, f64),
    zoh_steps_s: &[f64],
    max_zoh_steps: usize,
    progress: &mut dyn FnMut(f64),
) -> Result<Vec<FidelityRow>, MasterError> {
    let mut case = template.clone();
    case.model = model;
    case.geometry = BearingGeometry::paper(ld);
    let with = |coupling: CaseCoupling| Case {
        coupling,
        ..case.clone()
    };
    let reference = run_case(&with(CaseCoupling::Monolithic), progress)?;
    let row = |coupling, step_s, run: Result<CaseResult, MasterError>| {
        let (orbit_error, steps, force_reversals, wall_s) = match run {
            Ok(r) => (
                errors::orbit_relative_rms(&r.samples, &reference.samples, window_rad)
                    .ok_or_else(|| "did not reach the compared revolution".to_string()),
                r.steps,
                r.force_reversals.unwrap_or(0),
                r.wall_s,
            ),
            // A collapse is this coupling's result at this step, not a failure of the study.
            Err(e @ MasterError::FilmCollapse { .. }) => (Err(e.to_string()), 0, 0, 0.0),
            Err(e) => return Err(e),
        };
        Ok(FidelityRow {
            model,
            ld,
            coupling,
            step_s,
            orbit_error,
            steps,
            force_reversals,
            wall_s,
        })
    };
    let linearized = run_case(
        &with(CaseCoupling::Fmi(Coupling::linearized_default())),
        progress,
    );
    let mut rows = vec![row("linearized", None, linearized)?];
    for &step_s in zoh_steps_s {
        if case.end_time_s() / step_s > max_zoh_steps as f64 {
            break;
        }
        let run = run_case(
            &with(CaseCoupling::Fmi(Coupling::ZeroOrderHold { step_s })),
            progress,
        );
        let zoh = row("zoh", Some(step_s), run)?;
        let done = zoh.accurate();
        rows.push(zoh);
        if done {
            break;
        }
    }
    Ok(rows)
}

/// `fidelity.csv`: one line per run.
pub fn csv(rows: &[FidelityRow]) -> String {
    let mut out = String::from(
        "ld,model,coupling,step_s,orbit_error_percent,steps,force_reversals,stable,wall_s\n",
    );
    for r in rows {
        writeln!(
            out,
            "{},{},{},{},{},{},{},{},{:.4}",
            r.ld,
            r.model.name(),
            r.coupling,
            r.step_s.map_or(String::new(), |h| format!("{h:e}")),
            r.orbit_error
                .as_ref()
                .map_or("collapse".into(), |e| format!("{:.4}", 100.0 * e)),
            r.steps,
            r.force_reversals,
            r.stable(),
            r.wall_s
        )
        .unwrap();
    }
    out
}

/// The report's section: the scan per case, then what it shows.
pub fn markdown(rows: &[FidelityRow]) -> String {
    let mut out = String::new();
    writeln!(
        out,
        "Each coupling through the FMUs against the monolithic run of the same models, relative \
RMS of the eccentricity vector over the compared revolution (requirement: < {:.1} %). `zoh` holds \
the force over a fixed step; its scan goes from large to small steps and stops at the first that \
is stable and meets the requirement. Stable: fewer than {:.0} % of the communication steps reverse \
the force increment (ΔF_n · ΔF_n−1 < 0).\n",
        100.0 * REQUIRED_ORBIT_ERROR,
        100.0 * STABLE_REVERSAL_FRACTION
    )
    .unwrap();
    writeln!(
        out,
        "| model | L/D | coupling | step [s] | e error [%] | communication steps | force reversals | stable | wall [s] |"
    )
    .unwrap();
    writeln!(out, "|---|---|---|---|---|---|---|---|---|").unwrap();
    for r in rows {
        let error = match &r.orbit_error {
            Ok(e) => format!("{:.3}", 100.0 * e),
            Err(_) => "collapse".into(),
        };
        writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {:.2} |",
            r.model.name(),
            r.ld,
            r.coupling,
            r.step_s.map_or("adaptive".into(), |h| format!("{h:.0e}")),
            error,
            r.steps,
            r.force_reversals,
            if r.stable() { "yes" } else { "no" },
            r.wall_s
        )
        .unwrap();
    }
    writeln!(out).unwrap();
    let mut cases: Vec<(ModelChoice, f64)> = rows.iter().map(|r| (r.model, r.ld)).collect();
    cases.dedup();
    for (model, ld) in cases {
        let scan: Vec<&FidelityRow> = rows
            .iter()
            .filter(|r| r.model == model && r.ld == ld && r.coupling == "zoh")
            .collect();
        let stable = scan.iter().find(|r| r.stable());
        let accurate = scan.iter().find(|r| r.accurate());
        let linearized = rows
            .iter()
            .find(|r| r.model == model && r.ld == ld && r.coupling == "linearized");
        let smallest = scan
            .iter()
            .filter_map(|r| r.step_s)
            .fold(f64::INFINITY, f64::min);
        let step_text = |r: Option<&&FidelityRow>| {
            r.and_then(|r| r.step_s).map_or(
                format!("below {smallest:.0e} s (the smallest step scanned)"),
                |h| format!("{h:.0e} s"),
            )
        };
        writeln!(
            out,
            "- {} at L/D = {ld}: largest stable `zoh` step {}; largest meeting {:.1} %: {}{}; \
`linearized`: {} steps.",
            model.name(),
            step_text(stable),
            100.0 * REQUIRED_ORBIT_ERROR,
            step_text(accurate),
            accurate.map_or(String::new(), |r| format!(" ({} steps)", r.steps)),
            linearized.map_or("–".into(), |r| r.steps.to_string()),
        )
        .unwrap();
    }
    writeln!(
        out,
        "\nA `zoh` run that completes is not yet stable: above the explicit limit of the squeeze \
damping (h ≈ 2m/C at the thinnest film) the held force oscillates from step to step while the \
film is thin, which the reversal count shows and the orbit error alone can hide. The scan skips \
steps that would need too many communication steps for the model's cost (noted as missing)."
    )
    .unwrap();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn zoh(step_s: f64, error: f64, steps: usize, force_reversals: usize) -> FidelityRow {
        FidelityRow {
            model: ModelChoice::Dynamic,
            ld: 0.5,
            coupling: "zoh",
            step_s: Some(step_s),
            orbit_error: Ok(error),
            steps,
            force_reversals,
            wall_s: 0.0,
        }
    }

    #[test]
    fn a_run_that_oscillates_is_not_stable_however_small_its_error() {
        // 20 % of the steps reverse the force: unstable even at 0.2 % orbit error (the case
        // measured at 1e-7 s in the study); 0 reversals and 0.001 %: stable and accurate.
        let oscillating = zoh(1e-7, 0.002, 1000, 200);
        assert!(!oscillating.stable() && !oscillating.accurate());
        let smooth = zoh(5e-8, 1e-5, 2000, 0);
        assert!(smooth.stable() && smooth.accurate());
        let collapsed = FidelityRow {
            orbit_error: Err("collapse".into()),
            ..zoh(2e-5, 0.0, 0, 0)
        };
        assert!(!collapsed.stable());
        let summary = markdown(&[collapsed, oscillating, smooth]);
        assert!(
            summary.contains("largest stable `zoh` step 5e-8 s"),
            "{summary}"
        );
    }
}
