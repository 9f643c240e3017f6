//! Blade-element aerodynamics: one pure, allocation-free kernel used by every model.
//!
//! * `flow`: an element's local flow (the one definition).
//! * `kernel`: the scalar sum, the reference definition, with its `Conditions`.
//! * `packed`: the same sum four elements at a time (what the step loops evaluate), and one
//!   element at four phases (the tables' phase average).
//! * `kernel_path`: which build of the four-wide kernel runs (portable or AVX, the same bits);
//!   `lanes`: the four lanes both builds compute on.
//! * `inflow`: the induced velocity through the disk and its momentum balance.
//! * `wrench`: the kernel's result.

pub mod flow;
pub mod inflow;
pub mod kernel;
pub mod kernel_path;
mod lane_trig;
pub mod lanes;
pub mod packed;
pub mod wrench;

pub use inflow::InflowField;
pub use kernel::{
    blade_element_wrench, blade_element_wrench_in, element_wrench, element_wrench_in, Conditions,
};
pub use lane_trig::sin_cos as sin_cos_four;
pub use packed::{FlowModes, PackedAero};
pub use wrench::Wrench;
