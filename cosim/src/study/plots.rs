//! Figures shaped like the paper's Figs. 7–16: the orbit inside the clearance circle, the
//! minimum film thickness and the film forces against crank angle, all models overlaid.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::master::CommunicationPoint;

/// One overlaid curve: a label and the samples of one run (already windowed).
pub struct Curve<'a> {
    pub label: &'a str,
    pub samples: &'a [CommunicationPoint],
}

/// How one curve is drawn: a colour of the Okabe–Ito palette (distinguishable with every
/// common colour-vision deficiency) and a dash pattern, so that curves also differ in grey.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveStyle {
    pub color: RGBColor,
    /// Dash and gap lengths [px]; None: solid.
    pub dash: Option<(u32, u32)>,
}

/// One style per curve of a figure, in order: colour and dash both differ from curve to curve.
pub const STYLES: [CurveStyle; 7] = [
    CurveStyle {
        color: RGBColor(0, 0, 0),
        dash: None,
    },
    CurveStyle {
        color: RGBColor(230, 159, 0),
        dash: Some((12, 6)),
    },
    CurveStyle {
        color: RGBColor(86, 180, 233),
        dash: Some((4, 4)),
    },
    CurveStyle {
        color: RGBColor(0, 158, 115),
        dash: Some((18, 5)),
    },
    CurveStyle {
        color: RGBColor(0, 114, 178),
        dash: Some((8, 3)),
    },
    CurveStyle {
        color: RGBColor(213, 94, 0),
        dash: Some((2, 3)),
    },
    CurveStyle {
        color: RGBColor(204, 121, 167),
        dash: Some((24, 8)),
    },
];

/// The clearance circle and other references: grey, solid, thin.
const REFERENCE: CurveStyle = CurveStyle {
    color: RGBColor(150, 150, 150),
    dash: None,
};

/// Axis titles and tick labels, large enough to read in a report at half size.
pub(super) const AXIS_DESC_FONT: (&str, u32) = ("sans-serif", 18);
pub(super) const TICK_LABEL_FONT: (&str, u32) = ("sans-serif", 15);

/// Width of the legend panel beside the plot [px].
const LEGEND_WIDTH: u32 = 230;

/// Fonts are not compiled in: the first plot reads a TrueType font from the system
/// (Debian's fonts-dejavu-core, which `cargo xtask` installs when missing).
const FONT_CANDIDATES: [&str; 3] = [
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
];

pub(super) fn ensure_font() -> Result<(), String> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            let bytes = FONT_CANDIDATES
                .iter()
                .find_map(|p| std::fs::read(p).ok())
                .ok_or_else(|| {
                    format!(
                        "no TrueType font found (looked for {}); install fonts-dejavu-core",
                        FONT_CANDIDATES.join(", ")
                    )
                })?;
            // plotters keeps fonts for the life of the process.
            let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
            plotters::style::register_font("sans-serif", FontStyle::Normal, bytes)
                .map_err(|_| "the font file is not a valid TrueType font".to_string())
        })
        .clone()
}

type PlotResult = Result<(), String>;

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() || !hi.is_finite() {
        return (0.0, 1.0);
    }
    let pad = 0.05 * (hi - lo).max(1e-12);
    (lo - pad, hi + pad)
}

/// Crank angle within its revolution [deg].
fn crank_deg(p: &CommunicationPoint) -> f64 {
    p.q_rad.to_degrees().rem_euclid(360.0)
}

/// One legend entry: a style and the polylines drawn in it.
struct Series<'a> {
    label: &'a str,
    style: CurveStyle,
    segments: Vec<Vec<(f64, f64)>>,
}

/// The one chart layout every figure uses: title, labelled axes, series, and the legend in a
/// panel to the right of the plot so that it never hides data.
fn line_chart(
    path: &Path,
    size: (u32, u32),
    title: &str,
    (x_desc, x_range): (&str, (f64, f64)),
    (y_desc, y_range): (&str, (f64, f64)),
    series: Vec<Series>,
) -> PlotResult {
    ensure_font()?;
    let root = BitMapBackend::new(path, (size.0 + LEGEND_WIDTH, size.1)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (plot, legend) = root.split_horizontally(size.0);
    let mut chart = ChartBuilder::on(&plot)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(80)
        .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .axis_desc_style(AXIS_DESC_FONT)
        .label_style(TICK_LABEL_FONT)
        .draw()
        .map_err(err)?;
    for one in &series {
        for points in &one.segments {
            let stroke = one.style.color.stroke_width(2);
            match one.style.dash {
                None => chart.draw_series(LineSeries::new(points.iter().copied(), stroke)),
                Some((dash, gap)) => chart.draw_series(DashedLineSeries::new(
                    points.iter().copied(),
                    dash,
                    gap,
                    stroke,
                )),
            }
            .map_err(err)?;
        }
    }
    for (k, one) in series.iter().enumerate() {
        let y = 60 + 28 * k as i32;
        let sample = vec![(8, y), (58, y)];
        let stroke = one.style.color.stroke_width(2);
        match one.style.dash {
            None => legend.draw(&PathElement::new(sample, stroke)),
            Some((dash, gap)) => legend.draw(&DashedPathElement::new(sample, dash, gap, stroke)),
        }
        .map_err(err)?;
        legend
            .draw(&Text::new(
                one.label.to_string(),
                (66, y - 8),
                ("sans-serif", 16).into_font().color(&BLACK),
            ))
            .map_err(err)?;
    }
    root.present().map_err(err)
}

/// A signal against crank angle, e.g. `h_min` in µm.
fn against_crank_angle(
    path: &Path,
    title: &str,
    y_label: &str,
    curves: &[Curve],
    signal: &dyn Fn(&CommunicationPoint) -> f64,
) -> PlotResult {
    let y_range = range(curves.iter().flat_map(|c| c.samples.iter().map(signal)));
    let series = curves
        .iter()
        .enumerate()
        .map(|(i, curve)| {
            // Split where the crank angle wraps so no line crosses the plot.
            let mut segments = vec![Vec::new()];
            for p in curve.samples {
                let x = crank_deg(p);
                let current = segments.last_mut().expect("never empty");
                if current.last().is_some_and(|&(last, _)| x < last) {
                    segments.push(Vec::new());
                }
                segments
                    .last_mut()
                    .expect("never empty")
                    .push((x, signal(p)));
            }
            Series {
                label: curve.label,
                style: STYLES[i % STYLES.len()],
                segments,
            }
        })
        .collect();
    line_chart(
        path,
        (900, 600),
        title,
        ("crank angle [deg]", (0.0, 360.0)),
        (y_label, y_range),
        series,
    )
}

/// The journal's orbit e/c inside the clearance circle.
fn orbit(path: &Path, title: &str, clearance_m: f64, curves: &[Curve]) -> PlotResult {
    let circle = (0..=360)
        .map(|i| {
            let a = (i as f64).to_radians();
            (a.cos(), a.sin())
        })
        .collect();
    let mut series = vec![Series {
        label: "clearance",
        style: REFERENCE,
        segments: vec![circle],
    }];
    series.extend(curves.iter().enumerate().map(|(i, curve)| Series {
        label: curve.label,
        style: STYLES[i % STYLES.len()],
        segments: vec![curve
            .samples
            .iter()
            .map(|p| (p.e_m.x / clearance_m, p.e_m.y / clearance_m))
            .collect()],
    }));
    let axis = (-1.1, 1.1);
    line_chart(
        path,
        (700, 700),
        title,
        ("e_x / c", axis),
        ("e_y / c", axis),
        series,
    )
}

/// Writes the four figures of one L/D into `dir`; returns their paths.
pub fn figures_for_ratio(
    dir: &Path,
    ld: f64,
    clearance_m: f64,
    curves: &[Curve],
) -> Result<Vec<PathBuf>, String> {
    let stem = format!("ld{ld}");
    let paths = [
        dir.join(format!("{stem}_orbit.png")),
        dir.join(format!("{stem}_h_min.png")),
        dir.join(format!("{stem}_F_x.png")),
        dir.join(format!("{stem}_F_y.png")),
    ];
    orbit(
        &paths[0],
        &format!("Pin orbit, L/D = {ld}"),
        clearance_m,
        curves,
    )?;
    against_crank_angle(
        &paths[1],
        &format!("Minimum oil film thickness, L/D = {ld}"),
        "h_min [µm]",
        curves,
        &|p| p.h_min_m * 1e6,
    )?;
    against_crank_angle(
        &paths[2],
        &format!("Film force in X, L/D = {ld}"),
        "F_x [N]",
        curves,
        &|p| p.force_n.x,
    )?;
    against_crank_angle(
        &paths[3],
        &format!("Film force in Y, L/D = {ld}"),
        "F_y [N]",
        curves,
        &|p| p.force_n.y,
    )?;
    Ok(paths.to_vec())
}

/// The engineering figures of one run or one L/D over crank angle: the thinnest film, the
/// pressure peak and the power loss. `stem` prefixes the file names; returns their paths.
pub fn engineering_figures(
    dir: &Path,
    stem: &str,
    subtitle: &str,
    curves: &[Curve],
) -> Result<Vec<PathBuf>, String> {
    let paths = [
        dir.join(format!("{stem}_h_min.png")),
        dir.join(format!("{stem}_p_max.png")),
        dir.join(format!("{stem}_power_loss.png")),
    ];
    against_crank_angle(
        &paths[0],
        &format!("Minimum oil film thickness{subtitle}"),
        "h_min [µm]",
        curves,
        &|p| p.h_min_m * 1e6,
    )?;
    against_crank_angle(
        &paths[1],
        &format!("Peak film pressure{subtitle}"),
        "p_max [MPa]",
        curves,
        &|p| p.film.p_max_pa * 1e-6,
    )?;
    against_crank_angle(
        &paths[2],
        &format!("Film power loss{subtitle}"),
        "power loss [W]",
        curves,
        &|p| p.film.power_loss_w,
    )?;
    Ok(paths.to_vec())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn writes_four_png_figures() {
        let samples: Vec<CommunicationPoint> = (0..720)
            .map(|i| {
                let q = (i as f64).to_radians();
                CommunicationPoint {
                    t_s: q / 250.0,
                    q_rad: q,
                    q_dot_rad_s: 250.0,
                    e_m: Vector2::new(15e-6 * q.cos(), 5e-6 * q.sin()),
                    v_m_s: Vector2::zeros(),
                    omega_rad_s: 0.0,
                    force_n: Vector2::new(100.0 * q.sin(), 10.0 * q.cos()),
                    eps: 0.5,
                    h_min_m: 10e-6,
                    film: Default::default(),
                }
            })
            .collect();
        let dir = std::env::temp_dir().join(format!("lubejoint-plots-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let curves = [Curve {
            label: "test",
            samples: &samples,
        }];
        let paths = figures_for_ratio(&dir, 0.2, 20e-6, &curves).unwrap();
        for path in paths {
            let bytes = std::fs::read(&path).unwrap();
            // A PNG starts with its 8-byte signature.
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
        }
        if std::env::var_os("KEEP_PLOTS").is_none() {
            std::fs::remove_dir_all(&dir).unwrap();
        }
    }
}
