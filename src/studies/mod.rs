//! Experiments built on `models::fly`: ensembles, path divergence, the ladder of models, the
//! return search, sweeps, the tables/trim/polar analyses, Floquet stability, the torque split
//! and the closed-form contact cases.

pub mod analysis;
pub mod contact_cases;
pub mod divergence;
pub mod ensemble;
pub mod ladder;
pub mod periodic_premise;
pub mod periodic_tables;
pub mod returning;
pub mod stability;
pub mod stability_along;
pub mod steady_torque;
pub mod sweep_grid;
pub mod thrower;
pub mod torque_split;
