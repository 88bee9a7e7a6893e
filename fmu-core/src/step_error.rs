//! Why a communication step was refused ([`StepError`]), with the message an importer shows.

use std::fmt;

use crate::inputs::InputError;
use crate::params::ParamError;
use crate::validity::{OnInvalid, Onset};

/// Why a communication step was refused; the model is left as it was.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepError {
    /// The step size is not a finite number > 0 (s).
    InvalidStepSize(f64),
    /// An input is out of its range.
    Input(InputError),
    /// A parameter is out of its range.
    Param(ParamError),
    /// The integration produced a non-finite state; the name of the first such state.
    NonFiniteState(&'static str),
    /// The step would make an output non-finite (extreme parameters); the output's name.
    NonFiniteOutput(&'static str),
    /// The step needs more than [`MAX_SUBSTEPS`] substeps of `max_internal_step`.
    TooManySubsteps {
        /// The communication step (s).
        h: f64,
        /// The largest substep (s).
        max_internal_step: f64,
    },
    /// Integrator 1 could not use the fixed substeps (free castor, or unstable there) and its
    /// own steps, which follow the stiffest mode, spent more than `adaptive::STIFF_BUDGET` times
    /// what the fixed substeps would cost: a parameter set far stiffer than the model is made
    /// for. The step is discarded.
    TooStiff {
        /// Where the integration stood (s).
        time: f64,
        /// The communication step (s).
        h: f64,
        /// The right-hand-side evaluations spent on it.
        evaluations: u32,
    },
    /// The error-controlled integrator (`integrator` = 1) could not meet `rel_tol` and
    /// `abs_tol` with a step of at least `min_step`.
    ToleranceNotMet {
        /// Where the integration stood (s).
        time: f64,
        /// The step size it needed to go below (s).
        step: f64,
        /// The error norm of the last trial step (1 = the tolerance; NaN if none was tried in
        /// this communication step).
        error: f64,
        /// `min_step` (s).
        min_step: f64,
        /// `rel_tol`.
        rel_tol: f64,
        /// `abs_tol`.
        abs_tol: f64,
    },
    /// A validity condition turned on during the step and `on_invalid` refuses such a step
    /// ([`Model::do_step_checked`]); the earliest onset.
    Invalid {
        /// The condition, when it turned on and at what value.
        onset: Onset,
        /// What `on_invalid` asks for: [`OnInvalid::Discard`] or [`OnInvalid::Error`].
        policy: OnInvalid,
    },
}

/// The most RK4 substeps one communication step may take (about 15 s of computing): a larger
/// count means a step size or `max_internal_step` far outside any sensible range, refused
/// rather than left to run for hours.
pub const MAX_SUBSTEPS: u64 = 100_000_000;

impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidStepSize(h) => {
                write!(
                    f,
                    "communication step size {h} s is invalid: it must be finite and > 0"
                )
            }
            Self::Input(e) => e.fmt(f),
            Self::Param(e) => e.fmt(f),
            Self::NonFiniteState(name) => write!(
                f,
                "the step would make state {name} non-finite; the step was not taken"
            ),
            Self::NonFiniteOutput(name) => write!(
                f,
                "the step would make output {name} non-finite (check the parameters); the step \
                 was not taken"
            ),
            Self::TooManySubsteps {
                h,
                max_internal_step,
            } => write!(
                f,
                "a step of {h} s in substeps of at most max_internal_step = {max_internal_step} s \
                 needs more than {MAX_SUBSTEPS} substeps; take shorter steps or a larger \
                 max_internal_step"
            ),
            Self::TooStiff {
                time,
                h,
                evaluations,
            } => write!(
                f,
                "at t = {time} s the communication step of {h} s took integrator 1 more than \
                 {evaluations} evaluations of the model: a mode is far stiffer than the parameters \
                 the model is made for (check bulk_modulus, actuator_volume, piston_area, \
                 castor_damping; docs/model.md §8.2); the step was not taken"
            ),
            Self::ToleranceNotMet {
                time,
                step,
                error,
                min_step,
                rel_tol,
                abs_tol,
            } => write!(
                f,
                "at t = {time} s the error-controlled integrator (integrator = 1) cannot meet \
                 rel_tol = {rel_tol:e} and abs_tol = {abs_tol:e} with steps above min_step = \
                 {min_step:e} s (it needed a step below {step:e} s; error norm {error:e} times \
                 the tolerance); the step was not taken: loosen the tolerances or lower min_step"
            ),
            Self::Invalid { onset, policy } => write!(
                f,
                "{onset}; on_invalid = {} refuses the step, which was not taken",
                policy.code()
            ),
        }
    }
}

impl std::error::Error for StepError {}
