//! The model instance: parameters, inputs, state, time, peaks and the validity record, and the
//! communication step (the right-hand side it integrates is [`crate::rhs`]'s).

use crate::adaptive::{self, StepStats, Walk};
use crate::dopri::StepControl;
use crate::inputs::{InputRates, Inputs};
pub use crate::outputs::{InputValues, Outputs, OutputsOf, Peaks};
use crate::params::{ParamError, Params};
use crate::state::{State, DELTA, DELTA_REF, INTEG, N_STATES, PL, STATE_NAMES};
use crate::validity::{Limits, OnInvalid, Sample, StepReport, Tracker, Validity};
use crate::{integrator, sizing};

pub use crate::rhs::{evaluate, evaluate_generic, ActuatorKind};
pub(crate) use crate::rhs::{evaluate_as, FLOW_LIMITED, IDEAL, VALVE};
pub use crate::step_error::{StepError, MAX_SUBSTEPS};

/// One instance of the model: parameters, inputs, state, time, peaks and the validity record.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// Parameters; validated by [`Model::new`], [`Model::initialize`] and every step.
    pub params: Params,
    /// Inputs at the current time.
    pub inputs: Inputs,
    /// Rates of the continuous inputs: over a step the inputs ramp as `inputs + rates * tau`,
    /// and at its end `inputs` has moved on to the ramp's end value.
    pub input_rates: InputRates,
    x: State,
    time: f64,
    peaks: Peaks,
    /// The validity conditions at the last internal point (end of the last step, or the
    /// initialization): a condition on at a step's first point turned on only if off here.
    validity: Validity,
    /// The validity record of the last step taken.
    last_step: StepReport,
    /// The parameters as last validated: a step re-validates only when they changed.
    validated: Params,
    /// The error-controlled integrator's step-size controller, carried from step to step.
    control: StepControl,
    /// What the last step did.
    stats: StepStats,
    /// The right-hand side at the end of the last step (held inputs), which the next step
    /// starts from when its inputs and parameters are the same: only the current state.
    end_eval: Option<EndEval>,
}

/// One evaluation of the right-hand side inside a step, for [`Model::do_step_observed`].
#[derive(Debug, Clone, Copy)]
pub struct Evaluation<'a> {
    /// Time of the evaluation (s).
    pub time: f64,
    /// The state it was evaluated at (an RK4 stage's trial state, or a substep's end).
    pub state: &'a State,
    /// The outputs there; their validity conditions are evaluated at internal points only.
    pub outputs: &'a Outputs,
    /// True at an internal point (the step's start or a substep's end), where peaks and
    /// validity are taken; false at an RK4 stage.
    pub point: bool,
}

/// The evaluation at the end of the last step, with the inputs it was made with (held).
#[derive(Debug, Clone, Copy, PartialEq)]
struct EndEval {
    inputs: Inputs,
    k: State,
    out: Outputs,
}

/// The same inputs to the bit (so that a reused evaluation is the one that would be made).
fn same_inputs(a: &Inputs, b: &Inputs) -> bool {
    a.handwheel_cmd.to_bits() == b.handwheel_cmd.to_bits()
        && a.pedal_cmd.to_bits() == b.pedal_cmd.to_bits()
        && a.vx.to_bits() == b.vx.to_bits()
        && a.steering_mode == b.steering_mode
        && a.fault == b.fault
}

/// A completed step not yet committed.
struct Advanced {
    x: State,
    peaks: Peaks,
    end_eval: Option<EndEval>,
    inputs: Inputs,
    report: StepReport,
    control: StepControl,
    stats: StepStats,
}

impl Model {
    /// A model at rest at time 0 with the given parameters and the default inputs.
    pub fn new(params: Params) -> Result<Self, ParamError> {
        params.validate()?;
        let mut m = Model {
            params,
            inputs: Inputs::DEFAULT,
            input_rates: InputRates::ZERO,
            x: State::zeros(),
            time: 0.0,
            peaks: Peaks::default(),
            validity: Validity::VALID,
            last_step: StepReport::default(),
            validated: params,
            control: StepControl::START,
            stats: StepStats::default(),
            end_eval: None,
        };
        m.restart_records();
        Ok(m)
    }

    /// Re-validates the parameters and inputs, puts the model at `time` (s) and restarts the
    /// peaks and the validity record from the current outputs. The state is kept (all zero
    /// unless set with [`Model::set_state`]).
    pub fn initialize(&mut self, time: f64) -> Result<(), StepError> {
        self.params.validate().map_err(StepError::Param)?;
        self.inputs.validate().map_err(StepError::Input)?;
        self.time = time;
        self.validated = self.params;
        self.control = StepControl::START;
        self.stats = StepStats::default();
        self.end_eval = None;
        self.restart_records();
        Ok(())
    }

    fn restart_records(&mut self) {
        self.peaks = Peaks::default();
        let out = self.outputs();
        self.peaks.update(&out);
        self.validity = out.validity;
        self.last_step = StepReport::at_rest(out.validity);
    }

    /// Current time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Puts the model at time `t` (s) without changing its state; used by an importer whose
    /// clock differs from the model's accumulated time by rounding only.
    pub fn set_time(&mut self, t: f64) {
        self.time = t;
    }

    /// Current continuous state.
    pub fn state(&self) -> &State {
        &self.x
    }

    /// Replaces the continuous state (used by tests and by FMU-state restore); refuses
    /// non-finite values.
    pub fn set_state(&mut self, x: State) -> Result<(), StepError> {
        check_finite(&x)?;
        self.x = x;
        self.end_eval = None;
        Ok(())
    }

    /// Peaks since initialization.
    pub fn peaks(&self) -> &Peaks {
        &self.peaks
    }

    /// Outputs for the current state and inputs.
    ///
    /// Right after a step with held inputs this is the step's own end evaluation (the same
    /// function at the same state and inputs, so the same numbers) and costs no evaluation.
    pub fn outputs(&self) -> Outputs {
        match &self.end_eval {
            Some(e)
                if self.params.same_bits(&self.validated)
                    && same_inputs(&e.inputs, &self.inputs) =>
            {
                let mut out = e.out;
                crate::rhs::with_validity(&self.params, &self.inputs, &mut out);
                out
            }
            _ => evaluate(&self.params, &self.inputs, &self.x).1,
        }
    }

    /// State derivative for the current state and inputs.
    pub fn derivatives(&self) -> State {
        evaluate(&self.params, &self.inputs, &self.x).0
    }

    /// Piston area that keeps the peak torque within the system pressure (m²).
    pub fn required_piston_area(&self) -> f64 {
        sizing::required_piston_area(&self.params, self.peaks.applied_torque)
    }

    /// True when `vx` exceeds the critical speed of the linear model, where `r` diverges
    /// (the condition `above_critical_speed` now).
    pub fn above_critical_speed(&self) -> bool {
        let v_crit = self.params.critical_speed();
        v_crit > 0.0 && self.inputs.vx > v_crit
    }

    /// The validity record of the last step (after initialization: the conditions then).
    pub fn last_step(&self) -> &StepReport {
        &self.last_step
    }

    /// The conditions to show as the validity outputs with the current outputs `now`: on now,
    /// or on at any internal point of the last step (docs/model.md §7.2).
    pub fn shown_validity(&self, now: &Outputs) -> Validity {
        now.validity.union(self.last_step.seen)
    }

    /// The conditions at the last internal point, from which the next step detects onsets.
    pub fn last_point_validity(&self) -> Validity {
        self.validity
    }

    /// Restores the validity record (FMU-state restore): the conditions at the last internal
    /// point, from which the next step detects onsets, and the record of the last step, from
    /// which [`Model::shown_validity`] shows what was seen during it. A restore that keeps only
    /// what the outputs need passes `StepReport::at_rest(seen)` with the seen conditions.
    pub fn restore_validity(&mut self, last_point: Validity, last_step: StepReport) {
        self.validity = last_point;
        self.last_step = last_step;
    }

    /// Time derivatives of the outputs and of the peaks, with the inputs ramping at
    /// `input_rates`; see [`crate::sensitivity::output_rates`].
    pub fn output_rates(&self) -> (Outputs, Peaks) {
        crate::sensitivity::output_rates(
            &self.params,
            &self.inputs,
            &self.input_rates,
            &self.x,
            &self.peaks,
        )
    }

    /// Partial derivatives of the outputs with respect to one continuous input, the state held;
    /// see [`crate::sensitivity::input_sensitivity`].
    pub fn input_sensitivity(&self, input: crate::sensitivity::RealInput) -> Outputs {
        crate::sensitivity::input_sensitivity(&self.params, &self.inputs, &self.x, input)
    }

    /// The error-controlled integrator's controller: the step size it tries next and the error
    /// of its last accepted step (part of the FMU state, so that a restored run continues bit
    /// for bit).
    pub fn step_control(&self) -> StepControl {
        self.control
    }

    /// Restores the controller (FMU-state restore); refuses a step size that is negative or
    /// not finite, or an error that is not finite and positive.
    pub fn set_step_control(&mut self, c: StepControl) -> Result<(), String> {
        if !(c.h.is_finite() && c.h >= 0.0) {
            return Err(format!("controller step size {} s", c.h));
        }
        if !(c.err_prev.is_finite() && c.err_prev > 0.0) {
            return Err(format!("controller error {}", c.err_prev));
        }
        self.control = c;
        Ok(())
    }

    /// What the last step did: right-hand-side evaluations, accepted and rejected steps.
    pub fn last_step_stats(&self) -> StepStats {
        self.stats
    }

    /// Replaces the peaks (used by FMU-state restore).
    pub fn set_peaks(&mut self, peaks: Peaks) {
        self.peaks = peaks;
    }

    /// Model Exchange's event iteration: in free castor, the discrete reset a step applies at
    /// its start ([`castor_reset`]); whether it changed a state.
    pub fn event_reset(&mut self) -> bool {
        if !self.inputs.castor() {
            return false;
        }
        let before = self.x;
        castor_reset(&self.params, &mut self.x);
        self.x != before
    }

    /// Takes the current point into the peaks and the validity record, as a step does at each
    /// of its internal points, and returns the record of this one point (the onsets since the
    /// last point). For Model Exchange, whose integrator's completed steps are these points.
    pub fn record_point(&mut self) -> StepReport {
        let out = self.outputs();
        self.peaks.update(&out);
        let mut tracker = Tracker::new(self.validity);
        tracker.point(
            &Limits::of(&self.params),
            self.time,
            out.validity,
            Sample::of(&out, self.inputs.vx),
        );
        let report = tracker.finish();
        self.validity = report.end;
        self.last_step = report;
        report
    }

    /// Advances the model by `h` (s) in `ceil(h / max_internal_step)` equal RK4 substeps with
    /// the inputs ramped at `input_rates` (held when the rates are 0), and returns the step's
    /// validity record (also kept, see [`Model::last_step`]). The step is taken whatever
    /// `on_invalid` says; [`Model::do_step_checked`] honours it. On error nothing changes.
    pub fn do_step(&mut self, h: f64) -> Result<StepReport, StepError> {
        let step = self.advance(h, &Quiet)?;
        Ok(self.commit(h, step))
    }

    /// [`Model::do_step`], except that with `on_invalid` = 1 or 2 a step during which a
    /// validity condition turns on is refused with [`StepError::Invalid`] (the earliest
    /// onset) and the model is left exactly as it was.
    pub fn do_step_checked(&mut self, h: f64) -> Result<StepReport, StepError> {
        let step = self.advance(h, &Quiet)?;
        let policy = OnInvalid::from_code(self.params.on_invalid).unwrap_or(OnInvalid::Warn);
        if policy != OnInvalid::Warn {
            if let Some(onset) = step.report.first_onset() {
                return Err(StepError::Invalid { onset, policy });
            }
        }
        Ok(self.commit(h, step))
    }

    /// [`Model::do_step`] calling `each` at every evaluation of the right-hand side (every RK4
    /// stage and every internal point), for tests of what holds inside a step. The plain
    /// step does not pay for this.
    pub fn do_step_observed(
        &mut self,
        h: f64,
        each: impl FnMut(Evaluation<'_>),
    ) -> Result<StepReport, StepError> {
        let observer = Calls {
            each: std::cell::RefCell::new(each),
            t0: self.time,
            count: std::cell::Cell::new(0),
            stages: std::cell::Cell::new(false),
        };
        let step = self.advance(h, &observer)?;
        Ok(self.commit(h, step))
    }

    fn commit(&mut self, h: f64, step: Advanced) -> StepReport {
        self.x = step.x;
        self.peaks = step.peaks;
        self.inputs = step.inputs;
        self.time += h;
        self.validated = self.params;
        self.validity = step.report.end;
        self.last_step = step.report;
        self.control = step.control;
        self.stats = step.stats;
        self.end_eval = step.end_eval;
        step.report
    }

    /// Computes the step on copies; nothing of the model changes.
    fn advance<O: Observer>(&self, h: f64, observer: &O) -> Result<Advanced, StepError> {
        match ActuatorKind::of(&self.params) {
            ActuatorKind::Ideal => self.advance_as::<O, IDEAL>(h, observer),
            ActuatorKind::FlowLimited => self.advance_as::<O, FLOW_LIMITED>(h, observer),
            ActuatorKind::Valve => self.advance_as::<O, VALVE>(h, observer),
        }
    }

    /// [`Model::advance`] for the actuator kind `K`: a function of its own for each kind, so
    /// that the right-hand side inlines into its loop.
    #[inline(never)]
    fn advance_as<O: Observer, const K: u8>(
        &self,
        h: f64,
        observer: &O,
    ) -> Result<Advanced, StepError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(StepError::InvalidStepSize(h));
        }
        let params_same = self.params.same_bits(&self.validated);
        if !params_same {
            self.params.validate().map_err(StepError::Param)?;
        }
        self.inputs.validate().map_err(StepError::Input)?;
        self.input_rates.validate().map_err(StepError::Input)?;
        let p = &self.params;
        let u = self.inputs;
        let rates = self.input_rates;
        let u_end = u.ramped(&rates, h);
        u_end.validate().map_err(StepError::Input)?;
        let ramped = rates != InputRates::ZERO;

        let mut x = self.x;
        if u.castor() {
            castor_reset(p, &mut x);
        }
        let substeps = h / p.max_internal_step;
        if substeps > MAX_SUBSTEPS as f64 {
            return Err(StepError::TooManySubsteps {
                h,
                max_internal_step: p.max_internal_step,
            });
        }
        let n = integrator::substeps(h, p.max_internal_step);
        let hs = h / n as f64;
        let f = StepRhs::<O, K> {
            p,
            u: &u,
            rates: &rates,
            ramped,
            observer,
        };
        // The speed at local time t, as Inputs::ramped has it.
        let vx_at = |t: f64| if ramped { u.vx + rates.vx * t } else { u.vx };
        // The step's start counts too: a changed input can make Ta' (and so Q) jump there.
        let limits = Limits::of(p);
        // The last step's end evaluation is this one's start when nothing it depends on changed
        // (the same state, inputs and parameters, no ramp, no castor reset): the same numbers.
        let reuse = match &self.end_eval {
            Some(e) if params_same && !ramped && !u.castor() && same_inputs(&e.inputs, &u) => {
                Some((e.k, e.out))
            }
            _ => None,
        };
        let fresh = reuse.is_none();
        let (mut k1, mut out) = reuse.unwrap_or_else(|| f.eval_point(0.0, &x));
        let sample = Sample::of(&out, u.vx);
        out.validity = limits.check(&sample);
        observer.point(0.0, &x, &out);
        let mut peaks = self.peaks;
        peaks.update(&out);
        let mut tracker = Tracker::new(self.validity);
        let t0 = self.time;
        tracker.point(&limits, t0, out.validity, sample);
        let mut control = self.control;
        let mut stats = StepStats {
            evaluations: u32::from(fresh),
            ..StepStats::default()
        };
        if p.integrator == 1 {
            // Copies of their own for the error-controlled path, so that what the fixed path
            // reads never escapes into a call: the compiler then keeps what it derives from
            // them out of the RK4 loop (measured: 3 % fewer instructions per step).
            let (pa, ua, ra) = (*p, u, rates);
            let fa = StepRhs::<O, K> {
                p: &pa,
                u: &ua,
                rates: &ra,
                ramped,
                observer,
            };
            let mut walk = Walk {
                peaks: &mut peaks,
                tracker: &mut tracker,
                limits: &limits,
                t0,
                stats: &mut stats,
            };
            let (x_end, k_end, out_end) =
                adaptive::advance(&fa, &pa, h, x, k1, out, &mut control, &mut walk)?;
            check_finite(&x_end)?;
            if let Some(name) = out_end.first_non_finite() {
                return Err(StepError::NonFiniteOutput(name));
            }
            return Ok(Advanced {
                x: x_end,
                peaks,
                end_eval: (!ramped).then_some(EndEval {
                    inputs: u,
                    k: k_end,
                    out: out_end,
                }),
                inputs: u_end,
                report: tracker.finish(),
                control,
                stats,
            });
        }
        stats.rk4_substeps = n as u32;
        stats.evaluations = (u64::from(fresh) + 4 * n).min(u64::from(u32::MAX)) as u32;
        for i in 0..n {
            let t = i as f64 * hs;
            let (x_new, k_end, out_end) = integrator::rk4_step(&f, t, &x, &k1, hs);
            x = x_new;
            k1 = k_end;
            out = out_end;
            let sample = Sample::of(&out, vx_at(t + hs));
            out.validity = limits.check(&sample);
            observer.point(t + hs, &x, &out);
            peaks.update(&out);
            tracker.point(&limits, t0 + (t + hs), out.validity, sample);
        }
        check_finite(&x)?;
        if let Some(name) = out.first_non_finite() {
            return Err(StepError::NonFiniteOutput(name));
        }
        Ok(Advanced {
            x,
            peaks,
            end_eval: (!ramped).then_some(EndEval {
                inputs: u,
                k: k1,
                out,
            }),
            inputs: u_end,
            report: tracker.finish(),
            control,
            stats,
        })
    }
}

/// What a step reports of its evaluations beyond the results: nothing on the plain path.
pub(crate) trait Observer {
    /// Whether the observer looks at anything (false for the plain step).
    const WATCHES: bool = true;
    /// An internal point (the step's start or a substep's end) at local time `t` (s since
    /// the step's start).
    fn point(&self, t: f64, x: &State, out: &Outputs);
    /// Any right-hand-side evaluation by [`integrator::rk4_step`]: three stages, then the
    /// substep's end (which is reported again, with its validity, as a point).
    fn eval(&self, t: f64, x: &State, out: &Outputs);
    /// From now on every evaluation is a stage (the error-controlled step reports its points
    /// itself).
    fn every_eval_is_a_stage(&self) {}
    /// From now on every fourth evaluation is an RK4 substep's end, reported as a point.
    fn every_fourth_eval_is_a_point(&self) {}
}

/// The plain step's observer.
struct Quiet;

impl Observer for Quiet {
    const WATCHES: bool = false;
    #[inline(always)]
    fn point(&self, _: f64, _: &State, _: &Outputs) {}
    #[inline(always)]
    fn eval(&self, _: f64, _: &State, _: &Outputs) {}
}

/// Calls a closure with every evaluation of a step that started at `t0` (s).
struct Calls<F> {
    each: std::cell::RefCell<F>,
    t0: f64,
    count: std::cell::Cell<u64>,
    /// Every evaluation is a stage (the error-controlled integrator's trial steps).
    stages: std::cell::Cell<bool>,
}

impl<F: FnMut(Evaluation<'_>)> Calls<F> {
    fn call(&self, t: f64, x: &State, out: &Outputs, point: bool) {
        (self.each.borrow_mut())(Evaluation {
            time: self.t0 + t,
            state: x,
            outputs: out,
            point,
        });
    }
}

impl<F: FnMut(Evaluation<'_>)> Observer for Calls<F> {
    fn point(&self, t: f64, x: &State, out: &Outputs) {
        self.call(t, x, out, true);
    }
    fn every_eval_is_a_stage(&self) {
        self.stages.set(true);
    }
    fn every_fourth_eval_is_a_point(&self) {
        self.stages.set(false);
        self.count.set(0);
    }
    fn eval(&self, t: f64, x: &State, out: &Outputs) {
        if self.stages.get() {
            self.call(t, x, out, false);
            return;
        }
        // rk4_step evaluates k2, k3, k4 and then the substep's end: every fourth is the end,
        // reported by `point`.
        let n = if self.count.get() == 3 {
            0
        } else {
            self.count.get() + 1
        };
        self.count.set(n);
        if n != 0 {
            self.call(t, x, out, false);
        }
    }
}

/// The right-hand side of one communication step for the actuator kind `K`: the model with
/// the step's inputs, ramped at `rates` when `ramped`.
pub(crate) struct StepRhs<'a, O, const K: u8> {
    p: &'a Params,
    u: &'a Inputs,
    rates: &'a InputRates,
    ramped: bool,
    pub(crate) observer: &'a O,
}

impl<O: Observer, const K: u8> StepRhs<'_, O, K> {
    /// Whether the step runs in free castor.
    pub(crate) fn castor(&self) -> bool {
        self.u.castor()
    }

    /// The speed at local time `t`, as [`Inputs::ramped`] has it.
    #[inline(always)]
    pub(crate) fn vx_at(&self, t: f64) -> f64 {
        if self.ramped {
            self.u.vx + self.rates.vx * t
        } else {
            self.u.vx
        }
    }

    /// The rate of the speed over the step (m/s²): 0 with held inputs.
    #[inline(always)]
    pub(crate) fn vx_rate(&self) -> f64 {
        if self.ramped {
            self.rates.vx
        } else {
            0.0
        }
    }

    /// The evaluation at local time `t`, without the validity conditions and not reported.
    #[inline(always)]
    pub(crate) fn eval_point(&self, t: f64, x: &State) -> (State, Outputs) {
        if self.ramped {
            evaluate_as::<K>(self.p, &self.u.ramped(self.rates, t), x)
        } else {
            evaluate_as::<K>(self.p, self.u, x)
        }
    }
}

impl<O: Observer, const K: u8> integrator::Rhs<N_STATES> for StepRhs<'_, O, K> {
    type Aux = Outputs;
    #[inline(always)]
    fn eval(&self, t: f64, x: &State) -> (State, Outputs) {
        let (dx, out) = self.eval_point(t, x);
        self.observer.eval(t, x, &out);
        (dx, out)
    }
}

/// The discrete part of free castor, applied where a step starts (or at an event of Model
/// Exchange): the shaped command follows the wheel and the integral is held at 0, so that
/// re-engaging the steering is bumpless; the paper's actuator applies no torque, so its
/// (flow-limited) pressure state restarts from 0.
fn castor_reset(p: &Params, x: &mut State) {
    x[DELTA_REF] = x[DELTA];
    x[INTEG] = 0.0;
    if p.hydraulic_model == 0 {
        x[PL] = 0.0;
    }
}

fn check_finite(x: &State) -> Result<(), StepError> {
    match (0..N_STATES).find(|&i| !x[i].is_finite()) {
        Some(i) => Err(StepError::NonFiniteState(STATE_NAMES[i])),
        None => Ok(()),
    }
}

impl Default for Model {
    /// The model with the defaults of docs/model.md §9 and the start inputs, at rest at t = 0.
    fn default() -> Self {
        let mut m = Model {
            params: Params::DEFAULT,
            inputs: Inputs::DEFAULT,
            input_rates: InputRates::ZERO,
            x: State::zeros(),
            time: 0.0,
            peaks: Peaks::default(),
            validity: Validity::VALID,
            last_step: StepReport::default(),
            // The defaults are valid (checked by the tests).
            validated: Params::DEFAULT,
            control: StepControl::START,
            stats: StepStats::default(),
            end_eval: None,
        };
        m.restart_records();
        m
    }
}
