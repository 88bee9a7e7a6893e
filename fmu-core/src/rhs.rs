//! The right-hand side `x' = f(x, u)` of the assembled model and its algebraic outputs at the
//! same point, over any [`Scalar`] (f64 to simulate, dual numbers to differentiate), once for
//! each actuator kind: what every integrator (§8 of docs/model.md) and Model Exchange's
//! importer evaluate.

use crate::inputs::Inputs;
use crate::outputs::{InputValues, Outputs, OutputsOf};
use crate::params::Params;
use crate::scalar::Scalar;
use crate::state::{State, DELTA, DELTA_DOT, DELTA_REF, INTEG, N_STATES, PL, PSI, R, TWIST, VY};
use crate::validity::{Limits, Sample, Validity};
use crate::{bicycle, controller, gear, hydraulics, tyre, valve};

/// Which actuator equations a parameter set selects: the paper's ideal torque source (§5),
/// the same fed by a limited supply (§6.4), or the valve-controlled actuator (§6.3). A step's
/// loop is compiled once for each, so that the paper's model pays nothing for the others.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ActuatorKind {
    /// `hydraulic_model` = 0 without a supply flow limit.
    Ideal,
    /// `hydraulic_model` = 0 with `supply_flow_limit` > 0.
    FlowLimited,
    /// `hydraulic_model` = 1.
    Valve,
}

impl ActuatorKind {
    /// The kind `p` selects.
    pub fn of(p: &Params) -> Self {
        if p.hydraulic_model == 1 {
            Self::Valve
        } else if p.supply_flow_limit > 0.0 {
            Self::FlowLimited
        } else {
            Self::Ideal
        }
    }
}

pub(crate) const IDEAL: u8 = 0;
pub(crate) const FLOW_LIMITED: u8 = 1;
pub(crate) const VALVE: u8 = 2;

/// Right-hand side `x' = f(x, u)` and the algebraic outputs at the same point, with the
/// validity conditions of the outputs.
pub fn evaluate(p: &Params, u: &Inputs, x: &State) -> (State, Outputs) {
    let (dx, mut out) = match ActuatorKind::of(p) {
        ActuatorKind::Ideal => evaluate_as::<IDEAL>(p, u, x),
        ActuatorKind::FlowLimited => evaluate_as::<FLOW_LIMITED>(p, u, x),
        ActuatorKind::Valve => evaluate_as::<VALVE>(p, u, x),
    };
    with_validity(p, u, &mut out);
    (dx, out)
}

/// Sets the validity conditions of `out`, outputs at inputs `u` ([`evaluate`] leaves them to
/// this, and so does a step's reused end evaluation).
pub(crate) fn with_validity(p: &Params, u: &Inputs, out: &mut Outputs) {
    out.validity = Limits::of(p).check(&Sample::of(out, u.vx));
}

/// [`evaluate`] for the actuator kind `K`, without the validity conditions.
#[inline(always)]
pub(crate) fn evaluate_as<const K: u8>(p: &Params, u: &Inputs, x: &State) -> (State, Outputs) {
    let xa: [f64; N_STATES] = (*x).into();
    let (dx, out) = evaluate_generic_as::<f64, K>(p, u, InputValues::of(u), &xa);
    (State::from(dx), out)
}

/// [`evaluate`] over any [`Scalar`]: the mode and discrete inputs come from `u`, the
/// continuous inputs from `uc`, the state from `x`. The validity conditions are left empty.
pub fn evaluate_generic<T: Scalar>(
    p: &Params,
    u: &Inputs,
    uc: InputValues<T>,
    x: &[T; N_STATES],
) -> ([T; N_STATES], OutputsOf<T>) {
    match ActuatorKind::of(p) {
        ActuatorKind::Ideal => evaluate_generic_as::<T, IDEAL>(p, u, uc, x),
        ActuatorKind::FlowLimited => evaluate_generic_as::<T, FLOW_LIMITED>(p, u, uc, x),
        ActuatorKind::Valve => evaluate_generic_as::<T, VALVE>(p, u, uc, x),
    }
}

/// What the right-hand side is made of before the actuator: the aircraft's and the gear's
/// terms and what drives the actuator (the PID, the steer rate, the loads), at one point.
pub(crate) struct Assembly<T> {
    pub slip: bicycle::SlipAngles<T>,
    pub ty: tyre::TyreForces<T>,
    pub bike: bicycle::BicycleRates<T>,
    pub load: T,
    pub twist_dot: T,
    pub delta_ref: T,
    /// The command after the authority limit (rad); 0 in castor.
    pub cmd: T,
    pub drive: hydraulics::Drive<T>,
}

/// The terms of the right-hand side at the point `(u, uc, x)` that every actuator shares.
#[inline(always)]
pub(crate) fn assemble<T: Scalar>(
    p: &Params,
    u: &Inputs,
    uc: InputValues<T>,
    x: &[T; N_STATES],
) -> Assembly<T> {
    let zero = T::cst(0.0);
    let delta = x[DELTA];
    let delta_dot = x[DELTA_DOT];
    let (vy, r) = (x[VY], x[R]);
    let vx = uc.vx;

    let slip = bicycle::slip_angles(p, delta, vy, r, vx);
    let ty = tyre::forces(p, slip.alpha_nw, slip.alpha_mw);
    let bike = bicycle::rates(p, vx, vy, r, x[PSI], ty.fy_nw, ty.fy_mw);
    let load = gear::load_torque(p, delta, x[TWIST]);
    let twist_dot = gear::twist_rate(p, delta_dot, x[TWIST], vx);

    let castor = u.castor();
    let (delta_ref, cmd, delta_ref_dot, e, pid) = if castor {
        let off = controller::PidOutput {
            demand: zero,
            ta: zero,
            clamped: false,
            integ_dot: zero,
        };
        (delta, zero, delta_dot, zero, off)
    } else {
        let delta_ref = x[DELTA_REF];
        let cmd = controller::command(p, u, uc.handwheel_cmd, uc.pedal_cmd);
        let e = delta_ref - delta;
        (
            delta_ref,
            cmd,
            controller::reference_rate(p, cmd, delta_ref, p.max_steer_rate),
            e,
            controller::pid(p, e, x[INTEG], delta_dot),
        )
    };
    let drive = hydraulics::Drive {
        castor,
        pid,
        e,
        delta_ref_dot,
        delta_dot,
        tr: ty.tr,
        load,
        pl: x[PL],
    };
    Assembly {
        slip,
        ty,
        bike,
        load,
        twist_dot,
        delta_ref,
        cmd,
        drive,
    }
}

/// [`evaluate_generic`] for the actuator kind `K`.
#[inline(always)]
pub(crate) fn evaluate_generic_as<T: Scalar, const K: u8>(
    p: &Params,
    u: &Inputs,
    uc: InputValues<T>,
    x: &[T; N_STATES],
) -> ([T; N_STATES], OutputsOf<T>) {
    let Assembly {
        slip,
        ty,
        bike,
        load,
        twist_dot,
        delta_ref,
        cmd: _,
        drive,
    } = assemble(p, u, uc, x);
    let (delta, delta_dot, vy, r) = (x[DELTA], x[DELTA_DOT], x[VY], x[R]);
    let (castor, delta_ref_dot) = (drive.castor, drive.delta_ref_dot);
    let act = match K {
        VALVE => valve::actuator(p, &drive),
        FLOW_LIMITED => hydraulics::flow_limited(p, &drive),
        _ => hydraulics::ideal(p, &drive),
    };

    let dx = [
        bike.vy_dot,
        bike.r_dot,
        bike.psi_dot,
        bike.x_dot,
        bike.y_dot,
        delta_dot,
        act.delta_ddot,
        delta_ref_dot,
        act.integ_dot,
        twist_dot,
        act.pl_state_dot,
    ];
    let out = OutputsOf {
        steer_angle_ref: delta_ref,
        steer_angle: delta,
        steer_rate: delta_dot,
        steer_acceleration: act.delta_ddot,
        applied_torque: act.ta,
        applied_torque_rate: act.ta_dot,
        resistive_torque: ty.tr,
        load_torque: load,
        load_pressure: act.pl,
        flow_rate: act.q,
        supply_flow: act.supply_flow,
        torque_demand: act.torque_demand,
        valve_opening: act.valve_opening,
        lateral_velocity: vy,
        yaw_rate: r,
        heading: x[PSI],
        position_x: x[crate::state::X],
        position_y: x[crate::state::Y],
        slip_angle_nose: slip.alpha_nw,
        slip_angle_main: slip.alpha_mw,
        lateral_force_nose: ty.fy_nw,
        lateral_force_main: ty.fy_mw,
        castor_active: castor,
        pressure_limited: act.pressure_limited,
        flow_limited: act.flow_limited,
        validity: Validity::VALID,
    };
    (dx, out)
}
