//! Model parameters (docs/model.md §9) with their defaults and their validation.

use std::fmt;

use param_range::Range;

/// The parameters of the model. Units are SI; angles in rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    /// Aircraft mass (kg).
    pub mass: f64,
    /// Yaw moment of inertia of the aircraft (kg·m²).
    pub izz: f64,
    /// Distance from the CG to the nose-gear axle, `a` (m).
    pub l_nw: f64,
    /// Distance from the CG to the main-gear axle, `b` (m).
    pub l_mw: f64,
    /// Cornering stiffness of the nose gear (N/rad).
    pub cs_nw: f64,
    /// Cornering stiffness of the main gear (N/rad).
    pub cs_mw: f64,
    /// Bulk modulus of the hydraulic fluid (Pa).
    pub bulk_modulus: f64,
    /// Total fluid volume of the actuator (m³).
    pub actuator_volume: f64,
    /// Actuator piston area (m²).
    pub piston_area: f64,
    /// Pinion pitch radius of the rack and pinion (m).
    pub pinion_radius: f64,
    /// Viscous damping of the steering gear (N·m·s/rad).
    pub damping: f64,
    /// Torsional load stiffness of the gear (N·m/rad).
    pub load_stiffness: f64,
    /// Moment of inertia of the steerable part of the gear (kg·m²).
    pub inertia: f64,
    /// Caster length (mechanical trail) of the nose gear (m).
    pub caster_length: f64,
    /// Self-aligning-torque stiffness of one nose tyre (N·m/rad).
    pub sas_nw: f64,
    /// Number of nose wheels (–).
    pub nose_wheels: i32,
    /// Hydraulic system pressure used for sizing and for the torque limit (Pa).
    pub system_pressure: f64,
    /// Authority of the hand wheel (tiller) (rad).
    pub handwheel_limit: f64,
    /// Authority of the rudder pedals (rad).
    pub pedal_limit: f64,
    /// Lowest speed used in the slip-angle formulas (m/s).
    pub vx_min: f64,
    /// Rate limit of the shaped steer command (rad/s).
    pub max_steer_rate: f64,
    /// Bandwidth of the first-order command filter (1/s).
    pub cmd_bandwidth: f64,
    /// Proportional gain of the steering PID (N·m/rad).
    pub kp: f64,
    /// Integral gain of the steering PID (N·m/(rad·s)).
    pub ki: f64,
    /// Derivative gain of the steering PID, on the measured steer rate (N·m·s/rad).
    pub kd: f64,
    /// Extra damping of the shimmy damper in free castor (N·m·s/rad).
    pub castor_damping: f64,
    /// Clamp the applied torque at `torque_limit`, with anti-windup (–).
    pub limit_torque: bool,
    /// Largest internal RK4 substep (s).
    pub max_internal_step: f64,
    /// Tyre model: 0 the paper's linear tyre, 1 a saturating Magic-Formula tyre (–).
    pub tyre_model: i32,
    /// Tyre–ground friction coefficient (–).
    pub mu: f64,
    /// Magic Formula shape factor `C` of the lateral force, in (0, 2) (–).
    pub mf_shape: f64,
    /// Magic Formula curvature factor `E` of the lateral force, at most 1 (–).
    pub mf_curvature: f64,
    /// Scrub model: 0 the paper's load stiffness on the steer angle, 1 a tyre twist that slips
    /// at the breakaway scrub torque and relaxes when rolling (–).
    pub scrub_model: i32,
    /// Distance between the two nose-wheel centres (m).
    pub wheel_spacing: f64,
    /// Radius of one tyre's (circular) contact patch (m).
    pub contact_patch_radius: f64,
    /// Rolling distance over which the tyre twist relaxes (m).
    pub twist_relaxation_length: f64,
    /// Largest flow the hydraulic supply delivers to the actuator; 0 = unlimited (m³/s).
    pub supply_flow_limit: f64,
    /// Hydraulic model: 0 the paper's ideal torque source, 1 the valve-controlled actuator
    /// with the load pressure as a state (–).
    pub hydraulic_model: i32,
    /// What a result outside the model's validity does: 0 flag and warn, 1 discard the step,
    /// 2 error (–). The model only validates it; the importer's layer acts on it.
    pub on_invalid: i32,
    /// Pressure of the return line the valve drains to (Pa).
    pub return_pressure: f64,
    /// Servo-valve flow at full opening and the rated pressure drop (m³/s).
    pub valve_rated_flow: f64,
    /// Pressure drop across both valve lands at which `valve_rated_flow` is rated (Pa).
    pub valve_rated_pressure_drop: f64,
    /// Valve opening per unit pressure error, `u = pressure_gain (P_dem - Pl)` (1/Pa).
    pub pressure_gain: f64,
    /// Internal leakage across the piston, flow per unit load pressure (m³/(s·Pa)).
    pub leakage_coefficient: f64,
    /// Cracking pressure of the cross-port relief valves (Pa).
    pub relief_pressure: f64,
    /// Flow of an open relief valve per unit pressure above `relief_pressure` (m³/(s·Pa)).
    pub relief_conductance: f64,
    /// Largest slip angle the paper's linear tyre is trusted at (rad).
    pub linear_slip_limit: f64,
    /// Integration method: 0 fixed-substep classic RK4 in substeps of `max_internal_step`,
    /// 1 the error-controlled Dormand–Prince 5(4) pair (docs/model.md §8) (–).
    pub integrator: i32,
    /// Relative tolerance of the error-controlled integrator (–).
    pub rel_tol: f64,
    /// Absolute tolerance of the error-controlled integrator, in units of each state's nominal
    /// value ([`crate::adaptive::nominal`]) (–).
    pub abs_tol: f64,
    /// Smallest step of the error-controlled integrator: a step that cannot meet the
    /// tolerances above it is refused (s).
    pub min_step: f64,
    /// Largest step of the error-controlled integrator (s).
    pub max_step: f64,
}

impl Params {
    /// Whether every parameter has the same bits as in `other`: the model's check that nothing
    /// changed since the last validation, made at every step and every read after one. The
    /// derived `==` compares field by field with a branch each; this folds them without one
    /// (a 0.0 that became -0.0 counts as a change, and a NaN never passes validation).
    #[inline]
    pub fn same_bits(&self, other: &Params) -> bool {
        // Destructured, so that a new parameter cannot be left out.
        let Params {
            mass,
            izz,
            l_nw,
            l_mw,
            cs_nw,
            cs_mw,
            bulk_modulus,
            actuator_volume,
            piston_area,
            pinion_radius,
            damping,
            load_stiffness,
            inertia,
            caster_length,
            sas_nw,
            nose_wheels,
            system_pressure,
            handwheel_limit,
            pedal_limit,
            vx_min,
            max_steer_rate,
            cmd_bandwidth,
            kp,
            ki,
            kd,
            castor_damping,
            limit_torque,
            max_internal_step,
            tyre_model,
            mu,
            mf_shape,
            mf_curvature,
            scrub_model,
            wheel_spacing,
            contact_patch_radius,
            twist_relaxation_length,
            supply_flow_limit,
            hydraulic_model,
            on_invalid,
            return_pressure,
            valve_rated_flow,
            valve_rated_pressure_drop,
            pressure_gain,
            leakage_coefficient,
            relief_pressure,
            relief_conductance,
            linear_slip_limit,
            integrator,
            rel_tol,
            abs_tol,
            min_step,
            max_step,
        } = self;
        let diff = (mass.to_bits() ^ other.mass.to_bits())
            | (izz.to_bits() ^ other.izz.to_bits())
            | (l_nw.to_bits() ^ other.l_nw.to_bits())
            | (l_mw.to_bits() ^ other.l_mw.to_bits())
            | (cs_nw.to_bits() ^ other.cs_nw.to_bits())
            | (cs_mw.to_bits() ^ other.cs_mw.to_bits())
            | (bulk_modulus.to_bits() ^ other.bulk_modulus.to_bits())
            | (actuator_volume.to_bits() ^ other.actuator_volume.to_bits())
            | (piston_area.to_bits() ^ other.piston_area.to_bits())
            | (pinion_radius.to_bits() ^ other.pinion_radius.to_bits())
            | (damping.to_bits() ^ other.damping.to_bits())
            | (load_stiffness.to_bits() ^ other.load_stiffness.to_bits())
            | (inertia.to_bits() ^ other.inertia.to_bits())
            | (caster_length.to_bits() ^ other.caster_length.to_bits())
            | (sas_nw.to_bits() ^ other.sas_nw.to_bits())
            | u64::from((nose_wheels ^ other.nose_wheels).unsigned_abs())
            | (system_pressure.to_bits() ^ other.system_pressure.to_bits())
            | (handwheel_limit.to_bits() ^ other.handwheel_limit.to_bits())
            | (pedal_limit.to_bits() ^ other.pedal_limit.to_bits())
            | (vx_min.to_bits() ^ other.vx_min.to_bits())
            | (max_steer_rate.to_bits() ^ other.max_steer_rate.to_bits())
            | (cmd_bandwidth.to_bits() ^ other.cmd_bandwidth.to_bits())
            | (kp.to_bits() ^ other.kp.to_bits())
            | (ki.to_bits() ^ other.ki.to_bits())
            | (kd.to_bits() ^ other.kd.to_bits())
            | (castor_damping.to_bits() ^ other.castor_damping.to_bits())
            | u64::from(limit_torque ^ other.limit_torque)
            | (max_internal_step.to_bits() ^ other.max_internal_step.to_bits())
            | u64::from((tyre_model ^ other.tyre_model).unsigned_abs())
            | (mu.to_bits() ^ other.mu.to_bits())
            | (mf_shape.to_bits() ^ other.mf_shape.to_bits())
            | (mf_curvature.to_bits() ^ other.mf_curvature.to_bits())
            | u64::from((scrub_model ^ other.scrub_model).unsigned_abs())
            | (wheel_spacing.to_bits() ^ other.wheel_spacing.to_bits())
            | (contact_patch_radius.to_bits() ^ other.contact_patch_radius.to_bits())
            | (twist_relaxation_length.to_bits() ^ other.twist_relaxation_length.to_bits())
            | (supply_flow_limit.to_bits() ^ other.supply_flow_limit.to_bits())
            | u64::from((hydraulic_model ^ other.hydraulic_model).unsigned_abs())
            | u64::from((on_invalid ^ other.on_invalid).unsigned_abs())
            | (return_pressure.to_bits() ^ other.return_pressure.to_bits())
            | (valve_rated_flow.to_bits() ^ other.valve_rated_flow.to_bits())
            | (valve_rated_pressure_drop.to_bits() ^ other.valve_rated_pressure_drop.to_bits())
            | (pressure_gain.to_bits() ^ other.pressure_gain.to_bits())
            | (leakage_coefficient.to_bits() ^ other.leakage_coefficient.to_bits())
            | (relief_pressure.to_bits() ^ other.relief_pressure.to_bits())
            | (relief_conductance.to_bits() ^ other.relief_conductance.to_bits())
            | (linear_slip_limit.to_bits() ^ other.linear_slip_limit.to_bits())
            | u64::from((integrator ^ other.integrator).unsigned_abs())
            | (rel_tol.to_bits() ^ other.rel_tol.to_bits())
            | (abs_tol.to_bits() ^ other.abs_tol.to_bits())
            | (min_step.to_bits() ^ other.min_step.to_bits())
            | (max_step.to_bits() ^ other.max_step.to_bits());
        diff == 0
    }
}

/// A parameter value the model refuses, with the parameter's name and the reason.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamError {
    /// Name of the offending parameter, as in the interface.
    pub name: &'static str,
    /// The value that was refused.
    pub value: f64,
    /// What the value must be.
    pub requirement: &'static str,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "parameter {} = {} is invalid: it must be {}",
            self.name, self.value, self.requirement
        )
    }
}

impl std::error::Error for ParamError {}

/// Standard gravity (m/s²).
pub const GRAVITY: f64 = 9.80665;

/// Degrees to radians, exact to the f64 rounding of π/180.
const DEG: f64 = std::f64::consts::PI / 180.0;

impl Params {
    /// The defaults of docs/model.md §9 (paper Table 1 plus the documented choices).
    pub const DEFAULT: Params = Params {
        mass: 17690.0,
        izz: 189740.0,
        l_nw: 3.81,
        l_mw: 0.58,
        cs_nw: 33015.0,
        cs_mw: 48287.0,
        bulk_modulus: 8e8,
        actuator_volume: 0.0014,
        piston_area: 0.0053,
        pinion_radius: 0.1,
        damping: 10.0,
        load_stiffness: 1e5,
        inertia: 1.0,
        caster_length: 0.1,
        sas_nw: 38000.0,
        nose_wheels: 2,
        system_pressure: 21e6,
        handwheel_limit: 70.0 * DEG,
        pedal_limit: 6.0 * DEG,
        vx_min: 0.1,
        max_steer_rate: 20.0 * DEG,
        cmd_bandwidth: 20.0,
        kp: 1e6,
        ki: 2e7,
        kd: 1.5e3,
        castor_damping: 600.0,
        limit_torque: false,
        max_internal_step: 1e-4,
        tyre_model: 0,
        mu: 0.8,
        mf_shape: 1.3,
        mf_curvature: 0.0,
        scrub_model: 0,
        wheel_spacing: 0.35,
        contact_patch_radius: 0.08,
        twist_relaxation_length: 0.4,
        supply_flow_limit: 0.0,
        hydraulic_model: 0,
        on_invalid: 0,
        return_pressure: 5e5,
        valve_rated_flow: 5e-4,
        valve_rated_pressure_drop: 7e6,
        pressure_gain: 1e-6,
        leakage_coefficient: 1e-13,
        relief_pressure: 2.4e7,
        relief_conductance: 1e-10,
        linear_slip_limit: 5.0 * DEG,
        integrator: 1,
        rel_tol: 1e-10,
        abs_tol: 1e-10,
        min_step: 1e-12,
        max_step: 1e-2,
    };

    /// Wheelbase `L = l_nw + l_mw` (m).
    pub fn wheelbase(&self) -> f64 {
        self.l_nw + self.l_mw
    }

    /// Torque limit `system_pressure * piston_area * pinion_radius` (N·m).
    pub fn torque_limit(&self) -> f64 {
        self.system_pressure * self.piston_area * self.pinion_radius
    }

    /// Understeer gradient `K = mass/L * (b/cs_nw - a/cs_mw)` (rad/(m/s²)).
    pub fn understeer_gradient(&self) -> f64 {
        self.mass / self.wheelbase() * (self.l_mw / self.cs_nw - self.l_nw / self.cs_mw)
    }

    /// Critical speed of the linear bicycle model (m/s); 0 when it has none (`K >= 0`).
    pub fn critical_speed(&self) -> f64 {
        let l = self.wheelbase();
        let den = self.mass * (self.l_nw * self.cs_nw - self.l_mw * self.cs_mw);
        if den > 0.0 {
            (self.cs_nw * self.cs_mw * l * l / den).sqrt()
        } else {
            0.0
        }
    }

    /// Steady yaw rate for a held steer angle `delta` (rad) at speed `vx` (m/s) (rad/s).
    pub fn steady_yaw_rate(&self, vx: f64, delta: f64) -> f64 {
        vx * delta / (self.wheelbase() + self.understeer_gradient() * vx * vx)
    }

    /// Torsional stiffness of the tyre resistive torque, `nose_wheels*(sas_nw + caster_length*cs_nw)` (N·m/rad).
    pub fn resistive_stiffness(&self) -> f64 {
        f64::from(self.nose_wheels) * (self.sas_nw + self.caster_length * self.cs_nw)
    }

    /// Static vertical loads on the nose and main gear from the moment balance about the CG,
    /// `(mass*g*l_mw/L, mass*g*l_nw/L)` (N).
    pub fn static_loads(&self) -> (f64, f64) {
        let w = self.mass * GRAVITY / self.wheelbase();
        (w * self.l_mw, w * self.l_nw)
    }

    /// Breakaway scrub torque of the twin-tyre contact patch at standstill,
    /// `mu*Fz_nose*(wheel_spacing/2 + 2/3*contact_patch_radius)` (N·m).
    pub fn breakaway_scrub_torque(&self) -> f64 {
        let (fz_nose, _) = self.static_loads();
        self.mu * fz_nose * (0.5 * self.wheel_spacing + 2.0 / 3.0 * self.contact_patch_radius)
    }

    /// Steer rate the supply flow limit allows on a steady ramp (rad/s); infinite when unlimited.
    pub fn flow_limited_steer_rate(&self) -> f64 {
        crate::hydraulics::flow_limited_rate(self)
    }

    /// The range of the parameter `name` (from [`RANGES`]), at compile time: the FMU's variable
    /// table takes its bounds from here.
    pub const fn range(name: &str) -> Range {
        param_range::find(RANGES, name)
    }

    /// Checks every parameter against its range in [`RANGES`], then the conditions between
    /// parameters; the first refused value is returned with its name.
    pub fn validate(&self) -> Result<(), ParamError> {
        param_range::check(RANGES, self).map_err(|e| ParamError {
            name: e.name,
            value: e.value,
            requirement: e.requirement,
        })?;
        if self.return_pressure >= self.system_pressure {
            return Err(ParamError {
                name: "return_pressure",
                value: self.return_pressure,
                requirement: "below system_pressure, so that the valve has a pressure drop to \
                              work with",
            });
        }
        if self.relief_pressure < self.system_pressure {
            return Err(ParamError {
                name: "relief_pressure",
                value: self.relief_pressure,
                requirement: "at least system_pressure, so that the relief valves stay shut \
                              while the supply drives the actuator",
            });
        }
        if self.hydraulic_model == 1 && self.castor_damping <= 0.0 {
            return Err(ParamError {
                name: "castor_damping",
                value: self.castor_damping,
                requirement: "> 0 with hydraulic_model = 1: the castor bypass's conductance is \
                              (piston_area pinion_radius)² / castor_damping",
            });
        }
        if self.min_step > self.max_step {
            return Err(ParamError {
                name: "min_step",
                value: self.min_step,
                requirement: "at most max_step, so that the error-controlled integrator has a \
                              step size to choose from",
            });
        }
        if self.scrub_model == 1 && self.breakaway_scrub_torque() <= 0.0 {
            return Err(ParamError {
                name: "contact_patch_radius",
                value: self.contact_patch_radius,
                requirement: "> 0 (or wheel_spacing > 0) with scrub_model = 1, so that the \
                              breakaway scrub torque is positive",
            });
        }
        Ok(())
    }
}

/// The range of every Real and Integer parameter: the one place they are written. Validation
/// checks them ([`Params::validate`]) and the FMU's variable table takes its `min`/`max` from
/// them ([`Params::range`]). Conditions between parameters are checked in [`Params::validate`].
#[rustfmt::skip]
pub const RANGES: &[param_range::Entry<Params>] = param_range::ranges![Params;
    mass: Range::positive(),
    izz: Range::positive(),
    l_nw: Range::positive(),
    l_mw: Range::positive(),
    cs_nw: Range::positive(),
    cs_mw: Range::positive(),
    bulk_modulus: Range::positive(),
    actuator_volume: Range::positive(),
    piston_area: Range::positive(),
    pinion_radius: Range::positive(),
    damping: Range::non_negative(),
    load_stiffness: Range::non_negative(),
    inertia: Range::positive(),
    caster_length: Range::non_negative(),
    sas_nw: Range::non_negative(),
    nose_wheels: Range::non_negative(),
    system_pressure: Range::positive(),
    handwheel_limit: Range::non_negative(),
    pedal_limit: Range::non_negative(),
    vx_min: Range::positive(),
    max_steer_rate: Range::positive(),
    cmd_bandwidth: Range::positive(),
    kp: Range::non_negative(),
    ki: Range::non_negative(),
    kd: Range::non_negative(),
    castor_damping: Range::non_negative(),
    max_internal_step: Range::positive(),
    tyre_model: Range::closed(0.0, 1.0, "0 (the paper's model) or 1"),
    mu: Range::positive(),
    mf_shape: Range::open(0.0, 2.0, "in (0, 2)"),
    mf_curvature: Range::at_most(1.0, "<= 1"),
    scrub_model: Range::closed(0.0, 1.0, "0 (the paper's model) or 1"),
    wheel_spacing: Range::non_negative(),
    contact_patch_radius: Range::non_negative(),
    twist_relaxation_length: Range::positive(),
    supply_flow_limit: Range::non_negative(),
    hydraulic_model: Range::closed(0.0, 1.0, "0 (the paper's ideal torque source) or 1 (the valve-controlled actuator)"),
    on_invalid: Range::closed(0.0, 2.0, "0 (flag and warn), 1 (discard the step) or 2 (error)"),
    return_pressure: Range::non_negative(),
    valve_rated_flow: Range::positive(),
    valve_rated_pressure_drop: Range::positive(),
    pressure_gain: Range::positive(),
    leakage_coefficient: Range::non_negative(),
    relief_pressure: Range::positive(),
    relief_conductance: Range::positive(),
    linear_slip_limit: Range::positive(),
    integrator: Range::closed(0.0, 1.0, "0 (fixed-substep RK4) or 1 (error-controlled Dormand-Prince 5(4))"),
    rel_tol: Range::positive(),
    abs_tol: Range::positive(),
    min_step: Range::positive(),
    max_step: Range::positive(),
];

impl Default for Params {
    fn default() -> Self {
        Self::DEFAULT
    }
}
