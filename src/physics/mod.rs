//! Film-force models of a hydrodynamic journal bearing (DESIGN.md section 2).
//!
//! Every model implements [`FilmModel`]; [`Film`] is the closed set of them, chosen at run time
//! from a [`FilmSpec`]. The core is plain Rust: no FFI, no global state.

mod film;

pub use film::*;
