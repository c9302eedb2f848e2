//! The cycle summary: per crank revolution, the numbers a bearing designer checks (thinnest
//! film, pressure peak, friction loss, oil flows), written as JSON beside the time series.

use std::f64::consts::TAU;
use std::fmt::Write as _;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::master::{write_atomically, CommunicationPoint};

/// One revolution's summary. SI units; angles in degrees.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RevolutionSummary {
    /// 1 for the first revolution from the start.
    pub revolution: usize,
    /// False for a last revolution the run ended inside.
    pub complete: bool,
    pub t_start: f64,
    pub t_end: f64,
    /// Thinnest film over the revolution [m].
    pub min_h_min: f64,
    /// The crank angle q there, counter-clockwise from +X, in [0, 360) [deg].
    pub min_h_min_crank_angle: f64,
    /// Largest film pressure [Pa].
    pub max_p_max: f64,
    /// The FMU's p_max_angle at that instant, counter-clockwise from +X in the bearing, in
    /// [0, 360) [deg]; None when the FMU does not declare p_max_angle.
    pub max_p_max_angle: Option<f64>,
    /// Time average over the revolution [W] (trapezoid rule over the samples).
    pub mean_power_loss: f64,
    pub peak_power_loss: f64,
    /// Time average [m³/s].
    pub mean_side_flow: f64,
    /// Time average [m³/s].
    pub mean_supply_flow: f64,
    pub max_eps: f64,
}

/// The summary file's content.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CycleSummary {
    pub revolutions: Vec<RevolutionSummary>,
}

/// Time average of `value` over `samples` by the trapezoid rule (the plain mean when they
/// span no time).
fn time_mean(samples: &[CommunicationPoint], value: impl Fn(&CommunicationPoint) -> f64) -> f64 {
    let span = samples.last().map_or(0.0, |l| l.t_s) - samples.first().map_or(0.0, |f| f.t_s);
    if span <= 0.0 {
        return samples.iter().map(&value).sum::<f64>() / samples.len().max(1) as f64;
    }
    let integral: f64 = samples
        .windows(2)
        .map(|w| 0.5 * (value(&w[0]) + value(&w[1])) * (w[1].t_s - w[0].t_s))
        .sum();
    integral / span
}

fn degrees_0_360(angle_rad: f64) -> f64 {
    angle_rad.rem_euclid(TAU).to_degrees()
}

/// The summary of `samples` (uniform in crank angle, from the run's start): revolution k holds
/// the samples whose crank angle has travelled [2π(k−1), 2πk] from the first (the boundary
/// sample belongs to both neighbours).
pub fn summarize(samples: &[CommunicationPoint]) -> CycleSummary {
    let Some(first) = samples.first() else {
        return CycleSummary {
            revolutions: Vec::new(),
        };
    };
    let travelled = |p: &CommunicationPoint| (p.q_rad - first.q_rad).abs() / TAU;
    let total = samples.last().map_or(0.0, travelled);
    // A whisker beyond a whole number of turns is rounding, not a new revolution.
    let count = ((total - 1e-9).ceil() as usize).max(1);
    let revolutions = (1..=count)
        .filter_map(|k| {
            let (lo, hi) = ((k - 1) as f64, k as f64);
            let tolerance = 1e-9;
            let window: Vec<CommunicationPoint> = samples
                .iter()
                .filter(|p| {
                    let r = travelled(p);
                    r >= lo - tolerance && r <= hi + tolerance
                })
                .copied()
                .collect();
            let by = |f: fn(&CommunicationPoint) -> f64| {
                move |a: &&CommunicationPoint, b: &&CommunicationPoint| f(a).total_cmp(&f(b))
            };
            let thinnest = window.iter().min_by(by(|p| p.h_min_m))?;
            let peak = window.iter().max_by(by(|p| p.film.p_max_pa))?;
            Some(RevolutionSummary {
                revolution: k,
                complete: total >= hi - tolerance,
                t_start: window.first()?.t_s,
                t_end: window.last()?.t_s,
                min_h_min: thinnest.h_min_m,
                min_h_min_crank_angle: degrees_0_360(thinnest.q_rad),
                max_p_max: peak.film.p_max_pa,
                max_p_max_angle: peak.film.p_max_angle_rad.map(degrees_0_360),
                mean_power_loss: time_mean(&window, |p| p.film.power_loss_w),
                peak_power_loss: window
                    .iter()
                    .map(|p| p.film.power_loss_w)
                    .fold(f64::NEG_INFINITY, f64::max),
                mean_side_flow: time_mean(&window, |p| p.film.side_flow_m3_s),
                mean_supply_flow: time_mean(&window, |p| p.film.supply_flow_m3_s),
                max_eps: window
                    .iter()
                    .map(|p| p.eps)
                    .fold(f64::NEG_INFINITY, f64::max),
            })
        })
        .collect();
    CycleSummary { revolutions }
}

impl CycleSummary {
    /// Writes the summary as JSON to `path` via a temporary file renamed into place, so that a
    /// failure never leaves a partial summary.
    pub fn write_json(&self, path: &Path) -> std::io::Result<()> {
        let json = serde_json::to_string_pretty(self).map_err(std::io::Error::other)?;
        write_atomically(path, &(json + "\n"))
    }

    /// The summary as a plain-text table in engineering units (µm, MPa, W, mm³/s).
    pub fn table(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "{:>4} {:>11} {:>7} {:>11} {:>7} {:>9} {:>9} {:>12} {:>12} {:>7}",
            "rev",
            "h_min [µm]",
            "at q °",
            "p_max [MPa]",
            "at θ °",
            "P avg [W]",
            "P max [W]",
            "Q side mm³/s",
            "Q feed mm³/s",
            "eps max"
        );
        for r in &self.revolutions {
            let angle = r
                .max_p_max_angle
                .map_or("-".to_string(), |a| format!("{a:.1}"));
            let _ = writeln!(
                out,
                "{:>3}{} {:>11.3} {:>7.1} {:>11.3} {:>7} {:>9.3} {:>9.3} {:>12.2} {:>12.2} {:>7.4}",
                r.revolution,
                if r.complete { ' ' } else { '*' },
                r.min_h_min * 1e6,
                r.min_h_min_crank_angle,
                r.max_p_max * 1e-6,
                angle,
                r.mean_power_loss,
                r.peak_power_loss,
                r.mean_side_flow * 1e9,
                r.mean_supply_flow * 1e9,
                r.max_eps
            );
        }
        if self.revolutions.iter().any(|r| !r.complete) {
            out.push_str("* the run ended inside this revolution\n");
        }
        out
    }
}
