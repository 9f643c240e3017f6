//! The experiments by subject; each kind is a function of the harness's `Runner`,
//! `Params` and `Outcome` (registered in `registry`).

pub(crate) mod contact;
pub(crate) mod elbow_family;
pub(crate) mod flights;
pub(crate) mod inflow;
pub(crate) mod ladder;
pub(crate) mod ladder_corrected;
pub(crate) mod published;
pub(crate) mod published_budget;
pub(crate) mod published_readings;
pub(crate) mod rigid_body;
pub(crate) mod smoothed_theory;
pub(crate) mod smoothing_map;
pub(crate) mod smoothing_map_corrected;
pub(crate) mod stability;
pub(crate) mod stability_boundary;
pub(crate) mod stability_mechanism;
pub(crate) mod tumble;
pub(crate) mod wobble;
