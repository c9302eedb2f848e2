//! Per-evaluation cost of the Finite (FVM) model at the paper's 30 × 30 mesh.
//!
//! cold: a fresh model per call (no warm start, buffers allocated);
//! warm: one model stepping along a slowly moving trajectory, as in a time series.
//! supply/*: the same warm evaluations with each oil supply (Reynolds cavitation).

use criterion::{criterion_group, criterion_main, Criterion};
use lubejoint::physics::{
    BearingGeometry, Cavitation, FilmModel, Finite, FiniteOptions, Kinematics, Supply,
};
use std::hint::black_box;

/// Whirl at ε ≈ 0.6–0.8 with squeeze: 2000 points per revolution of the orbit.
fn trajectory(g: &BearingGeometry) -> Vec<Kinematics> {
    let c = g.clearance_m;
    (0..2000)
        .map(|i| {
            let t = i as f64 * std::f64::consts::TAU / 2000.0;
            let eps = 0.7 + 0.1 * (3.0 * t).sin();
            let eps_dot = 0.3 * (3.0 * t).cos();
            let (s, co) = t.sin_cos();
            let whirl = 50.0;
            Kinematics::new(
                [eps * c * co, eps * c * s],
                [
                    c * whirl * (eps_dot * co - eps * s),
                    c * whirl * (eps_dot * s + eps * co),
                ],
                250.0,
            )
        })
        .collect()
}

fn bench(crit: &mut Criterion) {
    let g = BearingGeometry::paper(0.5);
    let path = trajectory(&g);
    for cavitation in [Cavitation::Reynolds, Cavitation::Clip] {
        let options = FiniteOptions {
            cavitation,
            ..FiniteOptions::default()
        };
        let name = format!("{cavitation:?}").to_lowercase();
        crit.bench_function(&format!("finite30x30/{name}/cold"), |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % path.len();
                let mut m = Finite::new(g, options).unwrap();
                black_box(m.evaluate(&path[i]).unwrap())
            })
        });
        crit.bench_function(&format!("finite30x30/{name}/warm"), |b| {
            let mut m = Finite::new(g, options).unwrap();
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % path.len();
                black_box(m.evaluate(&path[i]).unwrap())
            })
        });
        crit.bench_function(&format!("finite30x30/{name}/warm_linearized"), |b| {
            let mut m = Finite::new(g, options).unwrap();
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % path.len();
                black_box(m.evaluate_linearized(&path[i]).unwrap())
            })
        });
    }
}

/// What an oil supply costs on top of the periodic film, side by side.
fn supply_bench(crit: &mut Criterion) {
    let g = BearingGeometry::paper(0.5);
    let path = trajectory(&g);
    let supplies = [
        ("none", Supply::None),
        ("max_film_line", Supply::MaxFilmLine { pressure_pa: 2e5 }),
        (
            "axial_grooves",
            Supply::AxialGrooves {
                pressure_pa: 2e5,
                count: 2,
                angle_rad: 0.0,
                width_rad: 20f64.to_radians(),
            },
        ),
    ];
    for (name, supply) in supplies {
        let options = FiniteOptions {
            supply,
            ..FiniteOptions::default()
        };
        crit.bench_function(&format!("finite30x30/supply/{name}/warm_linearized"), |b| {
            let mut m = Finite::new(g, options).unwrap();
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % path.len();
                black_box(m.evaluate_linearized(&path[i]).unwrap())
            })
        });
    }
}

criterion_group!(benches, bench, supply_bench);
criterion_main!(benches);
