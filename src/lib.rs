//! Lubricated-joint co-simulation toolkit.
//!
//! * [`physics`]: hydrodynamic film-force models of a journal bearing (no FFI).
//! * [`fmi2`]: the FMI 2.0 co-simulation export layer (all FFI lives there).
//! * [`fmus`]: the two FMUs (JournalBearing, SliderCrank), thin declarations on the layer.
//! * [`mechanism`]: the slider–crank with a lubricated piston-pin joint, its stiff integrator and
//!   the monolithic simulation used as the co-simulation reference.
//!
//! Conventions (frames, signs, units) are those of [`docs::theory`] section 1: SI units
//! everywhere, force = force of the film on the journal, `K = -dF/de`, `C = -dF/dv`.
//! The co-simulation master and the paper's study are in the `lubejoint-cosim` package.

pub mod fmi2;
pub mod fmus;
pub mod mechanism;
pub mod physics;

// The exported fmi2Instantiate serves the FMUs of this registry (the only place that joins the
// generic layer and the concrete FMUs).
export_fmi2!(fmus::REGISTRY);

/// The project's documentation (the files in docs/), rendered with the API.
pub mod docs {
    #[doc = include_str!("../docs/theory.md")]
    pub mod theory {}
    #[doc = include_str!("../docs/fmus.md")]
    pub mod fmus {}
    #[doc = include_str!("../docs/architecture.md")]
    pub mod architecture {}
}
