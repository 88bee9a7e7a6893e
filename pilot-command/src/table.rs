//! The one variable table of PilotCommand and its interface: units, capability flags, log
//! categories, default experiment — from which `modelDescription.xml` and the GUID are made.

use fmi_interface::units::{self, Unit};
use fmi_interface::{output, param, Capabilities, Interface, Variable};

use crate::profile::{Outputs, Params};

/// modelName and modelIdentifier of the FMU (also the binary's file name).
pub const MODEL_NAME: &str = "PilotCommand";

/// The `description` attribute of `<fmiModelDescription>`.
pub const DESCRIPTION: &str = "Scripted pilot steer demand for nose-wheel steering system \
    tests: step, ramp-hold, sine sweep or S-turn on the hand wheel or the rudder pedals";

/// What the getters and setters of the table read and write: the parameters.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PilotState {
    /// The parameters.
    pub params: Params,
}

impl fmi_interface::TableModel for PilotState {
    type Outputs = Outputs;
    type Peaks = ();
    type RealInput = ();
}

/// Every variable of the FMU, in the order of `<ModelVariables>` (index = position + 1) and of
/// increasing value reference.
#[rustfmt::skip]
pub static VARIABLES: &[Variable<PilotState>] = &[
    param!(1, profile, Integer, _, Fixed, "demand profile: 0 step, 1 ramp-hold, 2 sine sweep, 3 S-turn"),
    param!(2, amplitude, Real, "rad", Fixed, "demand amplitude (signed)"),
    param!(3, t_start, Real, "s", Fixed, "time the profile starts; 0 before"),
    param!(4, ramp_rate, Real, "rad/s", Fixed, "ramp rate of the ramp-hold profile"),
    param!(5, sweep_f0, Real, "Hz", Fixed, "sine sweep start frequency"),
    param!(6, sweep_f1, Real, "Hz", Fixed, "sine sweep end frequency"),
    param!(7, sweep_duration, Real, "s", Fixed, "sine sweep duration; 0 after the sweep"),
    param!(8, s_turn_period, Real, "s", Fixed, "S-turn period (one full sine); 0 after it"),
    param!(9, mode, Integer, _, Fixed, "steering mode commanded: 1 hand wheel, 2 rudder pedals"),
    output!(100, handwheel_cmd, Real, "rad", &[], "hand-wheel steer command: the demand when mode = 1, else 0"),
    output!(101, pedal_cmd, Real, "rad", &[], "rudder-pedal steer command: the demand when mode = 2, else 0"),
    output!(102, steering_mode, Integer, _, &[], "steering mode to select (= mode)"),
];

/// Every unit used by a variable of the FMU.
pub static UNITS: &[Unit] = &[units::RAD, units::RAD_PER_S, units::SECOND, units::HERTZ];

/// What the binary implements. No inputs, so nothing to interpolate and no directional
/// derivatives; no FMU state and no output derivatives (the runtime refuses those calls).
pub static CAPABILITIES: Capabilities = Capabilities {
    needs_execution_tool: false,
    can_handle_variable_communication_step_size: true,
    can_interpolate_inputs: false,
    max_output_derivative_order: 0,
    can_run_asynchronuously: false,
    can_be_instantiated_only_once_per_process: false,
    can_not_use_memory_management_functions: true,
    can_get_and_set_fmu_state: false,
    can_serialize_fmu_state: false,
    provides_directional_derivative: false,
};

/// The log categories: the runtime's names, with this FMU's descriptions.
pub static LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logEvents", "none are logged by this FMU"),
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
pub static INTERFACE: Interface<'static, PilotState> = Interface {
    model_name: MODEL_NAME,
    description: DESCRIPTION,
    version: fmi_interface::VERSION,
    variables: VARIABLES,
    vr_index: &VR_INDEX,
    units: UNITS,
    capabilities: &CAPABILITIES,
    model_exchange: None,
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_categories_match_the_runtime() {
        let names: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
        assert_eq!(names, fmu_runtime::logging::CATEGORY_NAMES);
    }

    #[test]
    fn xml_carries_the_guid_and_the_flags() {
        let xml = model_description_xml("2024-01-01T00:00:00Z");
        assert!(xml.contains(&format!("guid=\"{}\"", guid())));
        assert!(xml.contains("modelIdentifier=\"PilotCommand\""));
        assert!(xml.contains("canGetAndSetFMUstate=\"false\""));
    }

    #[test]
    fn start_values_are_within_min_max() {
        for v in VARIABLES {
            if let Some(start) = v.start {
                assert_eq!(v.refuses(start.as_f64()), None, "{}", v.name);
            }
        }
    }

    #[test]
    fn value_references_increase_so_the_runtime_can_binary_search() {
        assert!(VARIABLES.windows(2).all(|w| w[0].vr < w[1].vr));
    }
}
