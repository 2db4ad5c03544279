//! Studies of the paper: minimising the comfort index J5 over a suspension
//! layout's free parameters (Sec. 3.1, Tables 2–3), the numerics behind
//! `railsim optimise`.
//!
//! - [`space`]: the free parameters of a layout mapped onto the unit box, with
//!   `0` (no inerter) and `∞` (a rigid series element) as exact corners;
//! - [`search`]: seeded Latin-hypercube sampling, then coarse pattern searches
//!   from one sample per basin, then refinement of the best;
//! - [`bounds`]: search ranges of one's own (`--bounds FILE`);
//! - [`constraint`]: stability with a minimum damping ratio over a speed range;
//! - [`criterion`]: what `--objective` minimises (J5, EN 12299, Tγ, weighted sums);
//! - [`objective`]: J5 and the EN 12299 comfort from the frequency response on a track spectrum;
//! - [`time_domain`]: the same measures from an FMU run on any track (record, line);
//! - [`binding`]: which parameter bounds an optimum sits on;
//! - [`optimise`]: one layout (with a stability screen), or several in parallel;
//! - [`table`]: the paper's table as text, CSV and JSON.
//!
//! ```no_run
//! use railsim::study::{layout_table, OptimiseOptions, Screen, SpectralJ5};
//! use railsim::track::StandIn;
//! use railvehicle::{LateralLayout, LongitudinalLayout, Parameters};
//!
//! let j5 = SpectralJ5::new(StandIn::named("track110").unwrap().spectrum);
//! let options = OptimiseOptions { screen: Screen::ByObjective, ..OptimiseOptions::default() };
//! let table = layout_table(&Parameters::default(), &LateralLayout::ALL, LongitudinalLayout::Lx1,
//!                          &|p: &Parameters| j5.cost(p), &options, &|_| {}).unwrap();
//! print!("{}", table.to_text());
//! ```

pub mod binding;
pub mod bounds;
pub mod constraint;
pub mod criterion;
pub mod objective;
pub mod optimise;
pub mod search;
pub mod space;
pub mod table;
pub mod time_domain;

pub use binding::{binding_bounds, BindingBound, End, BOUND_TOLERANCE};
pub use bounds::Bounds;
pub use criterion::{Criterion, Measure};
pub use constraint::{least_damping_ratio, ConstraintError, DampingMargin, StabilityConstraint, DEFAULT_SPEED_STEP};
pub use objective::{SpectralJ5, SpectralMeasures};
pub use time_domain::{RunMeasures, TimeDomain};
pub use optimise::{optimise, optimise_all, screened_cost, OptimiseOptions, Optimum, Screen, StudyError};
pub use search::{minimise, Minimum, SearchOptions};
pub use space::{Dimension, Scale, SearchSpace, SpaceError};
pub use table::{format_value, format_values, layout_table, LayoutTable};
