//! Minimising J5 over a layout's free parameters (paper Sec. 3.1, Tables 2–3):
//! the search space of [`super::space`], the search of [`super::search`],
//! a stability screen, and the run over several layouts in parallel.
//!
//! The objective is any `Fn(&Parameters) -> f64` (the spectral J5, a
//! time-domain FMU run, …): `+∞` or NaN marks a vehicle without a cost.

use std::fmt;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use railvehicle::stability::{max_real_eigenvalue, INSTABILITY_THRESHOLD};
use railvehicle::{LateralLayout, LongitudinalLayout, Param, Parameters, Vehicle};

use super::binding::{binding_bounds, BindingBound};
use super::constraint::StabilityConstraint;
use super::search::{minimise, SearchOptions, PENALTY};
use super::space::{Scale, SearchSpace, SpaceError};

/// How candidates are screened for stability before the objective sees them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Screen {
    /// Eigenvalues of `A`: a largest real part above
    /// [`INSTABILITY_THRESHOLD`] is rejected (cost `+∞`) without calling the objective.
    Eigenvalues,
    /// The objective rejects unstable vehicles itself (the spectral J5 does:
    /// its Schur form yields the eigenvalues), saving a decomposition each.
    ByObjective,
}

/// Options of [`optimise`].
#[derive(Debug, Clone, PartialEq)]
pub struct OptimiseOptions {
    pub search: SearchOptions,
    pub screen: Screen,
    /// Further start points besides the base vehicle (e.g. a neighbouring
    /// layout's optimum); only their free parameters are used.
    pub starts: Vec<Parameters>,
    /// Worker threads of [`optimise_all`] (`None`: all available cores).
    pub threads: Option<usize>,
    /// Candidates must also be stable over this speed range (a penalty by
    /// the damping missing otherwise, checked before the objective). Not applied to
    /// the baseline of a table, which is the paper's vehicle as it is.
    pub stability: Option<StabilityConstraint>,
    /// Candidates must also keep the steady mean Tγ [N] in the paper's curve
    /// (R = 1000 m, cant π/30, at the study's speed) at most this.
    pub max_tgamma: Option<f64>,
    /// Search ranges replacing the defaults of the parameters they name
    /// (applied by [`super::layout_table`]).
    pub bounds: super::bounds::Bounds,
}

impl Default for OptimiseOptions {
    fn default() -> Self {
        OptimiseOptions {
            search: SearchOptions::default(),
            screen: Screen::Eigenvalues,
            starts: Vec::new(),
            threads: None,
            stability: None,
            max_tgamma: None,
            bounds: Default::default(),
        }
    }
}

/// The optimised vehicle of one layout pair.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimum {
    pub lateral: LateralLayout,
    pub longitudinal: LongitudinalLayout,
    /// The whole optimised vehicle.
    pub params: Parameters,
    /// The free parameters' optimal values in search order (`+∞` = rigid).
    pub values: Vec<(Param, f64)>,
    /// The minimised J5 [m/s²].
    pub j5: f64,
    /// Distinct candidates evaluated (including rejected ones).
    pub evaluations: usize,
    /// Candidates without a cost (unstable).
    pub rejected: usize,
    /// Whether every local search reached its final mesh within the budget.
    pub converged: bool,
    pub wall_time: Duration,
    /// Free parameters sitting on an *artificial* end of their search range
    /// (not on `0` of an inerter or `∞` of a series element, which are
    /// physical limits): the range may be too narrow.
    pub at_range_end: Vec<Param>,
    /// Every end of a search range (default or `--bounds`, physical ends
    /// included) that the optimum sits on.
    pub binding_bounds: Vec<BindingBound>,
}

/// Why an optimisation has no result.
#[derive(Debug, Clone, PartialEq)]
pub enum StudyError {
    Space(SpaceError),
    /// Every candidate was unstable, had no cost or broke a constraint.
    NoFeasibleVehicle {
        lateral: LateralLayout,
        longitudinal: LongitudinalLayout,
        evaluations: usize,
    },
    /// The baseline (default Ly1) vehicle has no cost.
    Baseline {
        j5: f64,
    },
}

impl fmt::Display for StudyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StudyError::Space(e) => e.fmt(f),
            StudyError::NoFeasibleVehicle { lateral, longitudinal, evaluations } => write!(
                f,
                "optimising {lateral}/{longitudinal}: none of the {evaluations} candidates evaluated was stable with a finite J5 (and met the constraints)"
            ),
            StudyError::Baseline { j5 } => {
                write!(f, "the default Ly1 vehicle has no finite J5 ({j5}): is it unstable at this speed?")
            }
        }
    }
}

impl std::error::Error for StudyError {}

impl From<SpaceError> for StudyError {
    fn from(e: SpaceError) -> Self {
        StudyError::Space(e)
    }
}

/// The cost of a candidate under `screen`: `+∞` if unstable (or its
/// stability cannot be computed) or without a finite cost.
pub fn screened_cost(p: &Parameters, screen: Screen, objective: &impl Fn(&Parameters) -> f64) -> f64 {
    if screen == Screen::Eigenvalues && max_real_eigenvalue(&Vehicle::new(p)).map_or(true, |m| m > INSTABILITY_THRESHOLD) {
        return f64::INFINITY;
    }
    let c = objective(p);
    if c.is_nan() {
        f64::INFINITY
    } else {
        c
    }
}

/// How far `p` is from meeting the constraints of `options` (0: it meets
/// them): the damping ratio missing and the relative Tγ excess, summed; a
/// vehicle whose margin cannot be computed counts as 1.
fn violation(p: &Parameters, options: &OptimiseOptions) -> f64 {
    let stability = options.stability.as_ref().map_or(0.0, |c| match c.margin(p) {
        Some(m) => (c.min_damping - m.damping).max(0.0),
        None => 1.0,
    });
    let tgamma = options.max_tgamma.map_or(0.0, |limit| {
        let t = crate::reproduce::steady_tgamma(p);
        if t.is_nan() {
            1.0
        } else {
            ((t - limit) / limit).max(0.0)
        }
    });
    stability + tgamma
}

/// Minimises `objective` over `space`, starting from the base vehicle's own
/// values (so that the result is never worse than it) and `options.starts`.
pub fn optimise(
    space: &SearchSpace,
    objective: &impl Fn(&Parameters) -> f64,
    options: &OptimiseOptions,
) -> Result<Optimum, StudyError> {
    let start = Instant::now();
    let mut starts = vec![space.coordinates(space.base())];
    starts.extend(options.starts.iter().map(|p| space.coordinates(p)));
    let cost = |t: &[f64]| match space.parameters(t) {
        Ok(p) => match violation(&p, options) {
            v if v > 0.0 => PENALTY * (1.0 + v),
            _ => screened_cost(&p, options.screen, objective),
        },
        _ => f64::INFINITY,
    };
    let m = minimise(space.len(), &starts, &options.search, cost);
    let base = space.base();
    let (lateral, longitudinal) = (base.lateral_layout(), base.longitudinal_layout());
    if m.cost >= PENALTY {
        return Err(StudyError::NoFeasibleVehicle { lateral, longitudinal, evaluations: m.evaluations });
    }
    let params = space.parameters(&m.x).map_err(|e| StudyError::Space(SpaceError::Value(e)))?;
    let at_range_end = space
        .dims()
        .iter()
        .zip(&m.x)
        .filter(|(d, &t)| match d.scale {
            Scale::Log { .. } => t == 0.0 || t == 1.0,
            Scale::ZeroToMax { .. } => t == 1.0,
            Scale::MinToRigid { .. } => t == 0.0,
        })
        .map(|(d, _)| d.param)
        .collect();
    let values = space.values(&m.x);
    Ok(Optimum {
        lateral,
        longitudinal,
        binding_bounds: binding_bounds(space.dims(), &values),
        values,
        params,
        j5: m.cost,
        evaluations: m.evaluations,
        rejected: m.infeasible,
        converged: m.converged,
        wall_time: start.elapsed(),
        at_range_end,
    })
}

/// [`optimise`] over several spaces on `options.threads` workers, the
/// largest spaces first (they take longest); results in the order of
/// `spaces`. `on_done` is called as each finishes (for progress bars).
pub fn optimise_all<F>(
    spaces: &[SearchSpace],
    objective: &F,
    options: &OptimiseOptions,
    on_done: &(dyn Fn(&Result<Optimum, StudyError>) + Sync),
) -> Vec<Result<Optimum, StudyError>>
where
    F: Fn(&Parameters) -> f64 + Sync,
{
    let threads = options.threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get())).max(1);
    let mut order: Vec<usize> = (0..spaces.len()).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(spaces[i].len()));
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<Optimum, StudyError>>>> = Mutex::new(vec![None; spaces.len()]);
    std::thread::scope(|scope| {
        for _ in 0..threads.min(spaces.len()) {
            scope.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                let Some(&i) = order.get(k) else { break };
                let r = optimise(&spaces[i], objective, options);
                on_done(&r);
                results.lock().expect("a worker panicked")[i] = Some(r);
            });
        }
    });
    results
        .into_inner()
        .expect("a worker panicked")
        .into_iter()
        .map(|r| r.expect("every space was optimised"))
        .collect()
}
