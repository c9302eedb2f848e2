//! The co-simulation side of lubejoint: a master that couples the JournalBearing and
//! SliderCrank FMUs through FMI 2.0 only (the `fmi` crate's importer), and the paper's study
//! built on it (cases, the global error, tables, figures, run times).
//!
//! This crate is separate from the FMU package so that building the FMU binary compiles none
//! of the importer, the CLI, the plotting or the progress bars. It uses the FMU package's
//! physics and mechanism only for the monolithic reference runs; the FMUs themselves it reaches
//! through their `.fmu` files, by variable and enumeration-item names from their
//! modelDescription.xml.

pub mod case_file;
pub mod master;
pub mod study;
