//! `cosim`: run the slider–crank with a lubricated piston pin, coupled through FMI 2.0.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};

use lubejoint::mechanism::{CrankDrive, GravityDirection};
use lubejoint::physics::{Cavitation, FiniteMesh, Quadrature, MAX_ACCURACY, MIN_ACCURACY};
use lubejoint_cosim::master::{write_csv, Coupling};
use lubejoint_cosim::study::{self, Case, CaseCoupling, ModelChoice};

#[derive(Parser)]
#[command(
    name = "cosim",
    version,
    about = "Co-simulate a slider-crank whose piston pin runs in a hydrodynamic journal bearing",
    long_about = "Couples JournalBearing.fmu (film force from eccentricity and velocities) to \
SliderCrank.fmu (the mechanism) through FMI 2.0 co-simulation, after Daniel, Machado & Cavalca, \
Mech. Mach. Theory 99 (2016). All quantities are SI. The defaults are the paper's case: \
D = 20 mm, c = 20 um, mu = 0.0117 Pa.s, free crank starting at 250 rad/s from top dead centre, \
gravity along the slider axis."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run one case and write its time series (sampled at uniform crank angle) to a CSV file.
    Run(RunArgs),
    /// Reproduce the paper's study: every model at every L/D through the FMUs, the global
    /// errors (Tables 3-8), run times (Table 9) and figures, written to results/.
    Reproduce(ReproduceArgs),
    /// Measure run times side by side: each case through the FMUs (linearized coupling) and
    /// monolithic, rounds interleaved; prints the FMI overhead and the ratio to the Dynamic
    /// model, and writes bench.csv and bench.md.
    Bench(BenchArgs),
}

#[derive(Args)]
struct BenchArgs {
    /// Directory for bench.csv and bench.md
    #[arg(long, default_value = "results")]
    out_dir: PathBuf,
    /// L/D ratios (comma-separated)
    #[arg(long, value_delimiter = ',', default_values_t = [0.2, 0.5])]
    ld: Vec<f64>,
    /// Models (comma-separated)
    #[arg(long, value_enum, value_delimiter = ',', default_values_t = [ModelArg::Dynamic, ModelArg::Finite])]
    model: Vec<ModelArg>,
    /// Crank revolutions per run
    #[arg(long, default_value_t = 5.0)]
    revolutions: f64,
    /// Runs of each case (the median is reported)
    #[arg(long, default_value_t = 5)]
    rounds: usize,
    /// The bearing FMU
    #[arg(long, default_value = "fmu-build/JournalBearing.fmu")]
    bearing_fmu: PathBuf,
    /// The mechanism FMU
    #[arg(long, default_value = "fmu-build/SliderCrank.fmu")]
    crank_fmu: PathBuf,
}

#[derive(Args)]
struct ReproduceArgs {
    /// Directory for REPORT.md, the CSV tables and the PNG figures
    #[arg(long, default_value = "results")]
    out_dir: PathBuf,
    /// L/D ratios (comma-separated)
    #[arg(long, value_delimiter = ',', default_values_t = [0.2, 0.3, 0.4, 0.5, 1.0])]
    ld: Vec<f64>,
    /// Crank revolutions per run (the comparison uses the last one)
    #[arg(long, default_value_t = 5.0)]
    revolutions: f64,
    /// How the bearing and the mechanism are coupled
    #[arg(long, value_enum, default_value = "linearized")]
    coupling: CouplingArg,
    /// The bearing FMU
    #[arg(long, default_value = "fmu-build/JournalBearing.fmu")]
    bearing_fmu: PathBuf,
    /// The mechanism FMU
    #[arg(long, default_value = "fmu-build/SliderCrank.fmu")]
    crank_fmu: PathBuf,
    /// Skip the coupling-fidelity section (each coupling against the monolithic run, with a
    /// scan of the zoh step); saves about a minute
    #[arg(long)]
    no_fidelity: bool,
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
enum ModelArg {
    /// Infinitely short bearing, full film (pressure integrated over 2 pi)
    Sommerfeld,
    /// Infinitely short bearing, half film fixed to the line of centres
    Gumbel,
    /// Infinitely short bearing, positive half film moving with the squeeze term (the paper's model)
    Dynamic,
    /// Full 2-D Reynolds equation by finite volumes, p >= 0
    Finite,
}

impl From<ModelArg> for ModelChoice {
    fn from(model: ModelArg) -> Self {
        match model {
            ModelArg::Sommerfeld => ModelChoice::Sommerfeld,
            ModelArg::Gumbel => ModelChoice::Gumbel,
            ModelArg::Dynamic => ModelChoice::Dynamic,
            ModelArg::Finite => ModelChoice::Finite,
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum CouplingArg {
    /// Fixed step, force held over the step (needs tiny steps near contact: set --step)
    Zoh,
    /// Force linearised with the bearing's K and C, adaptive step (recommended)
    Linearized,
    /// One ODE with the film model inside, no FMI: the reference
    Monolithic,
}

#[derive(Clone, Copy, ValueEnum)]
enum CavitationArg {
    /// p >= 0 complementarity (Reynolds / Swift-Stieber boundary condition)
    Reynolds,
    /// Solve the linear problem, then zero negative pressures
    Clip,
}

#[derive(Clone, Copy, ValueEnum)]
enum QuadratureArg {
    /// Closed-form integrals over the moving limits
    Exact,
    /// The paper's rectangle rule (see --rectangle-points)
    Rectangle,
}

#[derive(Clone, Copy, ValueEnum)]
enum DriveArg {
    /// No torque on the crank; it starts at --crank-speed (the paper)
    Free,
    /// The crank turns at --crank-speed whatever the load
    ConstantSpeed,
}

#[derive(Clone, Copy, ValueEnum)]
enum MeshArg {
    /// Cells chosen and graded by the model for --accuracy (the FMU's default)
    Adaptive,
    /// --cells uniform cells turning with the line of centres
    Uniform,
    /// --cells uniform cells fixed in the bearing frame (the paper's mesh)
    Paper,
}

#[derive(Clone, Copy, ValueEnum)]
enum GravityArg {
    /// Along +X, the slider axis (the paper)
    AlongX,
    /// Along -Y
    MinusY,
    /// No gravity
    Off,
}

#[derive(Args)]
struct RunArgs {
    /// Film model of the piston-pin bearing
    #[arg(long, value_enum, default_value = "dynamic")]
    model: ModelArg,
    /// Length-to-diameter ratio L/D of the bearing (paper: 0.2, 0.3, 0.4, 0.5, 1.0)
    #[arg(long, default_value_t = 0.5)]
    ld: f64,
    /// Cavitation treatment of the finite model
    #[arg(long, value_enum, default_value = "reynolds")]
    cavitation: CavitationArg,
    /// How the finite model lays out its cells: adaptive picks them for --accuracy; uniform
    /// (turning with the line of centres) and paper (fixed in the bearing) use --cells
    #[arg(long, value_enum, default_value = "adaptive")]
    mesh: MeshArg,
    /// Target relative error of the finite model's force with --mesh adaptive (1e-4 ... 0.1)
    #[arg(long, default_value_t = 0.01)]
    accuracy: f64,
    /// Cells of --mesh uniform or paper, around x along (paper: 30x30)
    #[arg(long, default_value = "30x30", value_parser = parse_cells)]
    cells: (usize, usize),
    /// How the dynamic model integrates the pressure
    #[arg(long, value_enum, default_value = "exact")]
    quadrature: QuadratureArg,
    /// Points of the rectangle rule (paper: 100)
    #[arg(long, default_value_t = 100)]
    rectangle_points: usize,
    /// Crank revolutions to simulate (the paper compares after the 4th)
    #[arg(long, default_value_t = 5.0)]
    revolutions: f64,
    /// How the bearing and the mechanism are coupled
    #[arg(long, value_enum, default_value = "linearized")]
    coupling: CouplingArg,
    /// Communication step of --coupling zoh [s]
    #[arg(long, default_value_t = 1e-7)]
    step: f64,
    /// Relative tolerance on the force predicted over a communication step (--coupling linearized)
    #[arg(long, default_value_t = 1e-3)]
    coupling_rtol: f64,
    /// Relative tolerance of the mechanism's integrator
    #[arg(long, default_value_t = 1e-8)]
    rtol: f64,
    /// Crank drive
    #[arg(long, value_enum, default_value = "free")]
    drive: DriveArg,
    /// Initial (free) or constant crank speed [rad/s]
    #[arg(long, default_value_t = 250.0)]
    crank_speed: f64,
    /// Direction of gravity (9.81 m/s^2)
    #[arg(long, value_enum, default_value = "along-x")]
    gravity: GravityArg,
    /// Output samples per crank revolution (uniform in crank angle)
    #[arg(long, default_value_t = 360)]
    points_per_rev: usize,
    /// The bearing FMU
    #[arg(long, default_value = "fmu-build/JournalBearing.fmu")]
    bearing_fmu: PathBuf,
    /// The mechanism FMU
    #[arg(long, default_value = "fmu-build/SliderCrank.fmu")]
    crank_fmu: PathBuf,
    /// CSV file to write (columns time,q,e_x,e_y,v_x,v_y,F_x,F_y,h_min,eps,omega,q_dot; SI)
    #[arg(long)]
    out: PathBuf,
}

fn parse_cells(text: &str) -> Result<(usize, usize), String> {
    let (a, b) = text
        .split_once('x')
        .ok_or_else(|| format!("cells '{text}' is not of the form N_THETAxN_Z, e.g. 30x30"))?;
    let parse = |s: &str| {
        s.trim()
            .parse::<usize>()
            .map_err(|_| format!("cells '{text}': '{s}' is not a whole number"))
    };
    let cells = (parse(a)?, parse(b)?);
    if cells.0 < 4 || cells.1 < 4 {
        return Err(format!(
            "cells '{text}': at least 4 cells in each direction"
        ));
    }
    Ok(cells)
}

fn positive(name: &str, value: f64) -> Result<(), String> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(format!("--{name} must be a finite number > 0, got {value}"))
    }
}

impl RunArgs {
    fn case(&self) -> Result<Case, String> {
        positive("ld", self.ld)?;
        positive("revolutions", self.revolutions)?;
        positive("step", self.step)?;
        positive("coupling-rtol", self.coupling_rtol)?;
        positive("rtol", self.rtol)?;
        positive("crank-speed", self.crank_speed)?;
        if self.points_per_rev == 0 {
            return Err("--points-per-rev must be at least 1".into());
        }
        if self.rectangle_points == 0 {
            return Err("--rectangle-points must be at least 1".into());
        }
        let mut case = Case::paper(self.model.into(), self.ld);
        case.quadrature = match self.quadrature {
            QuadratureArg::Exact => Quadrature::Exact,
            QuadratureArg::Rectangle => Quadrature::Rectangle {
                points: self.rectangle_points,
            },
        };
        if !(MIN_ACCURACY..=MAX_ACCURACY).contains(&self.accuracy) {
            return Err(format!(
                "--accuracy must be in [{MIN_ACCURACY:e}, {MAX_ACCURACY}], got {}",
                self.accuracy
            ));
        }
        case.finite.mesh = match self.mesh {
            MeshArg::Adaptive => FiniteMesh::Adaptive,
            MeshArg::Uniform => FiniteMesh::Uniform,
            MeshArg::Paper => FiniteMesh::Paper,
        };
        case.finite.accuracy = self.accuracy;
        case.finite.n_theta = self.cells.0;
        case.finite.n_z = self.cells.1;
        case.finite.cavitation = match self.cavitation {
            CavitationArg::Reynolds => Cavitation::Reynolds,
            CavitationArg::Clip => Cavitation::Clip,
        };
        case.revolutions = self.revolutions;
        case.coupling = match self.coupling {
            CouplingArg::Zoh => CaseCoupling::Fmi(Coupling::ZeroOrderHold { step_s: self.step }),
            CouplingArg::Linearized => {
                let mut coupling = Coupling::linearized_default();
                if let Coupling::Linearized { rtol, .. } = &mut coupling {
                    *rtol = self.coupling_rtol;
                }
                CaseCoupling::Fmi(coupling)
            }
            CouplingArg::Monolithic => CaseCoupling::Monolithic,
        };
        case.integrator_rtol = self.rtol;
        case.mechanism.drive = match self.drive {
            DriveArg::Free => CrankDrive::Free {
                initial_speed_rad_s: self.crank_speed,
            },
            DriveArg::ConstantSpeed => CrankDrive::ConstantSpeed {
                speed_rad_s: self.crank_speed,
            },
        };
        case.mechanism.gravity_direction = match self.gravity {
            GravityArg::AlongX => GravityDirection::AlongX,
            GravityArg::MinusY => GravityDirection::MinusY,
            GravityArg::Off => GravityDirection::Off,
        };
        case.points_per_revolution = self.points_per_rev;
        case.bearing_fmu = self.bearing_fmu.clone();
        case.crank_fmu = self.crank_fmu.clone();
        Ok(case)
    }
}

/// A bar over simulated time; indicatif hides it when stderr is not a terminal.
fn progress_bar(end_s: f64) -> ProgressBar {
    let bar = ProgressBar::new(1000);
    bar.set_style(
        ProgressStyle::with_template("{spinner} [{elapsed_precise}] {bar:40} {percent}% {msg}")
            .expect("static template"),
    );
    bar.set_message(format!("of {end_s:.4} s simulated"));
    bar
}

fn run(args: &RunArgs) -> Result<(), String> {
    let case = args.case()?;
    let end_s = case.end_time_s();
    let bar = progress_bar(end_s);
    let mut progress = |t: f64| bar.set_position((1000.0 * t / end_s) as u64);
    let result = study::run_case(&case, &mut progress).map_err(|e| e.to_string());
    bar.finish_and_clear();
    let result = result?;
    write_csv(&args.out, &result.samples).map_err(|e| e.to_string())?;
    let reversals = result
        .force_reversals
        .map_or(String::new(), |n| format!(", {n} force reversals"));
    eprintln!(
        "{} samples written to {} ({} steps, {} force evaluations{reversals}, {:.2} s wall)",
        result.samples.len(),
        args.out.display(),
        result.steps,
        result.force_evaluations,
        result.wall_s
    );
    Ok(())
}

/// The paper's case as the template of a multi-case command, after checking its options.
fn study_template(
    revolutions: f64,
    ratios: &[f64],
    bearing_fmu: &Path,
    crank_fmu: &Path,
) -> Result<Case, String> {
    positive("revolutions", revolutions)?;
    for &ld in ratios {
        positive("ld", ld)?;
    }
    let mut template = Case::paper(ModelChoice::Dynamic, 0.5);
    template.revolutions = revolutions;
    template.bearing_fmu = bearing_fmu.to_path_buf();
    template.crank_fmu = crank_fmu.to_path_buf();
    Ok(template)
}

fn reproduce(args: &ReproduceArgs) -> Result<(), String> {
    let mut template = study_template(
        args.revolutions,
        &args.ld,
        &args.bearing_fmu,
        &args.crank_fmu,
    )?;
    template.coupling = match args.coupling {
        CouplingArg::Zoh => CaseCoupling::Fmi(Coupling::ZeroOrderHold { step_s: 1e-7 }),
        CouplingArg::Linearized => CaseCoupling::Fmi(Coupling::linearized_default()),
        CouplingArg::Monolithic => CaseCoupling::Monolithic,
    };
    let options = study::StudyOptions {
        out_dir: args.out_dir.clone(),
        ratios: args.ld.clone(),
        models: ModelChoice::ALL.to_vec(),
        template,
        fidelity: !args.no_fidelity,
    };
    let end_s = options.template.end_time_s();
    let bar = progress_bar(end_s);
    let result = study::reproduce(
        &options,
        &mut |name| bar.println(format!("running {name}")),
        &mut |t| bar.set_position((1000.0 * t / end_s).min(1000.0) as u64),
    );
    bar.finish_and_clear();
    let report = result.map_err(|e| e.to_string())?;
    eprintln!("report written to {}", report.display());
    Ok(())
}

fn bench(args: &BenchArgs) -> Result<(), String> {
    let template = study_template(
        args.revolutions,
        &args.ld,
        &args.bearing_fmu,
        &args.crank_fmu,
    )?;
    let options = study::bench::BenchOptions {
        template,
        models: args.model.iter().map(|&m| m.into()).collect(),
        ratios: args.ld.clone(),
        rounds: args.rounds,
    };
    let rows = study::bench::benchmark(&options, &mut |round| {
        eprintln!("round {} of {}", round + 1, args.rounds)
    })
    .map_err(|e| e.to_string())?;
    let table = study::bench::markdown(&rows);
    println!("{table}");
    std::fs::create_dir_all(&args.out_dir)
        .and_then(|_| std::fs::write(args.out_dir.join("bench.csv"), study::bench::csv(&rows)))
        .and_then(|_| std::fs::write(args.out_dir.join("bench.md"), &table))
        .map_err(|e| format!("cannot write to {}: {e}", args.out_dir.display()))?;
    eprintln!(
        "bench.csv and bench.md written to {}",
        args.out_dir.display()
    );
    Ok(())
}

fn main() -> ExitCode {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let cli = Cli::parse();
    let outcome = match &cli.command {
        Command::Run(args) => run(args),
        Command::Reproduce(args) => reproduce(args),
        Command::Bench(args) => bench(args),
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("cosim: error: {message}");
            ExitCode::FAILURE
        }
    }
}
