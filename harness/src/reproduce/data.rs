//! The results of `railsim reproduce`, as plain data: what the figures and
//! the report are drawn from, and what the cache stores (JSON).

use serde::{Deserialize, Serialize};

/// One optimised layout (a row of the paper's Tables 2–3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LayoutResult {
    /// `"Ly1"` … `"Ly6"`.
    pub lateral: String,
    /// `"Lx1"` or `"Lx2"`.
    pub longitudinal: String,
    /// Minimised J5 [m/s²].
    pub j5: f64,
    /// Against the default Ly1 vehicle on the same track [%].
    pub reduction_percent: f64,
    /// Optimised free parameters, by FMU name; `+∞` (rigid) is written as `null` in JSON
    /// and `inf` in text.
    pub values: Vec<(String, Option<f64>)>,
    pub evaluations: usize,
    pub seconds: f64,
    /// The speed windows `[from, to]` [m/s] in which this optimum is stable,
    /// within [`super::STABILITY_SCAN`].
    #[serde(default)]
    pub stable_speeds: Vec<(f64, f64)>,
    /// With a stability constraint: its least damping ratio over the
    /// constraint's speeds, and whether the constraint binds.
    #[serde(default)]
    pub constraint: Option<ConstraintState>,
}

/// How a constrained optimum stands against its constraint.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ConstraintState {
    pub least_damping_ratio: f64,
    pub at_speed: f64,
    pub binds: bool,
}

/// J5 against speed for one optimised layout (Fig. 5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpeedCurve {
    pub lateral: String,
    /// `(V [m/s], J5 [m/s²])`; J5 is `None` where the vehicle is unstable.
    pub points: Vec<(f64, Option<f64>)>,
}

/// One point of a trade-off curve (Figs. 8–11).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TradeoffPoint {
    /// Static yaw stiffness per axlebox [N/m].
    pub kx: f64,
    /// Re-optimised J5 [m/s²].
    pub j5: f64,
    /// Steady mean Tγ in the paper's curve [N].
    pub tgamma: f64,
    pub values: Vec<(String, Option<f64>)>,
    /// Stable speed windows [m/s] within [`super::STABILITY_SCAN`].
    #[serde(default)]
    pub stable_speeds: Vec<(f64, f64)>,
}

/// Tγ against optimised J5 as Kx varies, for one layout pair and creep level.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TradeoffCurve {
    pub lateral: String,
    pub longitudinal: String,
    /// 1 full creep, 0.5 the paper's half creep (Fig. 11).
    pub creep_factor: f64,
    pub points: Vec<TradeoffPoint>,
}

/// Everything computed for one track.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackStudy {
    /// `"track110"` or `"track160"`.
    pub track: String,
    /// The stand-in's spectrum and band, in words.
    pub spectrum: String,
    /// The paper's J5 of the default vehicle on the real track [m/s²].
    pub paper_j5: f64,
    /// Tables 2–3: all six lateral layouts with Lx1 at Kx = 1e6.
    pub table: Vec<LayoutResult>,
    /// The same, re-optimised to be stable at every speed of
    /// [`super::SERVICE_SPEEDS`] (empty when not run).
    #[serde(default)]
    pub stable_table: Vec<LayoutResult>,
    pub speed_sweep: Vec<SpeedCurve>,
    pub tradeoffs: Vec<TradeoffCurve>,
    /// Spectral J5 against the time-domain FMU run on a synthesised record,
    /// for the default vehicle: `(spectral, time_domain)`.
    pub cross_check: Option<(f64, f64)>,
    /// The difference between the two, measured stage by stage.
    #[serde(default)]
    pub gap: Option<super::gap::GapBreakdown>,
    /// Optimisations without a stable candidate (left out of the curves), in words.
    #[serde(default)]
    pub infeasible: Vec<String>,
}

/// The whole reproduction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Reproduction {
    pub tracks: Vec<TrackStudy>,
    /// A reduced run (fewer Kx points and starts), as in CI.
    pub quick: bool,
    /// Operating speed of the tables and trade-offs [m/s].
    pub speed: f64,
    pub seconds: f64,
}
