//! The oil supply as a Dirichlet condition p = p_supply on the θ mesh (docs/theory.md).
//!
//! A supply is a set of arcs [a, a + w] in ψ, each the full length (a zero-width arc is the
//! axial line through the maximum film). A θ column whose centre lies on an arc is
//! *prescribed*: p = p_supply there. A θ link between centres ψ_k < ψ_k+1 that an arc edge
//! crosses is *cut*: each free end couples to its nearest edge instead of to the other centre,
//! at its own distance δ, with conductance g·Δψ/δ (g the link's conductance over the centre
//! distance Δψ, i.e. the same face value of h³). This is the Shortley–Weller treatment of a
//! boundary between nodes. It is why F stays continuous while grooves fixed in the bearing
//! slide through a mesh that turns with the line of centres: as an edge approaches a centre,
//! δ → 0 and that cell's pressure tends to p_supply, the value it takes once prescribed, while
//! its neighbour's coupling g·Δψ/δ has become exactly g, its link to a prescribed cell.
//!
//! A prescribed column is decoupled (its links are cut, no axial or source term) and keeps
//! only w_j s (p − p_supply) = 0 with a positive s of the cell's own scale, so the folded system
//! stays symmetric positive definite and every solver and derivative handles it unchanged.

use super::assemble::{cell, Columns, Perturbation};
use super::field::LineOfCentres;
use super::mesh::{AxialMesh, ThetaMesh};
use crate::physics::Supply;
use std::f64::consts::{PI, TAU};

/// A centre within this fraction of a uniform cell of an arc is on it. Bounds the supply
/// conductance by g/TOUCH; the pressure of a cell that close differs from p_supply by about
/// TOUCH relative, which is the size of the only (rounding-like) step F takes as it becomes
/// prescribed.
const TOUCH: f64 = 1e-6;

/// The supply arcs of one evaluation, in the line-of-centres angle ψ.
#[derive(Debug, Clone, Default)]
pub(super) struct Arcs {
    pub pressure_pa: f64,
    /// (start ψ in [0, 2π), width) of each arc [rad].
    arcs: Vec<(f64, f64)>,
    /// dψ_arc/dφ: how far the arcs move through the mesh per radian the line of centres
    /// turns. −1 for grooves fixed in the bearing on a mesh that turns with the line of
    /// centres, 0 for the max-film line; the tangential stiffness adds this times
    /// ∂F/∂(shift) (Perturbation::SupplyShift). (A mesh fixed in the bearing would swap them.)
    pub shift_per_turn: f64,
}

impl Arcs {
    /// Rebuilds the arcs of `supply` for the line of centres `dir` (in place, no allocation
    /// after the first call).
    pub fn rebuild(&mut self, supply: &Supply, dir: LineOfCentres) {
        self.arcs.clear();
        self.pressure_pa = supply.pressure_pa();
        self.shift_per_turn = if matches!(supply, Supply::AxialGrooves { .. }) {
            -1.0
        } else {
            0.0
        };
        match *supply {
            Supply::None => {}
            Supply::MaxFilmLine { .. } => self.arcs.push((0.0, 0.0)),
            Supply::AxialGrooves {
                count,
                angle_rad,
                width_rad,
                ..
            } => {
                let phi = dir.sin_phi.atan2(dir.cos_phi);
                for i in 0..count {
                    let centre_theta = angle_rad + TAU * i as f64 / count as f64;
                    // ψ = θ − φ − π (docs/theory.md section 1).
                    let start = (centre_theta - 0.5 * width_rad - phi - PI).rem_euclid(TAU);
                    self.arcs.push((start, width_rad));
                }
            }
        }
    }

    pub fn is_empty(&self) -> bool {
        self.arcs.is_empty()
    }

    /// Copies of the arcs shifted by −2π, 0, 2π (so that intervals up to 2π + a cell are
    /// covered without wrapping logic), as (start, end).
    fn copies(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.arcs.iter().flat_map(|&(a, w)| {
            [-TAU, 0.0, TAU]
                .into_iter()
                .map(move |shift| (a + shift, a + shift + w))
        })
    }
}

/// A cut θ link (between centre k = `link` and the next).
#[derive(Debug, Clone, Copy)]
struct Cut {
    link: usize,
    /// Distance from centre k to the first edge in the link, when k is free [rad].
    left: Option<f64>,
    /// Distance from the last edge in the link to centre k + 1, when k + 1 is free [rad].
    right: Option<f64>,
    /// The link's regular conductance (base coefficients only; kept for the derivatives).
    g: f64,
}

/// Which cells are prescribed and which links are cut, for the current mesh and arcs.
#[derive(Debug, Clone, Default)]
pub(super) struct SupplyCells {
    pub active: bool,
    pub pressure_pa: f64,
    /// Per θ column.
    pub prescribed: Vec<bool>,
    cuts: Vec<Cut>,
    /// Per θ link (centre k to k + 1): whether it is cut.
    cut_link: Vec<bool>,
}

impl SupplyCells {
    /// Whether θ column k is held at the supply pressure.
    #[inline]
    pub fn is_prescribed(&self, k: usize) -> bool {
        self.active && self.prescribed[k]
    }

    /// Whether the θ link from centre k to k + 1 is cut (a supply edge lies on it, or one
    /// of its ends is prescribed).
    #[inline]
    pub fn is_cut(&self, link: usize) -> bool {
        self.active && self.cut_link[link]
    }
}

/// Finds the prescribed columns and cut links of `arcs` on `mesh` and writes the supply terms
/// into `coef` (already filled without a supply). `dz` is the axial cell height [m].
pub(super) fn impose(
    layout: &mut SupplyCells,
    arcs: &Arcs,
    mesh: &ThetaMesh,
    dz: f64,
    coef: &mut Columns,
) {
    let n = mesh.n;
    layout.active = !arcs.is_empty();
    layout.pressure_pa = arcs.pressure_pa;
    layout.prescribed.clear();
    layout.prescribed.resize(n, false);
    layout.cuts.clear();
    layout.cut_link.clear();
    layout.cut_link.resize(n, false);
    if !layout.active {
        return;
    }
    let touch = TOUCH * TAU / n as f64;
    for (k, flag) in layout.prescribed.iter_mut().enumerate() {
        // The centres of a mesh fixed in the bearing run over any 2π window; the copies of
        // the arcs cover [−2π, 4π), so measure from [0, 2π).
        let psi = mesh.centre[k].rem_euclid(TAU);
        *flag = arcs
            .copies()
            .any(|(a, b)| a - touch <= psi && psi <= b + touch);
    }
    for k in 0..n {
        let next = (k + 1) % n;
        let lo = mesh.centre[k].rem_euclid(TAU);
        let hi = lo + mesh.gap(k);
        let (mut first, mut last) = (f64::INFINITY, f64::NEG_INFINITY);
        for (a, b) in arcs.copies() {
            if b >= lo - touch && a <= hi + touch {
                first = first.min(a);
                last = last.max(b);
            }
        }
        let (free_k, free_next) = (!layout.prescribed[k], !layout.prescribed[next]);
        if first.is_infinite() && free_k && free_next {
            continue;
        }
        layout.cuts.push(Cut {
            link: k,
            left: free_k.then_some(first - lo),
            right: free_next.then_some(hi - last),
            g: coef.g[k],
        });
    }
    coef.supply_pressure_pa = arcs.pressure_pa;
    for cut in &layout.cuts {
        layout.cut_link[cut.link] = true;
        let gap = mesh.gap(cut.link);
        if let Some(delta) = cut.left {
            coef.supply[cut.link] += cut.g * gap / delta;
        }
        if let Some(delta) = cut.right {
            coef.supply[(cut.link + 1) % n] += cut.g * gap / delta;
        }
        coef.g[cut.link] = 0.0;
    }
    for k in (0..n).filter(|&k| layout.prescribed[k]) {
        // Any s > 0 gives p = p_supply; one of the size of the cell's own axial diagonal
        // keeps the scales the solver's tolerances see unchanged.
        coef.supply[k] = 4.0 * coef.d[k] / dz;
        coef.d[k] = 0.0;
        coef.beta[k] = 0.0;
    }
}

/// Turns the derivative coefficients `dcoef` (filled without a supply, along `direction`)
/// into those of the supplied system of `layout`, with the cut links and prescribed cells held
/// fixed (the one-sided derivative, as for the cavitated set).
pub(super) fn impose_derivative(
    layout: &SupplyCells,
    mesh: &ThetaMesh,
    direction: Perturbation,
    dcoef: &mut Columns,
) {
    if !layout.active {
        return;
    }
    let n = mesh.n;
    dcoef.supply_pressure_pa = layout.pressure_pa;
    let moving_mesh = direction == Perturbation::Radial;
    let edge_rate = if direction == Perturbation::SupplyShift {
        1.0
    } else {
        0.0
    };
    let centre_rate = |k: usize| {
        if moving_mesh {
            mesh.centre_rate[k]
        } else {
            0.0
        }
    };
    for cut in &layout.cuts {
        let (k, next) = (cut.link, (cut.link + 1) % n);
        let gap = mesh.gap(k);
        let dgap = if moving_mesh { mesh.gap_rate(k) } else { 0.0 };
        let dg = dcoef.g[k];
        // s = g Δψ/δ: ds = (dg Δψ + g dΔψ)/δ − g Δψ dδ/δ².
        let ds = |delta: f64, ddelta: f64| {
            (dg * gap + cut.g * dgap) / delta - cut.g * gap * ddelta / (delta * delta)
        };
        if let Some(delta) = cut.left {
            dcoef.supply[k] += ds(delta, edge_rate - centre_rate(k));
        }
        if let Some(delta) = cut.right {
            dcoef.supply[next] += ds(delta, centre_rate(next) - edge_rate);
        }
        dcoef.g[k] = 0.0;
    }
    for k in (0..n).filter(|&k| layout.prescribed[k]) {
        // p = p_supply there whatever s is: nothing of the cell's own equation moves.
        dcoef.supply[k] = 0.0;
        dcoef.d[k] = 0.0;
        dcoef.beta[k] = 0.0;
    }
}

/// What pᵀA p needs to become the film's Dirichlet energy with a supply: a cut link carries
/// w s (p − p_supply)², not the w s p² that A holds, and a prescribed column's own w s p² is
/// no flow at all (the groove's dissipation is not the film's).
pub(super) fn energy_correction(
    layout: &SupplyCells,
    coef: &Columns,
    axial: &AxialMesh,
    p: &[f64],
) -> f64 {
    if !layout.active {
        return 0.0;
    }
    let m = axial.m;
    let mut correction = 0.0;
    for k in 0..layout.prescribed.len() {
        for j in 0..m {
            let pc = p[cell(k, j, m)];
            let ws = axial.weight[j] * coef.supply[k];
            correction -= ws * pc * pc;
            if !layout.prescribed[k] {
                let dp = pc - layout.pressure_pa;
                correction += ws * dp * dp;
            }
        }
    }
    correction
}
