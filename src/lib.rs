//! Boomerang flight dynamics: Hess's smoothed theory (1973), Vassberg's closed forms (2012),
//! and a full rigid body with per-blade-element aerodynamics, on one boomerang description.
//!
//! Data flow: file (`model::file`) → compiled, immutable `model::Boomerang` → models that
//! advance a separate state (`smoothed`, `rigid`, `rapier_model`) using the one pure
//! aerodynamic kernel (`aero`). See ARCHITECTURE.md.

pub mod aero;
pub mod closed_form;
pub mod error;
pub mod flight;
pub mod frames;
pub mod launch;
pub mod model;
pub mod models;
pub mod ode;
pub mod output;
pub mod plot;
pub mod rapier_model;
pub mod returning;
pub mod rigid;
pub mod search;
pub mod smoothed;
pub mod spline;
pub mod tables;
pub mod trim;
pub mod vassberg;
pub mod view;

pub use error::{Error, InputError, Result, SimError};
pub use model::Boomerang;

/// Hess §10 (10.2): air density.
pub const RHO_AIR_KG_M3: f64 = 1.20;
/// Hess §10 (10.2): gravity.
pub const G_M_S2: f64 = 9.80;
