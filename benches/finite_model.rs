//! Per-evaluation cost of the Finite (FVM) model.
//!
//! cold: a fresh model per call (no warm start, buffers allocated);
//! warm: one model stepping along a slowly moving trajectory, as in a time series.
//!
//! `run5rev/*`: the states (e, v, ω) of the paper's slider-crank over 5 revolutions (a
//! monolithic run with the Dynamic model, 1000 samples per revolution, about the spacing of the
//! linearised co-simulation's steps), evaluated in order; the adaptive Finite model at its
//! default accuracy beside the Dynamic model on the same states.
//!
//! supply/*: the same warm evaluations with each oil supply (Reynolds cavitation).
//!
//! mass_conserving/*: one warm mass-conserving `advance` beside one warm `reynolds` `evaluate`
//! on the same cells along the same trajectory and with the same ends, fed so that the film
//! neither starves nor fills over the many orbits a measurement takes (ends at 0 with the
//! study's pin grooves; ends at 1e5 Pa with a max-film-line feed): the paper's 30 × 30 mesh,
//! and the default (adaptive) meshes, where the mass-conserving film's fixed cells are more
//! numerous than the turning graded ones `reynolds` gets.

use criterion::{criterion_group, criterion_main, Criterion};
use lubejoint::physics::{
    BearingGeometry, Cavitation, FilmModel, Finite, FiniteMesh, FiniteOptions, Kinematics, Supply,
};
use lubejoint::physics::{Film, FilmSpec, Quadrature};
use lubejoint_cosim::study::{run_case, Case, CaseCoupling, ModelChoice};
use std::hint::black_box;

/// The bearing states of a 5-revolution monolithic run of the paper's mechanism at `l_over_d`.
fn five_revolutions(l_over_d: f64) -> Vec<Kinematics> {
    let mut case = Case::paper(ModelChoice::Dynamic, l_over_d);
    case.coupling = CaseCoupling::Monolithic;
    case.points_per_revolution = 1000;
    let run = run_case(&case, &mut |_| {}).expect("the monolithic Dynamic run");
    run.samples
        .iter()
        .map(|s| Kinematics {
            eccentricity_m: s.e_m,
            velocity_m_s: s.v_m_s,
            omega_rad_s: s.omega_rad_s,
        })
        .collect()
}

fn bench_run(crit: &mut Criterion) {
    for l_over_d in [0.2, 0.5, 1.0] {
        let g = BearingGeometry::paper(l_over_d);
        let path = five_revolutions(l_over_d);
        let eps_max = path
            .iter()
            .map(|k| k.eccentricity_m.norm() / g.clearance_m)
            .fold(0.0, f64::max);
        println!(
            "L/D {l_over_d}: {} states, eps up to {eps_max:.4}",
            path.len()
        );
        let specs = [
            (
                "finite_adaptive",
                FilmSpec::Finite(FiniteOptions::default()),
            ),
            (
                "dynamic",
                FilmSpec::Dynamic {
                    quadrature: Quadrature::Exact,
                },
            ),
        ];
        for (name, spec) in specs {
            crit.bench_function(
                &format!("run5rev/ld{l_over_d}/{name}/warm_linearized"),
                |b| {
                    let mut film = Film::new(g, &spec).unwrap();
                    let mut i = 0;
                    b.iter(|| {
                        i = (i + 1) % path.len();
                        black_box(film.evaluate_linearized(&path[i]).unwrap())
                    })
                },
            );
            crit.bench_function(&format!("run5rev/ld{l_over_d}/{name}/warm"), |b| {
                let mut film = Film::new(g, &spec).unwrap();
                let mut i = 0;
                b.iter(|| {
                    i = (i + 1) % path.len();
                    black_box(film.evaluate(&path[i]).unwrap())
                })
            });
            crit.bench_function(&format!("run5rev/ld{l_over_d}/{name}/cold"), |b| {
                let mut i = 0;
                b.iter(|| {
                    i = (i + 1) % path.len();
                    let mut film = Film::new(g, &spec).unwrap();
                    black_box(film.evaluate(&path[i]).unwrap())
                })
            });
        }
    }
}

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
    for (mesh, cavitation) in [
        (FiniteMesh::Adaptive, Cavitation::Reynolds),
        (FiniteMesh::Uniform, Cavitation::Reynolds),
        (FiniteMesh::Uniform, Cavitation::Clip),
    ] {
        let options = FiniteOptions {
            cavitation,
            mesh,
            ..FiniteOptions::default()
        };
        let name = format!("{mesh:?}/{cavitation:?}").to_lowercase();
        crit.bench_function(&format!("finite/{name}/cold"), |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % path.len();
                let mut m = Finite::new(g, options).unwrap();
                black_box(m.evaluate(&path[i]).unwrap())
            })
        });
        crit.bench_function(&format!("finite/{name}/warm"), |b| {
            let mut m = Finite::new(g, options).unwrap();
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % path.len();
                black_box(m.evaluate(&path[i]).unwrap())
            })
        });
        crit.bench_function(&format!("finite/{name}/warm_linearized"), |b| {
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

/// A mass-conserving step against a Reynolds evaluation, side by side.
fn mass_conserving_bench(crit: &mut Criterion) {
    let g = BearingGeometry::paper(0.5);
    let path = trajectory(&g);
    // The trajectory's 2000 points span one orbit of the 50 rad/s whirl.
    let step_s = std::f64::consts::TAU / 50.0 / path.len() as f64;
    // Ends at the cavitation pressure with the study's pin feed (two grooves at ±90°, 1 MPa):
    // the cavity reaches the ends. Ends open to the atmosphere with a max-film-line feed: the
    // end rows refill and close the cavity off (the step's harder case).
    let feeds = [
        (
            "ends_at_0",
            Supply::AxialGrooves {
                pressure_pa: 1e6,
                count: 2,
                angle_rad: std::f64::consts::FRAC_PI_2,
                width_rad: 20f64.to_radians(),
            },
            0.0,
        ),
        ("ends_at_1e5", Supply::MaxFilmLine { pressure_pa: 2e5 }, 1e5),
    ];
    for (ends, supply, ambient) in feeds {
        let base = FiniteOptions {
            supply,
            ambient_pressure_pa: ambient,
            ..FiniteOptions::default()
        };
        mass_conserving_feed(crit, &g, &path, step_s, ends, base);
    }
}

fn mass_conserving_feed(
    crit: &mut Criterion,
    g: &BearingGeometry,
    path: &[Kinematics],
    step_s: f64,
    ends: &str,
    base: FiniteOptions,
) {
    let g = *g;
    for (mesh_name, mesh) in [
        ("paper30x30", FiniteMesh::Paper),
        ("adaptive", FiniteMesh::Adaptive),
    ] {
        let reynolds = FiniteOptions { mesh, ..base };
        let mass_conserving = FiniteOptions {
            cavitation: Cavitation::MassConserving,
            mesh,
            ..base
        };
        crit.bench_function(
            &format!("mass_conserving/{ends}/{mesh_name}/reynolds_evaluate"),
            |b| {
                let mut m = Finite::new(g, reynolds).unwrap();
                let mut i = 0;
                b.iter(|| {
                    i = (i + 1) % path.len();
                    black_box(m.evaluate(&path[i]).unwrap())
                })
            },
        );
        // The active-set solves a step takes (each one block-cyclic factorisation and solve):
        // an orbit to settle, then one measured.
        let mut m = Finite::new(g, mass_conserving).unwrap();
        let mut solves = Vec::new();
        for k in path.iter().cycle().take(2 * path.len()) {
            m.advance(k, step_s).unwrap();
            solves.push(m.last_film_step().unwrap().iterations);
        }
        let orbit = &solves[path.len()..];
        println!(
            "mass_conserving/{ends}/{mesh_name}: {:.2} solves per step on average, at most {}",
            orbit.iter().sum::<usize>() as f64 / orbit.len() as f64,
            orbit.iter().max().unwrap()
        );
        crit.bench_function(
            &format!("mass_conserving/{ends}/{mesh_name}/advance"),
            |b| {
                let mut m = Finite::new(g, mass_conserving).unwrap();
                let mut i = 0;
                b.iter(|| {
                    i = (i + 1) % path.len();
                    m.advance(&path[i], step_s).unwrap();
                    black_box(m.last_film_step())
                })
            },
        );
        crit.bench_function(
            &format!("mass_conserving/{ends}/{mesh_name}/advance_and_evaluate"),
            |b| {
                let mut m = Finite::new(g, mass_conserving).unwrap();
                let mut i = 0;
                b.iter(|| {
                    i = (i + 1) % path.len();
                    m.advance(&path[i], step_s).unwrap();
                    black_box(m.evaluate(&path[(i + 1) % path.len()]).unwrap())
                })
            },
        );
    }
    // The adaptive mass-conserving film's own cells (fixed, uniform) for `reynolds` too.
    let cells = FiniteOptions {
        cavitation: Cavitation::MassConserving,
        mesh: FiniteMesh::Adaptive,
        ..base
    };
    let fixed = Finite::new(g, cells).unwrap();
    let field = {
        let mut m = fixed;
        m.evaluate(&path[0]).unwrap();
        m.pressure_field().unwrap()
    };
    let (n_theta, n_z) = (field.theta_rad.len(), field.z_m.len());
    let same_cells = FiniteOptions {
        mesh: FiniteMesh::Paper,
        n_theta,
        n_z,
        ..base
    };
    crit.bench_function(
        &format!("mass_conserving/{ends}/adaptive/reynolds_evaluate_on_{n_theta}x{n_z}_fixed"),
        |b| {
            let mut m = Finite::new(g, same_cells).unwrap();
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % path.len();
                black_box(m.evaluate(&path[i]).unwrap())
            })
        },
    );
}

criterion_group!(
    benches,
    bench_run,
    bench,
    supply_bench,
    mass_conserving_bench
);
criterion_main!(benches);
