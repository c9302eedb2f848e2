//! fmi2GetDirectionalDerivative of the packaged JournalBearing through the raw C ABI: every
//! output/input pair that ModelStructure declares, for every film model, at several states
//! (journal centred, ε = 0.5, ε = 0.9, pure squeeze), against central differences of
//! fmi2GetReal taken here. The pairs come from the FMU's own modelDescription.xml, so an
//! output added to the table later is covered with no change here.
//!
//! The expected numbers are central differences of the FMU's plain outputs with a step 10×
//! larger than the FMU's internal one, checked for convergence by halving the step: where the
//! two quotients disagree the output is not differentiable at that state (θ1, θ2 at e = 0,
//! where the line of centres turns discontinuously; p_max with a change of cavitated cells),
//! and only a finite answer is required there. Undeclared pairs must have a zero difference
//! (ModelStructure is truthful), and the instance's outputs read back bit-identical after
//! every derivative call (the derivative neither replaces the cache nor moves the warm start).

mod common;

use common::raw::{RawFmu, Records};
use common::*;
use fmi::fmi2::binding::*;

/// The FMU's declared outputs and inputs, with ModelStructure's dependencies.
struct Structure {
    inputs: Vec<(String, u32)>,
    outputs: Vec<(String, u32)>,
    /// Whether each output is an angle (unit rad): differenced the short way round.
    angle: Vec<bool>,
    /// `depends[i][j]`: output i is declared to depend on input j.
    depends: Vec<Vec<bool>>,
    enums: Vec<(String, String, i32)>,
}

fn structure(fmu: &RawFmu) -> Structure {
    let text = fmu.model_description_xml().expect("modelDescription.xml");
    let doc = roxmltree::Document::parse(&text).expect("well-formed XML");
    let variables: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("ScalarVariable"))
        .collect();
    let named = |n: &roxmltree::Node| {
        let vr = n.attribute("valueReference").unwrap().parse().unwrap();
        (n.attribute("name").unwrap().to_string(), vr)
    };
    let inputs: Vec<_> = variables
        .iter()
        .filter(|n| n.attribute("causality") == Some("input"))
        .map(named)
        .collect();
    let mut outputs = Vec::new();
    let mut angle = Vec::new();
    let mut depends = Vec::new();
    let listed = doc
        .descendants()
        .find(|n| n.has_tag_name("Outputs"))
        .expect("ModelStructure/Outputs");
    for unknown in listed.children().filter(|n| n.has_tag_name("Unknown")) {
        let index: usize = unknown.attribute("index").unwrap().parse().unwrap();
        let variable = &variables[index - 1];
        let output = named(variable);
        angle.push(
            variable
                .children()
                .any(|n| n.has_tag_name("Real") && n.attribute("unit") == Some("rad")),
        );
        let on: Vec<usize> = unknown
            .attribute("dependencies")
            .expect("dependencies declared")
            .split_whitespace()
            .map(|i| i.parse().unwrap())
            .collect();
        depends.push(
            inputs
                .iter()
                .map(|(_, vr)| on.iter().any(|&i| named(&variables[i - 1]).1 == *vr))
                .collect(),
        );
        outputs.push(output);
    }
    let enums = doc
        .descendants()
        .filter(|n| n.has_tag_name("SimpleType"))
        .flat_map(|t| {
            let ty = t.attribute("name").unwrap().to_string();
            t.descendants()
                .filter(|n| n.has_tag_name("Item"))
                .map(move |i| {
                    let value = i.attribute("value").unwrap().parse().unwrap();
                    (ty.clone(), i.attribute("name").unwrap().to_string(), value)
                })
                .collect::<Vec<_>>()
        })
        .collect();
    Structure {
        inputs,
        outputs,
        angle,
        depends,
        enums,
    }
}

impl Structure {
    fn item(&self, ty: &str, name: &str) -> i32 {
        self.enums
            .iter()
            .find(|(t, n, _)| t == ty && n == name)
            .unwrap_or_else(|| panic!("enumeration {ty}.{name}"))
            .2
    }
}

const CLEARANCE_M: f64 = 20e-6;

/// (label, e, v, omega): centred with and without squeeze, moderate, near the wall, and a
/// pure squeeze near the wall (omega = 0).
fn states() -> Vec<(&'static str, [f64; 5])> {
    let at = |eps: f64, angle_deg: f64| {
        let a = angle_deg.to_radians();
        [eps * CLEARANCE_M * a.cos(), eps * CLEARANCE_M * a.sin()]
    };
    let state = |e: [f64; 2], v: [f64; 2], omega: f64| [e[0], e[1], v[0], v[1], omega];
    vec![
        ("e = 0, rotating", state([0.0, 0.0], [0.0, 0.0], 250.0)),
        ("e = 0, squeezing", state([0.0, 0.0], [1e-3, -5e-4], 250.0)),
        ("eps = 0.5", state(at(0.5, 30.0), [2e-4, 1e-4], 250.0)),
        ("eps = 0.9", state(at(0.9, 200.0), [-1e-4, 3e-4], -180.0)),
        (
            "eps = 0.9, squeeze",
            state(at(0.9, 100.0), [0.0, -2e-4], 0.0),
        ),
    ]
}

struct Bearing<'a> {
    fmu: &'a RawFmu,
    c: fmi2Component,
    input_vrs: Vec<u32>,
    output_vrs: Vec<u32>,
}

impl Bearing<'_> {
    fn set_inputs(&self, x: &[f64; 5]) {
        // SAFETY: a live instance; arrays of the stated lengths.
        let status = unsafe {
            self.fmu
                .lib
                .fmi2SetReal(self.c, self.input_vrs.as_ptr(), 5, x.as_ptr())
        };
        assert_eq!(status, fmi2Status_fmi2OK, "fmi2SetReal {x:?}");
    }

    fn outputs(&self, x: &[f64; 5]) -> Vec<f64> {
        self.set_inputs(x);
        self.read()
    }

    fn read(&self) -> Vec<f64> {
        let mut y = vec![0.0; self.output_vrs.len()];
        // SAFETY: as above.
        let status = unsafe {
            self.fmu
                .lib
                .fmi2GetReal(self.c, self.output_vrs.as_ptr(), y.len(), y.as_mut_ptr())
        };
        assert_eq!(status, fmi2Status_fmi2OK, "fmi2GetReal at {x:?}", x = y);
        y
    }

    /// J · seed for every output.
    fn derivative(&self, knowns: &[u32], seed: &[f64]) -> Vec<f64> {
        let mut out = vec![f64::NAN; self.output_vrs.len()];
        // SAFETY: as above.
        let status = unsafe {
            self.fmu.lib.fmi2GetDirectionalDerivative(
                self.c,
                self.output_vrs.as_ptr(),
                out.len(),
                knowns.as_ptr(),
                knowns.len(),
                seed.as_ptr(),
                out.as_mut_ptr(),
            )
        };
        assert_eq!(status, fmi2Status_fmi2OK, "fmi2GetDirectionalDerivative");
        out
    }
}

/// The central difference step of input j here: 1e-3 of its scale (the FMU uses 1e-4).
fn test_step(x: &[f64; 5], j: usize) -> f64 {
    let eps = x[0].hypot(x[1]) / CLEARANCE_M;
    let omega = x[4].abs().max(1.0);
    match j {
        0 | 1 => 1e-3 * CLEARANCE_M * (1.0 - eps),
        2 | 3 => 1e-3 * x[2].hypot(x[3]).max(CLEARANCE_M * omega),
        _ => 1e-3 * omega,
    }
}

fn wrap(d: f64, angle: bool) -> f64 {
    if angle {
        (d + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
    } else {
        d
    }
}

#[derive(Default, Debug)]
struct Tally {
    compared: usize,
    /// At e = 0, where |e| and the line of centres have their corner.
    not_differentiable_centred: usize,
    not_differentiable: usize,
    undeclared_zero: usize,
}

#[test]
fn every_declared_pair_of_every_model_matches_central_differences() {
    let fmu = RawFmu::load(&fmu_path(FMU)).expect("JournalBearing.fmu loads");
    let s = structure(&fmu);
    assert_eq!(s.inputs.len(), 5, "the five kinematic inputs");
    assert!(
        s.outputs.len() >= 17,
        "every output listed in ModelStructure"
    );
    let angle = &s.angle;
    assert!(
        angle.iter().filter(|&&a| a).count() >= 2,
        "theta_1 and theta_2 are in rad"
    );
    let configurations = [
        ("sommerfeld", "exact", "reynolds"),
        ("gumbel", "exact", "reynolds"),
        ("dynamic", "exact", "reynolds"),
        ("dynamic", "rectangle", "reynolds"),
        ("finite", "exact", "reynolds"),
        ("finite", "exact", "clip"),
    ];
    let mut tally = Tally::default();
    let mut mismatches = Vec::new();
    let mut corners = Vec::new();
    for (model, quadrature, cavitation) in configurations {
        let records = Records::default();
        let c = fmu.instantiate(c"directional", &records, true);
        assert!(!c.is_null());
        let set_int = |name: &str, value: i32| {
            let vr = vr(&fmu.import, name);
            // SAFETY: live instance, one element.
            assert_eq!(unsafe { fmu.lib.fmi2SetInteger(c, &vr, 1, &value) }, 0);
        };
        // SAFETY: live instance.
        unsafe {
            assert_eq!(fmu.lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
            assert_eq!(fmu.lib.fmi2EnterInitializationMode(c), 0);
        }
        set_int("model", s.item("FilmModel", model));
        set_int("quadrature", s.item("Quadrature", quadrature));
        set_int("cavitation", s.item("Cavitation", cavitation));
        // The paper's uniform 30 × 30 cells: the default adaptive mesh has finer cells, more of
        // which change state within this test's large step, so fewer pairs would qualify as
        // differentiable here; its K and C are checked against central differences in
        // tests/finite_model.rs and tests/finite_supply.rs.
        set_int("mesh", s.item("Mesh", "uniform"));
        // SAFETY: live instance.
        assert_eq!(unsafe { fmu.lib.fmi2ExitInitializationMode(c) }, 0);
        let bearing = Bearing {
            fmu: &fmu,
            c,
            input_vrs: s.inputs.iter().map(|(_, vr)| *vr).collect(),
            output_vrs: s.outputs.iter().map(|(_, vr)| *vr).collect(),
        };
        let config = format!("{model}/{quadrature}/{cavitation}");
        // Each output's size over the states, for an absolute floor of the comparison.
        let mut typical = vec![0.0f64; s.outputs.len()];
        for (_, x) in states() {
            for (t, y) in typical.iter_mut().zip(bearing.outputs(&x)) {
                *t = t.max(y.abs());
            }
        }
        for (label, x) in states() {
            let y0 = bearing.outputs(&x);
            let mut columns = Vec::new();
            let mut smooth = vec![true; s.outputs.len()];
            for j in 0..5 {
                columns.push(bearing.derivative(&[bearing.input_vrs[j]], &[1.0]));
                assert_eq!(
                    bearing
                        .read()
                        .iter()
                        .map(|v| v.to_bits())
                        .collect::<Vec<_>>(),
                    y0.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                    "{config} {label}: outputs changed by a derivative call"
                );
            }
            // The largest change of each output over the inputs' scales (1e3 test steps), at
            // least 1e-2 of the output's size over the states.
            let sensitivity: Vec<f64> = (0..s.outputs.len())
                .map(|i| {
                    (0..5)
                        .map(|j| columns[j][i].abs() * 1e3 * test_step(&x, j))
                        .fold(1e-2 * typical[i], f64::max)
                })
                .collect();
            for j in 0..5 {
                let d = &columns[j];
                let h = test_step(&x, j);
                // Central, forward and backward quotients with step h.
                let quotients = |h: f64| {
                    let (mut plus, mut minus) = (x, x);
                    plus[j] += h;
                    minus[j] -= h;
                    let (p, m) = (bearing.outputs(&plus), bearing.outputs(&minus));
                    let q = |a: &[f64], b: &[f64], over: f64| {
                        (0..a.len())
                            .map(|i| wrap(a[i] - b[i], angle[i]) / over)
                            .collect::<Vec<_>>()
                    };
                    (q(&p, &m, 2.0 * h), q(&p, &y0, h), q(&y0, &m, h))
                };
                let (coarse, forward, backward) = quotients(h);
                let (fine, _, _) = quotients(0.5 * h);
                bearing.set_inputs(&x);
                for (i, (name, _)) in s.outputs.iter().enumerate() {
                    let pair = format!("{config} {label}: d{name}/d{}", s.inputs[j].0);
                    assert!(d[i].is_finite(), "{pair} = {}", d[i]);
                    if !s.depends[i][j] {
                        assert!(
                            d[i] == 0.0 && coarse[i] == 0.0,
                            "{pair} undeclared in ModelStructure but {} (difference {})",
                            d[i],
                            coarse[i]
                        );
                        tally.undeclared_zero += 1;
                        continue;
                    }
                    // Floor: 1e-7 of that (rounding, solver tolerance, and the short-bearing
                    // models' linearisation at eps = 1e-8 instead of 0 are below it).
                    let floor = 1e-7 * sensitivity[i] / (1e3 * h);
                    // A corner (|e| at e = 0) has equal central quotients but unequal
                    // one-sided ones; a jump has unequal central quotients.
                    let one_sided = forward[i].abs().max(backward[i].abs());
                    if (coarse[i] - fine[i]).abs() > 1e-3 * fine[i].abs() + 10.0 * floor
                        || (forward[i] - backward[i]).abs() > 2e-2 * one_sided + 10.0 * floor
                    {
                        let centred = x[0] == 0.0 && x[1] == 0.0;
                        let exact = matches!(name.as_str(), "F_x" | "F_y" | "eps" | "h_min");
                        // The closed forms are smooth off e = 0; the Finite model's
                        // force has kinks where a cell cavitates.
                        assert!(
                            centred || !exact || model == "finite",
                            "{pair}: not differentiable? {coarse:?} {fine:?}",
                            coarse = coarse[i],
                            fine = fine[i]
                        );
                        if centred {
                            tally.not_differentiable_centred += 1;
                        } else {
                            tally.not_differentiable += 1;
                            corners.push(format!("{config} {label} d{name}/d{}", s.inputs[j].0));
                        }
                        smooth[i] = false;
                        continue;
                    }
                    // Richardson's extrapolation of the two: error O(h⁴), so the expected
                    // value is closer to the derivative than either quotient (or the FMU's).
                    let expected = (4.0 * fine[i] - coarse[i]) / 3.0;
                    if (d[i] - expected).abs() > 2e-3 * expected.abs().max(d[i].abs()) + floor {
                        mismatches.push(format!(
                            "{pair}: FMU {} vs {expected} from central differences {} and {} \
                             (floor {floor})",
                            d[i], coarse[i], fine[i],
                        ));
                    }
                    tally.compared += 1;
                }
            }
            // One call with every input seeded is the same linear combination (where the
            // output is differentiable: at a corner the answer along a combined direction is
            // the symmetric difference along it, not a sum).
            let seed = [0.3, -0.7, 0.5, 1.1, -0.2];
            let combined = bearing.derivative(&bearing.input_vrs, &seed);
            // Except for the Finite model at e = 0: its mesh turns with e, so there the output
            // along a direction depends (by the discretisation error) on the mesh orientation
            // that direction selects, and is not linear in it.
            let centred = x[0] == 0.0 && x[1] == 0.0;
            for (i, (name, _)) in s.outputs.iter().enumerate() {
                // film_volume and cavitated_area_fraction of reynolds and clip sum over the
                // cells with p > 0: their derivatives are at the rounding level (the seeded
                // call and the sum of columns differ in the 15th digit of the volume).
                let cell_count = matches!(name.as_str(), "film_volume" | "cavitated_area_fraction");
                if !smooth[i] || (model == "finite" && (centred || cell_count)) {
                    continue;
                }
                let sum: f64 = (0..5).map(|j| columns[j][i] * seed[j]).sum();
                let size: f64 = (0..5)
                    .map(|j| {
                        let floor = 1e-7 * sensitivity[i] / (1e3 * test_step(&x, j));
                        (columns[j][i].abs() + floor) * seed[j].abs()
                    })
                    .sum();
                if (combined[i] - sum).abs() > 2e-3 * size {
                    mismatches.push(format!(
                        "{config} {label}: seeded d{name} {} vs {sum}",
                        combined[i]
                    ));
                }
            }
        }
        // The instance is still in a good state: it steps and terminates, and nothing was
        // refused on the way.
        // SAFETY: live instance.
        unsafe {
            assert_eq!(fmu.lib.fmi2DoStep(c, 0.0, 1e-5, 1), fmi2Status_fmi2OK);
            assert_eq!(fmu.lib.fmi2Terminate(c), fmi2Status_fmi2OK);
            fmu.lib.fmi2FreeInstance(c);
        }
        let refused: Vec<_> = records
            .lock()
            .unwrap()
            .iter()
            .filter(|r| r.status >= fmi2Status_fmi2Warning)
            .map(|r| r.message.clone())
            .collect();
        assert!(refused.is_empty(), "{config}: {refused:?}");
    }
    eprintln!("{tally:?}\nnot differentiable off e = 0: {corners:#?}");
    assert!(mismatches.is_empty(), "{}", mismatches.join("\n"));
    // Away from e = 0 nearly every pair is differentiable and compared (the rest: the
    // Dynamic zone edges and cavitated cells switching within the test's step).
    assert!(
        tally.not_differentiable * 20 < tally.compared,
        "too few pairs compared: {tally:?}"
    );
}

/// A journal a subnormal distance off centre (5e-324 m: a fuzzed input): eps and h_min have a
/// finite derivative there (|e| c underflowed to 0 and made it 0/0), along e or along nothing.
#[test]
fn eps_and_h_min_have_a_finite_derivative_at_a_subnormal_eccentricity() {
    let fmu = RawFmu::load(&fmu_path(FMU)).expect("JournalBearing.fmu loads");
    let s = structure(&fmu);
    let records = Records::default();
    let c = fmu.instantiate(c"subnormal", &records, true);
    assert!(!c.is_null());
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmu.lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
        assert_eq!(fmu.lib.fmi2EnterInitializationMode(c), 0);
        assert_eq!(fmu.lib.fmi2ExitInitializationMode(c), 0);
    }
    let bearing = Bearing {
        fmu: &fmu,
        c,
        input_vrs: s.inputs.iter().map(|(_, vr)| *vr).collect(),
        output_vrs: ["eps", "h_min"]
            .iter()
            .map(|n| vr(&fmu.import, n))
            .collect(),
    };
    bearing.set_inputs(&[5e-324, 0.0, 0.0, 0.0, 250.0]);
    let e_x = vr(&fmu.import, "e_x");
    for (knowns, seed) in [(vec![e_x], vec![1.0]), (vec![], vec![])] {
        let d = bearing.derivative(&knowns, &seed);
        assert!(d.iter().all(|v| v.is_finite()), "{knowns:?}: {d:?}");
    }
    // SAFETY: live instance, freed once.
    unsafe { fmu.lib.fmi2FreeInstance(c) };
}
