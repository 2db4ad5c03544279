//! `railsim system FILE.ssp`: an SSP 1.0 system of FMUs, run by the fixed-step master;
//! CSV, units JSON, summary.json and plots. Nothing is written unless the system loads,
//! checks and initialises.

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde_json::json;

use crate::plot::{plot_run, Panel};
use crate::run::{write_atomically, write_json, Recording};
use crate::system::{Algorithm, Outcome, Settings, System, SystemError};

use super::output::{file_stem, prepare_dir};
use super::progress::{multi, Progress};
use super::Failure;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The SSP archive (SystemStructure.ssd, FMUs under resources/).
    ssp: PathBuf,
    /// The master algorithm.
    #[arg(long, value_enum, default_value_t = Algorithm::Jacobi)]
    algorithm: Algorithm,
    /// Communication step [s] (default: OMSimulator's FixedStepMaster stepSize in the SSD,
    /// else the smallest DefaultExperiment stepSize of the FMUs).
    #[arg(long)]
    step: Option<f64>,
    /// Stop time [s] (default: the SSD's DefaultExperiment stopTime).
    #[arg(long)]
    stop: Option<f64>,
    /// First-order extrapolation of connected signals, as input derivatives, for FMUs that
    /// can interpolate their inputs.
    #[arg(long)]
    extrapolate: bool,
    /// Output folder.
    #[arg(long, default_value = "out/system")]
    out: PathBuf,
    /// Skip the PNG/SVG plots.
    #[arg(long)]
    no_plots: bool,
}

impl From<SystemError> for Failure {
    fn from(e: SystemError) -> Failure {
        Failure { code: e.exit_code(), message: e.to_string() }
    }
}

/// The settings from the arguments and the SSD's defaults.
pub fn settings(system: &System, algorithm: Algorithm, step: Option<f64>, stop: Option<f64>, extrapolate: bool) -> Result<Settings, Failure> {
    let step = step.or(system.default_step()).ok_or_else(|| Failure::bad_input(format!("{}: give --step (neither the SSD nor its FMUs give a step size)", system.source().display())))?;
    let stop = stop.or(system.default_stop()).ok_or_else(|| Failure::bad_input(format!("{}: give --stop (the SSD has no DefaultExperiment stopTime)", system.source().display())))?;
    let settings = Settings { algorithm, start: system.default_start(), step, stop, extrapolate };
    settings.steps()?;
    Ok(settings)
}

/// Loads, prepares and runs a system: the outcome, or the error with the rows so far.
pub fn run_system(system: &System, settings: &Settings, label: &str) -> Result<Outcome, (SystemError, Option<Outcome>)> {
    let running = system.prepare(settings).map_err(|e| (e, None))?;
    let bars = multi();
    let mut bar = Progress::new(&bars, label);
    let result = running.execute(&mut |d, t| bar.update(d, t));
    bar.finish();
    result.map_err(|(e, o)| (e, Some(o)))
}

/// A panel per component and unit (so that metres and newtons do not share an axis), then
/// the system's own connectors.
fn panels(rec: &Recording, components: &[(String, String, String)]) -> Vec<Panel> {
    let mut panels: Vec<Panel> = Vec::new();
    let mut claimed = vec![false; rec.names.len()];
    for (name, model, _) in components {
        let mut units: Vec<&str> = Vec::new();
        for (i, column) in rec.names.iter().enumerate() {
            if column.strip_prefix(name.as_str()).is_some_and(|r| r.starts_with('.')) {
                claimed[i] = true;
                if !units.contains(&rec.units[i].as_str()) {
                    units.push(&rec.units[i]);
                }
            }
        }
        for unit in units {
            let series = rec.names.iter().zip(&rec.units).filter(|(n, u)| u.as_str() == unit && n.strip_prefix(name.as_str()).is_some_and(|r| r.starts_with('.'))).map(|(n, _)| n.clone()).collect();
            let label = if unit.is_empty() { format!("{name} ({model})") } else { format!("{name} ({model}) [{unit}]") };
            panels.push(Panel { label, series, scale: 1.0 });
        }
    }
    let rest: Vec<String> = rec.names.iter().zip(&claimed).filter(|(_, c)| !**c).map(|(n, _)| n.clone()).collect();
    if !rest.is_empty() {
        panels.push(Panel { label: "system connectors".into(), series: rest, scale: 1.0 });
    }
    panels
}

fn write_files(dir: &Path, stem: &str, rec: &Recording, summary: &serde_json::Value, title: &str, components: &[(String, String, String)], plots: bool) -> Result<Vec<PathBuf>, Failure> {
    let base = dir.join(stem);
    let csv = base.with_extension("csv");
    write_atomically(&csv, |w| rec.write_csv(w)).map_err(|e| Failure::run(e.to_string()))?;
    let units = PathBuf::from(format!("{}.units.json", base.display()));
    write_json(&units, &rec.units_json()).map_err(|e| Failure::run(e.to_string()))?;
    let mut files = vec![csv, units];
    if plots && !rec.names.is_empty() {
        match plot_run(rec, title, &panels(rec, components), &base) {
            Ok(p) => files.extend(p),
            Err(e) => eprintln!("railsim: warning: {e} (the run's data files are complete)"),
        }
    }
    let summary_path = dir.join("summary.json");
    let mut summary = summary.clone();
    summary["files"] = json!(files.iter().chain([&summary_path]).map(|f| f.display().to_string()).collect::<Vec<_>>());
    write_json(&summary_path, &summary).map_err(|e| Failure::run(e.to_string()))?;
    files.push(summary_path);
    Ok(files)
}

pub fn execute(a: Args) -> Result<(), Failure> {
    let began = Instant::now();
    let system = System::open(&a.ssp)?;
    let settings = settings(&system, a.algorithm, a.step, a.stop, a.extrapolate)?;
    let components = system.components();
    let result = run_system(&system, &settings, system.name());
    let (outcome, error) = match result {
        Ok(o) => (o, None),
        // Bad input (a parameter the FMU refuses, an algebraic loop): nothing is written.
        Err((e, None)) => return Err(e.into()),
        Err((e, Some(o))) => (o, Some(e)),
    };
    let wall = began.elapsed().as_secs_f64();
    let simulated = outcome.recording.time.last().copied().unwrap_or(settings.start) - settings.start;
    let summary = json!({
        "system": system.name(),
        "ssp": a.ssp.display().to_string(),
        "algorithm": settings.algorithm.to_string(),
        "extrapolate": settings.extrapolate,
        "start": settings.start,
        "step": settings.step,
        "stop": settings.stop,
        "steps": outcome.recording.len().saturating_sub(1),
        "components": components.iter().map(|(n, m, s)| json!({ "name": n, "model": m, "source": s })).collect::<Vec<_>>(),
        "fmus": system.fmu_count(),
        "connections": system.connection_count(),
        "order": outcome.order,
        "notes": outcome.notes,
        "wallTime": wall,
        "loopTime": outcome.loop_time.as_secs_f64(),
        "realTimeFactor": simulated / wall,
        "error": error.as_ref().map(|e| e.to_string()),
    });
    prepare_dir(&a.out)?;
    let stem = file_stem(system.name());
    let files = write_files(&a.out, &stem, &outcome.recording, &summary, system.name(), &components, !a.no_plots)?;
    for note in &outcome.notes {
        eprintln!("railsim: note: {note}");
    }
    match error {
        None => {
            println!("{}: {} components, {} steps of {} s ({}) in {wall:.2} s -> {}", system.name(), components.len(), outcome.recording.len() - 1, settings.step, settings.algorithm, files[0].display());
            Ok(())
        }
        Some(e) => Err(Failure { code: e.exit_code(), message: format!("{e} (the rows up to the failure are in {})", files[0].display()) }),
    }
}

/// fmpy.ssp.simulate_ssp on `ssp`: its wall time in seconds (extraction, instantiation and
/// the loop, as railsim's is measured).
fn fmpy_ssp(python: &Path, ssp: &Path, stop: f64, step: f64) -> Result<f64, String> {
    let script = format!(
        "import time\nfrom fmpy.ssp.simulation import simulate_ssp\nt0 = time.perf_counter()\nsimulate_ssp({ssp:?}, stop_time={stop:?}, step_size={step:?})\nprint(time.perf_counter() - t0)\n",
        ssp = ssp.display().to_string()
    );
    let out = std::process::Command::new(python).arg("-c").arg(script).output().map_err(|e| format!("cannot run {}: {e}", python.display()))?;
    if !out.status.success() {
        return Err(String::from_utf8_lossy(&out.stderr).lines().last().unwrap_or("fmpy failed").to_string());
    }
    String::from_utf8_lossy(&out.stdout).trim().lines().last().and_then(|l| l.parse().ok()).ok_or_else(|| "fmpy printed no time".into())
}

/// The systems to bench, each with whether fmpy.ssp runs it too: those given (all against
/// fmpy), else every `target/ssp/*.ssp`, fmpy on ActiveSkyhook only (its run of the
/// three-car train takes minutes).
fn bench_systems(given: &[PathBuf]) -> Result<Vec<(PathBuf, bool)>, Failure> {
    if !given.is_empty() {
        return Ok(given.iter().map(|p| (p.clone(), true)).collect());
    }
    let mut found: Vec<PathBuf> = std::fs::read_dir("target/ssp").into_iter().flatten().flatten().map(|e| e.path()).filter(|p| p.extension().is_some_and(|x| x == "ssp")).collect();
    found.sort();
    if found.is_empty() {
        return Err(Failure::bad_input("bench --systems: no systems in target/ssp/; give them with --ssp FILE.ssp"));
    }
    Ok(found.into_iter().map(|p| { let with_fmpy = p.file_stem().is_some_and(|s| s == "ActiveSkyhook"); (p, with_fmpy) }).collect())
}

/// `railsim bench --systems`: each system through railsim's Jacobi master (and through
/// fmpy.ssp, in the same run), with the SSD's (or the given) stop time and step.
pub fn bench(given: &[PathBuf], stop: Option<f64>, step: Option<f64>, python: &Path) -> Result<(), Failure> {
    println!("railsim bench --systems: railsim system --algorithm jacobi vs fmpy.ssp.simulate_ssp (both: unpack, instantiate, run, results in memory)");
    for (ssp, with_fmpy) in bench_systems(given)? {
        let began = Instant::now();
        let system = System::open(&ssp)?;
        let settings = settings(&system, Algorithm::Jacobi, step, stop, false)?;
        let outcome = run_system(&system, &settings, system.name()).map_err(|(e, _)| Failure::from(e))?;
        drop(system);
        let ours = began.elapsed().as_secs_f64();
        let simulated = settings.stop - settings.start;
        let steps = outcome.recording.len() - 1;
        let loop_time = outcome.loop_time.as_secs_f64();
        println!("  {}: {} components, {steps} steps of {} s, {} columns", ssp.display(), outcome.order.len(), settings.step, outcome.recording.width());
        println!(
            "    railsim: {ours:>8.3} s  ({:.1}x real time; the loop alone {loop_time:.3} s, {:.2} us/step)",
            simulated / ours,
            1e6 * loop_time / steps.max(1) as f64
        );
        if !with_fmpy {
            println!("    fmpy.ssp: not run (minutes; give --ssp {} to measure it)", ssp.display());
            continue;
        }
        match fmpy_ssp(python, &ssp, settings.stop, settings.step) {
            Ok(theirs) => println!(
                "    fmpy.ssp:{theirs:>8.3} s  ({:.1}x real time, {:.1} us/step)   fmpy/railsim = {:.1}  (goal >= 20)",
                simulated / theirs,
                1e6 * theirs / steps.max(1) as f64,
                theirs / ours
            ),
            Err(e) => println!("    fmpy.ssp not measured: {e}"),
        }
    }
    Ok(())
}
