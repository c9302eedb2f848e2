//! Derived outputs of a solved pressure field, and the field itself for plotting.

use super::assemble::{apply, cell, force, Columns};
use super::mesh::{AxialMesh, ThetaMesh};
use super::supply::{self, SupplyCells};
use crate::physics::{BearingGeometry, FilmOutput};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};

/// A pressure field on the FVM mesh, for plotting.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PressureField {
    /// θ of the cell centres in the bearing frame, counter-clockwise from +X [rad],
    /// ascending in [0, 2π).
    pub theta_rad: Vec<f64>,
    /// z of the cell centres [m], ascending in (−L/2, L/2).
    pub z_m: Vec<f64>,
    /// Gauge pressure [Pa]: `pressure_pa[i * z_m.len() + j]` is at (`theta_rad[i]`, `z_m[j]`).
    pub pressure_pa: Vec<f64>,
}

/// The line-of-centres frame of one evaluation: unit vector toward h_min in the bearing frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(super) struct LineOfCentres {
    pub cos_phi: f64,
    pub sin_phi: f64,
}

impl LineOfCentres {
    /// θ (bearing frame, wrapped to [0, 2π)) of the line-of-centres angle ψ.
    pub fn theta(self, psi: f64) -> f64 {
        let theta = (psi + self.sin_phi.atan2(self.cos_phi) + PI).rem_euclid(TAU);
        if theta >= TAU {
            0.0
        } else {
            theta
        }
    }

    /// Bearing-frame vector of line-of-centres components (r, t).
    pub fn rotate_to_bearing(self, local: [f64; 2]) -> Vector2<f64> {
        Vector2::new(
            self.cos_phi * local[0] - self.sin_phi * local[1],
            self.sin_phi * local[0] + self.cos_phi * local[1],
        )
    }
}

/// Everything `outputs` needs about the evaluated state.
pub(super) struct State<'a> {
    pub geometry: &'a BearingGeometry,
    pub mesh: &'a ThetaMesh,
    pub axial: &'a AxialMesh,
    pub coef: &'a Columns,
    pub supply: &'a SupplyCells,
    pub frame: LineOfCentres,
    pub e: Vector2<f64>,
    pub omega: f64,
    /// p solves A p = b exactly on its free cells and is 0 on the others (Reynolds; not Clip,
    /// whose p⁺ does not).
    pub solves_free_system: bool,
}

/// Force, p_max, the positive zone, friction torque and power loss of the field `p`
/// (`ax` is scratch for A·p).
///
/// Friction: the shear stress of the Couette–Poiseuille profile at the journal surface,
/// τ = μωR/h + (h/2R) ∂p/∂θ, integrated over the whole surface with a full film (Petroff's
/// assumption, also in the cavitated zone). The Couette part integrates exactly,
/// ∫dθ/h = 2π/√(c² − |e|²); integrating the pressure part by parts (p periodic) turns it into
/// (e × F)/2. So the torque of the film on the journal is
///   T = −μωR³L·2π/√(c² − |e|²) − (e_x F_y − e_y F_x)/2.
/// Power loss: the viscous dissipation of the same profile, ∫∫[μω²R²/h + h³|∇p|²/(12μ)] dA
/// = μω²R³L·2π/√(c² − |e|²) + R/(12μ)·pᵀA p (the discrete Dirichlet energy, its wall links
/// taken as d t (p − p_a)²), ≥ 0 by construction; for the complementarity solution it equals
/// −Tω − F·v − p_a Q_side (energy balance: the oil leaving through the ends does the work
/// p_a Q_side against the ambient pressure; a supply at a pressure above zero adds the work it
/// does, and its grooves' own dissipation is not counted).
///
/// Pressures are gauge above the cavitation pressure: p_max and the positive zone are those of
/// the field as solved, which with the ends at p_a > 0 includes p_a where the film is full.
pub(super) fn outputs(state: &State, p: &[f64], ax: &mut Vec<f64>) -> FilmOutput {
    let g = state.geometry;
    let (r, l, c, mu) = (g.radius_m(), g.length_m, g.clearance_m, g.viscosity_pa_s);
    let m = state.axial.m;
    let n = state.mesh.n;
    let e_norm = state.e.norm();
    let force_n = state
        .frame
        .rotate_to_bearing(force(state.coef, state.axial, p));

    // p_max over all cells; its θ is that of its column centre.
    let (mut p_max, mut k_max) = (0.0, None);
    for (idx, &value) in p.iter().enumerate() {
        if value > p_max {
            p_max = value;
            k_max = Some(idx / m);
        }
    }
    let theta_min_film = state.frame.theta(ThetaMesh::psi_min_film());
    let p_max_angle_rad = k_max.map_or(theta_min_film, |k| state.frame.theta(state.mesh.centre[k]));

    // Positive zone on the mid-plane row (the folded row nearest z = 0): the run of positive
    // cells around the mid-plane maximum, bounded by the outer faces of its end cells.
    let mid = |k: usize| p[cell(k, m - 1, m)];
    let (theta_1_rad, theta_2_rad) = match (0..n).max_by(|&a, &b| mid(a).total_cmp(&mid(b))) {
        Some(top) if mid(top) > 0.0 => {
            let mut start = top;
            let mut count = 1;
            while count < n && mid((start + n - 1) % n) > 0.0 {
                start = (start + n - 1) % n;
                count += 1;
            }
            let mut end = top;
            while count < n && mid((end + 1) % n) > 0.0 {
                end = (end + 1) % n;
                count += 1;
            }
            if count == n {
                // Full film: the zone starts (and ends) at the maximum film, ψ = 0.
                let theta = state.frame.theta(0.0);
                (theta, theta)
            } else {
                (
                    state.frame.theta(state.mesh.face[start]),
                    state.frame.theta(state.mesh.face[end + 1]),
                )
            }
        }
        _ => (theta_min_film, theta_min_film),
    };

    let root = ((c - e_norm) * (c + e_norm)).sqrt();
    let couette = mu * state.omega * r.powi(3) * l * TAU / root;
    let cross = state.e.x * force_n.y - state.e.y * force_n.x;
    let friction_torque_n_m = -couette - 0.5 * cross;
    let quadratic = if state.solves_free_system {
        // A p = b on the free cells and p = 0 on the others, so pᵀA p = pᵀb (no product).
        let coef = state.coef;
        p.chunks_exact(m)
            .enumerate()
            .map(|(k, column)| {
                let weighted: f64 = column
                    .iter()
                    .zip(&state.axial.weight)
                    .map(|(p, w)| p * w)
                    .sum();
                weighted * coef.column_source(k) + end_sum(state.axial, column) * coef.end_source(k)
            })
            .sum::<f64>()
    } else {
        ax.resize(p.len(), 0.0);
        apply(state.coef, state.axial, p, ax);
        p.iter().zip(ax.iter()).map(|(a, b)| a * b).sum::<f64>()
    };
    // pᵀ A_full p = 2 pᵀ A_folded p.
    let corrections = supply::energy_correction(state.supply, state.coef, state.axial, p)
        + end_energy_correction(state.coef, state.axial, p);
    let energy: f64 = 2.0 * (quadratic + corrections);
    let power_loss_w = couette * state.omega + r / (12.0 * mu) * energy.max(0.0);

    FilmOutput {
        force_n,
        eps: e_norm / c,
        h_min_m: c - e_norm,
        p_max_pa: p_max,
        p_max_angle_rad,
        theta_1_rad,
        theta_2_rad,
        friction_torque_n_m,
        power_loss_w,
        // Filled by the caller (flows.rs, `film_measures`).
        side_flow_m3_s: 0.0,
        supply_flow_m3_s: 0.0,
        film_volume_m3: 0.0,
        cavitated_area_fraction: 0.0,
    }
}

/// Σ_j t_j p_j of one column (t the axial row sums: the pressure at the wall conductance).
fn end_sum(axial: &AxialMesh, column: &[f64]) -> f64 {
    column.iter().zip(&axial.row_sum).map(|(p, t)| p * t).sum()
}

/// What pᵀA p needs with the ends at p_a: a wall link carries d t (p − p_a)², not the d t p²
/// that A holds, so add d t (p_a² − 2 p p_a) (0 when p_a = 0).
fn end_energy_correction(coef: &Columns, axial: &AxialMesh, p: &[f64]) -> f64 {
    let p_a = coef.ambient_pa;
    if p_a == 0.0 {
        return 0.0;
    }
    let t_sum: f64 = axial.row_sum.iter().sum();
    p.chunks_exact(axial.m)
        .zip(&coef.d)
        .map(|(column, d)| d * p_a * (p_a * t_sum - 2.0 * end_sum(axial, column)))
        .sum()
}

/// How much oil the clearance holds and how much of it is cavitated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct FilmMeasures {
    pub volume_m3: f64,
    pub cavitated_area_fraction: f64,
}

/// The oil volume R Σ θ ∫h dψ dz and the cavitated area fraction, with each cell's film
/// fraction from `fill(cell)` (θ < 1 counts as cavitated); h at the evaluated state.
pub(super) fn film_measures(state: &State, fill: impl Fn(usize) -> f64) -> FilmMeasures {
    let mesh = state.mesh;
    let axial = state.axial;
    let m = axial.m;
    let (c, e_r) = (state.geometry.clearance_m, state.e.norm());
    let (mut volume, mut cavitated) = (0.0, 0.0);
    for k in 0..mesh.n {
        let width = mesh.face[k + 1] - mesh.face[k];
        // ∫ h dψ over the cell, h = c + e_r cos ψ in the line-of-centres frame.
        let h_integral = c * width + e_r * (mesh.sin_face[k + 1] - mesh.sin_face[k]);
        for (j, w) in axial.weight.iter().enumerate() {
            let theta = fill(cell(k, j, m));
            volume += w * theta * h_integral;
            if theta < 1.0 {
                cavitated += w * width;
            }
        }
    }
    let weights: f64 = axial.weight.iter().sum();
    // Folded half → whole length: Σ_j 2 w_j dz = L.
    FilmMeasures {
        volume_m3: 2.0 * axial.dz * state.geometry.radius_m() * volume,
        cavitated_area_fraction: cavitated / (TAU * weights),
    }
}

/// The full (unfolded) field, θ rotated to ascend from [0, 2π).
pub(super) fn pressure_field(
    mesh: &ThetaMesh,
    axial: &AxialMesh,
    frame: LineOfCentres,
    p: &[f64],
) -> PressureField {
    let n = mesh.n;
    let m = axial.m;
    let n_z = axial.n_z;
    let theta: Vec<f64> = (0..n).map(|k| frame.theta(mesh.centre[k])).collect();
    let first = (0..n)
        .min_by(|&a, &b| theta[a].total_cmp(&theta[b]))
        .unwrap_or(0);
    let mut theta_rad = Vec::with_capacity(n);
    let mut pressure_pa = Vec::with_capacity(n * n_z);
    for i in 0..n {
        let k = (first + i) % n;
        theta_rad.push(theta[k]);
        for j in 0..n_z {
            pressure_pa.push(p[cell(k, j.min(n_z - 1 - j), m)]);
        }
    }
    PressureField {
        theta_rad,
        z_m: axial.z_centre.clone(),
        pressure_pa,
    }
}
