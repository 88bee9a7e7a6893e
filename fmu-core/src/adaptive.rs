//! The error-controlled communication step (`integrator` = 1, docs/model.md §8): Dormand–Prince
//! 5(4) steps ([`crate::dopri`]) chosen by a PI controller within `[min_step, max_step]`, that
//! end exactly at the communication point; the peaks and the validity record taken at every
//! accepted step's end, inside it from the dense output wherever a quantity can have an
//! extremum above what the step's points show, and at the located onset of every condition.
//!
//! Nonsmooth points (the rate limiter, the torque clamp, the valve's saturation and its
//! anti-windup, the flow clamps, the relief) are handled by step rejection: a trial step across
//! a switch has a large error estimate and is retried shorter until it meets the tolerances.
//! Where switching repeats faster than that pays (a sliding mode, as along the saturated
//! valve's `|u| = 1`), the step falls back to the fixed RK4 substeps of `integrator` = 0 once
//! it has spent [`BUDGET`] times what those would have cost for the whole communication step,
//! so that no step costs more than about five times the fixed method's; after such a step the
//! following ones take
//! the fixed substeps from their start, and every [`RETRY`]-th tries the error-controlled
//! method again, so that a stiff or sliding phase costs about what the fixed method costs.

use std::cell::Cell;

use crate::dopri::{self, Dense, StepControl, Trial};
use crate::integrator;
use crate::integrator::Rhs;
use crate::model::{Observer, StepError, StepRhs};
use crate::outputs::{Outputs, Peaks};
use crate::params::Params;
use crate::scalar::Dual;
use crate::state::{State, INTEG, N_STATES, PL, TWIST};
use crate::state::{DELTA, R, VY};
use crate::validity::{Condition, Limits, Sample, Tracker, Validity};
use crate::{bicycle, hydraulics};

/// The nominal magnitude of each state, the unit of `abs_tol`: 1 in SI units for the motion
/// states and the controller's, `system_pressure` for the load pressure, the
/// torque at `system_pressure` (`torque_limit`) for the tyre twist, and for the integral the
/// integral that gives that torque through `ki` (`torque_limit / ki`, or 1 rad·s with
/// `ki = 0`).
pub fn nominal(p: &Params) -> State {
    let mut n = State::repeat(1.0);
    n[PL] = p.system_pressure;
    n[TWIST] = p.torque_limit();
    if p.ki > 0.0 {
        n[INTEG] = p.torque_limit() / p.ki;
    }
    n
}

/// After a communication step that fell back to the fixed substeps, every `RETRY`-th one
/// tries the error-controlled method again; the others take the fixed substeps from the start.
pub const RETRY: u32 = 64;

/// A communication step falls back to the fixed substeps once it has cost `BUDGET` times
/// what they would have cost for the whole step: more than the fastest transients after a
/// command step take (at most three times, measured on the default experiment and a 70°
/// step with `limit_torque`), far less than a sliding mode would.
pub const BUDGET: u32 = 4;

/// Where the fixed substeps cannot be used (free castor, or unstable there), the
/// error-controlled method may spend up to this many times what the default 0.1 ms fixed
/// substeps would cost for the whole step (about 41 000 evaluations, some 40 ms, for 1 ms):
/// far more than any parameter set within reach needs (a 1 000 cm² piston in castor takes at
/// most about 24 times), and a bound on what an absurdly stiff one can cost before the step is
/// refused.
pub const STIFF_BUDGET: u32 = 1_000;

/// A fallback substep whose state moved by more than this fraction of its scale (the state's
/// nominal plus its size) away from the trapezoid of its end slopes is no approximation of the
/// solution but the fixed method's instability: a mode too stiff for the substep.
const FALLBACK_DEFECT: f64 = 1e-2;

/// What the error-controlled step did, for the benchmarks and tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StepStats {
    /// Evaluations of the right-hand side (model equations), all stages and samples included.
    pub evaluations: u32,
    /// Accepted Dormand–Prince steps (0 with `integrator` = 0).
    pub accepted: u32,
    /// Rejected Dormand–Prince trial steps.
    pub rejected: u32,
    /// Fixed RK4 substeps (all of them with `integrator` = 0; with 1, those of a fallback).
    pub rk4_substeps: u32,
}

/// The quantities whose extrema matter: the four peaked ones, then the two slip angles of
/// `slip_beyond_linear`. `load_pressure` is also the quantity of `pressure_above_supply`.
const N_QUANTITIES: usize = 6;

fn quantities(o: &Outputs) -> [f64; N_QUANTITIES] {
    [
        o.applied_torque,
        o.load_pressure,
        o.flow_rate,
        o.supply_flow,
        o.slip_angle_nose,
        o.slip_angle_main,
    ]
}

/// The most points one accepted step can hold: its two ends, the midpoint and nine located
/// extrema or onsets (in practice rarely more than one).
const MAX_POINTS: usize = 12;

/// Refinements of one quantity's extremum stop when the estimate moves by less than this (s).
const LOCATE_TIME: f64 = 1e-10;

/// A point inside an accepted step: its fraction of the step, the quantities there, the
/// conditions on and the sample they compared.
#[derive(Clone, Copy)]
struct Point {
    theta: f64,
    q: [f64; N_QUANTITIES],
    validity: Validity,
    sample: Sample,
}

impl Point {
    fn of(theta: f64, out: &Outputs, sample: Sample) -> Self {
        Point {
            theta,
            q: quantities(out),
            validity: out.validity,
            sample,
        }
    }
}

/// The points of one accepted step, in increasing `theta`.
struct Points {
    list: [Point; MAX_POINTS],
    len: usize,
}

impl Points {
    fn get(&self, i: usize) -> &Point {
        &self.list[i]
    }

    /// Inserts `pt` in order; false when full.
    fn insert(&mut self, pt: Point) -> bool {
        if self.len == MAX_POINTS {
            return false;
        }
        let mut i = self.len;
        while i > 0 && self.list[i - 1].theta > pt.theta {
            self.list[i] = self.list[i - 1];
            i -= 1;
        }
        self.list[i] = pt;
        self.len += 1;
        true
    }
}

/// What the loop carries from one accepted step to the next.
pub(crate) struct Walk<'a> {
    /// Peaks since initialization.
    pub peaks: &'a mut Peaks,
    /// The step's validity record so far.
    pub tracker: &'a mut Tracker,
    /// The limits of the conditions.
    pub limits: &'a Limits,
    /// Time of the communication step's start (s).
    pub t0: f64,
    /// What the step has done.
    pub stats: &'a mut StepStats,
}

/// Integrates the communication step `[0, h]` (local time) from `x` with `k1 = f(0, x)` and
/// the outputs `out` there (already taken into the peaks and the record): returns the state,
/// derivative and outputs at `h`. `ctrl` carries the step size from one communication step to
/// the next.
#[allow(clippy::too_many_arguments)]
#[inline(never)]
pub(crate) fn advance<O: Observer, const K: u8>(
    f: &StepRhs<'_, O, K>,
    p: &Params,
    h: f64,
    mut x: State,
    mut k1: State,
    mut out: Outputs,
    ctrl: &mut StepControl,
    w: &mut Walk<'_>,
) -> Result<(State, State, Outputs), StepError> {
    f.observer.every_eval_is_a_stage();
    let atol = nominal(p) * p.abs_tol;
    let fixed_cost =
        4 * integrator::substeps(h, p.max_internal_step).min(u64::from(u32::MAX / 32)) as u32 + 1;
    let mut budget = BUDGET * fixed_cost;
    // Set where the fixed substeps cannot be used: the budget is then STIFF_BUDGET's.
    let mut stiff = false;
    let default_substeps = integrator::substeps(h, Params::DEFAULT.max_internal_step);
    let stiff_budget = (4 * default_substeps.min(u64::from(u32::MAX)) + 1)
        .saturating_mul(u64::from(STIFF_BUDGET))
        .min(u64::from(u32::MAX / 2)) as u32;
    if ctrl.h.is_nan() || ctrl.h <= 0.0 {
        ctrl.h = p.max_internal_step;
    }
    if f.castor() {
        // Free castor has no sliding mode (no controller, no valve, no supply), and its
        // bypass stiffens as (A r)²: past about 250 cm² the fixed substeps are unstable there
        // (docs/model.md §8.2). The error-controlled method takes the whole step.
        ctrl.skip = 0;
        (stiff, budget) = (true, stiff_budget);
    }
    if ctrl.skip > 0 {
        ctrl.skip -= 1;
        match guarded_fallback(f, p, 0.0, h, x, k1, out, w) {
            Some(end) => return Ok(end),
            None => {
                ctrl.skip = 0;
                (stiff, budget) = (true, stiff_budget);
            }
        }
    }
    let mut t = 0.0;
    let mut rejected_last = false;
    // The error norm of the last trial step (none yet).
    let mut last_err = f64::NAN;
    while t < h {
        if w.stats.evaluations > budget {
            if stiff {
                return Err(StepError::TooStiff {
                    time: w.t0 + t,
                    h,
                    evaluations: w.stats.evaluations,
                });
            }
            match guarded_fallback(f, p, t, h, x, k1, out, w) {
                Some(end) => {
                    ctrl.skip = RETRY - 1;
                    return Ok(end);
                }
                // The fixed substeps are unstable here (a mode stiffer than they can take):
                // the error-controlled method goes on, within STIFF_BUDGET.
                None => (stiff, budget) = (true, stiff_budget),
            }
        }
        let remaining = h - t;
        let mut hh = ctrl.h.min(p.max_step);
        let last = hh * 1.01 >= remaining;
        if last {
            hh = remaining;
        } else if hh < p.min_step {
            return Err(tolerance_not_met(p, w.t0 + t, hh, last_err));
        }
        let staged = Staged {
            f,
            flow: Cell::new(0.0),
            supply: Cell::new(0.0),
        };
        let trial = dopri::trial(&staged, t, &x, &k1, hh);
        w.stats.evaluations += dopri::EVALS_PER_TRIAL;
        let finite = trial.x_new.iter().all(|v| v.is_finite());
        let err = if finite {
            dopri::error_norm(&trial.error, &x, &trial.x_new, &atol, p.rel_tol)
        } else {
            f64::INFINITY
        };
        last_err = err;
        if err <= 1.0 {
            w.stats.accepted += 1;
            let t_end = if last { h } else { t + hh };
            let start = Start {
                x: &x,
                k: &k1,
                out: &out,
            };
            let stages = [staged.flow.get(), staged.supply.get()];
            out = take_points(f, p, &trial, t, t_end - t, &start, stages, w);
            x = trial.x_new;
            k1 = trial.k_end;
            t = t_end;
            if last && hh < ctrl.h {
                // Clipped to the communication point: the step size stays unless the error
                // says the unclipped step would fail (error ~ h^5).
                let r = ctrl.h / hh;
                if err * (r * r) * (r * r) * r > 1.0 {
                    ctrl.accept(hh, err);
                }
            } else {
                ctrl.accept(hh, err);
            }
            if rejected_last {
                ctrl.h = ctrl.h.min(hh);
            }
            rejected_last = false;
        } else {
            w.stats.rejected += 1;
            ctrl.reject(hh, err);
            rejected_last = true;
            if ctrl.h < p.min_step && ctrl.h * 1.01 < remaining {
                return Err(tolerance_not_met(p, w.t0 + t, hh, err));
            }
        }
    }
    Ok((x, k1, out))
}

fn tolerance_not_met(p: &Params, time: f64, step: f64, error: f64) -> StepError {
    StepError::ToleranceNotMet {
        time,
        step,
        error,
        min_step: p.min_step,
        rel_tol: p.rel_tol,
        abs_tol: p.abs_tol,
    }
}

/// [`fallback`], undone when a substep is unstable or the end non-finite: the fixed substeps
/// cannot take a mode much stiffer than `1 / max_internal_step`, and there the
/// error-controlled method, whose step size follows the stability limit, must go on instead.
/// The peaks, the validity record and the counts are restored; `None` says the fallback was
/// refused. (An observer of the step has seen the refused points.)
#[allow(clippy::too_many_arguments)]
fn guarded_fallback<O: Observer, const K: u8>(
    f: &StepRhs<'_, O, K>,
    p: &Params,
    t: f64,
    h: f64,
    x: State,
    k1: State,
    out: Outputs,
    w: &mut Walk<'_>,
) -> Option<(State, State, Outputs)> {
    let (peaks, tracker, stats) = (*w.peaks, *w.tracker, *w.stats);
    let (end, stable) = fallback(f, p, t, h, x, k1, out, w);
    if stable && end.0.iter().all(|v| v.is_finite()) && end.2.first_non_finite().is_none() {
        return Some(end);
    }
    *w.peaks = peaks;
    *w.tracker = tracker;
    // The refused substeps' evaluations still count (they were made).
    let spent = w.stats.evaluations;
    *w.stats = stats;
    w.stats.evaluations = spent;
    None
}

/// The rest of the communication step, from local time `t` to `h`, in the fixed RK4
/// substeps of `integrator` = 0 (at most `max_internal_step`), with the points at their ends;
/// and whether every substep stayed within [`FALLBACK_DEFECT`] of the trapezoid of its end
/// slopes (false: the substeps are unstable here).
#[allow(clippy::too_many_arguments)]
fn fallback<O: Observer, const K: u8>(
    f: &StepRhs<'_, O, K>,
    p: &Params,
    t: f64,
    h: f64,
    mut x: State,
    mut k1: State,
    mut out: Outputs,
    w: &mut Walk<'_>,
) -> ((State, State, Outputs), bool) {
    let remaining = h - t;
    let n = integrator::substeps(remaining, p.max_internal_step);
    let hs = remaining / n as f64;
    let scale = nominal(p);
    let mut stable = true;
    f.observer.every_fourth_eval_is_a_point();
    for i in 0..n {
        let ti = t + i as f64 * hs;
        let (x_new, k_end, out_end) = integrator::rk4_step(f, ti, &x, &k1, hs);
        stable &= (0..N_STATES).all(|j| {
            let defect = x_new[j] - x[j] - 0.5 * hs * (k1[j] + k_end[j]);
            defect.abs() <= FALLBACK_DEFECT * (scale[j] + x[j].abs())
        });
        if !stable {
            w.stats.evaluations += 4 * (i + 1) as u32;
            return ((x_new, k_end, out_end), false);
        }
        x = x_new;
        k1 = k_end;
        out = out_end;
        let te = if i + 1 == n { h } else { ti + hs };
        let sample = Sample::of(&out, f.vx_at(te));
        out.validity = w.limits.check(&sample);
        f.observer.point(te, &x, &out);
        w.peaks.update(&out);
        w.tracker.point(w.limits, w.t0 + te, out.validity, sample);
    }
    w.stats.rk4_substeps += n as u32;
    w.stats.evaluations += 4 * n as u32;
    ((x, k1, out), true)
}

/// The right-hand side of the step, keeping the largest `|flow_rate|` and `supply_flow` of
/// the trial's stages: an estimate of the flow inside the step, which has no exact rate at
/// the step's points.
struct Staged<'a, 'b, O, const K: u8> {
    f: &'a StepRhs<'b, O, K>,
    flow: Cell<f64>,
    supply: Cell<f64>,
}

impl<O: Observer, const K: u8> Rhs<N_STATES> for Staged<'_, '_, O, K> {
    type Aux = Outputs;
    #[inline(always)]
    fn eval(&self, t: f64, x: &State) -> (State, Outputs) {
        let (dx, out) = self.f.eval(t, x);
        self.flow.set(self.flow.get().max(out.flow_rate.abs()));
        self.supply.set(self.supply.get().max(out.supply_flow));
        (dx, out)
    }
}

/// The start of an accepted step: state, derivative and outputs.
struct Start<'a> {
    x: &'a State,
    k: &'a State,
    out: &'a Outputs,
}

/// Evaluates the model inside an accepted step from its dense output, computed once.
struct Sampler<'a, 'b, O, const K: u8> {
    f: &'a StepRhs<'b, O, K>,
    trial: &'a Trial<N_STATES, Outputs>,
    dense: Option<Dense<N_STATES>>,
    t: f64,
    h: f64,
    limits: &'a Limits,
}

impl<O: Observer, const K: u8> Sampler<'_, '_, O, K> {
    /// The state at the fraction `theta` of the step.
    fn state(&mut self, theta: f64) -> State {
        let trial = self.trial;
        self.dense
            .get_or_insert_with(|| trial.dense_output())
            .at(theta)
    }

    /// The model at the fraction `theta` of the step.
    fn at(&mut self, theta: f64, stats: &mut StepStats) -> Point {
        let x = self.state(theta);
        let tt = self.t + theta * self.h;
        let (_, mut out) = self.f.eval_point(tt, &x);
        stats.evaluations += 1;
        let sample = Sample::of(&out, self.f.vx_at(tt));
        out.validity = self.limits.check(&sample);
        Point::of(theta, &out, sample)
    }
}

/// The exact time derivatives at a point of the quantities that have one there: the torque and
/// the pressure (`applied_torque_rate`), the slip angles (the bicycle model's own formula on
/// dual numbers along the state's derivative `k` and the speed's ramp); NaN for the flows.
fn rates(
    p: &Params,
    x: &State,
    k: &State,
    out: &Outputs,
    vx: f64,
    vx_rate: f64,
) -> [f64; N_QUANTITIES] {
    let d = |i: usize| Dual::new(x[i], k[i]);
    let slip = bicycle::slip_angles(p, d(DELTA), d(VY), d(R), Dual::new(vx, vx_rate));
    let ta = out.applied_torque_rate;
    [
        ta,
        ta / hydraulics::displacement(p),
        f64::NAN,
        f64::NAN,
        slip.alpha_nw.d,
        slip.alpha_mw.d,
    ]
}

/// The interior extremum of largest magnitude of the cubic Hermite interpolant of the values
/// `q0`, `q1` and rates `r0`, `r1` at the ends of a step of length `h`: its fraction of the
/// step and value, if its magnitude exceeds both ends'.
fn hermite_extremum(q0: f64, r0: f64, q1: f64, r1: f64, h: f64) -> Option<(f64, f64)> {
    let (m0, m1) = (r0 * h, r1 * h);
    // H'(s) = a s² + b s + c.
    let a = 6.0 * (q0 - q1) + 3.0 * (m0 + m1);
    let b = 6.0 * (q1 - q0) - 4.0 * m0 - 2.0 * m1;
    let c = m0;
    let value = |s: f64| {
        let (s2, s3) = (s * s, s * s * s);
        (2.0 * s3 - 3.0 * s2 + 1.0) * q0
            + (s3 - 2.0 * s2 + s) * m0
            + (3.0 * s2 - 2.0 * s3) * q1
            + (s3 - s2) * m1
    };
    let roots = if a.abs() > 1e-300 {
        let disc = b * b - 4.0 * a * c;
        if disc < 0.0 {
            return None;
        }
        let sq = disc.sqrt();
        [(-b - sq) / (2.0 * a), (-b + sq) / (2.0 * a)]
    } else if b != 0.0 {
        [-c / b, f64::NAN]
    } else {
        return None;
    };
    roots
        .into_iter()
        .filter(|s| *s > 0.0 && *s < 1.0)
        .map(|s| (s, value(s)))
        .filter(|(_, v)| v.abs() > q0.abs().max(q1.abs()))
        .max_by(|x, y| x.1.abs().total_cmp(&y.1.abs()))
}

/// A flow within this fraction of its peak somewhere in a step (at its ends or, as estimated,
/// at its stages) has the step's midpoint evaluated, and from there its extremum located.
const FLOW_MARGIN: f64 = 0.9;

/// The vertex of the parabola through three points `(s, v)`: its abscissa and value, if it
/// has one strictly between the outer two.
fn vertex(s: [f64; 3], v: [f64; 3]) -> Option<(f64, f64)> {
    let d01 = (v[1] - v[0]) / (s[1] - s[0]);
    let d12 = (v[2] - v[1]) / (s[2] - s[1]);
    let a = (d12 - d01) / (s[2] - s[0]);
    if !(a.is_finite() && a != 0.0) {
        return None;
    }
    // v(s) = v[1] + d01' (s - s[1]) + a (s - s[0])(s - s[1]), with the slope at s[1] folded in.
    let b = d01 + a * (s[1] - s[0]);
    let sv = s[1] - b / (2.0 * a);
    if !(sv > s[0] && sv < s[2]) {
        return None;
    }
    let vv = v[1] + b * (sv - s[1]) + a * (sv - s[1]) * (sv - s[1]);
    Some((sv, vv))
}

/// Takes the points of the accepted step `trial` (from local time `t`, length `h`, from
/// `start`) into the peaks and the validity record: the end; inside the step, where a quantity
/// can rise above both ends and the level that matters (the peak so far, or the condition's
/// limit when neither end is above it), the extremum of the cubic Hermite interpolant of the
/// torque, the pressure and the slip angles (exact values and rates at both ends), and the
/// midpoint when a flow comes within [`FLOW_MARGIN`] of its peak (at the ends or the trial's
/// stages); from there each extremum followed along the parabola through the largest point
/// and its neighbours; and the located onset of every condition that turns on between two
/// points. `stages` holds the largest `|flow_rate|` and `supply_flow` of the trial's stages.
/// Returns the outputs at the step's end, with their validity.
#[allow(clippy::too_many_arguments)]
fn take_points<O: Observer, const K: u8>(
    f: &StepRhs<'_, O, K>,
    p: &Params,
    trial: &Trial<N_STATES, Outputs>,
    t: f64,
    h: f64,
    start: &Start<'_>,
    stages: [f64; 2],
    w: &mut Walk<'_>,
) -> Outputs {
    let limits = w.limits;
    let mut end = trial.aux_end;
    let end_sample = Sample::of(&end, f.vx_at(t + h));
    end.validity = limits.check(&end_sample);

    let peak = [
        w.peaks.applied_torque,
        w.peaks.load_pressure,
        w.peaks.flow_rate,
        w.peaks.supply_flow,
    ];
    let slip_limit = limits.of_condition(Condition::SlipBeyondLinear);
    let pressure_limit = limits.of_condition(Condition::PressureAboveSupply);
    // The level a quantity must pass inside the step to matter, given the largest |value| its
    // points show.
    let level = |j: usize, shown: f64| match j {
        0..=3 => {
            if j == 1 && shown <= pressure_limit {
                peak[j].min(pressure_limit)
            } else {
                peak[j]
            }
        }
        _ if shown <= slip_limit => slip_limit,
        _ => f64::INFINITY,
    };
    let q0 = quantities(start.out);
    let q1 = quantities(&end);
    let r0 = rates(p, start.x, start.k, start.out, f.vx_at(t), f.vx_rate());
    let r1 = rates(
        p,
        &trial.x_new,
        &trial.k_end,
        &end,
        f.vx_at(t + h),
        f.vx_rate(),
    );
    let mut candidates = [None; 4];
    for (c, j) in candidates.iter_mut().zip([0, 1, 4, 5]) {
        if let Some((theta, v)) = hermite_extremum(q0[j], r0[j], q1[j], r1[j], h) {
            let shown = q0[j].abs().max(q1[j].abs());
            if v.abs() > level(j, shown) {
                *c = Some(theta);
            }
        }
    }
    let near_peak = (2..4).any(|j| {
        let largest = stages[j - 2].max(q0[j].abs()).max(q1[j].abs());
        largest > 0.0 && largest >= FLOW_MARGIN * peak[j]
    });
    let rising = end.validity.rising_since(start.out.validity);
    if candidates.iter().all(Option::is_none) && !near_peak && rising.model_valid() {
        // Nothing can happen inside the step: its end is its only new point.
        f.observer.point(t + h, &trial.x_new, &end);
        let pk = &mut *w.peaks;
        pk.applied_torque = pk.applied_torque.max(q1[0].abs());
        pk.load_pressure = pk.load_pressure.max(q1[1].abs());
        pk.flow_rate = pk.flow_rate.max(q1[2].abs());
        pk.supply_flow = pk.supply_flow.max(q1[3]);
        w.tracker
            .point(limits, w.t0 + t + h, end.validity, end_sample);
        return end;
    }

    let first = Point::of(0.0, start.out, Sample::of(start.out, f.vx_at(t)));
    let mut pts = Points {
        list: [first; MAX_POINTS],
        len: 1,
    };
    pts.insert(Point::of(1.0, &end, end_sample));
    let mut sampler = Sampler {
        f,
        trial,
        dense: None,
        t,
        h,
        limits,
    };
    for theta in candidates.into_iter().flatten() {
        pts.insert(sampler.at(theta, w.stats));
    }
    if near_peak {
        pts.insert(sampler.at(0.5, w.stats));
    }

    for j in 0..N_QUANTITIES {
        let mut last_theta = f64::NAN;
        for _ in 0..3 {
            if pts.len < 3 {
                break;
            }
            // The point of largest |q| and its neighbours.
            let q = |i: usize| pts.get(i).q[j];
            let best = (0..pts.len)
                .max_by(|&a, &b| q(a).abs().total_cmp(&q(b).abs()))
                .expect("three points");
            let mid = best.clamp(1, pts.len - 2);
            let s = [mid - 1, mid, mid + 1].map(|i| pts.get(i).theta);
            let v = [mid - 1, mid, mid + 1].map(q);
            let Some((theta, predicted)) = vertex(s, v) else {
                break;
            };
            let shown = q(best).abs();
            if !(predicted.abs() > shown && predicted.abs() > level(j, shown)) {
                break;
            }
            if (theta - last_theta).abs() * h < LOCATE_TIME {
                break;
            }
            last_theta = theta;
            if !pts.insert(sampler.at(theta, w.stats)) {
                break;
            }
        }
    }

    // The onset of each condition between two points, located by bisection on the dense
    // output to the nanosecond.
    let mut located = [false; 3];
    let mut i = 1;
    while i < pts.len {
        let before = pts.get(i - 1).validity;
        let after = pts.get(i).validity;
        let rising = after.rising_since(before);
        let mut inserted = false;
        for c in rising.conditions() {
            if located[c.index()] {
                continue;
            }
            located[c.index()] = true;
            let (mut lo, mut hi) = (pts.get(i - 1).theta, pts.get(i).theta);
            let mut on = None;
            while (hi - lo) * h > 1e-9 {
                let mid = 0.5 * (lo + hi);
                let pt = sampler.at(mid, w.stats);
                if pt.validity.has(c) {
                    hi = mid;
                    on = Some(pt);
                } else {
                    lo = mid;
                }
            }
            if let Some(pt) = on {
                inserted = pts.insert(pt);
                break;
            }
        }
        if !inserted {
            i += 1;
        }
    }

    for k in 1..pts.len {
        let pt = *pts.get(k);
        let tt = t + pt.theta * h;
        if O::WATCHES {
            // The observer sees the point's state and outputs: the end as computed, the others
            // evaluated again (the same numbers) from the dense output.
            if pt.theta == 1.0 {
                f.observer.point(tt, &trial.x_new, &end);
            } else {
                let x = sampler.state(pt.theta);
                let (_, mut out) = f.eval_point(tt, &x);
                out.validity = pt.validity;
                f.observer.point(tt, &x, &out);
            }
        }
        let [ta, pl, q, supply, ..] = pt.q;
        let pk = &mut *w.peaks;
        pk.applied_torque = pk.applied_torque.max(ta.abs());
        pk.load_pressure = pk.load_pressure.max(pl.abs());
        pk.flow_rate = pk.flow_rate.max(q.abs());
        pk.supply_flow = pk.supply_flow.max(supply);
        w.tracker.point(limits, w.t0 + tt, pt.validity, pt.sample);
    }
    end
}
