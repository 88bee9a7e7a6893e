//! A third FMU takes one table, one adapter and one macro call (docs/architecture.md): a
//! first-order lag `x' = (u - x) / tau`, exported in-process with `export_fmi2!` and driven
//! through the functions that macro emits, as an importer would through the binary's symbols.

use std::ffi::CString;
use std::ptr::null_mut;

use fmi_interface::{input, output, param, Capabilities, Interface, Variable, View};
use fmi_sys::*;
use fmu_runtime::{FmuModel, Log, Outcome};
use fmu_tests::{c_logger, LogSink};

// --- 1. The table ----------------------------------------------------------------------------

/// The lag's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    /// Time constant (s).
    pub tau: f64,
}
impl Params {
    const DEFAULT: Params = Params { tau: 0.5 };
}

/// Its input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inputs {
    /// The value the lag follows.
    pub u: f64,
}
impl Inputs {
    const DEFAULT: Inputs = Inputs { u: 1.0 };
}

/// Its output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outputs {
    /// The lagged value.
    pub x: f64,
}

/// What the table reads and writes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lag {
    params: Params,
    inputs: Inputs,
    x: f64,
}

impl fmi_interface::TableModel for Lag {
    type Outputs = Outputs;
    type Peaks = ();
    type RealInput = ();
}

#[rustfmt::skip]
static VARIABLES: &[Variable<Lag>] = &[
    param!(1, tau, Real, "s", Fixed, (> 0.0), _, "time constant"),
    input!(2, u, Real, _, Continuous, _, _, _, "value to follow"),
    output!(3, x, Real, _, &[], "lagged value"),
];

static CAPABILITIES: Capabilities = Capabilities {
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

/// Where each value reference is among [`VARIABLES`], for the FMI getters and setters.
static VR_INDEX: [u16; fmi_interface::vr_index_len(VARIABLES)] = fmi_interface::vr_index(VARIABLES);

static INTERFACE: Interface<'static, Lag> = Interface {
    model_name: "Lag",
    description: "first-order lag",
    version: "1.0",
    variables: VARIABLES,
    vr_index: &VR_INDEX,
    units: &[fmi_interface::units::SECOND],
    capabilities: &CAPABILITIES,
    model_exchange: None,
    log_categories: &[],
    default_experiment: (0.0, 1.0, 0.1),
};

// --- 2. The adapter --------------------------------------------------------------------------

impl FmuModel for Lag {
    type Table = Lag;
    type Snapshot = ();

    fn interface() -> &'static Interface<'static, Lag> {
        &INTERFACE
    }
    fn new() -> Self {
        Lag {
            params: Params::DEFAULT,
            inputs: Inputs::DEFAULT,
            x: 0.0,
        }
    }
    fn table(&self) -> &Lag {
        self
    }
    fn with_view<R>(&mut self, _time: f64, f: impl FnOnce(&View<Lag>) -> R) -> R {
        f(&View {
            model: self,
            out: &Outputs { x: self.x },
            peaks: &(),
        })
    }
    fn commit(&mut self, table: Lag, _initialized: bool) -> Result<(), String> {
        *self = table;
        Ok(())
    }
    fn initialize(&mut self, _start_time: f64, _log: &Log) -> Outcome {
        Outcome::Ok
    }
    /// The exact solution over the step with the input held.
    fn step(&mut self, _t: f64, h: f64, _log: &Log) -> Outcome {
        let u = self.inputs.u;
        self.x = u + (self.x - u) * (-h / self.params.tau).exp();
        Outcome::Ok
    }
}

// --- 3. The macro call -----------------------------------------------------------------------

#[allow(clippy::missing_safety_doc, non_snake_case)]
mod api {
    fmu_runtime::export_fmi2!(crate::Lag);
}

// --- The checks ------------------------------------------------------------------------------

#[test]
fn the_toy_fmu_runs_through_the_runtime_as_any_fmu_does() {
    let guid = CString::new(INTERFACE.guid()).unwrap();
    let sink = Box::new(LogSink::default());
    let callbacks = fmi2CallbackFunctions {
        logger: c_logger(),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: (&*sink as *const LogSink).cast_mut().cast(),
    };
    // SAFETY: every pointer is valid for the call it is passed to; the instance is freed at the
    // end, before the sink it logs to.
    unsafe {
        let c = api::fmi2Instantiate(
            c"lag".as_ptr(),
            fmi2Type::CoSimulation,
            guid.as_ptr(),
            c"".as_ptr(),
            &callbacks,
            fmi2False,
            fmi2False,
        );
        assert!(!c.is_null(), "{:?}", sink.records());
        assert_eq!(
            api::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
            fmi2Status::OK
        );
        assert_eq!(api::fmi2EnterInitializationMode(c), fmi2Status::OK);
        // The table's exclusive bound is enforced by the runtime.
        let tau = [1u32];
        assert_eq!(
            api::fmi2SetReal(c, tau.as_ptr(), 1, [0.0].as_ptr()),
            fmi2Status::Error
        );
        assert!(sink
            .records()
            .last()
            .unwrap()
            .message
            .contains("at or below its min 0"));
        assert_eq!(
            api::fmi2SetReal(c, tau.as_ptr(), 1, [0.25].as_ptr()),
            fmi2Status::OK
        );
        assert_eq!(api::fmi2ExitInitializationMode(c), fmi2Status::OK);
        let mut t = 0.0;
        for _ in 0..10 {
            assert_eq!(api::fmi2DoStep(c, t, 0.1, fmi2True), fmi2Status::OK);
            t += 0.1;
        }
        let mut x = [f64::NAN];
        assert_eq!(
            api::fmi2GetReal(c, [3u32].as_ptr(), 1, x.as_mut_ptr()),
            fmi2Status::OK
        );
        // x(1) = 1 - exp(-1 / 0.25): the closed form of the lag's step response.
        assert!(
            (x[0] - (1.0 - (-4.0f64).exp())).abs() < 1e-12,
            "x = {}",
            x[0]
        );
        // What it does not support, it refuses and says so.
        let mut s: fmi2FMUstate = null_mut();
        assert_eq!(api::fmi2GetFMUstate(c, &mut s), fmi2Status::Error);
        assert!(sink
            .records()
            .last()
            .unwrap()
            .message
            .contains("canGetAndSetFMUstate"));
        api::fmi2FreeInstance(c);
    }
}

#[test]
fn the_toy_fmu_has_a_valid_model_description() {
    let xml = fmi_interface::fmi2_xml(&INTERFACE, "2026-01-01T00:00:00Z");
    let md = fmi_interface::ModelDescription::from_xml(&xml).unwrap();
    assert_eq!(md.co_simulation.as_deref(), Some("Lag"));
    assert_eq!(md.guid, INTERFACE.guid());
    let names: Vec<&str> = md.variables.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, ["tau", "u", "x"]);
    assert_eq!(md.variable("tau").unwrap().min, Some(0.0));
}
