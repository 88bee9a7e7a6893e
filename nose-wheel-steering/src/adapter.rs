//! NoseWheelSteering as the shared runtime sees it ([`fmu_runtime::FmuModel`]): the `fmu-core`
//! model with its output cache and the bookkeeping of its log messages, its FMU state, and its
//! input rates, output derivatives and sensitivities.

use fmi_interface::{Interface, View};
use fmu_core::sensitivity::RealInput;
use fmu_core::validity::{Condition, OnInvalid, Onset, Sample};
use fmu_core::{Inputs, Outputs, Peaks, State, SteeringMode, StepError};
use fmu_runtime::{ByteReader, ByteWriter, FmuModel, Log, Outcome, Sequence, StateFormat};

use crate::table::{Steering, INTERFACE};

/// The model half of a NoseWheelSteering instance.
pub struct Nws {
    /// The model (parameters, inputs, state, peaks).
    pub model: Steering,
    /// Outputs of the current state and inputs, computed on first read after a change.
    cache: Option<Outputs>,
    /// What the warnings and events are about: kept from step to step, saved with the state.
    pub watch: Watch,
}

/// What the `logEvents` messages compare against: the steering mode and castor flag of the
/// last step. (The validity warnings compare against the model's own record of the last
/// internal point, so that each rising edge is reported once.)
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Watch {
    /// Steering mode and castor flag of the last step.
    pub last_mode: (SteeringMode, bool),
}

impl Watch {
    /// At the start: in the start inputs' mode.
    pub fn start() -> Watch {
        Watch {
            last_mode: (Inputs::DEFAULT.steering_mode, Inputs::DEFAULT.castor()),
        }
    }
}

/// The model's part of an FMU state.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// The model, inputs, input rates, state, time and peaks.
    pub model: Steering,
    /// The log bookkeeping.
    pub watch: Watch,
}

impl Nws {
    /// The outputs of the current state and inputs, computed at most once per change.
    fn outputs(&mut self) -> Outputs {
        *self.cache.get_or_insert_with(|| self.model.outputs())
    }

    /// Logs a change of steering mode or of free castor since the last step (`logEvents`).
    fn log_mode_change(&mut self, log: &Log) {
        let u = self.model.inputs;
        let now = (u.steering_mode, u.castor());
        if now != self.watch.last_mode {
            let t = self.model.time();
            log.event(|| {
                format!(
                    "t = {t} s: steering mode {:?} (code {}), fault {}: free castor {}",
                    u.steering_mode,
                    u.steering_mode.code(),
                    u.fault,
                    if now.1 {
                        "engaged"
                    } else {
                        "released, steering re-engaged"
                    }
                )
            });
        }
        self.watch.last_mode = now;
    }

    /// The conditions on at initialization, as onsets at the start time: a warning (whatever
    /// debug logging is set to), or with `on_invalid` = 1 or 2 a refusal, since no step could
    /// be discarded before the results leave the model's validity.
    fn check_initial_validity(&mut self, start: f64) -> Outcome {
        let seen = self.model.last_step().seen;
        if seen.model_valid() {
            return Outcome::Ok;
        }
        let sample = Sample::of(&self.outputs(), self.model.inputs.vx);
        let messages: Vec<String> = seen
            .conditions()
            .map(|c: Condition| {
                Onset {
                    condition: c,
                    time: start,
                    value: c.value(&sample),
                    limit: c.limit(&self.model.params),
                }
                .to_string()
            })
            .collect();
        let message = messages.join("; ");
        match OnInvalid::from_code(self.model.params.on_invalid) {
            Some(OnInvalid::Warn) | None => Outcome::Warning(message),
            Some(policy) => Outcome::Error(format!(
                "{message}; with on_invalid = {} the simulation does not start outside the \
                 model's validity",
                policy.code()
            )),
        }
    }
}

impl Nws {
    /// Takes the current point into the peaks and the validity record (Model Exchange): a
    /// warning for each condition that turned on since the last point; with `on_invalid` = 1
    /// the importer is asked to stop (there is no step to discard), with 2 it is an error.
    fn record_point(&mut self) -> (Outcome, bool) {
        let report = self.model.record_point();
        let onsets: Vec<String> = report.onsets().map(Onset::to_string).collect();
        if onsets.is_empty() {
            return (Outcome::Ok, false);
        }
        let message = onsets.join("; ");
        match OnInvalid::from_code(self.model.params.on_invalid) {
            Some(OnInvalid::Warn) | None => (Outcome::Warning(message), false),
            Some(OnInvalid::Discard) => (
                Outcome::Warning(format!(
                    "{message}; with on_invalid = 1 the simulation should stop here \
                     (terminateSimulation)"
                )),
                true,
            ),
            Some(OnInvalid::Error) => (
                Outcome::Error(format!("{message}; on_invalid = 2 makes this an error")),
                false,
            ),
        }
    }
}

impl FmuModel for Nws {
    type Table = Steering;
    type Snapshot = Snapshot;

    fn interface() -> &'static Interface<'static, Steering> {
        &INTERFACE
    }

    fn new() -> Self {
        Nws {
            model: Steering::default(),
            cache: None,
            watch: Watch::start(),
        }
    }

    fn table(&self) -> &Steering {
        &self.model
    }

    fn with_view<R>(&mut self, _time: f64, f: impl FnOnce(&View<Steering>) -> R) -> R {
        let outputs = self.outputs();
        f(&View {
            model: &self.model,
            out: &outputs,
            peaks: self.model.peaks(),
        })
    }

    fn commit(&mut self, model: Steering, initialized: bool) -> Result<(), String> {
        // After initialization a tunable parameter takes effect at once: check it here, so a bad
        // value is refused by the setter rather than by the next step.
        if initialized {
            model.params.validate().map_err(|e| e.to_string())?;
        }
        self.model = model;
        self.cache = None;
        Ok(())
    }

    /// Validates every parameter and input and starts at `start_time`.
    fn initialize(&mut self, start_time: f64, _log: &Log) -> Outcome {
        if let Err(e) = self.model.initialize(start_time) {
            return Outcome::Error(e.to_string());
        }
        self.cache = None;
        self.check_initial_validity(start_time)
    }

    fn step(&mut self, t: f64, h: f64, log: &Log) -> Outcome {
        let before = self.model.time();
        // The importer's clock, which the runtime has checked to equal ours up to rounding.
        self.model.set_time(t);
        self.log_mode_change(log);
        match self.model.do_step_checked(h) {
            Ok(report) => {
                self.cache = None;
                // One message per condition that turned on during the step (each rising edge
                // once), naming the flag, the time and the value.
                let onsets: Vec<String> = report.onsets().map(Onset::to_string).collect();
                if onsets.is_empty() {
                    Outcome::Ok
                } else {
                    Outcome::Warning(onsets.join("; "))
                }
            }
            Err(
                e @ (StepError::NonFiniteState(_)
                | StepError::NonFiniteOutput(_)
                | StepError::ToleranceNotMet { .. }
                | StepError::TooStiff { .. }
                | StepError::Invalid {
                    policy: OnInvalid::Discard,
                    ..
                }),
            ) => {
                self.model.set_time(before);
                Outcome::Discard(format!("{e} (step from t = {before} s, h = {h} s)"))
            }
            Err(e) => {
                self.model.set_time(before);
                Outcome::Error(e.to_string())
            }
        }
    }

    fn save(&self) -> Option<Snapshot> {
        Some(Snapshot {
            model: self.model.clone(),
            watch: self.watch,
        })
    }

    fn restore(&mut self, s: &Snapshot) {
        self.model = s.model.clone();
        self.watch = s.watch;
        self.cache = None;
    }

    const STATE_FORMAT: Option<StateFormat> = Some(crate::snapshot::FORMAT);

    fn write_state(sequence: &Sequence, s: &Snapshot, w: &mut ByteWriter) {
        crate::snapshot::write(sequence, s, w);
    }

    fn read_state(version: u32, r: &mut ByteReader) -> Result<(Sequence, Snapshot), String> {
        crate::snapshot::read(version, r)
    }

    fn continuous_states(&self, x: &mut [f64]) {
        x.copy_from_slice(self.model.state().as_slice());
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), String> {
        self.model
            .set_state(State::from_column_slice(x))
            .map_err(|e| e.to_string())?;
        self.cache = None;
        Ok(())
    }

    fn derivatives(&mut self, time: f64, dx: &mut [f64]) -> Result<(), String> {
        self.model.set_time(time);
        dx.copy_from_slice(self.model.derivatives().as_slice());
        Ok(())
    }

    fn event_indicators(&mut self, _time: f64, z: &mut [f64]) -> Result<(), String> {
        let m = &self.model;
        z.copy_from_slice(&fmu_core::events::event_indicators(
            &m.params,
            &m.inputs,
            m.state(),
        ));
        Ok(())
    }

    /// The discrete reset of free castor when the mode inputs engaged it, with the mode-change
    /// event message; the point is taken into the records as a completed step's is.
    fn event_update(&mut self, time: f64, log: &Log) -> (Outcome, bool) {
        self.model.set_time(time);
        self.log_mode_change(log);
        let changed = self.model.event_reset();
        self.cache = None;
        let (outcome, _) = self.record_point();
        (outcome, changed)
    }

    fn completed_integrator_step(&mut self, time: f64, _log: &Log) -> (Outcome, bool) {
        self.model.set_time(time);
        self.record_point()
    }

    fn set_input_rate(&mut self, input: RealInput, rate: f64) {
        let rates = &mut self.model.input_rates;
        match input {
            RealInput::HandwheelCmd => rates.handwheel_cmd = rate,
            RealInput::PedalCmd => rates.pedal_cmd = rate,
            RealInput::Vx => rates.vx = rate,
        }
        self.cache = None;
    }

    fn with_rate_view<R>(&mut self, f: impl FnOnce(&View<Steering>) -> R) -> Option<R> {
        let (d_out, d_peaks) = self.model.output_rates();
        Some(f(&View {
            model: &self.model,
            out: &d_out,
            peaks: &d_peaks,
        }))
    }

    fn with_sensitivity_view<R>(
        &mut self,
        input: RealInput,
        f: impl FnOnce(&View<Steering>) -> R,
    ) -> Option<R> {
        let sens = self.model.input_sensitivity(input);
        Some(f(&View {
            model: &self.model,
            out: &sens,
            peaks: &Peaks::default(),
        }))
    }
}
