//! `railsim bench`: speed measured side by side in one run, on the 5 km
//! straight stand-in track110 at 31 m/s (161,290 steps of 1 ms), Ly6 + Lx2,
//! every output recorded: (a) the harness through the FMU, (b) a bare
//! in-process loop of the model crate's exact step with the same outputs,
//! (c) fmpy's simulate_fmu on the same FMU, when fmpy is installed.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use railvehicle::{Inputs, Parameters, Simulator, Track as ModelTrack};

use crate::fmi::Fmu;
use crate::run::{HugePageVec, RecordSignal, RearDelay, Scenario, Signal, Track, Value};
use crate::track::StandIn;

use super::{default_fmu, Failure};

mod instructions;
mod scipy;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The FMU (default $RAILSIM_FMU or target/fmu/TwoAxleRailVehicle.fmu).
    #[arg(long)]
    fmu: Option<PathBuf>,
    /// Python with fmpy for (c) (default .venv/bin/python, then python3).
    #[arg(long)]
    python: Option<PathBuf>,
    /// Also the studies: Table 2 on the spectral J5 beside time-domain runs.
    #[arg(long)]
    studies: bool,
    /// Instead: SSP systems, railsim's master vs fmpy.ssp (the --ssp files, else target/ssp/*.ssp).
    #[arg(long)]
    systems: bool,
    /// A system for --systems (repeatable).
    #[arg(long, requires = "systems")]
    ssp: Vec<PathBuf>,
    /// Stop time for --systems [s] (default: each SSD's DefaultExperiment stopTime).
    #[arg(long, requires = "systems")]
    stop: Option<f64>,
    /// Communication step for --systems [s] (default: each SSD's).
    #[arg(long, requires = "systems")]
    step: Option<f64>,
    /// Also count instructions per step with valgrind's callgrind (repeatable, unlike wall time).
    #[arg(long)]
    instructions: bool,
    /// Steps of the counted runs (default 20000; the count per step does not depend on it).
    #[arg(long)]
    steps: Option<usize>,
    /// Run only this loop, once (what --instructions runs under callgrind).
    #[arg(long, hide = true)]
    count_loop: Option<instructions::Loop>,
}

const SPEED: f64 = 31.0;
const STEP: f64 = 1e-3;
const LENGTH: f64 = 5000.0;

/// Ly6 with Table 3's values and a Hall-Bush: the largest state (18).
pub fn bench_parameters() -> Vec<(String, f64)> {
    let mut p: Vec<(String, f64)> = super::demo::LY6_TABLE3.iter().map(|(k, v)| (k.to_string(), *v)).collect();
    p.extend([("longitudinalLayout".to_string(), 2.0), ("ksx".to_string(), 5e6), ("V".to_string(), SPEED)]);
    p
}

fn steps() -> usize {
    (LENGTH / SPEED / STEP).round() as usize
}

/// The FMU's outputs before the ports existed: the 43 the bench records.
const RECORDED: usize = 43;

/// (b): the model crate's exact FOH step and the same outputs, in a plain loop
/// over `n` steps; the wall time.
fn bare_loop(record: &std::sync::Arc<crate::track::TrackRecord>, n: usize) -> Result<f64, Failure> {
    let mut params = Parameters::default();
    for (k, v) in bench_parameters() {
        params.set_by_name(&k, v).map_err(|e| Failure::bad_input(e.to_string()))?;
    }
    let mut sim = Simulator::new(&params);
    let td = sim.vehicle().derived().delay;
    let front = RecordSignal::new(record.clone(), SPEED, 0.0, 0.0);
    let rear = RecordSignal::new(record.clone(), SPEED, 0.0, SPEED * td);
    // The harness's own storage for recorded outputs (Recording::data), so
    // that both loops pay the same for keeping them.
    let mut kept = HugePageVec::with_capacity((n + 1) * RECORDED);
    let began = Instant::now();
    bare_steps(&mut sim, &front, &rear, n, &mut kept)?;
    let secs = began.elapsed().as_secs_f64();
    std::hint::black_box(&kept);
    Ok(secs)
}

/// The measured loop of (b); not inlined, so that callgrind can find it.
#[inline(never)]
fn bare_steps(sim: &mut Simulator, front: &RecordSignal, rear: &RecordSignal, n: usize, kept: &mut HugePageVec) -> Result<(), Failure> {
    let lateral = |y: [f64; 2]| Inputs { track: y.map(|y| ModelTrack { y, ..Default::default() }), ..Default::default() };
    // Each signal evaluated once per communication point, the value at a
    // step's end kept for the next, as the harness does (Plan::set_inputs):
    // the same inputs, bit for bit, at the same cost.
    let mut now = [front.value(0.0), rear.value(0.0)];
    for k in 0..n {
        let (t, t1) = (k as f64 * STEP, (k + 1) as f64 * STEP);
        let next = [front.value(t1), rear.value(t1)];
        let u = lateral(now);
        let s = lateral([0, 1].map(|i| (next[i] - now[i]) / (t1 - t)));
        now = next;
        sim.step(STEP, &u, Some(&s)).map_err(|e| Failure::run(e.to_string()))?;
        let o = sim.outputs(&u);
        // The FMU's 43 outputs, in its order, kept as the harness keeps them:
        // a row, then the row appended to the recording.
        let mut row = [0.0; RECORDED];
        let mut filled = 0;
        let mut put = |values: &[f64]| {
            row[filled..filled + values.len()].copy_from_slice(values);
            filled += values.len();
        };
        let c = &o.carbody;
        put(&[c.y, c.yaw, c.vy, c.yaw_rate, c.ay, sim.ay_rms(), o.tgamma]);
        for w in &o.wheelsets {
            let m = &w.motion;
            put(&[m.y, m.yaw, m.vy, m.yaw_rate, w.suspension_force, w.suspension_moment]);
            for wheel in [&w.left, &w.right] {
                put(&[wheel.creep_x, wheel.creep_y, wheel.creep_spin, wheel.fx, wheel.fy, wheel.tgamma]);
            }
        }
        debug_assert_eq!(filled, RECORDED);
        kept.extend_from_slice(&row);
    }
    Ok(())
}

/// (c): fmpy on the same FMU with the same inputs (front and harness-delayed rear).
fn fmpy(python: &Path, fmu: &Path, record_csv: &Path, td: f64, outputs: &[String]) -> Result<f64, String> {
    let params: Vec<String> = bench_parameters().iter().map(|(k, v)| format!("'{k}': {v}")).collect();
    let script = format!(
        r#"
import time, numpy as np, fmpy
d = np.loadtxt({csv:?}, delimiter=',', skiprows=1)
x, y = d[:, 0], d[:, 1]
L = x[-1] - x[0] + (x[1] - x[0])
n = {n}
t = np.arange(n + 1) * {h}
def at(s): return np.interp(np.mod(s - x[0], L) + x[0], np.append(x, x[0] + L), np.append(y, y[0]))
sig = np.zeros(n + 1, dtype=[('time', float), ('track1.y', float), ('track2.y', float)])
sig['time'] = t; sig['track1.y'] = at({v} * t); sig['track2.y'] = at({v} * t - {v} * {td})
start = {{{params}}}
start['lateralLayout'] = int(start['lateralLayout']); start['longitudinalLayout'] = int(start['longitudinalLayout'])
t0 = time.perf_counter()
r = fmpy.simulate_fmu({fmu:?}, stop_time=t[-1], step_size={h}, output_interval={h}, input=sig, start_values=start, output={outputs:?})
print(time.perf_counter() - t0)
"#,
        csv = record_csv.display().to_string(),
        fmu = fmu.display().to_string(),
        n = steps(),
        h = STEP,
        v = SPEED,
        td = td,
        params = params.join(", "),
        outputs = outputs
    );
    let out = Command::new(python).arg("-c").arg(script).output().map_err(|e| format!("cannot run {}: {e}", python.display()))?;
    if !out.status.success() {
        return Err(String::from_utf8_lossy(&out.stderr).lines().last().unwrap_or("fmpy failed").to_string());
    }
    String::from_utf8_lossy(&out.stdout).trim().lines().last().and_then(|l| l.parse().ok()).ok_or_else(|| "fmpy printed no time".into())
}

/// Length of the line benchmark [m].
const LINE_LENGTH: f64 = 50_000.0;

/// 50 km of line: twenty times a 2.5 km pattern of straights, transitions and
/// curves both ways (R 800 m with 110 mm, R −1200 m with 80 mm), ERRI low
/// irregularity over the whole length.
fn bench_line() -> Result<crate::track::line::BuiltLine, Failure> {
    let pattern = r#"{"straight": 300}, {"transition": 80, "radius": 800, "cant": "110 mm"}, {"curve": 600, "radius": 800, "cant": "110 mm"}, {"transition": 80},
        {"straight": 250}, {"transition": 70, "radius": -1200, "cant": "80 mm"}, {"curve": 700, "radius": -1200, "cant": "80 mm"}, {"transition": 70}, {"straight": 350}"#;
    let repeats = (LINE_LENGTH / 2500.0) as usize;
    let json = format!(r#"{{ "geometry": [ {} ], "irregularity": {{ "spectrum": "erri-low", "seed": 50 }} }}"#, vec![pattern; repeats].join(", "));
    let spec: crate::track::line::LineSpec = serde_json::from_str(&json).map_err(|e| Failure::run(e.to_string()))?;
    spec.build(Path::new(".")).map_err(|e| Failure::run(e.to_string()))
}

/// The line through the FMU, the straight track's real-time factor beside it.
fn line_bench(fmu: &Fmu, straight_rtf: f64) -> Result<(), Failure> {
    let built = bench_line()?;
    let line = std::sync::Arc::new(built.line);
    let scenario = Scenario {
        name: "bench-line".into(),
        fmu: None,
        speed: Some(SPEED),
        offset: 0.0,
        parameters: bench_parameters().into_iter().map(|(k, v)| (k, Value::Number(v))).collect(),
        track: Some(Track::Line { line: line.clone(), start: 0.0, source: built.source }),
        inputs: Vec::new(),
        step: Some(STEP),
        stop: None,
        // The key outputs only: 50 km at 1 ms is 1.6 million rows.
        outputs: Some(["wheelset1.y", "wheelset2.y", "carbody.y", "carbody.ay", "Tgamma"].map(String::from).to_vec()),
        rear_delay: RearDelay::Harness,
        input_derivatives: Some(true),
        assess: None,
        warnings: Vec::new(),
        written: Default::default(),
    };
    let began = Instant::now();
    let outcome = crate::session::run(&scenario, fmu, &mut |_, _| {})?;
    let wall = began.elapsed().as_secs_f64();
    let sim_time = (outcome.recording.len() - 1) as f64 * STEP;
    println!(
        "  (a') {} km line ({} sections, curves both ways, ERRI low irregularity), {} steps: {wall:>8.3} s  ({:.0}x real time; straight track above {straight_rtf:.0}x; goal >= 300x)",
        line.length() / 1e3,
        line.geometry().sections().len(),
        outcome.recording.len() - 1,
        sim_time / wall
    );
    Ok(())
}

/// The straight-track scenario of (a), over `n` steps, recording `outputs`.
fn scenario(record: &std::sync::Arc<crate::track::TrackRecord>, n: usize, outputs: Vec<String>) -> Scenario {
    Scenario {
        name: "bench".into(),
        fmu: None,
        speed: Some(SPEED),
        offset: 0.0,
        parameters: bench_parameters().into_iter().map(|(k, v)| (k, Value::Number(v))).collect(),
        track: Some(Track::Straight { record: record.clone(), start: 0.0, source: "stand-in track110".into() }),
        inputs: Vec::new(),
        step: Some(STEP),
        stop: Some(crate::run::Stop::Time(n as f64 * STEP)),
        outputs: Some(outputs),
        rear_delay: RearDelay::Harness,
        input_derivatives: Some(true),
        assess: None,
        warnings: Vec::new(),
        written: Default::default(),
    }
}

/// The FMU's first [`RECORDED`] Real outputs, in its order.
fn recorded_outputs(fmu: &Fmu) -> Vec<String> {
    let vars = &fmu.description().variables;
    vars.iter().filter(|v| v.causality == crate::fmi::Causality::Output && v.scalar_type() == crate::fmi::ScalarType::Real).take(RECORDED).map(|v| v.name.clone()).collect()
}

fn python(a: &Option<PathBuf>) -> PathBuf {
    a.clone().or_else(|| Some(PathBuf::from(".venv/bin/python")).filter(|p| p.exists())).unwrap_or_else(|| PathBuf::from("python3"))
}

pub fn execute(a: Args) -> Result<(), Failure> {
    if a.systems {
        return super::system::bench(&a.ssp, a.stop, a.step, &python(&a.python));
    }
    let fmu_path = a.fmu.clone().unwrap_or_else(default_fmu);
    let fmu = Fmu::open(&fmu_path)?;
    let record = std::sync::Arc::new(StandIn::named("track110").expect("a stand-in").record().map_err(|e| Failure::run(e.to_string()))?);
    let outputs = recorded_outputs(&fmu);
    if let Some(which) = a.count_loop {
        // One loop only, for callgrind (instructions::report).
        let n = a.steps.unwrap_or(steps());
        return match which {
            instructions::Loop::Bare => bare_loop(&record, n).map(|_| ()),
            instructions::Loop::Harness => crate::session::run(&scenario(&record, n, outputs), &fmu, &mut |_, _| {}).map(|_| ()).map_err(Failure::from),
        };
    }
    let scenario = scenario(&record, steps(), outputs.clone());
    println!("railsim bench: 5 km straight (stand-in track110) at {SPEED} m/s, {} steps of {STEP} s, Ly6 + Lx2, FOH inputs", steps());
    // Warm up caches and the allocator once, then measure.
    let _ = crate::session::run(&Scenario { stop: Some(crate::run::Stop::Time(1.0)), ..scenario.clone() }, &fmu, &mut |_, _| {});
    let began = Instant::now();
    let outcome = crate::session::run(&scenario, &fmu, &mut |_, _| {})?;
    let harness = began.elapsed().as_secs_f64();
    let bare = bare_loop(&record, steps())?;
    let sim_time = steps() as f64 * STEP;
    let looped = outcome.loop_time.as_secs_f64();
    println!("  (a) harness through the FMU, {} outputs recorded: {harness:>8.3} s  ({:.0}x real time; the loop alone {looped:.3} s)", outputs.len(), sim_time / harness);
    println!("  (b) bare model-crate loop (exact step + outputs):  {bare:>8.3} s");
    println!("      (a)/(b) = {:.2}, loop alone {:.2}   (goal <= 1.3, the loop)", harness / bare, looped / bare);

    let python = python(&a.python);
    let dir = tempfile::tempdir().map_err(|e| Failure::run(e.to_string()))?;
    let csv = dir.path().join("track110.csv");
    record.write_csv(&csv).map_err(|e| Failure::run(e.to_string()))?;
    let td = 2.0 * 4.5 / SPEED;
    match scipy::lsim(&python, &csv, td, steps(), STEP, SPEED, &bench_parameters()) {
        Ok(s) => println!("  (d) SciPy lsim (FOH), the same system and inputs:  {s:>8.3} s\n      (d)/(b) = {:.1}   (goal >= 15)", s / bare),
        Err(e) => println!("  (d) SciPy lsim not measured: {e}"),
    }
    match fmpy(&python, &fmu_path, &csv, td, &outputs) {
        Ok(c) => println!("  (c) fmpy simulate_fmu, same FMU, inputs, outputs:  {c:>8.3} s\n      (c)/(a) = {:.1}, against the loop alone {:.1}   (goal >= 30)", c / harness, c / looped),
        Err(e) => println!("  (c) fmpy not measured: {e}"),
    }

    line_bench(&fmu, sim_time / harness)?;
    if a.instructions {
        instructions::report(&fmu_path, a.steps.unwrap_or(20_000))?;
    }
    if a.studies {
        println!();
        super::study::bench_studies(&fmu_path)?;
    }
    Ok(())
}
