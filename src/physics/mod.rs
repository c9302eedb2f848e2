//! Film-force models of a hydrodynamic journal bearing (docs/theory.md section 2).
//!
//! Every model implements [`FilmModel`]; [`FilmSpec`] names one with its options and
//! [`Film::new`] builds it. The core is plain Rust: no FFI, no global state.
#![forbid(unsafe_code)]

mod dispatch;
mod film;
pub mod finite;
pub mod short_bearing;
mod spec;

pub use dispatch::Film;
pub use film::*;
pub use finite::{Finite, UnderResolvedPeak};
pub use short_bearing::{Dynamic, Gumbel, Sommerfeld};
pub use spec::*;
