//! The Finite model's options: what is accepted, and the error that names what is not.

use crate::physics::{Cavitation, FilmError, FiniteOptions, Supply, MAX_ACCURACY, MIN_ACCURACY};

/// Largest mesh accepted: the solver stores about n_theta · m² doubles (m = ⌈n_z/2⌉).
const MAX_STORAGE: usize = 100_000_000;
/// Largest ⌈n_z/2⌉ accepted.
const MAX_FOLDED_AXIAL: usize = 1024;

fn invalid(name: &'static str, value: f64, reason: &'static str) -> FilmError {
    FilmError::InvalidParameter {
        name,
        value,
        reason,
    }
}

impl FiniteOptions {
    /// Rejects fewer than 4 cells in either direction, a mesh too large to store, a
    /// non-finite or non-positive tolerance, a grading outside [0, 1), a negative or
    /// non-finite ambient pressure, or an initial fill outside [0, 1].
    pub fn validate(&self) -> Result<(), FilmError> {
        validate_supply(&self.supply)?;
        if self.n_theta < 4 {
            return Err(invalid(
                "n_theta",
                self.n_theta as f64,
                "must be at least 4",
            ));
        }
        if self.n_z < 4 {
            return Err(invalid("n_z", self.n_z as f64, "must be at least 4"));
        }
        let m = self.n_z.div_ceil(2);
        // The axial modes are a dense m × m eigenproblem, solved once.
        if m > MAX_FOLDED_AXIAL {
            return Err(invalid(
                "n_z",
                self.n_z as f64,
                "mesh too large (at most 2048)",
            ));
        }
        let too_big = self
            .n_theta
            .checked_mul(m)
            .and_then(|cells| cells.checked_mul(2 * m + 1))
            .is_none_or(|size| size > MAX_STORAGE);
        if too_big {
            return Err(invalid(
                "n_z",
                self.n_z as f64,
                "mesh too large (n_theta · n_z² must stay below about 2e8)",
            ));
        }
        if !self.tolerance.is_finite() || self.tolerance <= 0.0 {
            return Err(invalid(
                "tolerance",
                self.tolerance,
                "must be finite and > 0",
            ));
        }
        if !(0.0..1.0).contains(&self.theta_grading) {
            return Err(invalid(
                "theta_grading",
                self.theta_grading,
                "must be in [0, 1)",
            ));
        }
        if self.cavitation == Cavitation::MassConserving && self.theta_grading != 0.0 {
            return Err(invalid(
                "theta_grading",
                self.theta_grading,
                "must be 0 with mass_conserving (its cells are fixed in the bearing)",
            ));
        }
        if !(MIN_ACCURACY..=MAX_ACCURACY).contains(&self.accuracy) {
            return Err(invalid("accuracy", self.accuracy, "must be in [1e-4, 0.1]"));
        }
        if !(self.ambient_pressure_pa.is_finite() && self.ambient_pressure_pa >= 0.0) {
            return Err(invalid(
                "ambient_pressure",
                self.ambient_pressure_pa,
                "must be finite and >= 0 (gauge)",
            ));
        }
        if !(0.0..=1.0).contains(&self.initial_fill) {
            return Err(invalid(
                "initial_fill",
                self.initial_fill,
                "must be in [0, 1]",
            ));
        }
        Ok(())
    }
}

/// Rejects a negative or non-finite supply pressure, a groove count outside 1..=8, a
/// non-finite groove angle, and grooves of width ≤ 0 or so wide that they touch.
fn validate_supply(supply: &Supply) -> Result<(), FilmError> {
    if let Supply::AxialGrooves {
        count,
        angle_rad,
        width_rad,
        ..
    } = *supply
    {
        if !(1..=8).contains(&count) {
            return Err(invalid("groove_count", count as f64, "must be in 1..=8"));
        }
        if !angle_rad.is_finite() {
            return Err(invalid("groove_angle", angle_rad, "must be finite"));
        }
        // Equally spaced: they overlap (or leave no land) once w ≥ 2π/count.
        if !(width_rad > 0.0 && width_rad < std::f64::consts::TAU / count as f64) {
            return Err(invalid(
                "groove_width",
                width_rad,
                "must be > 0 and less than 2π/groove_count (grooves may not overlap)",
            ));
        }
    }
    let pressure = supply.pressure_pa();
    if !(pressure.is_finite() && pressure >= 0.0) {
        return Err(invalid(
            "supply_pressure",
            pressure,
            "must be finite and >= 0 (gauge)",
        ));
    }
    Ok(())
}
