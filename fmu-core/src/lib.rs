//! The NoseWheelSteering model: an aircraft nose-wheel steering system after Pavan, Vyas and
//! Balamurugan ("Modelling and simulation of aircraft nose wheel steering system").
//!
//! The crate knows nothing of FMI. It holds the parameters ([`Params`]), the inputs
//! ([`Inputs`]), the state vector ([`State`]), the right-hand side built from the modules named
//! after the physics they implement ([`bicycle`], [`tyre`], [`gear`], [`controller`],
//! [`hydraulics`] for the paper's actuator, [`valve`] for the valve-controlled one), the two
//! integrators (the error-controlled Dormand–Prince pair of [`dopri`] driven by [`adaptive`],
//! the default, and the fixed-substep RK4 of [`integrator`]), the [`validity`] conditions, and
//! the [`Model`] that advances one communication step and keeps the peaks used for [`sizing`]
//! and the record of where its results left the validity range.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod adaptive;
pub mod bicycle;
pub mod controller;
pub mod dopri;
pub mod events;
pub mod gear;
pub mod hydraulics;
pub mod inputs;
pub mod integrator;
pub mod model;
pub mod outputs;
pub mod params;
pub mod rhs;
pub mod scalar;
pub mod sensitivity;
pub mod sizing;
pub mod state;
pub mod step_error;
pub mod tyre;
pub mod validity;
pub mod valve;

pub use inputs::{InputError, InputRates, Inputs, SteeringMode};
pub use model::{Evaluation, Model, StepError};
pub use outputs::{Outputs, Peaks};
pub use params::{ParamError, Params};
pub use state::State;
pub use validity::{Condition, OnInvalid, Onset, StepReport, Validity};
