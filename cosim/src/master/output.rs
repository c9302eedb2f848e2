//! CSV output of a run, written so that a failed run never leaves a file that looks complete.

use std::io::Write;
use std::path::Path;

use super::{CommunicationPoint, MasterError};

/// Column header: the first nine are the contract scripts rely on.
pub const CSV_HEADER: &str = "time,q,e_x,e_y,v_x,v_y,F_x,F_y,h_min,eps,omega,q_dot";

/// Writes `samples` to `path` via a temporary file renamed into place on success.
pub fn write_csv(path: &Path, samples: &[CommunicationPoint]) -> Result<(), MasterError> {
    let fail = |source| MasterError::Output {
        path: path.to_path_buf(),
        source,
    };
    let mut tmp_name = path.as_os_str().to_owned();
    tmp_name.push(".partial");
    let tmp = std::path::PathBuf::from(tmp_name);
    let result = (|| -> std::io::Result<()> {
        let mut file = std::io::BufWriter::new(std::fs::File::create(&tmp)?);
        writeln!(file, "{CSV_HEADER}")?;
        for s in samples {
            writeln!(
                file,
                "{:.12e},{:.12e},{:.12e},{:.12e},{:.12e},{:.12e},{:.12e},{:.12e},{:.12e},{:.12e},{:.12e},{:.12e}",
                s.t_s, s.q_rad, s.e_m.x, s.e_m.y, s.v_m_s.x, s.v_m_s.y, s.force_n.x, s.force_n.y,
                s.h_min_m, s.eps, s.omega_rad_s, s.q_dot_rad_s
            )?;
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
