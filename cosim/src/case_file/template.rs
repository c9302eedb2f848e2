//! The commented starting file `cosim new-case` writes: the paper's case.

use super::schema::FilmModelName;

/// The paper's case (Daniel, Machado & Cavalca 2016, Tables 1 and 2) for `model` at
/// `length_to_diameter`, every key commented; the Finite model on the paper's 30 × 30 mesh.
pub fn paper_case_text(model: FilmModelName, length_to_diameter: f64) -> String {
    // Rounded to the nanometre so that the file reads 0.004, not 0.004000000000000001.
    let length_m = (0.020 * length_to_diameter * 1e9).round() / 1e9;
    let finite = if model == FilmModelName::Finite {
        "mesh = \"paper\"           # adaptive | uniform | paper (the paper's: fixed in the bearing)\n\
         n_theta = 30             # cells around (mesh = uniform | paper)\n\
         n_z = 30                 # cells along the axis (mesh = uniform | paper)\n"
    } else {
        "# mesh = \"adaptive\"     # finite model: adaptive | uniform | paper\n\
         # n_theta = 30           # cells around (mesh = uniform | paper)\n\
         # n_z = 30               # cells along the axis (mesh = uniform | paper)\n"
    };
    format!(
        r#"# A lubejoint case: `cosim run --case THIS.toml --out run.csv` (docs/cases.md).
# Keys are the FMUs' variable names; a commented key shows the FMU's default.
# The paper's case: Daniel, Machado & Cavalca, Mech. Mach. Theory 99 (2016), Tables 1-2,
# L/D = {length_to_diameter}.

[bearing]
model = {quoted_model:<16} # sommerfeld | gumbel | dynamic | finite
D = 0.020                # journal diameter [m]
L = {length_m:<20?} # bearing length [m]
c = 20e-6                # radial clearance [m] (also the SliderCrank's clearance)
mu = 0.0117              # dynamic viscosity [Pa s]
# quadrature = "exact"   # dynamic model: exact | rectangle
# quadrature_points = 100  # quadrature = rectangle: points (1..=100000)
# cavitation = "reynolds"  # finite model: reynolds | clip | mass_conserving
{finite}# accuracy = 0.01        # mesh = adaptive: target relative force error (1e-4 ... 0.1)
# supply = "none"        # finite model: none | max_film_line | axial_grooves
# supply_pressure = 0.0  # gauge supply pressure [Pa], >= 0
# groove_count = 2       # supply = axial_grooves: 1..=8
# groove_angle = 0.0     # first groove's centre, counter-clockwise from +X [rad]
# groove_width = 0.3490658503988659  # each groove's width [rad], < 2 pi / groove_count
# ambient_pressure = 0.0 # finite model: gauge pressure at the ends [Pa] (newer FMUs)
# initial_fill = 1.0     # mass_conserving: film fraction at the start, 0 ... 1 (newer FMUs)

[mechanism]
# crank_length = 0.0508  # r [m]
# rod_length = 0.2032    # l [m], > r
# rod_com = 0.0508       # rod centre of mass from the crank pin [m], 0 ... l
# crank_inertia = 0.006  # about the pivot [kg m^2]
# rod_inertia = 0.01     # about its centre of mass [kg m^2]
# crank_mass = 0.8       # [kg]
# rod_mass = 1.36        # [kg]
# slider_mass = 0.91     # [kg]
# g = 9.81               # [m/s^2], >= 0
# gravity_direction = "along_x"  # along_x | minus_y | off
# drive = "free"         # free | constant_speed
crank_speed_0 = 250.0    # initial (free) or constant crank speed [rad/s]; negative: clockwise
# tolerance = 1e-8       # relative tolerance of the mechanism's integrator, (0, 1)

[run]
revolutions = 5.0        # crank revolutions; or end_time = ... [s] (exactly one)
coupling = "linearized"  # linearized | zoh | monolithic
# rtol = 1e-3            # linearized: relative tolerance on the predicted force, (0, 1)
# atol = 1e-3            # linearized: absolute tolerance on it [N], >= 0
# initial_step = 1e-6    # linearized: first communication step [s]
# min_step = 1e-12       # linearized: smallest communication step [s]
# max_step = 1e-3        # linearized: largest communication step [s]
# step = 3e-8            # zoh: communication step [s]; absent: half its stability limit
# allow_unstable_step = false  # zoh: run a step above that limit anyway (with a warning)
# samples_per_revolution = 360  # output rows per revolution, uniform in crank angle
# outputs = ["K", "C"]   # extra columns: stiffness K_xx..K_yy, damping C_xx..C_yy
# bearing_fmu = "fmu-build/JournalBearing.fmu"
# crank_fmu = "fmu-build/SliderCrank.fmu"
"#,
        quoted_model = format!("\"{}\"", model.item()),
    )
}
