//! The figures of one run (`cosim run --plots`): h_min, p_max and power loss over crank angle,
//! and the film pressure p(θ, z) over the unwrapped bearing surface at the instants of the
//! largest p_max and the thinnest film, as a colour map with a colour bar (θ in degrees
//! counter-clockwise from +X, z across the width).

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use super::plots::{engineering_figures, ensure_font, Curve, AXIS_DESC_FONT, TICK_LABEL_FONT};
use super::summary::summarize;
use super::{Case, ModelChoice};
use crate::master::CommunicationPoint;
use lubejoint::physics::finite::PressureField;
use lubejoint::physics::{FilmModel, Finite, Kinematics};

/// The finite-volume pressure field at the state of `point`, on the case's bearing and Finite
/// options (whatever model the run used: the field is the full Reynolds solution there).
pub fn pressure_field_at(case: &Case, point: &CommunicationPoint) -> Result<PressureField, String> {
    let mut finite = Finite::new(case.geometry, case.finite).map_err(|e| e.to_string())?;
    let kinematics = Kinematics::new(
        [point.e_m.x, point.e_m.y],
        [point.v_m_s.x, point.v_m_s.y],
        point.omega_rad_s,
    );
    finite.evaluate(&kinematics).map_err(|e| e.to_string())?;
    finite
        .pressure_field()
        .ok_or_else(|| "the finite-volume model kept no pressure field".to_string())
}

/// Viridis (perceptually uniform, readable with colour-vision deficiencies and in grey) at
/// `s` in [0, 1], interpolated between nine of its published anchor colours.
fn viridis(s: f64) -> RGBColor {
    const ANCHORS: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 81, 139),
        (44, 113, 142),
        (33, 144, 141),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ];
    let x = s.clamp(0.0, 1.0) * (ANCHORS.len() - 1) as f64;
    let i = (x.floor() as usize).min(ANCHORS.len() - 2);
    let f = x - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (ANCHORS[i], ANCHORS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Cell edges from ascending centres: midpoints, the ends at `lo` and `hi`.
fn edges(centres: &[f64], lo: f64, hi: f64) -> Vec<f64> {
    let mut out = vec![lo];
    out.extend(centres.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    out.push(hi);
    out
}

/// Draws `field` (bearing length `length_m`) to `path` as a PNG.
pub fn pressure_map(
    path: &Path,
    title: &str,
    field: &PressureField,
    length_m: f64,
) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| e.to_string();
    let (n_theta, n_z) = (field.theta_rad.len(), field.z_m.len());
    if n_theta == 0 || n_z == 0 || field.pressure_pa.len() != n_theta * n_z {
        return Err(format!(
            "a pressure field of {} values on {n_theta} × {n_z} cells",
            field.pressure_pa.len()
        ));
    }
    ensure_font()?;
    let p_max_mpa = field.pressure_pa.iter().fold(0.0f64, |m, p| m.max(*p)) * 1e-6;
    let scale = if p_max_mpa > 0.0 { p_max_mpa } else { 1.0 };
    let root = BitMapBackend::new(path, (1000, 420)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let (plot, bar) = root.split_horizontally(860);
    let half_mm = 0.5 * length_m * 1e3;
    let mut chart = ChartBuilder::on(&plot)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..360.0, -half_mm..half_mm)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("θ [deg] from +X, counter-clockwise")
        .y_desc("z [mm]")
        .axis_desc_style(AXIS_DESC_FONT)
        .label_style(TICK_LABEL_FONT)
        .draw()
        .map_err(|e| err(&e))?;
    let theta_deg: Vec<f64> = field.theta_rad.iter().map(|t| t.to_degrees()).collect();
    let z_mm: Vec<f64> = field.z_m.iter().map(|z| z * 1e3).collect();
    let theta_edges = edges(&theta_deg, 0.0, 360.0);
    let z_edges = edges(&z_mm, -half_mm, half_mm);
    chart
        .draw_series((0..n_theta).flat_map(|i| {
            let (theta_edges, z_edges) = (&theta_edges, &z_edges);
            (0..n_z).map(move |j| {
                let p = field.pressure_pa[i * n_z + j] * 1e-6;
                Rectangle::new(
                    [
                        (theta_edges[i], z_edges[j]),
                        (theta_edges[i + 1], z_edges[j + 1]),
                    ],
                    viridis(p / scale).filled(),
                )
            })
        }))
        .map_err(|e| err(&e))?;
    // The colour bar: 0 to the peak, in MPa.
    let mut bar_chart = ChartBuilder::on(&bar)
        .margin_top(40)
        .margin_bottom(57)
        .margin_right(10)
        .y_label_area_size(75)
        .build_cartesian_2d(0.0..1.0, 0.0..scale)
        .map_err(|e| err(&e))?;
    bar_chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc("p [MPa]")
        .axis_desc_style(AXIS_DESC_FONT)
        .label_style(TICK_LABEL_FONT)
        .draw()
        .map_err(|e| err(&e))?;
    let steps = 100;
    bar_chart
        .draw_series((0..steps).map(|k| {
            let (lo, hi) = (k as f64 / steps as f64, (k + 1) as f64 / steps as f64);
            Rectangle::new([(0.0, lo * scale), (1.0, hi * scale)], viridis(lo).filled())
        }))
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))
}

/// Writes the figures of one run beside `out` (`<stem>_h_min.png`, `_p_max.png`,
/// `_power_loss.png`, `_pressure_at_max_p_max.png`, `_pressure_at_min_h_min.png`) for its last
/// revolution; returns their paths.
pub fn run_figures(
    out: &Path,
    case: &Case,
    samples: &[CommunicationPoint],
) -> Result<Vec<PathBuf>, String> {
    let summary = summarize(samples);
    let last = summary
        .revolutions
        .iter()
        .rev()
        .find(|r| r.complete)
        .or(summary.revolutions.last())
        .ok_or("no samples to plot")?;
    let window: Vec<CommunicationPoint> = samples
        .iter()
        .filter(|p| p.t_s >= last.t_start && p.t_s <= last.t_end)
        .copied()
        .collect();
    let dir = out
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let stem = out
        .file_stem()
        .map_or("run".into(), |s| s.to_string_lossy().into_owned());
    let label = match case.model {
        ModelChoice::Sommerfeld => "Sommerfeld",
        ModelChoice::Gumbel => "Gümbel",
        ModelChoice::Dynamic => "Dynamic",
        ModelChoice::Finite => "Finite",
    };
    let subtitle = format!(", revolution {}", last.revolution);
    let curves = [Curve {
        label,
        samples: &window,
    }];
    let mut paths = engineering_figures(dir, &stem, &subtitle, &curves)?;
    let by = |f: fn(&CommunicationPoint) -> f64| {
        move |a: &&CommunicationPoint, b: &&CommunicationPoint| f(a).total_cmp(&f(b))
    };
    let peak = window
        .iter()
        .max_by(by(|p| p.film.p_max_pa))
        .ok_or("no samples")?;
    let thinnest = window
        .iter()
        .min_by(by(|p| p.h_min_m))
        .ok_or("no samples")?;
    for (name, point, what) in [
        ("max_p_max", peak, "largest p_max"),
        ("min_h_min", thinnest, "thinnest film"),
    ] {
        let field = pressure_field_at(case, point)?;
        let path = dir.join(format!("{stem}_pressure_at_{name}.png"));
        let title = format!(
            "Film pressure at the {what}: crank angle {:.1}°, ε = {:.3}",
            point.q_rad.rem_euclid(std::f64::consts::TAU).to_degrees(),
            point.eps
        );
        pressure_map(&path, &title, &field, case.geometry.length_m)?;
        paths.push(path);
    }
    Ok(paths)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_runs_from_dark_purple_to_yellow_and_clamps() {
        // The colour map's published end colours (#440154, #fde725).
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        assert_eq!(viridis(-3.0), viridis(0.0));
        assert_eq!(viridis(7.0), viridis(1.0));
    }

    #[test]
    fn cell_edges_bracket_the_centres() {
        assert_eq!(edges(&[1.0, 3.0, 7.0], 0.0, 8.0), vec![0.0, 2.0, 5.0, 8.0]);
    }
}
