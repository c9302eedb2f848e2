//! `cosim bench` through the real FMUs when one of its cases cannot finish: the journal of the
//! Finite film on the paper's 30 × 30 cells, under a slider 100 times the paper's, reaches the
//! clearance within the first millisecond (cells 12° wide are too coarse for the film that
//! load needs), while the Dynamic model carries it. The bench reports the failed case and
//! keeps the others' results.

// This test needs only the packaged FMUs of the shared helpers.
#[allow(dead_code)]
mod support;

use lubejoint::physics::FiniteMesh;
use lubejoint_cosim::study::bench::{benchmark, markdown, BenchOptions};
use lubejoint_cosim::study::{Case, ModelChoice};
use support::fmu;

#[test]
fn a_case_that_collapses_is_reported_and_the_others_are_kept() {
    let mut template = Case::paper(ModelChoice::Dynamic, 0.5);
    template.revolutions = 0.02;
    template.points_per_revolution = 36;
    template.finite.mesh = FiniteMesh::Paper;
    template.mechanism.slider_mass_kg *= 100.0;
    template.bearing_fmu = fmu("JournalBearing");
    template.crank_fmu = fmu("SliderCrank");
    let options = BenchOptions {
        template,
        models: vec![ModelChoice::Dynamic, ModelChoice::Finite],
        ratios: vec![0.5],
        rounds: 2,
        fed: false,
    };
    let mut rounds = 0;
    let rows = benchmark(&options, &mut |_| rounds += 1).expect("the bench keeps going");
    assert_eq!(rounds, 2);
    let row = |model: ModelChoice, coupling: &str| {
        rows.iter()
            .find(|r| r.model == model && r.coupling == coupling)
            .unwrap()
    };
    let dynamic = row(ModelChoice::Dynamic, "linearized");
    assert!(dynamic.failure.is_none(), "{:?}", dynamic.failure);
    assert_eq!(dynamic.wall_s.len(), 2);
    let finite = row(ModelChoice::Finite, "linearized");
    let failure = finite
        .failure
        .as_deref()
        .expect("the coarse film gives way");
    assert!(failure.contains("reached the clearance"), "{failure}");
    // Not run again after it failed.
    assert!(finite.wall_s.is_empty(), "{:?}", finite.wall_s);
    let table = markdown(&rows);
    assert!(
        table.contains("| finite | 0.5 | linearized | failed: the journal reached the clearance |"),
        "{table}"
    );
    assert!(table.contains("| dynamic | 0.5 | linearized |"), "{table}");
}
