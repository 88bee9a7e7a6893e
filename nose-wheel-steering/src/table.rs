//! The one variable table of NoseWheelSteering and the rest of its interface: units,
//! capability flags, log categories and default experiment. `modelDescription.xml`, the GUID,
//! the value-reference dispatch, `docs/variables.md` and the HTML documentation are made from
//! [`INTERFACE`].

use std::ops::{Deref, DerefMut};

use fmi_interface::units::{self, Unit};
use fmi_interface::{calculated, derivative, event_indicator, input, output, param, state};
use fmi_interface::{Capabilities, Interface, ModelExchange, Variable};
use fmu_core::events::{EVENT_INDICATORS, N_EVENT_INDICATORS};
use fmu_core::sensitivity::RealInput;
use fmu_core::{Inputs, Model, Outputs, Params, Peaks, SteeringMode};

/// modelName and modelIdentifier of the FMU (also the binary's file name).
pub const MODEL_NAME: &str = "NoseWheelSteering";

/// The `description` attribute of `<fmiModelDescription>`.
pub const DESCRIPTION: &str = "Aircraft nose-wheel steering: steering control unit, \
    hydraulic rack-and-pinion actuator, nose landing gear and a linear 2-DOF bicycle model of \
    the aircraft";

/// What the table's getters and setters read and write: the `fmu-core` model (parameters,
/// inputs, state). A newtype, so that the interface layer's trait can be implemented here.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Steering(pub Model);

impl Deref for Steering {
    type Target = Model;
    fn deref(&self) -> &Model {
        &self.0
    }
}

impl DerefMut for Steering {
    fn deref_mut(&mut self) -> &mut Model {
        &mut self.0
    }
}

impl fmi_interface::TableModel for Steering {
    type Outputs = Outputs;
    type Peaks = Peaks;
    type RealInput = RealInput;
}

/// Inputs that select the mode and so switch the controller's torque on and off.
const MODE: &[&str] = &["steering_mode", "fault"];
/// The speed, which enters the slip angles.
const SPEED: &[&str] = &["vx"];
/// While the supply flow limits the motion, the actuator torque follows the tyre torque.
const FLOW: &[&str] = &["steering_mode", "fault", "vx"];
/// Every input: the flow rate depends on the command rate and the steer acceleration.
const ALL_INPUTS: &[&str] = &["handwheel_cmd", "pedal_cmd", "steering_mode", "fault", "vx"];

/// A continuous Real input: a value set without a derivative is held, so it ends any ramp
/// set before.
macro_rules! real_input {
    ($vr:expr, $name:ident, $min:tt, $input:ident, $desc:expr) => {
        input!(
            $vr,
            $name,
            Real,
            "rad",
            Continuous,
            $min,
            _,
            $input,
            $desc,
            set = |m: &mut Steering, v| {
                m.inputs.$name = v;
                m.input_rates.$name = 0.0;
                Ok(())
            }
        )
    };
}

/// Every variable of the FMU, in the order of `<ModelVariables>` (index = position + 1) and
/// of increasing value reference.
#[rustfmt::skip]
pub static VARIABLES: &[Variable<Steering>] = &[
    // Parameters: paper Table 1 and the documented choices (docs/model.md).
    param!(1, mass, Real, "kg", Fixed, "aircraft mass"),
    param!(2, izz, Real, "kg.m2", Fixed, "aircraft yaw moment of inertia"),
    param!(3, l_nw, Real, "m", Fixed, "CG to nose-gear axle distance a"),
    param!(4, l_mw, Real, "m", Fixed, "CG to main-gear axle distance b"),
    param!(5, cs_nw, Real, "N/rad", Fixed, "nose-gear cornering stiffness"),
    param!(6, cs_mw, Real, "N/rad", Fixed, "main-gear cornering stiffness"),
    param!(7, bulk_modulus, Real, "Pa", Fixed, "hydraulic fluid bulk modulus"),
    param!(8, actuator_volume, Real, "m3", Fixed, "actuator fluid volume"),
    param!(9, piston_area, Real, "m2", Fixed, "actuator piston area"),
    param!(10, pinion_radius, Real, "m", Fixed, "rack-and-pinion pinion radius"),
    param!(11, damping, Real, "N.m.s/rad", Fixed, "steering gear viscous damping"),
    param!(12, load_stiffness, Real, "N.m/rad", Fixed, "gear torsional load stiffness"),
    param!(13, inertia, Real, "kg.m2", Fixed, "steerable gear moment of inertia"),
    param!(14, caster_length, Real, "m", Fixed, "caster length (mechanical trail)"),
    param!(15, sas_nw, Real, "N.m/rad", Fixed, "self-aligning stiffness of one nose tyre"),
    param!(16, nose_wheels, Integer, _, Fixed, "number of nose wheels"),
    param!(17, system_pressure, Real, "Pa", Fixed, "hydraulic system pressure"),
    param!(18, handwheel_limit, Real, "rad", Fixed, "hand-wheel steering authority"),
    param!(19, pedal_limit, Real, "rad", Fixed, "rudder-pedal steering authority"),
    param!(20, vx_min, Real, "m/s", Fixed, "lowest speed used in the slip angles"),
    param!(21, max_steer_rate, Real, "rad/s", Tunable, "rate limit of the steer command"),
    param!(22, cmd_bandwidth, Real, "1/s", Fixed, "bandwidth of the command filter"),
    param!(23, kp, Real, "N.m/rad", Tunable, "PID proportional gain"),
    param!(24, ki, Real, "N.m/(rad.s)", Tunable, "PID integral gain"),
    param!(25, kd, Real, "N.m.s/rad", Tunable, "PID derivative gain on the steer rate"),
    param!(26, castor_damping, Real, "N.m.s/rad", Fixed, "shimmy damper damping in free castor"),
    param!(27, limit_torque, Boolean, _, Fixed, _, _, "clamp the applied torque at torque_limit, with anti-windup"),
    param!(28, max_internal_step, Real, "s", Fixed, "largest internal RK4 substep (integrator 0, and integrator 1's fallback)"),
    // Options beyond the paper's linear range (docs/model.md).
    param!(29, tyre_model, Integer, _, Fixed, "0 linear tyre (paper), 1 saturating Magic-Formula tyre"),
    param!(30, mu, Real, _, Fixed, "tyre-ground friction coefficient"),
    param!(31, mf_shape, Real, _, Fixed, "Magic Formula shape factor C, in (0, 2)"),
    param!(32, mf_curvature, Real, _, Fixed, "Magic Formula curvature factor E, at most 1"),
    param!(33, scrub_model, Integer, _, Fixed, "0 load stiffness on the steer angle (paper), 1 tyre twist that scrubs"),
    param!(34, wheel_spacing, Real, "m", Fixed, "distance between the two nose-wheel centres"),
    param!(35, contact_patch_radius, Real, "m", Fixed, "radius of one tyre's contact patch"),
    param!(36, twist_relaxation_length, Real, "m", Fixed, "rolling distance over which the tyre twist relaxes"),
    param!(37, supply_flow_limit, Real, "m3/s", Fixed, "largest supply flow to the actuator; 0 = unlimited"),
    // The valve-controlled actuator and the validity checks (docs/model.md §6, §7).
    param!(38, hydraulic_model, Integer, _, Fixed, "0 ideal torque source (paper), 1 valve-controlled actuator"),
    param!(39, on_invalid, Integer, _, Fixed, "when a validity flag turns on: 0 warn, 1 discard the step, 2 error"),
    param!(40, return_pressure, Real, "Pa", Fixed, "hydraulic return pressure"),
    param!(41, valve_rated_flow, Real, "m3/s", Fixed, "servo-valve flow at full opening and the rated pressure drop"),
    param!(42, valve_rated_pressure_drop, Real, "Pa", Fixed, "servo-valve rated pressure drop (both lands)"),
    param!(43, pressure_gain, Real, "1/Pa", Fixed, "valve opening per pressure error"),
    param!(44, leakage_coefficient, Real, "m3/(s.Pa)", Fixed, "cross-port leakage per load pressure"),
    param!(45, relief_pressure, Real, "Pa", Fixed, "cross-port relief valve cracking pressure"),
    param!(46, relief_conductance, Real, "m3/(s.Pa)", Fixed, "relief valve flow per pressure above cracking"),
    param!(47, linear_slip_limit, Real, "rad", Fixed, "largest slip angle for which the linear tyre is valid"),
    // Calculated parameters.
    calculated!(50, torque_limit, "N.m", "system_pressure * piston_area * pinion_radius"),
    calculated!(51, understeer_gradient, "rad.s2/m", "understeer gradient K of the bicycle model"),
    calculated!(52, critical_speed, "m/s", "critical speed of the linear model; 0 if none"),
    calculated!(53, breakaway_scrub_torque, "N.m", "mu*Fz_nose*(wheel_spacing/2 + 2/3*contact_patch_radius)"),
    calculated!(54, flow_limited_steer_rate, "rad/s", "steer rate the supply flow limit sustains on a steady ramp; 0 = unlimited",
        |v| Some(v.model.params.flow_limited_steer_rate()).filter(|w| w.is_finite()).unwrap_or(0.0)),
    // The integrator (docs/model.md §8).
    param!(55, integrator, Integer, _, Fixed, "0 fixed-substep RK4 in substeps of max_internal_step, 1 error-controlled Dormand-Prince 5(4)"),
    param!(56, rel_tol, Real, _, Fixed, "relative tolerance of integrator 1"),
    param!(57, abs_tol, Real, _, Fixed, "absolute tolerance of integrator 1, in units of each state's nominal value"),
    param!(58, min_step, Real, "s", Fixed, "smallest step of integrator 1: a step that cannot meet the tolerances above it is discarded"),
    param!(59, max_step, Real, "s", Fixed, "largest step of integrator 1"),
    // Inputs.
    real_input!(100, handwheel_cmd, _, HandwheelCmd, "hand-wheel (tiller) steer demand"),
    real_input!(101, pedal_cmd, _, PedalCmd, "rudder-pedal steer demand"),
    input!(102, steering_mode, Integer, _, Discrete, (>= 0.0), (<= 2.0), _, "0 off (free castor), 1 hand wheel, 2 rudder pedal",
        start = Inputs::DEFAULT.steering_mode.code(),
        get = |v| v.model.inputs.steering_mode.code(),
        set = |m: &mut Steering, v| match SteeringMode::from_code(v) {
            Some(mode) => {
                m.inputs.steering_mode = mode;
                Ok(())
            }
            None => Err("steering_mode must be 0 (off), 1 (hand wheel) or 2 (rudder pedal)"),
        }),
    input!(103, fault, Boolean, _, Discrete, _, _, _, "steering fault detected: free castor"),
    input!(104, vx, Real, "m/s", Continuous, (>= 0.0), _, Vx, "aircraft longitudinal speed",
        set = |m: &mut Steering, v| {
            m.inputs.vx = v;
            m.input_rates.vx = 0.0;
            Ok(())
        }),
    // Outputs.
    output!(200, steer_angle_ref, Real, "rad", MODE, "shaped steer command (after authority and rate limit)"),
    output!(201, steer_angle, Real, "rad", &[], "nose-wheel steer angle"),
    output!(202, steer_rate, Real, "rad/s", &[], "nose-wheel steer rate"),
    output!(203, applied_torque, Real, "N.m", MODE, "Ta, torque applied by the actuator"),
    output!(204, resistive_torque, Real, "N.m", SPEED, "Tr, tyre resistive torque"),
    output!(205, load_pressure, Real, "Pa", MODE, "Pl, load pressure difference across the actuator"),
    output!(206, flow_rate, Real, "m3/s", ALL_INPUTS, "Q, actuator flow rate"),
    output!(207, lateral_velocity, Real, "m/s", &[], "vy, lateral velocity of the CG"),
    output!(208, yaw_rate, Real, "rad/s", &[], "r, yaw rate"),
    output!(209, heading, Real, "rad", &[], "psi, heading"),
    output!(210, position_x, Real, "m", &[], "ground-fixed x of the CG"),
    output!(211, position_y, Real, "m", &[], "ground-fixed y of the CG"),
    output!(212, slip_angle_nose, Real, "rad", SPEED, "alpha_nw, nose tyre slip angle"),
    output!(213, slip_angle_main, Real, "rad", SPEED, "alpha_mw, main tyre slip angle"),
    output!(214, lateral_force_nose, Real, "N", SPEED, "fy_nw, nose-gear lateral force"),
    output!(215, lateral_force_main, Real, "N", SPEED, "fy_mw, main-gear lateral force"),
    output!(216, castor_active, Boolean, _, MODE, "free castor mode is active (annunciation)"),
    output!(217, peak_applied_torque, Real, "N.m", &[], "max |Ta| since initialization", |v| v.peaks.applied_torque),
    output!(218, peak_load_pressure, Real, "Pa", &[], "max |Pl| since initialization", |v| v.peaks.load_pressure),
    output!(219, peak_flow_rate, Real, "m3/s", &[], "max |Q| since initialization, free castor included", |v| v.peaks.flow_rate),
    output!(220, required_piston_area, Real, "m2", &[], "piston area that keeps the peak torque within system_pressure",
        |v| fmu_core::sizing::required_piston_area(&v.model.params, v.peaks.applied_torque)),
    output!(221, flow_limited, Boolean, _, FLOW, "the supply flow limits the steer rate"),
    output!(222, pressure_limited, Boolean, _, MODE, "limit_torque holds the load pressure at system_pressure (model 0 only)"),
    output!(223, torque_demand, Real, "N.m", MODE, "T_dem, the PID's torque demand before the hydraulics"),
    output!(224, valve_opening, Real, _, MODE, "servo-valve opening u in [-1, 1] (0 in model 0)"),
    output!(225, supply_flow, Real, "m3/s", ALL_INPUTS, "flow drawn from the hydraulic supply (0 in free castor)"),
    output!(226, peak_supply_flow, Real, "m3/s", &[], "max supply_flow since initialization", |v| v.peaks.supply_flow),
    output!(227, above_critical_speed, Boolean, _, SPEED, "vx above critical_speed, now or during the last step",
        |v| v.model.shown_validity(v.out).above_critical_speed()),
    output!(228, pressure_above_supply, Boolean, _, FLOW, "|load_pressure| above system_pressure, now or during the last step",
        |v| v.model.shown_validity(v.out).pressure_above_supply()),
    output!(229, slip_beyond_linear, Boolean, _, SPEED, "linear tyre beyond linear_slip_limit, now or during the last step",
        |v| v.model.shown_validity(v.out).slip_beyond_linear()),
    output!(230, model_valid, Boolean, _, FLOW, "none of the three validity flags is on",
        |v| v.model.shown_validity(v.out).model_valid()),
    // Model Exchange: the continuous states, in fmu_core::state order, and their derivatives
    // (docs/model.md §1, §8.4).
    state!(300, "x_vy", "m/s", 1.0, "state: lateral velocity vy", |v| v.model.state()[0]),
    state!(301, "x_r", "rad/s", 0.1, "state: yaw rate r", |v| v.model.state()[1]),
    state!(302, "x_psi", "rad", 1.0, "state: heading psi", |v| v.model.state()[2]),
    state!(303, "x_x", "m", 100.0, "state: ground-fixed x of the CG", |v| v.model.state()[3]),
    state!(304, "x_y", "m", 100.0, "state: ground-fixed y of the CG", |v| v.model.state()[4]),
    state!(305, "x_delta", "rad", 0.1, "state: steer angle delta", |v| v.model.state()[5]),
    state!(306, "x_delta_dot", "rad/s", 0.3, "state: steer rate delta'", |v| v.model.state()[6]),
    state!(307, "x_delta_ref", "rad", 0.1, "state: shaped steer command delta_ref", |v| v.model.state()[7]),
    state!(308, "x_integ", "rad.s", 0.01, "state: PID integral of the tracking error", |v| v.model.state()[8]),
    state!(309, "x_twist_torque", "N.m", 1000.0, "state: tyre twist torque of the scrub model", |v| v.model.state()[9]),
    state!(310, "x_load_pressure", "Pa", 1e7, "state: load pressure of the valve model and the supply-limited actuator", |v| v.model.state()[10]),
    derivative!(320, "x_vy", 300, "m/s2", |v| v.model.derivatives()[0]),
    derivative!(321, "x_r", 301, "rad/s2", |v| v.model.derivatives()[1]),
    derivative!(322, "x_psi", 302, "rad/s", |v| v.model.derivatives()[2]),
    derivative!(323, "x_x", 303, "m/s", |v| v.model.derivatives()[3]),
    derivative!(324, "x_y", 304, "m/s", |v| v.model.derivatives()[4]),
    derivative!(325, "x_delta", 305, "rad/s", |v| v.model.derivatives()[5]),
    derivative!(326, "x_delta_dot", 306, "rad/s2", |v| v.model.derivatives()[6]),
    derivative!(327, "x_delta_ref", 307, "rad/s", |v| v.model.derivatives()[7]),
    derivative!(328, "x_integ", 308, "rad", |v| v.model.derivatives()[8]),
    derivative!(329, "x_twist_torque", 309, "N.m/s", |v| v.model.derivatives()[9]),
    derivative!(330, "x_load_pressure", 310, "Pa/s", |v| v.model.derivatives()[10]),
    // The event indicators of Model Exchange, in fmu_core::events order (docs/model.md §8.4).
    event_indicator!(340, "z_command_limit", EVENT_INDICATORS[0], |v| indicator(v.model, 0)),
    event_indicator!(341, "z_rate_limiter", EVENT_INDICATORS[1], |v| indicator(v.model, 1)),
    event_indicator!(342, "z_torque_clamp", EVENT_INDICATORS[2], |v| indicator(v.model, 2)),
    event_indicator!(343, "z_valve_open", EVENT_INDICATORS[3], |v| indicator(v.model, 3)),
    event_indicator!(344, "z_valve_direction", EVENT_INDICATORS[4], |v| indicator(v.model, 4)),
    event_indicator!(345, "z_valve_lands", EVENT_INDICATORS[5], |v| indicator(v.model, 5)),
    event_indicator!(346, "z_relief", EVENT_INDICATORS[6], |v| indicator(v.model, 6)),
    event_indicator!(347, "z_supply_opening", EVENT_INDICATORS[7], |v| indicator(v.model, 7)),
    event_indicator!(348, "z_supply_closing", EVENT_INDICATORS[8], |v| indicator(v.model, 8)),
    event_indicator!(349, "z_integral_hold", EVENT_INDICATORS[9], |v| indicator(v.model, 9)),
    event_indicator!(350, "z_speed_floor", EVENT_INDICATORS[10], |v| indicator(v.model, 10)),
    event_indicator!(351, "z_tyre_sliding", EVENT_INDICATORS[11], |v| indicator(v.model, 11)),
];

/// Event indicator `i` of the model at its current state and inputs.
fn indicator(m: &Model, i: usize) -> f64 {
    fmu_core::events::event_indicators(&m.params, &m.inputs, m.state())[i]
}

/// The event-indicator variables, in the order of the indicator vector.
static EVENT_INDICATOR_VRS: [u32; N_EVENT_INDICATORS] = {
    let mut vrs = [0; N_EVENT_INDICATORS];
    let mut i = 0;
    while i < N_EVENT_INDICATORS {
        vrs[i] = 340 + i as u32;
        i += 1;
    }
    vrs
};

/// The continuous states of Model Exchange: (state, derivative) value references, in the
/// order of fmu_core::state.
static STATES: &[(u32, u32)] = &[
    (300, 320),
    (301, 321),
    (302, 322),
    (303, 323),
    (304, 324),
    (305, 325),
    (306, 326),
    (307, 327),
    (308, 328),
    (309, 329),
    (310, 330),
];

/// What the binary implements of Model Exchange.
pub static MODEL_EXCHANGE: ModelExchange = ModelExchange {
    states: STATES,
    event_indicators: &EVENT_INDICATOR_VRS,
    completed_integrator_step_not_needed: false,
    can_get_and_set_fmu_state: true,
    can_serialize_fmu_state: true,
    // The sensitivities are with respect to the inputs, the states held: Model Exchange's
    // Jacobians need the states as knowns too, which the FMU does not provide.
    provides_directional_derivative: false,
};

/// Every unit a variable of the FMU uses.
pub static UNITS: &[Unit] = &[
    units::RAD,
    units::RAD_PER_S,
    units::PASCAL,
    units::M3_PER_S,
    units::METRE,
    units::M_PER_S,
    units::SECOND,
    units::PER_SECOND,
    units::KILOGRAM,
    units::KG_M2,
    units::M2,
    units::M3,
    units::NEWTON,
    units::NEWTON_METRE,
    units::N_PER_RAD,
    units::NM_PER_RAD,
    units::NMS_PER_RAD,
    units::NM_PER_RAD_S,
    units::RAD_S2_PER_M,
    units::PER_PASCAL,
    units::M3_PER_S_PA,
    units::M_PER_S2,
    units::RAD_PER_S2,
    units::RAD_S,
    units::NM_PER_S,
    units::PA_PER_S,
];

/// What the binary implements; the runtime consults these flags before every optional call.
pub static CAPABILITIES: Capabilities = Capabilities {
    needs_execution_tool: false,
    can_handle_variable_communication_step_size: true,
    can_interpolate_inputs: true,
    max_output_derivative_order: 1,
    can_run_asynchronuously: false,
    can_be_instantiated_only_once_per_process: false,
    can_not_use_memory_management_functions: true,
    can_get_and_set_fmu_state: true,
    can_serialize_fmu_state: true,
    provides_directional_derivative: true,
};

/// The log categories: the runtime's names, with this FMU's descriptions.
pub static LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logEvents",
        "mode changes, castor engagement, critical-speed crossings",
    ),
    ("logStatusWarning", "calls that return fmi2Warning"),
    ("logStatusDiscard", "calls that return fmi2Discard"),
    ("logStatusError", "calls that return fmi2Error"),
    ("logStatusFatal", "calls that return fmi2Fatal"),
    ("logCalls", "every FMI function call on the instance"),
    ("logAll", "all of the above"),
];

/// The default experiment: start time, stop time and communication step size (s).
pub const DEFAULT_EXPERIMENT: (f64, f64, f64) = (0.0, 20.0, 1e-3);

/// Where each value reference is among [`VARIABLES`], for the FMI getters and setters.
static VR_INDEX: [u16; fmi_interface::vr_index_len(VARIABLES)] = fmi_interface::vr_index(VARIABLES);

/// The interface of this build.
pub static INTERFACE: Interface<'static, Steering> = Interface {
    model_name: MODEL_NAME,
    description: DESCRIPTION,
    version: fmi_interface::VERSION,
    variables: VARIABLES,
    vr_index: &VR_INDEX,
    units: UNITS,
    capabilities: &CAPABILITIES,
    model_exchange: Some(&MODEL_EXCHANGE),
    log_categories: LOG_CATEGORIES,
    default_experiment: DEFAULT_EXPERIMENT,
};

/// The GUID of this build.
pub fn guid() -> String {
    INTERFACE.guid()
}

/// The `modelDescription.xml` of this build with the given `generationDateAndTime`.
pub fn model_description_xml(generation_date_and_time: &str) -> String {
    fmi_interface::fmi2_xml(&INTERFACE, generation_date_and_time)
}

/// The text of `docs/variables.md`: a heading, how it is made, and the variable table.
pub fn variables_doc() -> String {
    format!(
        "# NoseWheelSteering variables\n\n\
         Generated from the variable table (`nose-wheel-steering/src/table.rs`) by\n\
         `cargo run -p nose-wheel-steering --bin write-variables-doc`; a test checks that this\n\
         file is up to date. Units are SI; display units are defined in `modelDescription.xml`.\n\n\
         The FMI 2.0 archive (`build/NoseWheelSteering.fmu`) and the FMI 3.0 one\n\
         (`build/fmi3/NoseWheelSteering.fmu`) declare the same variables with the same names, value\n\
         references, units, start values and bounds; FMI 3.0 adds its independent variable `time`\n\
         (value reference 0, s). The local variables are Model Exchange's: the continuous states\n\
         `x_*`, their derivatives `der(x_*)` and the event indicators `z_*` (docs/model.md §8.4).\n\n\
         {}",
        fmi_interface::doc::variables_markdown(VARIABLES, UNITS)
    )
}
