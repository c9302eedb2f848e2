//! ns per evaluation of the short-bearing models at a representative state: ε = 0.7 with
//! squeeze and whirl (ε̇ = 40 1/s, φ̇ = 80 rad/s, ω = 250 rad/s), paper bearing L/D = 0.5.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use lubejoint::physics::{
    BearingGeometry, Dynamic, FilmModel, Gumbel, Kinematics, Quadrature, Sommerfeld,
};

fn state(geometry: &BearingGeometry) -> Kinematics {
    let c = geometry.clearance_m;
    let (eps, phi, eps_dot, phi_dot) = (0.7_f64, 2.0_f64, 40.0, 80.0);
    let (s, co) = phi.sin_cos();
    Kinematics::new(
        [c * eps * co, c * eps * s],
        [
            c * (eps_dot * co - eps * phi_dot * s),
            c * (eps_dot * s + eps * phi_dot * co),
        ],
        250.0,
    )
}

fn bench(c: &mut Criterion) {
    let geometry = BearingGeometry::paper(0.5);
    let k = state(&geometry);
    let mut group = c.benchmark_group("short_bearing");
    let mut sommerfeld = Sommerfeld::new(geometry).unwrap();
    group.bench_function("sommerfeld_evaluate", |b| {
        b.iter(|| sommerfeld.evaluate(black_box(&k)).unwrap())
    });
    let mut gumbel = Gumbel::new(geometry).unwrap();
    group.bench_function("gumbel_evaluate", |b| {
        b.iter(|| gumbel.evaluate(black_box(&k)).unwrap())
    });
    let mut exact = Dynamic::new(geometry, Quadrature::Exact).unwrap();
    group.bench_function("dynamic_exact_evaluate", |b| {
        b.iter(|| exact.evaluate(black_box(&k)).unwrap())
    });
    let mut rectangle = Dynamic::new(geometry, Quadrature::Rectangle { points: 100 }).unwrap();
    group.bench_function("dynamic_rectangle100_evaluate", |b| {
        b.iter(|| rectangle.evaluate(black_box(&k)).unwrap())
    });
    group.bench_function("dynamic_exact_evaluate_linearized", |b| {
        b.iter(|| exact.evaluate_linearized(black_box(&k)).unwrap())
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
