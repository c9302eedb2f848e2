//! Film-force models of a hydrodynamic journal bearing (DESIGN.md section 2).
//!
//! Every model implements [`FilmModel`]; [`FilmSpec`] names one with its options. The core is
//! plain Rust: no FFI, no global state.

mod film;
mod spec;

pub use film::*;
pub use spec::*;
