//! `railsim reproduce`: the paper's studies on the stand-in tracks — Tables
//! 2–3, the speed sweep (Fig. 5), the yaw-stiffness trade-offs with and
//! without the Hall-Bush (Figs. 8–10) and with half creep (Fig. 11) — with
//! every optimisation cached by a hash of its inputs, so an interrupted run
//! resumes from what it finished.

pub mod data;
pub mod figures;
pub mod gap;
pub mod report;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use railvehicle::curving::steady_state;
use railvehicle::{Inputs, LateralLayout, LongitudinalLayout, Param, Parameters, Track, Vehicle};
use serde::{Deserialize, Serialize};

use crate::run::{write_json, WriteError};
use crate::analysis::boundaries::{stability_map, SpeedRange};
use crate::study::{optimise_all, OptimiseOptions, Screen, SearchOptions, SearchSpace, SpectralJ5, StabilityConstraint, StudyError};
use crate::track::StandIn;

pub use data::{ConstraintState, LayoutResult, Reproduction, SpeedCurve, TrackStudy, TradeoffCurve, TradeoffPoint};

/// The paper's operating speed [m/s] and curve (R = 1000 m, cant π/30).
pub const OPERATING_SPEED: f64 = 31.0;
pub const CURVE_RADIUS: f64 = 1000.0;
pub const CURVE_CANT: f64 = std::f64::consts::PI / 30.0;

/// The speeds over which every optimum's stable windows are reported [m/s].
pub const STABILITY_SCAN: SpeedRange = SpeedRange { from: 1.0, to: 60.0, step: 0.25 };

/// The service speeds of the second set of tables: stable at every one [m/s].
pub const SERVICE_SPEEDS: (f64, f64) = (5.0, 45.0);

/// A stability constraint binds when the least damping ratio is within this of its limit.
const BINDING_TOLERANCE: f64 = 2e-3;

/// The layout pairs and creep levels of Figs. 8–11.
pub const TRADEOFF_CURVES: [(LateralLayout, LongitudinalLayout, f64); 9] = [
    (LateralLayout::Ly1, LongitudinalLayout::Lx1, 1.0),
    (LateralLayout::Ly2, LongitudinalLayout::Lx1, 1.0),
    (LateralLayout::Ly4, LongitudinalLayout::Lx1, 1.0),
    (LateralLayout::Ly6, LongitudinalLayout::Lx1, 1.0),
    (LateralLayout::Ly1, LongitudinalLayout::Lx2, 1.0),
    (LateralLayout::Ly2, LongitudinalLayout::Lx2, 1.0),
    (LateralLayout::Ly6, LongitudinalLayout::Lx2, 1.0),
    (LateralLayout::Ly1, LongitudinalLayout::Lx1, 0.5),
    (LateralLayout::Ly2, LongitudinalLayout::Lx1, 0.5),
];

/// What to run.
#[derive(Debug, Clone)]
pub struct Options {
    pub quick: bool,
    pub tracks: Vec<&'static StandIn>,
    /// Optimisation results are cached here (one JSON file each).
    pub cache: Option<PathBuf>,
    /// The yaw-stiffness trade-offs (most of the work); the tables and the
    /// speed sweep are always computed.
    pub tradeoffs: bool,
    /// The second set of tables, re-optimised to be stable at every speed
    /// of [`SERVICE_SPEEDS`].
    pub stable_tables: bool,
}

impl Options {
    /// Kx values of the trade-off sweeps [N/m]: 0.5e6 to 4.5e6 in 0.5e6 (quick: four of them).
    pub fn kx_values(&self) -> Vec<f64> {
        if self.quick {
            vec![1e6, 2e6, 3e6, 4.5e6]
        } else {
            (1..=9).map(|k| 0.5e6 * k as f64).collect()
        }
    }

    /// Speeds of the sweep [m/s].
    pub fn speeds(&self) -> Vec<f64> {
        let step = if self.quick { 2.0 } else { 1.0 };
        let mut v = Vec::new();
        let mut s = 1.0;
        while s <= 35.0 + 1e-9 {
            v.push(s);
            s += step;
        }
        if *v.last().expect("non-empty") < 35.0 {
            v.push(35.0);
        }
        v
    }

    fn search(&self) -> OptimiseOptions {
        let search = if self.quick { SearchOptions::quick() } else { SearchOptions::default() };
        OptimiseOptions { search, screen: Screen::ByObjective, ..OptimiseOptions::default() }
    }

    /// The constraint of the second set of tables: stable (damping ratio
    /// ≥ 0) on a grid over [`SERVICE_SPEEDS`], 0.5 m/s apart (quick: 2.5 m/s).
    pub fn service_constraint(&self) -> StabilityConstraint {
        let step = if self.quick { 2.5 } else { 0.5 };
        StabilityConstraint::new(SERVICE_SPEEDS.0, SERVICE_SPEEDS.1, step, 0.0).expect("a valid range")
    }
}

/// The stable windows of `p` within [`STABILITY_SCAN`] (empty if its
/// eigenvalues cannot be computed somewhere in the scan).
pub fn stable_speeds(p: &Parameters) -> Vec<(f64, f64)> {
    stability_map(p, STABILITY_SCAN).map_or_else(|_| Vec::new(), |m| m.windows.iter().filter(|w| w.stable).map(|w| (w.from, w.to)).collect())
}

/// Why a reproduction stopped.
#[derive(Debug)]
pub enum ReproduceError {
    Study(StudyError),
    Write(WriteError),
    Cache(String),
}

impl std::fmt::Display for ReproduceError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReproduceError::Study(e) => write!(f, "optimisation: {e}"),
            ReproduceError::Write(e) => e.fmt(f),
            ReproduceError::Cache(e) => write!(f, "cache: {e}"),
        }
    }
}

impl std::error::Error for ReproduceError {}

/// One cached optimisation; `j5` is `None` when no candidate was stable
/// (a yaw stiffness too low for the speed, say), which is a result too.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Cached {
    key: String,
    values: Vec<(String, Option<f64>)>,
    j5: Option<f64>,
    evaluations: usize,
    seconds: f64,
}

/// An optimisation to run: the space and its cache key.
struct Job {
    space: SearchSpace,
    key: String,
}

fn fnv1a(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

/// `+∞` (rigid) as `None`, so JSON can hold it.
fn finite_or_none(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

fn values_by_name(values: &[(Param, f64)]) -> Vec<(String, Option<f64>)> {
    values.iter().map(|(p, v)| (p.name().to_string(), finite_or_none(*v))).collect()
}

/// The steady mean Tγ in the paper's curve, solved directly (layout-independent).
pub fn steady_tgamma(p: &Parameters) -> f64 {
    steady_tgamma_in(p, CURVE_RADIUS, CURVE_CANT)
}

/// The steady mean Tγ [N] in a curve of `radius` [m] (< 0: the mirror curve)
/// and `cant` [rad] at the vehicle's speed; NaN if there is no steady state.
pub fn steady_tgamma_in(p: &Parameters, radius: f64, cant: f64) -> f64 {
    let vehicle = Vehicle::new(p);
    let u = Inputs::uniform(Track { y: 0.0, curvature: 1.0 / radius, cant });
    match steady_state(&vehicle, &u) {
        Ok(x) => vehicle.outputs(&x, &u).tgamma,
        Err(_) => f64::NAN,
    }
}

/// Runs `jobs` (cached ones are read back), in parallel; results in job order.
fn run_jobs(jobs: &[Job], objective: &(dyn Fn(&Parameters) -> f64 + Sync), options: &OptimiseOptions, cache: Option<&Path>, done: &AtomicUsize, on_done: &(dyn Fn(usize) + Sync)) -> Result<Vec<Cached>, ReproduceError> {
    let path = |key: &str| cache.map(|c| c.join(format!("{key}.json")));
    let mut results: Vec<Option<Cached>> = jobs
        .iter()
        .map(|j| path(&j.key).and_then(|p| std::fs::read_to_string(p).ok()).and_then(|t| serde_json::from_str::<Cached>(&t).ok()).filter(|c| c.key == j.key))
        .collect();
    let todo: Vec<usize> = (0..jobs.len()).filter(|&i| results[i].is_none()).collect();
    done.fetch_add(jobs.len() - todo.len(), Ordering::Relaxed);
    on_done(done.load(Ordering::Relaxed));
    let spaces: Vec<SearchSpace> = todo.iter().map(|&i| jobs[i].space.clone()).collect();
    let fresh = optimise_all(&spaces, &|p: &Parameters| objective(p), options, &|_| on_done(done.fetch_add(1, Ordering::Relaxed) + 1));
    for (&i, r) in todo.iter().zip(fresh) {
        let c = match r {
            Ok(o) => Cached { key: jobs[i].key.clone(), values: values_by_name(&o.values), j5: Some(o.j5), evaluations: o.evaluations, seconds: o.wall_time.as_secs_f64() },
            Err(StudyError::NoFeasibleVehicle { evaluations, .. }) => Cached { key: jobs[i].key.clone(), values: Vec::new(), j5: None, evaluations, seconds: 0.0 },
            Err(e) => return Err(ReproduceError::Study(e)),
        };
        if let Some(p) = path(&c.key) {
            write_json(&p, &serde_json::to_value(&c).expect("serialisable")).map_err(ReproduceError::Write)?;
        }
        results[i] = Some(c);
    }
    Ok(results.into_iter().map(|r| r.expect("every job has a result")).collect())
}

/// Parameters of a cached optimum over the job's base.
fn optimum_params(job: &Job, c: &Cached) -> Parameters {
    let mut p = job.space.base().clone();
    for (name, v) in &c.values {
        p.set_by_name(name, v.unwrap_or(f64::INFINITY)).expect("cached values were valid");
    }
    p
}

fn job(base: &Parameters, lateral: LateralLayout, longitudinal: LongitudinalLayout, track: &StandIn, search: &OptimiseOptions) -> Result<Job, ReproduceError> {
    let space = SearchSpace::for_layouts(base, lateral, longitudinal).map_err(|e| ReproduceError::Study(StudyError::Space(e)))?;
    let text = format!("{}|{:?}|{:?}|{:?}|{:?}|{}", track.name, track.spectrum, space.base(), space.dims(), search, env!("CARGO_PKG_VERSION"));
    let kind = if search.stability.is_some() { "-stable" } else { "" };
    Ok(Job { space, key: format!("{}-{lateral}-{longitudinal}{kind}-{:016x}", track.name, fnv1a(&text)) })
}

/// The six layouts with Lx1 at the base's Kx, optimised under `search`
/// (with its constraint, if any): the table's rows and the optimised vehicles.
#[allow(clippy::too_many_arguments)]
fn layout_rows(
    base: &Parameters,
    track: &StandIn,
    search: &OptimiseOptions,
    baseline_j5: f64,
    cost: &(dyn Fn(&Parameters) -> f64 + Sync),
    options: &Options,
    done: &AtomicUsize,
    on_done: &(dyn Fn(usize) + Sync),
    infeasible: &mut Vec<String>,
) -> Result<(Vec<LayoutResult>, Vec<(LateralLayout, Parameters)>), ReproduceError> {
    let jobs = LateralLayout::ALL.iter().map(|&ly| job(base, ly, LongitudinalLayout::Lx1, track, search)).collect::<Result<Vec<_>, _>>()?;
    let cached = run_jobs(&jobs, cost, search, options.cache.as_deref(), done, on_done)?;
    let mut table = Vec::new();
    let mut optima = Vec::new();
    for ((j, c), ly) in jobs.iter().zip(&cached).zip(LateralLayout::ALL) {
        let Some(j5) = c.j5 else {
            let why = if search.stability.is_some() { "no candidate stable at every service speed" } else { "no stable candidate" };
            infeasible.push(format!("{ly} with Lx1 at Kx = 1e6 N/m: {why} in {} evaluations", c.evaluations));
            continue;
        };
        let p = optimum_params(j, c);
        let constraint = search.stability.as_ref().and_then(|k| {
            k.margin(&p).map(|m| ConstraintState { least_damping_ratio: m.damping, at_speed: m.speed, binds: m.damping - k.min_damping <= BINDING_TOLERANCE })
        });
        table.push(LayoutResult {
            lateral: ly.to_string(),
            longitudinal: "Lx1".into(),
            j5,
            reduction_percent: 100.0 * (1.0 - j5 / baseline_j5),
            values: c.values.clone(),
            evaluations: c.evaluations,
            seconds: c.seconds,
            stable_speeds: stable_speeds(&p),
            constraint,
        });
        optima.push((ly, p));
    }
    Ok((table, optima))
}

/// How many optimisations a reproduction runs (for progress).
pub fn total_jobs(options: &Options) -> usize {
    let sweeps = if options.tradeoffs { TRADEOFF_CURVES.len() * options.kx_values().len() } else { 0 };
    let stable = if options.stable_tables { LateralLayout::ALL.len() } else { 0 };
    options.tracks.len() * (LateralLayout::ALL.len() + stable + sweeps)
}

/// Everything, for every track; `progress(done, total)` counts optimisations.
pub fn reproduce(options: &Options, progress: &(dyn Fn(usize, usize) + Sync)) -> Result<Reproduction, ReproduceError> {
    let began = Instant::now();
    if let Some(c) = &options.cache {
        std::fs::create_dir_all(c).map_err(|e| ReproduceError::Cache(format!("cannot create {}: {e}", c.display())))?;
    }
    let total = total_jobs(options);
    let done = AtomicUsize::new(0);
    let on_done = |d: usize| progress(d, total);
    let search = options.search();
    let base = Parameters::default().with(Param::V, OPERATING_SPEED).expect("a valid speed");
    let mut tracks = Vec::new();
    for track in &options.tracks {
        let objective = SpectralJ5::new(track.spectrum);
        let cost = |p: &Parameters| objective.cost(p);
        let baseline_j5 = objective.cost(&base);
        let mut infeasible = Vec::new();

        // Tables 2–3: all six lateral layouts, Lx1, Kx = 1e6.
        let (table, optima) = layout_rows(&base, track, &search, baseline_j5, &cost, options, &done, &on_done, &mut infeasible)?;

        // The same, stable at every service speed.
        let stable_table = if options.stable_tables {
            let constrained = OptimiseOptions { stability: Some(options.service_constraint()), ..search.clone() };
            layout_rows(&base, track, &constrained, baseline_j5, &cost, options, &done, &on_done, &mut infeasible)?.0
        } else {
            Vec::new()
        };

        // Fig. 5: each optimised layout across speed.
        let speeds = options.speeds();
        let speed_sweep = optima
            .iter()
            .map(|(ly, p)| {
                let points = speeds
                    .iter()
                    .map(|&v| {
                        let pv = p.clone().with(Param::V, v).expect("a valid speed");
                        (v, finite_or_none(objective.cost(&pv)))
                    })
                    .collect();
                SpeedCurve { lateral: ly.to_string(), points }
            })
            .collect();

        // Figs. 8–11: re-optimised at each Kx, paired with the steady Tγ.
        let kxs = options.kx_values();
        let mut sweep_jobs = Vec::new();
        let curves: &[_] = if options.tradeoffs { &TRADEOFF_CURVES } else { &[] };
        for &(ly, lx, creep) in curves {
            for &kx in &kxs {
                let b = base.clone().with(Param::Kx, kx).and_then(|p| p.with(Param::CreepFactor, creep)).expect("valid sweep values");
                sweep_jobs.push(job(&b, ly, lx, track, &search)?);
            }
        }
        let sweep = run_jobs(&sweep_jobs, &cost, &search, options.cache.as_deref(), &done, &on_done)?;
        let mut tradeoffs = Vec::new();
        for (k, &(ly, lx, creep)) in curves.iter().enumerate() {
            let mut points = Vec::new();
            for (i, &kx) in kxs.iter().enumerate() {
                let (j, c) = (&sweep_jobs[k * kxs.len() + i], &sweep[k * kxs.len() + i]);
                match c.j5 {
                    Some(j5) => {
                        let p = optimum_params(j, c);
                        points.push(TradeoffPoint { kx, j5, tgamma: steady_tgamma(&p), values: c.values.clone(), stable_speeds: stable_speeds(&p) })
                    }
                    None => infeasible.push(format!("{ly} with {lx}, creep factor {creep}, Kx = {kx:e} N/m: no stable candidate in {} evaluations", c.evaluations)),
                }
            }
            tradeoffs.push(TradeoffCurve { lateral: ly.to_string(), longitudinal: lx.to_string(), creep_factor: creep, points });
        }

        tracks.push(TrackStudy {
            track: track.name.into(),
            spectrum: track.spectrum.to_string(),
            paper_j5: track.paper_j5,
            table,
            stable_table,
            speed_sweep,
            tradeoffs,
            cross_check: None,
            gap: None,
            infeasible,
        });
    }
    Ok(Reproduction { tracks, quick: options.quick, speed: OPERATING_SPEED, seconds: began.elapsed().as_secs_f64() })
}
