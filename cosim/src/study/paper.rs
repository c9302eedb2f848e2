//! The published numbers of Daniel, Machado & Cavalca (2016), set beside ours in the report.

use super::ModelChoice;

/// The L/D ratios of the paper's study (its Table 2).
pub const LENGTH_TO_DIAMETER: [f64; 5] = [0.2, 0.3, 0.4, 0.5, 1.0];

/// Global errors [%] (εx, εy, Fx, Fy) against the numerical solution: Tables 3–7.
pub fn global_error_percent(model: ModelChoice, ld: f64) -> Option<[f64; 4]> {
    let row = LENGTH_TO_DIAMETER
        .iter()
        .position(|x| (x - ld).abs() < 1e-9)?;
    let table: [[[f64; 4]; 5]; 3] = [
        // Gümbel
        [
            [71.4, 102.8, 91.7, 98.1],
            [71.4, 149.4, 26.8, 34.3],
            [72.0, 188.0, 12.6, 16.9],
            [71.8, 215.1, 7.9, 10.4],
            [67.6, 233.7, 3.1, 4.5],
        ],
        // Sommerfeld
        [
            [96.1, 95.3, 32.9, 39.2],
            [98.3, 101.8, 15.3, 17.4],
            [99.5, 110.1, 8.8, 9.5],
            [99.0, 135.0, 6.2, 6.9],
            [78.2, 652.0, 2.3, 7.4],
        ],
        // Proposed (our Dynamic)
        [
            [0.6, 14.4, 14.9, 15.3],
            [1.7, 11.2, 8.8, 9.1],
            [3.2, 10.5, 6.2, 5.9],
            [5.0, 12.0, 4.5, 4.0],
            [18.1, 23.6, 1.4, 1.6],
        ],
    ];
    let index = match model {
        ModelChoice::Gumbel => 0,
        ModelChoice::Sommerfeld => 1,
        ModelChoice::Dynamic => 2,
        ModelChoice::Finite => return None,
    };
    Some(table[index][row])
}

/// Table 8: the proposed model against a numerical solution of the short-bearing equation,
/// L/D = 0.2, global errors [%] (εx, εy, Fx, Fy).
pub const SHORT_BEARING_ERROR_PERCENT: [f64; 4] = [0.1, 5.23, 12.9, 12.4];

/// Table 9: wall time [s] of the paper's simulations (Core i7-3770K).
pub fn run_time_s(model: ModelChoice, ld: f64) -> Option<f64> {
    let row = LENGTH_TO_DIAMETER
        .iter()
        .position(|x| (x - ld).abs() < 1e-9)?;
    let times = match model {
        ModelChoice::Gumbel => [77.5, 61.8, 58.7, 59.0, 58.0],
        ModelChoice::Sommerfeld => [63.0, 60.0, 58.0, 60.2, 58.0],
        ModelChoice::Dynamic => [81.9, 76.2, 65.0, 63.1, 59.7],
        ModelChoice::Finite => [53906.0, 26040.0, 16365.0, 10316.0, 2971.0],
    };
    Some(times[row])
}
