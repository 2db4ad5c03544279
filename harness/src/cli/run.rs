//! `railsim run`: scenarios in parallel threads, one FMU instance each.

use std::collections::HashMap;
use std::path::PathBuf;

use crate::fmi::Fmu;
use crate::preflight;
use crate::run::{write_json, Scenario};
use crate::session::{self, Outcome, RunError};

use super::output::{self, prepare_dir, write_outcome};
use super::progress::{multi, Progress};
use super::{default_fmu, Failure};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario files (JSON); several run in parallel.
    #[arg(required = true)]
    scenarios: Vec<PathBuf>,
    /// The FMU (overrides the scenarios' "fmu"; default $RAILSIM_FMU or target/fmu/TwoAxleRailVehicle.fmu).
    #[arg(long)]
    fmu: Option<PathBuf>,
    /// Output folder.
    #[arg(long, default_value = "out/run")]
    out: PathBuf,
    /// Skip the PNG/SVG plots.
    #[arg(long)]
    no_plots: bool,
    /// Exit with code 1 if a run's vehicle is unstable at its speed (its files are written all the same).
    #[arg(long)]
    strict: bool,
}

/// Runs already-parsed scenarios on their FMUs in parallel (at most one thread per core).
pub fn run_parallel(jobs: &[(Scenario, Fmu)]) -> Vec<Result<Outcome, RunError>> {
    let bars = multi();
    let workers = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(2).min(jobs.len()).max(1);
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results: Vec<std::sync::Mutex<Option<Result<Outcome, RunError>>>> = jobs.iter().map(|_| std::sync::Mutex::new(None)).collect();
    std::thread::scope(|s| {
        for _ in 0..workers {
            s.spawn(|| loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some((scenario, fmu)) = jobs.get(i) else { break };
                let mut bar = Progress::new(&bars, &scenario.name);
                let r = session::run(scenario, fmu, &mut |d, t| bar.update(d, t));
                bar.finish();
                *results[i].lock().expect("no panics while holding the lock") = Some(r);
            });
        }
    });
    results.into_iter().map(|m| m.into_inner().expect("no poisoned lock").expect("every job ran")).collect()
}

/// Whether FMU and importer warnings go to stderr as they happen; `run`
/// turns this off and reports each run's warnings itself, once.
static LIVE_WARNINGS: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(true);

pub fn live_warnings() -> bool {
    LIVE_WARNINGS.load(std::sync::atomic::Ordering::Relaxed)
}

/// No live FMU warnings from now on: `run` reports them itself; `optimise
/// --method time` runs hundreds of candidates, each screened for stability.
pub fn silence_live_warnings() {
    LIVE_WARNINGS.store(false, std::sync::atomic::Ordering::Relaxed);
}

/// The run's warnings for stderr, once each: for an unstable vehicle,
/// railsim's own verdict replaces the vehicle FMU's warning at initialisation
/// (and the importer's echo of its status), which say the same with every digit.
fn report_warnings(summary: &serde_json::Value, already_reported: &[String]) {
    let name = summary["scenario"].as_str().unwrap_or("run");
    let verdict = summary.get("stable").and_then(|s| s.as_bool());
    if verdict == Some(false) {
        let text = summary["stabilityWarning"].as_str().unwrap_or("the vehicle is unstable");
        eprintln!("railsim: warning: {name}: {text}: its results are not a steady response");
    }
    for w in summary["warnings"].as_array().into_iter().flatten().filter_map(|w| w.as_str()) {
        if (verdict == Some(false) && w.starts_with("fmi2ExitInitializationMode")) || already_reported.iter().any(|r| r == w) {
            continue;
        }
        eprintln!("railsim: warning: {name}: {w}");
    }
}

/// ` [UNSTABLE vehicle: not a steady response]` after an unstable run's figures.
fn unstable_mark(summary: &serde_json::Value) -> &'static str {
    if summary.get("stable").and_then(|s| s.as_bool()) == Some(false) {
        " [UNSTABLE vehicle: not a steady response]"
    } else {
        ""
    }
}

pub fn execute(args: Args) -> Result<(), Failure> {
    silence_live_warnings();
    let scenarios = args.scenarios.iter().map(|p| Scenario::read(p).map_err(|e| Failure::bad_input(e.to_string()))).collect::<Result<Vec<_>, _>>()?;
    let mut fmus: HashMap<PathBuf, Fmu> = HashMap::new();
    let mut jobs = Vec::new();
    for s in scenarios {
        let path = args.fmu.clone().or_else(|| s.fmu.clone()).unwrap_or_else(default_fmu);
        if !fmus.contains_key(&path) {
            fmus.insert(path.clone(), Fmu::open(&path)?);
        }
        jobs.push((s, fmus[&path].clone()));
    }
    // Everything the files and the modelDescription can tell, before anything is written.
    for ((scenario, fmu), file) in jobs.iter().zip(&args.scenarios) {
        preflight::check(scenario, fmu).map_err(|e| Failure::bad_input(format!("{}: {e}", file.display())))?;
    }
    check_distinct_outputs(&jobs, &args.scenarios, &args.out)?;
    let created = output::missing_ancestors(&args.out);
    prepare_dir(&args.out)?;
    let results = run_parallel(&jobs);
    // A value the FMU itself refused is bad input too: then no run leaves a file.
    let refused: Vec<String> = jobs.iter().zip(&results).filter_map(|((s, _), r)| match r {
        Err(e @ RunError::BadInput(_)) => Some(format!("{}: {e}", s.name)),
        _ => None,
    }).collect();
    if !refused.is_empty() {
        output::remove_created(&created);
        return Err(Failure::bad_input(refused.join("\nrailsim: ")));
    }
    let mut summaries = Vec::new();
    let mut failure = None;
    let mut unstable = Vec::new();
    for ((scenario, _), result) in jobs.iter().zip(results) {
        match result {
            Ok(o) => {
                for w in &o.warnings {
                    eprintln!("railsim: warning: {}: {w}", o.scenario);
                }
                let files = write_outcome(&args.out, &o, &scenario.written, !args.no_plots)?;
                let j5 = o.summary["results"]["J5"].as_f64().map(|v| format!(" J5 = {v:.4} m/s²")).unwrap_or_default();
                let tg = o.summary["results"]["steadyTgamma"].as_f64().map(|v| format!(" steady Tγ = {v:.3} N")).unwrap_or_default();
                println!("{}: {} steps in {:.2} s{j5}{tg}{} -> {}", o.scenario, o.recording.len() - 1, o.wall_time.as_secs_f64(), unstable_mark(&o.summary), files[0].display());
                report_warnings(&o.summary, &o.warnings);
                if o.summary.get("stable").and_then(|s| s.as_bool()) == Some(false) {
                    unstable.push(o.scenario.clone());
                }
                summaries.push(o.summary);
            }
            Err(e) => {
                eprintln!("railsim: {}: {e}", scenario.name);
                summaries.push(serde_json::json!({ "scenario": scenario.name, "error": e.to_string() }));
                failure.get_or_insert(Failure { code: e.exit_code(), message: format!("{} of the scenarios failed", "some") });
            }
        }
    }
    write_json(&args.out.join("summary.json"), &serde_json::Value::Array(summaries)).map_err(|e| Failure::run(e.to_string()))?;
    if let Some(f) = failure {
        return Err(f);
    }
    if args.strict && !unstable.is_empty() {
        return Err(Failure::run(format!("--strict: the vehicle of {} is unstable at its speed", unstable.join(", "))));
    }
    Ok(())
}

/// Two scenarios whose files would have one name (the same `name`, or names
/// that the file system's character set makes equal) are refused, naming both.
fn check_distinct_outputs(jobs: &[(Scenario, Fmu)], files: &[PathBuf], out: &std::path::Path) -> Result<(), Failure> {
    let mut seen: HashMap<String, &PathBuf> = HashMap::new();
    for ((scenario, _), file) in jobs.iter().zip(files) {
        let stem = output::file_stem(&scenario.name);
        if let Some(first) = seen.insert(stem.clone(), file) {
            return Err(Failure::bad_input(format!(
                "{} and {}: both scenarios would write {stem}.csv (and its other files) in {}; give each its own \"name\"",
                first.display(),
                file.display(),
                out.display()
            )));
        }
    }
    Ok(())
}
