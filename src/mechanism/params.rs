//! Slider–crank parameters (docs/theory.md section 3, paper Tables 1–2).

use serde::{Deserialize, Serialize};

/// Where gravity points. The paper's Eq. 25 puts it along the slider axis (+X).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum GravityDirection {
    /// Along +X, the slider axis (paper default).
    #[default]
    AlongX,
    /// Along −Y, perpendicular to the slider axis.
    MinusY,
    /// No gravity.
    Off,
}

/// How the crank is driven.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum CrankDrive {
    /// No torque (τ = 0); the crank starts at `initial_speed_rad_s` and runs freely.
    Free { initial_speed_rad_s: f64 },
    /// The crank turns at exactly `speed_rad_s`; the torque this needs is an output.
    ConstantSpeed { speed_rad_s: f64 },
}

impl Default for CrankDrive {
    fn default() -> Self {
        CrankDrive::Free {
            initial_speed_rad_s: 250.0,
        }
    }
}

impl CrankDrive {
    /// Crank speed at t = 0 [rad/s].
    pub fn initial_speed_rad_s(&self) -> f64 {
        match *self {
            CrankDrive::Free {
                initial_speed_rad_s,
            } => initial_speed_rad_s,
            CrankDrive::ConstantSpeed { speed_rad_s } => speed_rad_s,
        }
    }
}

/// Mechanism parameters. Lengths [m], masses [kg], inertias [kg·m²].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// Crank length r (pivot O to crank pin B) [m].
    pub crank_length_m: f64,
    /// Connecting-rod length l (crank pin B to piston-pin journal P) [m].
    pub rod_length_m: f64,
    /// Distance a from B to the rod's centre of mass, along the rod [m].
    pub rod_com_distance_m: f64,
    /// Crank moment of inertia J_c about the pivot (crank CoM at the pivot) [kg·m²].
    pub crank_inertia_kg_m2: f64,
    /// Rod moment of inertia J_r about its centre of mass [kg·m²].
    pub rod_inertia_kg_m2: f64,
    /// Crank mass m_c [kg]. Its CoM is at the pivot, so it only enters through J_c; kept
    /// because the paper lists it and an FMU may report it.
    pub crank_mass_kg: f64,
    /// Rod mass m_r [kg].
    pub rod_mass_kg: f64,
    /// Slider mass m_s [kg].
    pub slider_mass_kg: f64,
    /// Gravity magnitude g [m/s²] (≥ 0; ignored when `gravity_direction` is `Off`).
    pub gravity_m_s2: f64,
    pub gravity_direction: GravityDirection,
    pub drive: CrankDrive,
}

impl Default for Parameters {
    /// The paper's mechanism (Table 1) with the docs/theory.md defaults: free crank at 250 rad/s,
    /// g = 9.81 m/s² along +X.
    fn default() -> Self {
        Self {
            crank_length_m: 0.0508,
            rod_length_m: 0.2032,
            rod_com_distance_m: 0.0508,
            crank_inertia_kg_m2: 0.006,
            rod_inertia_kg_m2: 0.010,
            crank_mass_kg: 0.80,
            rod_mass_kg: 1.36,
            slider_mass_kg: 0.91,
            gravity_m_s2: 9.81,
            gravity_direction: GravityDirection::AlongX,
            drive: CrankDrive::default(),
        }
    }
}

/// A parameter that fails [`Parameters::validate`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("mechanism parameter {name} = {value} is invalid: {reason}")]
pub struct InvalidParameter {
    pub name: &'static str,
    pub value: f64,
    pub reason: &'static str,
}

impl InvalidParameter {
    /// The parameter's name as the SliderCrank FMU and the case file spell it (`name` is the
    /// symbol of the equations).
    pub fn variable_name(&self) -> &'static str {
        match self.name {
            "r" => "crank_length",
            "l" => "rod_length",
            "a" => "rod_com",
            "J_c" => "crank_inertia",
            "J_r" => "rod_inertia",
            "m_c" => "crank_mass",
            "m_r" => "rod_mass",
            "m_s" => "slider_mass",
            "crank speed" => "crank_speed_0",
            other => other,
        }
    }
}

impl Parameters {
    /// Rejects non-finite values, non-positive lengths, masses and inertias, negative gravity,
    /// a rod not longer than the crank (the mechanism would lock), and a CoM outside the rod.
    pub fn validate(&self) -> Result<(), InvalidParameter> {
        let positive = [
            ("r", self.crank_length_m),
            ("l", self.rod_length_m),
            ("J_c", self.crank_inertia_kg_m2),
            ("J_r", self.rod_inertia_kg_m2),
            ("m_c", self.crank_mass_kg),
            ("m_r", self.rod_mass_kg),
            ("m_s", self.slider_mass_kg),
        ];
        for (name, value) in positive {
            if !value.is_finite() || value <= 0.0 {
                return Err(InvalidParameter {
                    name,
                    value,
                    reason: "must be finite and > 0",
                });
            }
        }
        if self.rod_length_m <= self.crank_length_m {
            return Err(InvalidParameter {
                name: "l",
                value: self.rod_length_m,
                reason: "must be longer than the crank r",
            });
        }
        let a = self.rod_com_distance_m;
        if !a.is_finite() || a < 0.0 || a > self.rod_length_m {
            return Err(InvalidParameter {
                name: "a",
                value: a,
                reason: "must be finite and within the rod, 0 <= a <= l",
            });
        }
        if !self.gravity_m_s2.is_finite() || self.gravity_m_s2 < 0.0 {
            return Err(InvalidParameter {
                name: "g",
                value: self.gravity_m_s2,
                reason: "must be finite and >= 0",
            });
        }
        let speed = self.drive.initial_speed_rad_s();
        if !speed.is_finite() {
            return Err(InvalidParameter {
                name: "crank speed",
                value: speed,
                reason: "must be finite",
            });
        }
        Ok(())
    }

    /// Gravity's acceleration vector [m/s²] in the mechanism frame.
    pub fn gravity_vector_m_s2(&self) -> [f64; 2] {
        match self.gravity_direction {
            GravityDirection::AlongX => [self.gravity_m_s2, 0.0],
            GravityDirection::MinusY => [0.0, -self.gravity_m_s2],
            GravityDirection::Off => [0.0, 0.0],
        }
    }
}
