//! Side leakage and supply flow of a solved field (docs/theory.md).
//!
//! Both are sums of the discrete operator's own face fluxes, so they balance its equations
//! exactly. In the units of A p (a volume flow times 12μ/R), over the folded half:
//!
//! * side: Σ_k d_k Σ_j t_j (p_kj − p_a), where t_j are the row sums of the folded axial
//!   operator (zero but for the end row, whose wall conductance carries the flow through
//!   z = ±L/2) and p_a the ambient pressure at the ends: oil leaves where p > p_a and enters
//!   through the ends where p < p_a (a cavitated cell next to an end at p_a > 0 draws oil);
//! * supply: the pressure flow through the cut links, Σ w_j s_k (p_supply − p_kj); plus the
//!   Couette flow the prescribed columns pass on, 6μωΔz Σ w_j (h at their downstream face −
//!   h upstream); plus what the cavitated cells hand back. With the Reynolds condition p = 0
//!   there, and the full-film Couette term leaves a residual r = (A p)_c − b_c ≥ 0 (its
//!   squeeze part aside): the flow that full film would have to create, which a real,
//!   striated film does not carry. That excess is oil the supply does not have to deliver, so
//!   it is counted there: supply − side is then the rate of change of the full film's volume,
//!   zero in a steady state.
//!
//! Flow out of the grooves' own ends is not included: it depends on the groove's depth and on
//! whether its ends are closed, which the film model does not know. Without a supply the
//! supply flow is 0 and nothing balances the side leakage: the periodic p ≥ 0 film does not
//! conserve mass. Clip (p = max(0, p_linear)) does not satisfy the discrete equations next to
//! its clipped cells, so there the two flows balance only approximately.

use super::assemble::{apply, cell, source, Columns, Frame};
use super::mesh::{AxialMesh, ThetaMesh};
use super::supply::SupplyCells;

/// Flows of one solved field [m³/s].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Flows {
    /// Out through both ends.
    pub side_m3_s: f64,
    /// In through the supply.
    pub supply_m3_s: f64,
}

/// The flows of the field `p` solved on `coef` (supply terms included); `ax` is scratch.
pub(super) fn flows(
    coef: &Columns,
    axial: &AxialMesh,
    mesh: &ThetaMesh,
    frame: &Frame,
    layout: &SupplyCells,
    p: &[f64],
    ax: &mut Vec<f64>,
) -> Flows {
    let (n, m) = (mesh.n, axial.m);
    // Folded half → whole film, and A units → m³/s.
    let scale = 2.0 * frame.radius_m / (12.0 * frame.viscosity_pa_s);
    let ambient = coef.ambient_pa;
    let side: f64 = p
        .chunks_exact(m)
        .zip(&coef.d)
        .map(|(column, d)| {
            d * column
                .iter()
                .zip(&axial.row_sum)
                .map(|(p, t)| (p - ambient) * t)
                .sum::<f64>()
        })
        .sum();
    if !layout.active {
        return Flows {
            side_m3_s: scale * side,
            supply_m3_s: 0.0,
        };
    }
    ax.resize(p.len(), 0.0);
    apply(coef, axial, p, ax);
    let weights: f64 = axial.weight.iter().sum();
    let couette = |k: usize| {
        6.0 * frame.viscosity_pa_s
            * frame.omega
            * frame.e_r
            * (mesh.cos_face[k + 1] - mesh.cos_face[k])
            * axial.dz
    };
    let mut supply = 0.0;
    for k in 0..n {
        if layout.is_prescribed(k) {
            supply += weights * couette(k);
            continue;
        }
        for j in 0..m {
            let c = cell(k, j, m);
            let w = axial.weight[j];
            supply += w * coef.supply[k] * (layout.pressure_pa - p[c]);
            if p[c] <= 0.0 {
                // r less its squeeze part: the squeeze of a cavitated cell is taken up by
                // the gas, not by the supply.
                let squeeze = -w * coef.beta[k] - w * couette(k);
                let r = ax[c] - source(coef, axial, c);
                supply += r + squeeze;
            }
        }
    }
    Flows {
        side_m3_s: scale * side,
        supply_m3_s: scale * supply,
    }
}
