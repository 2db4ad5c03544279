//! `railsim optimise`, `railsim sweep …` and `railsim reproduce`: the paper's
//! studies, on the spectral J5 (fast) or on time-domain FMU runs.

use std::path::PathBuf;
use std::sync::Mutex;

use railvehicle::{LateralLayout, LongitudinalLayout, Param, Parameters};

use crate::fmi::Fmu;
use crate::reproduce::{self, figures, report, steady_tgamma, Options, OPERATING_SPEED};
use crate::run::{write_atomically, write_json, Track};
use crate::reproduce::{CURVE_CANT, CURVE_RADIUS};
use crate::study::{layout_table, Bounds, Criterion, LayoutTable, Measure, OptimiseOptions, Screen, SearchOptions, SearchSpace, SpectralJ5, SpectralMeasures, StabilityConstraint, TimeDomain, BOUND_TOLERANCE, DEFAULT_SPEED_STEP};
use crate::track::{Spectrum, StandIn, TrackSpectrum, Waveband, STAND_INS};

use super::output::prepare_dir;
use super::study_track;
use super::progress::{multi, Progress};
use super::{default_fmu, Failure};

/// How the objective is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Method {
    /// The frequency response integrated against the track's PSD (steady state, exact to 1e-7).
    Spectral,
    /// A time-domain run of the FMU over the track (a stand-in's 5 km record, a record file, a line).
    Time,
}

#[derive(Debug, clap::Args)]
pub struct OptimiseArgs {
    /// Stand-in track (track110, track160), or a track file for --method time: a record CSV
    /// (curvature/radius/cant columns make it a line), a JSON track object or scenario (straight or line).
    #[arg(long, default_value = "track110", value_name = "NAME|FILE")]
    track: String,
    /// Instead of a stand-in, a track spectrum (spectral J5): paper, erri-low, erri-high, fra1 … fra6.
    #[arg(long, conflicts_with = "track")]
    spectrum: Option<String>,
    /// With --spectrum: the waveband as shortest-longest wavelength [m], e.g. 3-200, or d1, d2, d3, d1+d2+d3 (default 3-200, EN 13848 D1+D2+D3).
    #[arg(long, requires = "spectrum")]
    band: Option<String>,
    /// Forward speed [m/s].
    #[arg(long, default_value_t = OPERATING_SPEED)]
    speed: f64,
    /// Static yaw stiffness per axlebox [N/m].
    #[arg(long, default_value_t = 1e6)]
    kx: f64,
    /// Lateral layouts to optimise (1-6), comma separated.
    #[arg(long, value_delimiter = ',', default_value = "1,2,3,4,5,6")]
    layouts: Vec<i64>,
    /// Longitudinal layout: 1 (Kx || csx, csx fixed) or 2 (Hall-Bush, ksx and csx optimised).
    #[arg(long, default_value_t = 1)]
    longitudinal: i64,
    /// How the objective is evaluated: spectral (seconds) or time (FMU runs, minutes).
    #[arg(long, value_enum, default_value_t = Method::Spectral)]
    method: Method,
    /// What to minimise: j5, en12299 (Wd-weighted RMS carbody.ay), tgamma (spectral: steady in the
    /// curve of --radius/--cant; time: max |Tgamma| of the run), or a sum such as 0.7*j5+0.3*tgamma
    /// (each term divided by the baseline vehicle's value).
    #[arg(long, default_value = "j5", value_name = "EXPR")]
    objective: String,
    /// With --objective tgamma (spectral): the curve's radius [m] (< 0: the mirror curve).
    #[arg(long, default_value_t = CURVE_RADIUS, allow_negative_numbers = true)]
    radius: f64,
    /// With --objective tgamma (spectral): the curve's cant [rad].
    #[arg(long, default_value_t = CURVE_CANT, allow_negative_numbers = true)]
    cant: f64,
    /// Constraint: stable at every speed FROM to TO [m/s] (grid at most STEP apart, default 0.5), e.g. 5:45.
    #[arg(long, value_name = "FROM:TO[:STEP]")]
    stable_speeds: Option<String>,
    /// Constraint with --stable-speeds: every mode's damping ratio at least this (0.05 = 5 %).
    #[arg(long, value_name = "RATIO")]
    min_damping: Option<f64>,
    /// Constraint: steady mean Tγ in the paper's curve (R = 1000 m, cant π/30) at most this [N]
    /// (it depends on Kx only: a Kx above what the limit allows leaves nothing feasible).
    #[arg(long, value_name = "N")]
    max_tgamma: Option<f64>,
    /// Search ranges of one's own, a JSON file: {"csy": {"min": 5e3, "max": 5e4}, "ksy": {"min": 1e5, "max": "inf"}, "bsyp": {"max": 2e4}}.
    #[arg(long, value_name = "FILE")]
    bounds: Option<PathBuf>,
    /// Fewer samples and starts (and ~1 % resolution).
    #[arg(long)]
    quick: bool,
    /// The FMU for --method time.
    #[arg(long)]
    fmu: Option<PathBuf>,
    /// Output folder: table.txt, table.csv, table.json.
    #[arg(long, default_value = "out/optimise")]
    out: PathBuf,
}

#[derive(Debug, clap::Args)]
pub struct ReproduceArgs {
    /// The reduced run of CI: fewer Kx points, speeds and starts.
    #[arg(long)]
    quick: bool,
    /// The FMU for the spectral-vs-time-domain cross-check.
    #[arg(long)]
    fmu: Option<PathBuf>,
    /// Output folder: report.md, CSV/JSON data, figures, the optimisation cache.
    #[arg(long, default_value = "out/reproduce")]
    out: PathBuf,
}

#[derive(Debug, clap::Subcommand)]
pub enum SweepCommand {
    /// J5 against V (1-35 m/s) for each layout with its optimised values (Fig. 5).
    Speed(SweepArgs),
    /// Re-optimised J5 and steady Tγ for Kx = 0.5e6 … 4.5e6 N/m (Figs. 8-11).
    YawStiffness(SweepArgs),
}

#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    /// Stand-in track (track110, track160), or a track file for --method time: a record CSV
    /// (curvature/radius/cant columns make it a line), a JSON track object or scenario (straight or line).
    #[arg(long, default_value = "track110", value_name = "NAME|FILE")]
    track: String,
    /// Fewer points and starts (about 1 % resolution), for a quick look.
    #[arg(long)]
    quick: bool,
    /// Output folder: the sweep's CSV, JSON and figure.
    #[arg(long, default_value = "out/sweep")]
    out: PathBuf,
}

fn standin(name: &str) -> Result<&'static StandIn, Failure> {
    StandIn::named(name).ok_or_else(|| {
        let names: Vec<&str> = STAND_INS.iter().map(|s| s.name).collect();
        Failure::bad_input(format!("--track {name}: unknown; known stand-ins: {}", names.join(", ")))
    })
}

/// J5 of a vehicle from a time-domain FMU run over a stand-in's record.
fn time_domain_j5(fmu: &Fmu, track: &StandIn, p: &Parameters) -> Result<f64, Failure> {
    standin_run(fmu, track)?.j5(p).map_err(|e| Failure::run(e.to_string()))
}

/// Time-domain runs over a stand-in's whole record.
fn standin_run(fmu: &Fmu, track: &StandIn) -> Result<TimeDomain, Failure> {
    let record = std::sync::Arc::new(track.record().map_err(|e| Failure::run(e.to_string()))?);
    let track_run = Track::Straight { record, start: 0.0, source: track.name.into() };
    Ok(TimeDomain { fmu: fmu.clone(), track: track_run, distance: Some(track.synthesis.length) })
}

/// The stability constraint of `--stable-speeds FROM:TO[:STEP]` and `--min-damping RATIO`.
pub fn stability_constraint(speeds: Option<&str>, min_damping: Option<f64>) -> Result<Option<StabilityConstraint>, Failure> {
    let Some(speeds) = speeds else {
        return match min_damping {
            Some(_) => Err(Failure::bad_input("--min-damping: allowed only with --stable-speeds FROM:TO[:STEP], the speeds at which it holds")),
            None => Ok(None),
        };
    };
    let bad = |why: &str| Failure::bad_input(format!("--stable-speeds {speeds}: {why}; allowed is FROM:TO[:STEP] in m/s with 0 < FROM <= TO, STEP > 0 (e.g. 5:45)"));
    let numbers = speeds.split(':').map(|x| x.trim().parse::<f64>()).collect::<Result<Vec<_>, _>>().map_err(|_| bad("not numbers"))?;
    let (from, to, step) = match numbers[..] {
        [from, to] => (from, to, DEFAULT_SPEED_STEP),
        [from, to, step] => (from, to, step),
        _ => return Err(bad("not two or three numbers")),
    };
    let c = StabilityConstraint::new(from, to, step, min_damping.unwrap_or(0.0)).map_err(|e| {
        let option = if e.0.contains("damping") { "--min-damping" } else { "--stable-speeds" };
        Failure::bad_input(format!("{option}: {e}"))
    })?;
    Ok(Some(c))
}

/// Which constraints bind at each optimum, as text and as JSON: the
/// stability and Tγ constraints if given, and always the parameter bounds
/// (`--bounds` or the default search ranges).
fn constraint_report(table: &LayoutTable, stability: Option<&StabilityConstraint>, max_tgamma: Option<f64>, bounds: &Bounds) -> (String, serde_json::Value) {
    let mut text = String::new();
    if let Some(c) = stability {
        text.push_str(&format!("constraint: stable from {} to {} m/s with damping ratio >= {} (grid {} speeds)\n", c.from, c.to, c.min_damping, c.speeds().len()));
    }
    if let Some(t) = max_tgamma {
        text.push_str(&format!("constraint: steady mean Tgamma in the paper's curve <= {t} N\n"));
    }
    let own: Vec<&str> = bounds.0.iter().map(|d| d.param.name()).collect();
    let source = if own.is_empty() { "the default search ranges".to_string() } else { format!("--bounds for {}, else the default search ranges", own.join(", ")) };
    text.push_str(&format!("constraint: parameter bounds from {source}; a bound binds within {BOUND_TOLERANCE} of it (0 and inf: exactly)\n"));
    let state = |binds: bool| if binds { "binds" } else { "inactive" };
    let mut rows = Vec::new();
    for row in &table.rows {
        let mut parts = Vec::new();
        let mut json = serde_json::json!({ "lateral": row.lateral.to_string(), "longitudinal": row.longitudinal.to_string() });
        if let Some(c) = stability {
            let (d, v) = c.margin(&row.params).map_or((f64::NAN, f64::NAN), |m| (m.damping, m.speed));
            let binds = c.binds(&row.params, BINDING_TOLERANCE);
            parts.push(format!("least damping ratio {d:.4} at {v} m/s: {}", state(binds)));
            json["stability"] = serde_json::json!({ "leastDampingRatio": d, "atSpeed": v, "binds": binds });
        }
        if let Some(limit) = max_tgamma {
            let t = steady_tgamma(&row.params);
            let binds = t >= limit * (1.0 - TGAMMA_BINDING_TOLERANCE);
            parts.push(format!("steady Tgamma {t:.4} N: {}", state(binds)));
            json["tgamma"] = serde_json::json!({ "value": t, "binds": binds });
        }
        let binding: Vec<String> = row.binding_bounds.iter().map(|b| b.to_string()).collect();
        parts.push(if binding.is_empty() { "no bound binds".to_string() } else { format!("bounds binding: {}", binding.join(", ")) });
        json["bounds"] = serde_json::json!(row
            .binding_bounds
            .iter()
            .map(|b| {
                let mut j = b.to_json();
                j["fromFile"] = serde_json::json!(own.contains(&b.param.name()));
                j
            })
            .collect::<Vec<_>>());
        text.push_str(&format!("  {:<4} {}\n", row.lateral.to_string(), parts.join("; ")));
        rows.push(json);
    }
    let json = serde_json::json!({
        "stability": stability.map(|c| serde_json::json!({ "from": c.from, "to": c.to, "step": c.step, "minDamping": c.min_damping })),
        "maxTgamma": max_tgamma,
        "boundTolerance": BOUND_TOLERANCE,
        "optima": rows,
    });
    (text, json)
}

/// A Tγ limit binds when the optimum's Tγ is within this fraction of it.
const TGAMMA_BINDING_TOLERANCE: f64 = 1e-3;

/// A constraint binds when the optimum's margin is within this of its limit
/// (damping ratio): the search's mesh ends about this close to a barrier.
const BINDING_TOLERANCE: f64 = 2e-3;

/// The bounds of `--bounds FILE`, checked against the layouts' free
/// parameters and the parameters' own ranges (errors name the file).
fn read_bounds(path: Option<&std::path::Path>, base: &Parameters, layouts: &[LateralLayout], lx: LongitudinalLayout) -> Result<Bounds, Failure> {
    let Some(path) = path else { return Ok(Bounds::default()) };
    let shown = path.display();
    let text = std::fs::read_to_string(path).map_err(|e| Failure::bad_input(format!("--bounds {shown}: cannot read it: {e}")))?;
    let bounds = Bounds::parse(&text).map_err(|e| Failure::bad_input(format!("--bounds {shown}: {e}")))?;
    let spaces = layouts.iter().map(|&ly| SearchSpace::for_layouts(base, ly, lx)).collect::<Result<Vec<_>, _>>().map_err(|e| Failure::bad_input(e.to_string()))?;
    for b in &bounds.0 {
        if !spaces.iter().any(|s| s.dims().iter().any(|d| d.param == b.param)) {
            let mut free: Vec<&str> = spaces.iter().flat_map(|s| s.dims().iter().map(|d| d.param.name())).collect();
            free.sort();
            free.dedup();
            return Err(Failure::bad_input(format!("--bounds {shown}: at {}: not a free parameter of the layouts optimised; allowed are {}", b.param.name(), free.join(", "))));
        }
    }
    for s in &spaces {
        SearchSpace::new(s.base().clone(), bounds.apply(s.dims())).map_err(|e| Failure::bad_input(format!("--bounds {shown}: {e}")))?;
    }
    Ok(bounds)
}

/// The spectrum of `--spectrum NAME [--band B]`, or `None` for the stand-in of `--track`.
fn spectrum_track(name: Option<&str>, band: Option<&str>) -> Result<Option<TrackSpectrum>, Failure> {
    let Some(name) = name else { return Ok(None) };
    let spectrum: Spectrum = name.parse().map_err(|e| Failure::bad_input(format!("--spectrum {name}: {e}")))?;
    let band: Waveband = match band {
        Some(b) => b.parse().map_err(|e| Failure::bad_input(format!("--band {b}: {e}")))?,
        None => Waveband::EN13848,
    };
    Ok(Some(TrackSpectrum::new(spectrum, band)))
}

/// The objective's cost of a vehicle from its measures (`None`: no cost,
/// e.g. unstable); weight-0 terms are not evaluated.
fn criterion_cost(criterion: &Criterion, baseline: &[f64], measure: impl Fn(Measure) -> Option<f64>) -> f64 {
    let mut values = Vec::with_capacity(criterion.terms.len());
    for &(w, m) in &criterion.terms {
        match (w, measure(m)) {
            (0.0, _) => values.push(f64::NAN),
            (_, Some(v)) if v.is_finite() => values.push(v),
            _ => return f64::INFINITY,
        }
    }
    criterion.combine(&values, baseline)
}

/// The baseline's measures that a sum's terms are divided by (every one
/// must be finite and > 0), in term order; empty for a single measure.
fn normalisation(criterion: &Criterion, measure: impl Fn(Measure) -> Option<f64>) -> Result<Vec<(Measure, f64)>, Failure> {
    if criterion.single().is_some() {
        return Ok(Vec::new());
    }
    criterion
        .terms
        .iter()
        .map(|&(_, m)| match measure(m) {
            Some(v) if v.is_finite() && v > 0.0 => Ok((m, v)),
            other => Err(Failure::run(format!("--objective {}: the baseline vehicle's {m} is {other:?}: a term cannot be divided by it", criterion.text))),
        })
        .collect()
}

/// The curve of the spectral Tγ measure, checked.
fn tgamma_curve(a: &OptimiseArgs) -> Result<(f64, f64), Failure> {
    if !(a.radius.is_finite() && a.radius != 0.0) {
        return Err(Failure::bad_input(format!("--radius {}: allowed is a finite radius [m] other than 0 (< 0: the mirror curve)", a.radius)));
    }
    let max = crate::track::line::MAX_CANT;
    if !(a.cant.is_finite() && a.cant.abs() <= max) {
        return Err(Failure::bad_input(format!("--cant {}: allowed is an angle [rad] of at most {max} in magnitude", a.cant)));
    }
    let moved = a.radius != CURVE_RADIUS || a.cant != CURVE_CANT;
    if moved && a.method == Method::Time {
        return Err(Failure::bad_input("--radius/--cant: the steady curve is for --method spectral; with --method time give a line with its curves as --track FILE"));
    }
    Ok((a.radius, a.cant))
}

/// How the objective's measures are evaluated.
enum Evaluation {
    Spectral(TrackSpectrum),
    Time(TimeDomain),
}

pub fn optimise(a: OptimiseArgs) -> Result<(), Failure> {
    let track = study_track::resolve(&a.track)?;
    let own_spectrum = spectrum_track(a.spectrum.as_deref(), a.band.as_deref())?;
    if own_spectrum.is_some() && a.method == Method::Time {
        return Err(Failure::bad_input("--method time: needs a stand-in --track (its record) or a track file; with --spectrum allowed is --method spectral"));
    }
    let criterion = Criterion::parse(&a.objective).map_err(|e| Failure::bad_input(format!("--objective {}: {e}", a.objective)))?;
    let curve = tgamma_curve(&a)?;
    let constraint = stability_constraint(a.stable_speeds.as_deref(), a.min_damping)?;
    if let Some(t) = a.max_tgamma.filter(|t| !(t.is_finite() && *t > 0.0)) {
        return Err(Failure::bad_input(format!("--max-tgamma {t}: allowed is a finite wear number > 0 [N]")));
    }
    let lx = LongitudinalLayout::from_index(a.longitudinal).ok_or_else(|| Failure::bad_input(format!("--longitudinal {}: allowed are 1 and 2", a.longitudinal)))?;
    let layouts = a
        .layouts
        .iter()
        .map(|&i| LateralLayout::from_index(i).ok_or_else(|| Failure::bad_input(format!("--layouts: {i} is no layout: allowed are 1 to 6"))))
        .collect::<Result<Vec<_>, _>>()?;
    let base = Parameters::default()
        .with(Param::V, a.speed)
        .and_then(|p| p.with(Param::Kx, a.kx))
        .map_err(|e| Failure::bad_input(e.to_string()))?;
    let bounds = read_bounds(a.bounds.as_deref(), &base, &layouts, lx)?;
    // Everything checked (the FMU opened, the stand-in's record made) before anything is written.
    let evaluation = match (a.method, &track) {
        (Method::Spectral, study_track::OptimiseTrack::StandIn(s)) => Evaluation::Spectral(own_spectrum.unwrap_or(s.spectrum)),
        (Method::Spectral, study_track::OptimiseTrack::File { file, .. }) => {
            return Err(Failure::bad_input(format!("--track {file}: a track file is run in the time domain: allowed with it is --method time (the spectral method needs a spectrum: a stand-in or --spectrum)")))
        }
        (Method::Time, t) => {
            super::run::silence_live_warnings();
            let fmu = Fmu::open(a.fmu.clone().unwrap_or_else(default_fmu))?;
            Evaluation::Time(match t {
                study_track::OptimiseTrack::StandIn(s) => standin_run(&fmu, s)?,
                study_track::OptimiseTrack::File { track, .. } => TimeDomain { fmu, track: track.clone(), distance: None },
            })
        }
    };
    prepare_dir(&a.out)?;
    let search = if a.quick || a.method == Method::Time { SearchOptions::quick() } else { SearchOptions::default() };
    let baseline = base.clone().with_layouts(LateralLayout::Ly1, LongitudinalLayout::Lx1);
    let bars = multi();
    let bar = Mutex::new(Progress::new(&bars, "optimise"));
    bar.lock().expect("no panic while locked").update(0, layouts.len());
    let finished = std::sync::atomic::AtomicUsize::new(0);
    let on_done = |_: &Result<_, _>| {
        let d = finished.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        bar.lock().expect("no panic while locked").update(d, layouts.len());
    };
    let options = OptimiseOptions { search, stability: constraint, max_tgamma: a.max_tgamma, bounds: bounds.clone(), ..OptimiseOptions::default() };
    let (table, normalised_by) = match evaluation {
        Evaluation::Spectral(spectrum) => {
            let spectral = SpectralMeasures { j5: SpectralJ5::new(spectrum), curve };
            let measure = |p: &Parameters, m: Measure| Some(spectral.measure(p, m)).filter(|v| !v.is_nan());
            let by = normalisation(&criterion, |m| measure(&baseline, m))?;
            let norm: Vec<f64> = by.iter().map(|(_, v)| *v).collect();
            // The spectral measures reject unstable vehicles themselves.
            let options = OptimiseOptions { screen: Screen::ByObjective, ..options };
            (layout_table(&base, &layouts, lx, &|p: &Parameters| criterion_cost(&criterion, &norm, |m| measure(p, m)), &options, &on_done), by)
        }
        Evaluation::Time(runs) => {
            let by = if criterion.single().is_some() {
                Vec::new()
            } else {
                let m = runs.measures(&baseline).map_err(|e| Failure::run(format!("the baseline vehicle's run: {e}")))?;
                normalisation(&criterion, |x| Some(m.get(x)))?
            };
            let norm: Vec<f64> = by.iter().map(|(_, v)| *v).collect();
            let cost = |p: &Parameters| -> f64 {
                if criterion.single() == Some(Measure::J5) {
                    // Only the running RMS recorded: the cheapest run.
                    return runs.j5(p).unwrap_or(f64::INFINITY);
                }
                runs.measures(p).map_or(f64::INFINITY, |m| criterion_cost(&criterion, &norm, |x| Some(m.get(x))))
            };
            let options = OptimiseOptions { screen: Screen::Eigenvalues, ..options };
            (layout_table(&base, &layouts, lx, &cost, &options, &on_done), by)
        }
    };
    let mut table = table.map_err(|e| Failure::run(e.to_string()))?;
    table.objective = criterion;
    table.normalised_by = normalised_by;
    bar.lock().expect("no panic while locked").finish();
    let text = table.to_text();
    print!("{text}");
    if let study_track::OptimiseTrack::File { file, .. } = &track {
        println!("track: {file} (time-domain FMU runs at {} m/s)", a.speed);
    }
    if a.quick || a.method == Method::Time {
        println!("{QUICK_WARNING}");
    }
    write_atomically(&a.out.join("table.txt"), |w| std::io::Write::write_all(w, text.as_bytes())).map_err(|e| Failure::run(e.to_string()))?;
    write_atomically(&a.out.join("table.csv"), |w| std::io::Write::write_all(w, table.to_csv().as_bytes())).map_err(|e| Failure::run(e.to_string()))?;
    write_json(&a.out.join("table.json"), &table.to_json()).map_err(|e| Failure::run(e.to_string()))?;
    let (text, json) = constraint_report(&table, constraint.as_ref(), a.max_tgamma, &bounds);
    print!("{text}");
    write_json(&a.out.join("constraints.json"), &json).map_err(|e| Failure::run(e.to_string()))?;
    println!("wrote table.txt, table.csv, table.json, constraints.json under {}", a.out.display());
    Ok(())
}

/// What a quick search's numbers are (printed after its results).
const QUICK_WARNING: &str = "note: quick search (fewer samples and starts, about 1 % resolution): these optima are not converged, and a full run may find better ones by several points (Ly5 on track110: 4.3 % reduction quick, 10.1 % full)";

/// Runs the reproduction with a progress bar.
fn run_reproduction(options: &Options) -> Result<reproduce::Reproduction, Failure> {
    let bars = multi();
    let bar = Mutex::new(Progress::new(&bars, "optimisations"));
    let r = reproduce::reproduce(options, &|d, t| bar.lock().expect("no panic while locked").update(d, t)).map_err(|e| Failure::run(e.to_string()))?;
    bar.lock().expect("no panic while locked").finish();
    Ok(r)
}

fn write_data(r: &reproduce::Reproduction, dir: &std::path::Path) -> Result<Vec<PathBuf>, Failure> {
    let json = dir.join("results.json");
    write_json(&json, &serde_json::to_value(r).expect("serialisable")).map_err(|e| Failure::run(e.to_string()))?;
    let mut files = vec![json];
    for t in &r.tracks {
        let mut csv = String::from("layout,longitudinal,J5,reductionPercent,values\n");
        for row in &t.table {
            csv.push_str(&format!("{},{},{},{},\"{}\"\n", row.lateral, row.longitudinal, row.j5, row.reduction_percent, values_text(&row.values)));
        }
        let p = dir.join(format!("{}-table.csv", t.track));
        write_atomically(&p, |w| std::io::Write::write_all(w, csv.as_bytes())).map_err(|e| Failure::run(e.to_string()))?;
        files.push(p);
        let mut csv = String::from("layout,longitudinal,creepFactor,Kx,J5,Tgamma,values\n");
        for c in &t.tradeoffs {
            for pt in &c.points {
                csv.push_str(&format!("{},{},{},{},{},{},\"{}\"\n", c.lateral, c.longitudinal, c.creep_factor, pt.kx, pt.j5, pt.tgamma, values_text(&pt.values)));
            }
        }
        let p = dir.join(format!("{}-tradeoffs.csv", t.track));
        write_atomically(&p, |w| std::io::Write::write_all(w, csv.as_bytes())).map_err(|e| Failure::run(e.to_string()))?;
        files.push(p);
        let mut csv = String::from("layout,V,J5\n");
        for c in &t.speed_sweep {
            for (v, j) in &c.points {
                csv.push_str(&format!("{},{v},{}\n", c.lateral, j.map(|j| j.to_string()).unwrap_or_else(|| "unstable".into())));
            }
        }
        let p = dir.join(format!("{}-speed.csv", t.track));
        write_atomically(&p, |w| std::io::Write::write_all(w, csv.as_bytes())).map_err(|e| Failure::run(e.to_string()))?;
        files.push(p);
    }
    Ok(files)
}

fn values_text(values: &[(String, Option<f64>)]) -> String {
    values.iter().map(|(k, v)| format!("{k} = {}", v.map(|v| format!("{v:.4e}")).unwrap_or_else(|| "inf".into()))).collect::<Vec<_>>().join("; ")
}

pub fn reproduce(a: ReproduceArgs) -> Result<(), Failure> {
    prepare_dir(&a.out)?;
    let options = Options { quick: a.quick, tracks: STAND_INS.iter().collect(), cache: Some(a.out.join("cache")), tradeoffs: true, stable_tables: true };
    let mut r = run_reproduction(&options)?;
    // The spectral J5 against a time-domain FMU run on the stand-in record.
    let fmu_path = a.fmu.unwrap_or_else(default_fmu);
    match Fmu::open(&fmu_path) {
        Ok(fmu) => {
            for (t, s) in r.tracks.iter_mut().zip(STAND_INS.iter()) {
                let p = Parameters::default();
                let spectral = SpectralJ5::new(s.spectrum).cost(&p);
                let time = time_domain_j5(&fmu, s, &p)?;
                t.cross_check = Some((spectral, time));
                t.gap = reproduce::gap::GapBreakdown::measure(s, &p, Some(time)).map_err(|e| eprintln!("railsim: warning: the J5 gap was not measured: {e}")).ok();
            }
        }
        Err(e) => eprintln!("railsim: warning: no time-domain cross-check: {e}"),
    }
    let mut files = write_data(&r, &a.out)?;
    let figs = figures::write_figures(&r, &a.out).map_err(|e| Failure::run(e.to_string()))?;
    let md = report::report_markdown(&r, &figs);
    let report_path = a.out.join("report.md");
    write_atomically(&report_path, |w| std::io::Write::write_all(w, md.as_bytes())).map_err(|e| Failure::run(e.to_string()))?;
    files.extend(figs);
    files.push(report_path);
    for t in &r.tracks {
        println!("{}: Tables 2-3 (Lx1, Kx = 1e6 N/m)", t.track);
        for row in &t.table {
            println!("  {:<4} J5 = {:.4} m/s²  {:>5.1} %  {}", row.lateral, row.j5, row.reduction_percent, values_text(&row.values));
        }
    }
    println!("{} files under {} in {:.0} s (report.md)", files.len(), a.out.display(), r.seconds);
    if a.quick {
        println!("{QUICK_WARNING}");
    }
    Ok(())
}

pub fn sweep(c: SweepCommand) -> Result<(), Failure> {
    let (args, speed_only) = match c {
        SweepCommand::Speed(a) => (a, true),
        SweepCommand::YawStiffness(a) => (a, false),
    };
    let track = standin(&args.track)?;
    prepare_dir(&args.out)?;
    let options = Options { quick: args.quick, tracks: vec![track], cache: Some(args.out.join("cache")), tradeoffs: !speed_only, stable_tables: false };
    let r = run_reproduction(&options)?;
    let t = &r.tracks[0];
    if speed_only {
        println!("J5 [m/s²] against V for each layout optimised at {OPERATING_SPEED} m/s on {}:", t.track);
        for c in &t.speed_sweep {
            let pts: Vec<String> = c.points.iter().map(|(v, j)| format!("{v:.0}:{}", j.map(|j| format!("{j:.3}")).unwrap_or_else(|| "unstable".into()))).collect();
            println!("  {}  {}", c.lateral, pts.join(" "));
        }
    } else {
        println!("Trade-offs on {} (Kx [N/m], optimised J5 [m/s²], steady Tγ [N]):", t.track);
        for c in &t.tradeoffs {
            let pts: Vec<String> = c.points.iter().map(|p| format!("{:.1e}: {:.4} / {:.2}", p.kx, p.j5, p.tgamma)).collect();
            println!("  {}+{} creep {}: {}", c.lateral, c.longitudinal, c.creep_factor, pts.join(", "));
        }
    }
    let files = write_data(&r, &args.out)?;
    let figs = figures::write_figures(&r, &args.out).map_err(|e| Failure::run(e.to_string()))?;
    println!("{} files under {}", files.len() + figs.len(), args.out.display());
    Ok(())
}

/// `railsim bench --studies`: Table 2 (six layouts, track110) with the
/// spectral J5, and the same optimisation on time-domain FMU runs, side by
/// side. A full time-domain table takes hours (each evaluation is a 5 km
/// run), so the time-domain side optimises Ly1 with the quick search for
/// real and projects the six layouts from its measured cost per evaluation.
pub fn bench_studies(fmu_path: &std::path::Path) -> Result<(), Failure> {
    let track = standin("track110")?;
    let base = Parameters::default();
    let spectral = SpectralJ5::new(track.spectrum);
    let cost = |p: &Parameters| spectral.cost(p);
    let options = OptimiseOptions { screen: Screen::ByObjective, ..OptimiseOptions::default() };
    let began = std::time::Instant::now();
    let table = layout_table(&base, &LateralLayout::ALL, LongitudinalLayout::Lx1, &cost, &options, &|_| {}).map_err(|e| Failure::run(e.to_string()))?;
    let spectral_total = began.elapsed().as_secs_f64();
    let spectral_evals: usize = table.rows.iter().map(|r| r.evaluations).sum();
    println!("railsim bench --studies: Table 2 (six layouts, Lx1, track110, 31 m/s)");
    println!("  spectral J5, default search:   {spectral_total:>8.2} s for {spectral_evals} evaluations ({:.3} ms each; goal: table <= 10 s on 2 cores)", 1e3 * spectral_total / spectral_evals as f64);

    // The whole reproduction, uncached: both tracks' tables, the tables
    // stable from 5 to 45 m/s, the speed sweep and every trade-off point.
    let options = Options { quick: false, tracks: STAND_INS.iter().collect(), cache: None, tradeoffs: true, stable_tables: true };
    let began = std::time::Instant::now();
    let r = reproduce::reproduce(&options, &|_, _| {}).map_err(|e| Failure::run(e.to_string()))?;
    let whole = began.elapsed().as_secs_f64();
    let optimisations = reproduce::total_jobs(&options);
    let stable: f64 = r.tracks.iter().flat_map(|t| t.stable_table.iter().map(|row| row.seconds)).sum();
    println!("  full reproduce (no cache), {optimisations} optimisations: {whole:>8.1} s (goal: <= 360 s on 2 cores; of it the stability-constrained tables {stable:.1} s of optimiser time)");

    let quick = OptimiseOptions { search: SearchOptions::quick(), screen: Screen::Eigenvalues, threads: Some(1), ..OptimiseOptions::default() };
    let ly1 = |objective: &(dyn Fn(&Parameters) -> f64 + Sync)| -> Result<(f64, usize, f64), Failure> {
        let t0 = std::time::Instant::now();
        let t = layout_table(&base, &[LateralLayout::Ly1], LongitudinalLayout::Lx1, &|p: &Parameters| objective(p), &quick, &|_| {}).map_err(|e| Failure::run(e.to_string()))?;
        Ok((t0.elapsed().as_secs_f64(), t.rows[0].evaluations + 1, t.rows[0].j5))
    };
    let (ts, ns, js) = ly1(&cost)?;
    let fmu = Fmu::open(fmu_path)?;
    let (tt, nt, jt) = ly1(&|p: &Parameters| time_domain_j5(&fmu, track, p).unwrap_or(f64::INFINITY))?;
    println!("  Ly1, quick search, one thread, measured side by side:");
    println!("    spectral:     {ts:>8.3} s, {ns} evaluations, J5 = {js:.4} m/s²");
    println!("    time domain:  {tt:>8.3} s, {nt} evaluations, J5 = {jt:.4} m/s² (5 km FMU runs)");
    println!("    ratio time/spectral: {:.0} (per evaluation {:.0})", tt / ts, (tt / nt as f64) / (ts / ns as f64));
    let projected = spectral_evals as f64 * tt / nt as f64 / 2.0;
    println!("  six layouts on time-domain runs only, projected from the measured cost per evaluation on 2 cores: {:.1} h", projected / 3600.0);
    Ok(())
}
