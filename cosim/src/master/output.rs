//! CSV output of a run, written so that a failed run never leaves a file that looks complete.
//!
//! Each column is named after the FMU variable it comes from (`attitude` is the one derived
//! column); the line after the header gives each column's unit as a `#` comment, so that
//! readers that skip comments (numpy's `genfromtxt`, pandas' `read_csv(comment="#")`) keep the
//! bare names and numeric columns.

use std::io::Write;
use std::path::{Path, PathBuf};

use super::{CommunicationPoint, MasterError};

/// Which optional columns to write.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CsvColumns {
    /// K_xx … K_yy.
    pub stiffness: bool,
    /// C_xx … C_yy.
    pub damping: bool,
}

type Value = fn(&CommunicationPoint) -> Option<f64>;

/// A column: its name, its unit and how to read it from a point.
type Column = (&'static str, &'static str, Value);

/// The angle from the load line to the line of centres [rad], counter-clockwise positive: the
/// load carried is −F (the film's force balances it). NaN-free: 0 when F or e vanishes.
pub fn attitude_rad(point: &CommunicationPoint) -> f64 {
    let load = -point.force_n;
    let e = point.e_m;
    if load.norm() == 0.0 || e.norm() == 0.0 {
        return 0.0;
    }
    (load.x * e.y - load.y * e.x).atan2(load.dot(&e))
}

/// Every column that may be written, header first; a column whose value is None at any sample
/// (an output the FMU does not declare) is left out.
fn all_columns(columns: CsvColumns) -> Vec<Column> {
    let mut all: Vec<Column> = vec![
        ("time", "s", |p| Some(p.t_s)),
        ("q", "rad", |p| Some(p.q_rad)),
        ("e_x", "m", |p| Some(p.e_m.x)),
        ("e_y", "m", |p| Some(p.e_m.y)),
        ("v_x", "m/s", |p| Some(p.v_m_s.x)),
        ("v_y", "m/s", |p| Some(p.v_m_s.y)),
        ("F_x", "N", |p| Some(p.force_n.x)),
        ("F_y", "N", |p| Some(p.force_n.y)),
        ("h_min", "m", |p| Some(p.h_min_m)),
        ("eps", "1", |p| Some(p.eps)),
        ("omega", "rad/s", |p| Some(p.omega_rad_s)),
        ("q_dot", "rad/s", |p| Some(p.q_dot_rad_s)),
        ("attitude", "deg", |p| Some(attitude_rad(p).to_degrees())),
        ("p_max", "Pa", |p| Some(p.film.p_max_pa)),
        ("p_max_angle", "rad", |p| p.film.p_max_angle_rad),
        ("friction_torque", "N.m", |p| {
            Some(p.film.friction_torque_n_m)
        }),
        ("power_loss", "W", |p| Some(p.film.power_loss_w)),
        ("side_flow", "m3/s", |p| Some(p.film.side_flow_m3_s)),
        ("supply_flow", "m3/s", |p| Some(p.film.supply_flow_m3_s)),
        ("film_volume", "m3", |p| p.film.film_volume_m3),
        ("cavitated_area_fraction", "1", |p| {
            p.film.cavitated_area_fraction
        }),
    ];
    if columns.stiffness {
        all.extend::<[Column; 4]>([
            ("K_xx", "N/m", |p| Some(p.film.stiffness_n_m[(0, 0)])),
            ("K_xy", "N/m", |p| Some(p.film.stiffness_n_m[(0, 1)])),
            ("K_yx", "N/m", |p| Some(p.film.stiffness_n_m[(1, 0)])),
            ("K_yy", "N/m", |p| Some(p.film.stiffness_n_m[(1, 1)])),
        ]);
    }
    if columns.damping {
        all.extend::<[Column; 4]>([
            ("C_xx", "N.s/m", |p| Some(p.film.damping_n_s_m[(0, 0)])),
            ("C_xy", "N.s/m", |p| Some(p.film.damping_n_s_m[(0, 1)])),
            ("C_yx", "N.s/m", |p| Some(p.film.damping_n_s_m[(1, 0)])),
            ("C_yy", "N.s/m", |p| Some(p.film.damping_n_s_m[(1, 1)])),
        ]);
    }
    all
}

/// The columns written for `samples`: headers and value functions.
fn present_columns(samples: &[CommunicationPoint], columns: CsvColumns) -> Vec<Column> {
    all_columns(columns)
        .into_iter()
        .filter(|(_, _, value)| samples.iter().all(|p| value(p).is_some()))
        .collect()
}

/// The header line `write_csv` writes for `samples` (no newline).
pub fn csv_header(samples: &[CommunicationPoint], columns: CsvColumns) -> String {
    present_columns(samples, columns)
        .iter()
        .map(|(name, _, _)| *name)
        .collect::<Vec<_>>()
        .join(",")
}

/// The units line under the header: `# ` then one unit per column (`1`: dimensionless).
pub fn csv_units(samples: &[CommunicationPoint], columns: CsvColumns) -> String {
    let units: Vec<&str> = present_columns(samples, columns)
        .iter()
        .map(|(_, unit, _)| *unit)
        .collect();
    format!("# {}", units.join(","))
}

/// Writes `samples` to `path` via a temporary file renamed into place on success.
pub fn write_csv(
    path: &Path,
    samples: &[CommunicationPoint],
    columns: CsvColumns,
) -> Result<(), MasterError> {
    let fail = |source| MasterError::Output {
        path: path.to_path_buf(),
        source,
    };
    let tmp = partial_path(path);
    let present = present_columns(samples, columns);
    let result = (|| -> std::io::Result<()> {
        let mut file = std::io::BufWriter::new(std::fs::File::create(&tmp)?);
        writeln!(file, "{}", csv_header(samples, columns))?;
        writeln!(file, "{}", csv_units(samples, columns))?;
        for s in samples {
            let row: Vec<String> = present
                .iter()
                .map(|(_, _, value)| format!("{:.12e}", value(s).expect("present at every sample")))
                .collect();
            writeln!(file, "{}", row.join(","))?;
        }
        file.flush()?;
        file.get_ref().sync_all()
    })();
    match result {
        Ok(()) => std::fs::rename(&tmp, path).map_err(fail),
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            Err(fail(e))
        }
    }
}

/// Where a file is written before it is renamed to `path`: beside it, so that the rename stays
/// on one file system.
fn partial_path(path: &Path) -> PathBuf {
    let mut name = path.as_os_str().to_owned();
    name.push(".partial");
    PathBuf::from(name)
}

/// Writes `text` to `path` through a temporary file renamed into place, so that a failure
/// never leaves a partial file under the final name.
pub fn write_atomically(path: &Path, text: &str) -> std::io::Result<()> {
    let tmp = partial_path(path);
    let written = std::fs::write(&tmp, text).and_then(|()| std::fs::rename(&tmp, path));
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}
