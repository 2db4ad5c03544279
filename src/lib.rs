//! Two-axle, six-degree-of-freedom lateral railway vehicle with inerter-based
//! primary suspensions, as resolved in `shared/model/MODEL.md` from the paper
//! "Using an Inerter-Based Suspension to Improve Both Passenger Comfort and
//! Track Wear in Railway Vehicles".
//!
//! - [`Parameters`]: Table 1, the layouts Ly1–Ly6 / Lx1–Lx2 and the network
//!   elements, validated with the parameter's name and allowed range.
//! - [`Vehicle`]: the state-space model `ẋ = A x + B u` and its [`Outputs`];
//!   [`Inputs`] are the track and the co-simulation [`Ports`].
//! - [`Simulator`]: exact stepping (ZOH or FOH) with the running RMS of the
//!   carbody lateral acceleration.
//! - [`stability`], [`curving`]: eigenvalues, critical speed, steady curving.
//! - [`continuous`]: the vehicle as an ODE on a fixed state vector, with
//!   exact directional derivatives, for solvers outside (Model Exchange).
//!
//! All quantities are SI.

pub(crate) mod balancing;
pub mod continuous;
pub mod curving;
pub mod derived;
pub mod inputs;
mod kernels;
pub mod network;
pub mod outputs;
pub mod params;
pub mod simulator;
pub mod spectral;
pub mod stability;
pub mod stepping;
pub mod vehicle;

pub use derived::Derived;
pub use inputs::{Inputs, Ports, Track, INPUT_NAMES, NP, NU, N_INPUTS};
pub use outputs::{BodyMotion, Outputs, PointMotion, Wheel, Wheelset};
pub use params::{finite_encoding, is_rigid, LateralLayout, LongitudinalLayout, Param, ParamInfo, ParameterError, Parameters, Range, RIGID};
pub use simulator::{Simulator, SimulatorState, StepError};
pub use vehicle::{AssemblyError, Vehicle};
