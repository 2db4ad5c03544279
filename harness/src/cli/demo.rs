//! `railsim demo`: the README's main job. On the stand-in track110 at 31 m/s,
//! J5 for the default vehicle and for Ly6 with the paper's Table 3 values; the
//! steady mean Tγ in the paper's curve at Kx = 1e6 and 2e6 N/m.

use std::path::PathBuf;

use crate::fmi::Fmu;
use crate::run::{write_json, RearDelay, Scenario, Stop, Track, Value};
use crate::track::StandIn;

use super::output::{prepare_dir, write_outcome};
use super::run::run_parallel;
use super::{default_fmu, Failure};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The FMU (default $RAILSIM_FMU or target/fmu/TwoAxleRailVehicle.fmu).
    #[arg(long)]
    fmu: Option<PathBuf>,
    /// Output folder.
    #[arg(long, default_value = "out/demo")]
    out: PathBuf,
    /// Skip the PNG/SVG plots.
    #[arg(long)]
    no_plots: bool,
}

/// The paper's Table 3 optimum for Ly6 (Track160).
pub const LY6_TABLE3: [(&str, f64); 5] = [("lateralLayout", 6.0), ("ksy", 2.92e5), ("csy", 5.03e4), ("bsy", 6.42e3), ("bsyp", 1.03e3)];

fn scenario(name: &str, parameters: Vec<(String, Value)>, track: Track, stop: Option<Stop>) -> Scenario {
    Scenario {
        name: name.into(),
        fmu: None,
        speed: Some(31.0),
        offset: 0.0,
        parameters,
        track: Some(track),
        inputs: Vec::new(),
        step: Some(1e-3),
        stop,
        outputs: None,
        rear_delay: RearDelay::Harness,
        input_derivatives: None,
        assess: None,
        warnings: Vec::new(),
        written: Default::default(),
    }
}

/// The demo's four scenarios.
pub fn scenarios() -> Result<Vec<Scenario>, Failure> {
    let standin = StandIn::named("track110").expect("track110 is a stand-in");
    let record = std::sync::Arc::new(standin.record().map_err(|e| Failure::run(e.to_string()))?);
    let straight = || Track::Straight { record: record.clone(), start: 0.0, source: "stand-in track110".into() };
    let curve = || Track::Curve { radius: 1000.0, cant: std::f64::consts::PI / 30.0, entry: 1.0, ramp: 1.0, hold: 15.0 };
    let ly6 = LY6_TABLE3.iter().map(|(k, v)| (k.to_string(), Value::Number(*v))).collect();
    Ok(vec![
        scenario("straight-default", Vec::new(), straight(), None),
        scenario("straight-ly6-table3", ly6, straight(), None),
        scenario("curve-kx1e6", vec![("Kx".into(), Value::Number(1e6))], curve(), None),
        scenario("curve-kx2e6", vec![("Kx".into(), Value::Number(2e6))], curve(), None),
    ])
}

pub fn execute(a: Args) -> Result<(), Failure> {
    let fmu_path = a.fmu.unwrap_or_else(default_fmu);
    let fmu = Fmu::open(&fmu_path)?;
    prepare_dir(&a.out)?;
    let jobs: Vec<(Scenario, Fmu)> = scenarios()?.into_iter().map(|s| (s, fmu.clone())).collect();
    let results = run_parallel(&jobs);
    let mut summaries = Vec::new();
    let mut value = |i: usize, key: &str| -> Result<f64, Failure> {
        let o = results[i].as_ref().map_err(|e| Failure { code: e.exit_code(), message: format!("{}: {e}", jobs[i].0.name) })?;
        write_outcome(&a.out, o, &Default::default(), !a.no_plots)?;
        summaries.push(o.summary.clone());
        o.summary["results"][key].as_f64().ok_or_else(|| Failure::run(format!("{}: no {key} in the results", o.scenario)))
    };
    let j5_default = value(0, "J5")?;
    let j5_ly6 = value(1, "J5")?;
    let tg1 = value(2, "steadyTgamma")?;
    let tg2 = value(3, "steadyTgamma")?;

    println!("TwoAxleRailVehicle demo (stand-in track110, V = 31 m/s, 1 ms steps, FOH inputs)");
    println!();
    println!("  straight running: J5 = RMS carbody lateral acceleration");
    println!("    {:<44} {:>10.4} m/s²   (paper, Track110: 0.1335)", "default vehicle (Ly1, Lx1)", j5_default);
    println!("    {:<44} {:>10.4} m/s²   ({:.1} % lower; paper: 43.6 % on Track110)", "Ly6, Table 3 values", j5_ly6, 100.0 * (1.0 - j5_ly6 / j5_default));
    println!();
    println!("  curving (R = 1000 m, cant π/30, 1 s ramps): steady mean Tγ");
    println!("    {:<44} {:>10.3} N      (paper: 3.2 N)", "Kx = 1e6 N/m", tg1);
    println!("    {:<44} {:>10.3} N      (paper: 13 N)", "Kx = 2e6 N/m", tg2);
    println!();
    let summary = serde_json::json!({
        "fmu": fmu_path.display().to_string(),
        "J5": { "default": j5_default, "ly6Table3": j5_ly6, "reductionPercent": 100.0 * (1.0 - j5_ly6 / j5_default) },
        "steadyTgamma": { "Kx1e6": tg1, "Kx2e6": tg2 },
        "runs": summaries,
    });
    write_json(&a.out.join("summary.json"), &summary).map_err(|e| Failure::run(e.to_string()))?;
    println!("  wrote CSVs, units, plots and summary.json under {}", a.out.display());
    Ok(())
}
