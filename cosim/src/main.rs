//! `cosim`: run the slider–crank with a lubricated piston pin, coupled through FMI 2.0.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::parser::ValueSource;
use clap::{ArgMatches, Args, CommandFactory, FromArgMatches, Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};

use lubejoint_cosim::case_file::{self, FilmModelName};
use lubejoint_cosim::master::{
    operating_points, operating_points_csv, operating_points_table, write_atomically, write_csv,
    Coupling, CsvColumns,
};
use lubejoint_cosim::study::{self, zoh_stability, Case, CaseCoupling, ModelChoice};
use nalgebra::Vector2;

#[derive(Parser)]
#[command(
    name = "cosim",
    version,
    about = "Co-simulate a slider-crank whose piston pin runs in a hydrodynamic journal bearing",
    long_about = "Couples JournalBearing.fmu (film force from eccentricity and velocities) to \
SliderCrank.fmu (the mechanism) through FMI 2.0 co-simulation, after Daniel, Machado & Cavalca, \
Mech. Mach. Theory 99 (2016). All quantities are SI. The defaults are the paper's case: \
D = 20 mm, c = 20 µm, mu = 0.0117 Pa.s, free crank starting at 250 rad/s from top dead centre, \
gravity along the slider axis."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run one case and write its time series (sampled at uniform crank angle) to a CSV file
    /// and its cycle summary beside it (RUN.summary.json). The case comes from --case FILE
    /// (docs/cases.md), else the paper's case; --set and the other flags override it.
    Run(RunArgs),
    /// Write the paper's case as a commented starting case file.
    NewCase(NewCaseArgs),
    /// Find where the journal settles under a steady load at each speed (Newton on the
    /// JournalBearing FMU's force with its stiffness K) and print, and optionally write as CSV,
    /// the film there: eps, attitude, h_min, p_max, losses, flows, K and C, the Sommerfeld
    /// number S and K c/W, C c omega/W.
    OperatingPoint(OperatingPointArgs),
    /// Reproduce the paper's study: every model at every L/D through the FMUs, the global
    /// errors (Tables 3-8), run times (Table 9) and figures, written to results/.
    Reproduce(ReproduceArgs),
    /// Measure run times side by side: each case through the FMUs (linearized coupling) and
    /// monolithic, rounds interleaved; prints the FMI overhead and the ratio to the Dynamic
    /// model, and writes bench.csv and the table of bench.md (between its markers); --fed adds
    /// the study's fed films (through the FMUs).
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
    /// Also measure, at each L/D, the study's fed films: the Finite model with the pin feed,
    /// cavitation reynolds and mass_conserving, on the cells `reproduce` uses (fixed in the
    /// bearing: 360 x 20 at L/D <= 0.3, else 90 x 20), through the FMUs only (linearized, the
    /// mass-conserving film at its tighter default tolerance; no monolithic run, it would take
    /// minutes), in the same rounds. Their rows show the ratio to the Dynamic linearized row of
    /// the same L/D (so keep dynamic in --model) and no FMI overhead
    #[arg(long)]
    fed: bool,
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
    /// Mass-conserving film (JFO) with a film content carried between steps (newer FMUs)
    MassConserving,
}

#[derive(Args)]
struct NewCaseArgs {
    /// The case file to write
    file: PathBuf,
    /// Film model
    #[arg(long, value_enum, default_value = "dynamic")]
    model: ModelArg,
    /// L/D of the paper's bearing (L = L/D x 20 mm)
    #[arg(long, default_value_t = 0.5)]
    ld: f64,
    /// Overwrite FILE if it exists
    #[arg(long)]
    force: bool,
}

#[derive(Args)]
struct OperatingPointArgs {
    /// The case file: its [bearing] table is used (docs/cases.md); without it the paper's
    /// bearing (L/D 0.5, Dynamic model)
    #[arg(long)]
    case: Option<PathBuf>,
    /// Override one case-file key, TABLE.KEY=VALUE (as for `cosim run`); repeat for more
    #[arg(long = "set", value_name = "TABLE.KEY=VALUE")]
    set: Vec<String>,
    /// The steady load on the journal, FX,FY [N] (e.g. --load=0,-500)
    #[arg(long, value_name = "FX,FY", allow_hyphen_values = true, value_parser = parse_load)]
    load: (f64, f64),
    /// Journal speeds relative to the bearing [rad/s], comma-separated; negative: clockwise
    #[arg(
        long,
        value_name = "S1[,S2...]",
        value_delimiter = ',',
        required = true,
        allow_hyphen_values = true
    )]
    speed: Vec<f64>,
    /// CSV file to write, one row per speed (the columns are in docs/cases.md)
    #[arg(long)]
    out: Option<PathBuf>,
    /// The bearing FMU (overrides the case's run.bearing_fmu)
    #[arg(long)]
    bearing_fmu: Option<PathBuf>,
}

fn parse_load(text: &str) -> Result<(f64, f64), String> {
    let (x, y) = text
        .split_once(',')
        .ok_or_else(|| format!("load '{text}' is not of the form FX,FY, e.g. 0,-500"))?;
    let parse = |s: &str| {
        s.trim()
            .parse::<f64>()
            .map_err(|_| format!("load '{text}': '{s}' is not a number"))
    };
    Ok((parse(x)?, parse(y)?))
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

/// The flags below --set each override one case-file key when given on the command line
/// (their defaults are the paper's case, the starting point without --case).
#[derive(Args)]
struct RunArgs {
    /// The case file (TOML: [bearing], [mechanism], [run]; see docs/cases.md and
    /// `cosim new-case`)
    #[arg(long)]
    case: Option<PathBuf>,
    /// Override one case-file key, TABLE.KEY=VALUE (e.g. bearing.c=10e-6,
    /// mechanism.crank_speed_0=-250, run.outputs=["K","C"]); repeat for more; applied after the
    /// file, before the flags below
    #[arg(long = "set", value_name = "TABLE.KEY=VALUE")]
    set: Vec<String>,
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
    /// Communication step of --coupling zoh [s]; without it, half the case's stability limit
    /// (refused above the limit: docs/cases.md)
    #[arg(long)]
    step: Option<f64>,
    /// Relative tolerance on the force predicted over a communication step (--coupling linearized)
    #[arg(long, default_value_t = 1e-3)]
    coupling_rtol: f64,
    /// Relative tolerance of the mechanism's integrator
    #[arg(long, default_value_t = 1e-8)]
    rtol: f64,
    /// Crank drive
    #[arg(long, value_enum, default_value = "free")]
    drive: DriveArg,
    /// Initial (free) or constant crank speed [rad/s]; negative: clockwise
    #[arg(long, default_value_t = 250.0, allow_negative_numbers = true)]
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
    /// CSV file to write (one column per FMU variable, SI; see docs/cases.md); the cycle
    /// summary goes to the same stem + .summary.json
    #[arg(long)]
    out: PathBuf,
    /// Also write the run's figures beside the CSV (h_min, p_max and power loss over crank
    /// angle, and pressure maps at the largest p_max and the thinnest film, for the last
    /// revolution)
    #[arg(long)]
    plots: bool,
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

/// A value-enum flag's name as the FMU's enumeration item (`constant-speed` → `constant_speed`).
fn item<T: ValueEnum>(value: &T) -> String {
    let name = value
        .to_possible_value()
        .expect("no skipped variants")
        .get_name()
        .replace('-', "_");
    format!("\"{name}\"")
}

impl RunArgs {
    /// The case-file overrides of the flags given on the command line, in order, and the
    /// L/D of --ld (L = L/D × D, with D from the case), if given.
    fn flag_overrides(&self, matches: &ArgMatches) -> (Vec<String>, Option<f64>) {
        let given = |id: &str| matches.value_source(id) == Some(ValueSource::CommandLine);
        let path = |p: &Path| format!("{:?}", p.display().to_string());
        let flags: Vec<(&str, &str, String)> = vec![
            ("model", "bearing.model", item(&self.model)),
            ("cavitation", "bearing.cavitation", item(&self.cavitation)),
            ("mesh", "bearing.mesh", item(&self.mesh)),
            (
                "accuracy",
                "bearing.accuracy",
                format!("{:?}", self.accuracy),
            ),
            ("cells", "bearing.n_theta", self.cells.0.to_string()),
            ("cells", "bearing.n_z", self.cells.1.to_string()),
            ("quadrature", "bearing.quadrature", item(&self.quadrature)),
            (
                "rectangle_points",
                "bearing.quadrature_points",
                self.rectangle_points.to_string(),
            ),
            (
                "revolutions",
                "run.revolutions",
                format!("{:?}", self.revolutions),
            ),
            ("coupling", "run.coupling", item(&self.coupling)),
            (
                "step",
                "run.step",
                format!("{:?}", self.step.unwrap_or_default()),
            ),
            (
                "coupling_rtol",
                "run.rtol",
                format!("{:?}", self.coupling_rtol),
            ),
            ("rtol", "mechanism.tolerance", format!("{:?}", self.rtol)),
            ("drive", "mechanism.drive", item(&self.drive)),
            (
                "crank_speed",
                "mechanism.crank_speed_0",
                format!("{:?}", self.crank_speed),
            ),
            (
                "gravity",
                "mechanism.gravity_direction",
                item(&self.gravity),
            ),
            (
                "points_per_rev",
                "run.samples_per_revolution",
                self.points_per_rev.to_string(),
            ),
            ("bearing_fmu", "run.bearing_fmu", path(&self.bearing_fmu)),
            ("crank_fmu", "run.crank_fmu", path(&self.crank_fmu)),
        ];
        let mut overrides: Vec<String> = self.set.clone();
        overrides.extend(
            flags
                .into_iter()
                .filter(|(id, _, _)| given(id))
                .map(|(_, key, value)| format!("{key}={value}")),
        );
        (overrides, given("ld").then_some(self.ld))
    }

    /// The case, with the run.step the file or the flags give (None: not given) and whether
    /// a step above the zero-order hold's limit is allowed.
    fn case(&self, matches: &ArgMatches) -> Result<(Case, Option<f64>, bool), String> {
        if matches.value_source("ld") == Some(ValueSource::CommandLine) {
            positive("ld", self.ld)?;
        }
        let text = case_text(self.case.as_deref())?;
        let (mut overrides, ld) = self.flag_overrides(matches);
        let error = |e: case_file::CaseError| e.to_string();
        if let Some(ld) = ld {
            let (file, _) = case_file::parse(&text, &overrides).map_err(error)?;
            let diameter_m = file.bearing.diameter_m.unwrap_or(0.020);
            overrides.push(format!("bearing.L={:?}", ld * diameter_m));
        }
        let (file, case) = case_file::parse(&text, &overrides).map_err(error)?;
        Ok((
            case,
            file.run.step_s,
            file.run.allow_unstable_step.unwrap_or(false),
        ))
    }
}

/// The text of the case file at `path`, or of the paper's case.
fn case_text(path: Option<&Path>) -> Result<String, String> {
    match path {
        Some(path) => std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read the case file {}: {e}", path.display())),
        None => Ok(case_file::paper_case_text(FilmModelName::Dynamic, 0.5)),
    }
}

fn operating_point(args: &OperatingPointArgs) -> Result<(), String> {
    let text = case_text(args.case.as_deref())?;
    let mut overrides = args.set.clone();
    if let Some(path) = &args.bearing_fmu {
        overrides.push(format!("run.bearing_fmu={:?}", path.display().to_string()));
    }
    let (_, case) = case_file::parse(&text, &overrides).map_err(|e| e.to_string())?;
    let setup = study::operating_point_setup(&case);
    let load_n = Vector2::new(args.load.0, args.load.1);
    let points = operating_points(&setup, load_n, &args.speed).map_err(|e| e.to_string())?;
    print!("{}", operating_points_table(&points));
    if let Some(out) = &args.out {
        write_atomically(out, &operating_points_csv(&points))
            .map_err(|e| format!("cannot write {}: {e}", out.display()))?;
        eprintln!(
            "{} operating points written to {}",
            points.len(),
            out.display()
        );
    }
    Ok(())
}

fn new_case(args: &NewCaseArgs) -> Result<(), String> {
    positive("ld", args.ld)?;
    if args.file.exists() && !args.force {
        return Err(format!(
            "{} exists: pass --force to overwrite it",
            args.file.display()
        ));
    }
    let model = match args.model {
        ModelArg::Sommerfeld => FilmModelName::Sommerfeld,
        ModelArg::Gumbel => FilmModelName::Gumbel,
        ModelArg::Dynamic => FilmModelName::Dynamic,
        ModelArg::Finite => FilmModelName::Finite,
    };
    std::fs::write(&args.file, case_file::paper_case_text(model, args.ld))
        .map_err(|e| format!("cannot write {}: {e}", args.file.display()))?;
    eprintln!("case written to {}", args.file.display());
    Ok(())
}

/// The summary's path: the time series' stem + `.summary.json`, beside it.
fn summary_path(out: &Path) -> PathBuf {
    out.with_extension("summary.json")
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

fn run(args: &RunArgs, matches: &ArgMatches) -> Result<(), String> {
    let (mut case, given_step_s, allow_unstable) = args.case(matches)?;
    let limit = zoh_stability::settle_zoh_step(&mut case, given_step_s, allow_unstable)?;
    if let (Some(limit), CaseCoupling::Fmi(Coupling::ZeroOrderHold { step_s })) =
        (limit, case.coupling)
    {
        eprintln!(
            "zoh: stability limit {:.3e} s (eps = {:.4} at t = {:.6} s); step {step_s:.3e} s",
            limit.step_limit_s, limit.eps, limit.t_s
        );
        if step_s > limit.step_limit_s {
            eprintln!(
                "cosim: warning: running anyway (run.allow_unstable_step = true): {}",
                zoh_stability::above_limit(step_s, &limit)
            );
        }
    }
    let end_s = case.end_time_s();
    let bar = progress_bar(end_s);
    let mut progress = |t: f64| bar.set_position((1000.0 * t / end_s) as u64);
    let result = study::run_case(&case, &mut progress).map_err(|e| e.to_string());
    bar.finish_and_clear();
    let result = result?;
    let columns = CsvColumns {
        stiffness: case.output_stiffness,
        damping: case.output_damping,
    };
    write_csv(&args.out, &result.samples, columns).map_err(|e| e.to_string())?;
    let summary = study::summary::summarize(&result.samples);
    let summary_file = summary_path(&args.out);
    summary
        .write_json(&summary_file)
        .map_err(|e| format!("cannot write {}: {e}", summary_file.display()))?;
    print!("{}", summary.table());
    if args.plots {
        let paths = study::pressure_map::run_figures(&args.out, &case, &result.samples)?;
        for path in paths {
            eprintln!("figure written to {}", path.display());
        }
    }
    let reversals = result
        .force_reversals
        .map_or(String::new(), |n| format!(", {n} force reversals"));
    eprintln!(
        "{} samples written to {}, the cycle summary to {} ({} steps, {} force \
         evaluations{reversals}, {:.2} s wall)",
        result.samples.len(),
        args.out.display(),
        summary_file.display(),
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
        fed: args.fed,
    };
    let rows = study::bench::benchmark(&options, &mut |round| {
        eprintln!("round {} of {}", round + 1, args.rounds)
    })
    .map_err(|e| e.to_string())?;
    let table = study::bench::markdown(&rows);
    println!("{table}");
    std::fs::create_dir_all(&args.out_dir)
        .and_then(|_| std::fs::write(args.out_dir.join("bench.csv"), study::bench::csv(&rows)))
        .and_then(|_| {
            // Only the table between the page's markers: the rest of bench.md is written
            // by hand (how each number was measured) and must survive a rerun.
            let page_path = args.out_dir.join("bench.md");
            let page = std::fs::read_to_string(&page_path).unwrap_or_default();
            std::fs::write(&page_path, study::bench::with_table(&page, &table))
        })
        .map_err(|e| format!("cannot write to {}: {e}", args.out_dir.display()))?;
    eprintln!(
        "bench.csv and the table of bench.md written to {}",
        args.out_dir.display()
    );
    Ok(())
}

fn main() -> ExitCode {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let matches = Cli::command().get_matches();
    let cli = match Cli::from_arg_matches(&matches) {
        Ok(cli) => cli,
        Err(e) => e.exit(),
    };
    let outcome = match &cli.command {
        Command::Run(args) => run(
            args,
            matches
                .subcommand_matches("run")
                .expect("the run subcommand"),
        ),
        Command::NewCase(args) => new_case(args),
        Command::OperatingPoint(args) => operating_point(args),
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
