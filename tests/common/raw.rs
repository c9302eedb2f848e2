//! The raw C-ABI host (a logger that records every call, NULL and foreign pointers, raw
//! statuses) lives in the co-simulation crate, where the memory-check example shares it.
pub use lubejoint_cosim::raw_host::*;
