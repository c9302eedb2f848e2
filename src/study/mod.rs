//! The paper's study: cases, the global error of its Eq. 26, tables, figures and the report.

mod case;
pub mod errors;
pub mod paper;
pub mod plots;

pub use case::{Case, CaseCoupling, CaseResult, Drive, Gravity, ModelChoice};

use std::time::Instant;

use crate::master::{self, MasterError};

/// Runs one case through the FMUs or monolithically; `progress` gets the simulated time [s].
pub fn run_case(case: &Case, progress: &mut dyn FnMut(f64)) -> Result<CaseResult, MasterError> {
    let start = Instant::now();
    match case.coupling {
        CaseCoupling::Fmi(coupling) => {
            let result = master::run(&case.cosimulation_setup(coupling), progress)?;
            Ok(CaseResult {
                samples: result.samples,
                steps: result.stats.accepted_steps,
                force_evaluations: result.stats.force_evaluations,
                wall_s: start.elapsed().as_secs_f64(),
            })
        }
        CaseCoupling::Monolithic => monolithic::run(case, progress, start),
    }
}

mod monolithic {
    use super::*;

    pub fn run(
        _case: &Case,
        _progress: &mut dyn FnMut(f64),
        _start: Instant,
    ) -> Result<CaseResult, MasterError> {
        Err(MasterError::Protocol(
            "monolithic runs are not wired yet".into(),
        ))
    }
}
