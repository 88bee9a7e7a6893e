//! Test importer for the NoseWheelSteering FMU: unpacks the `.fmu`, loads the shared library
//! with `libloading` and drives it through the FMI 2.0 C API, as a co-simulation master does.
//!
//! The variadic FMI logger is the project's C one (`fmi2-logger`); it formats each message and
//! hands the text to [`log_sink`], which records it in the instance's [`LogSink`]. The FMI 3.0
//! importer is [`fmi3`].

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

use fmi_sys::*;

pub mod fmi3;

/// One message the FMU sent to the logger.
#[derive(Debug, Clone, PartialEq)]
pub struct LogRecord {
    /// The instance name the FMU passed.
    pub instance_name: String,
    /// The status the FMU passed.
    pub status: fmi2Status,
    /// The log category.
    pub category: String,
    /// The formatted message.
    pub message: String,
}

/// The importer's component environment: collects the messages of one instance.
#[repr(C)]
#[derive(Debug)]
pub struct LogSink {
    /// Where the C logger sends the messages: [`log_sink`] (first, as `fmi2-logger` needs).
    target: fmi2_logger::Target,
    /// Every message received, in order.
    pub records: Mutex<Vec<LogRecord>>,
}

impl Default for LogSink {
    fn default() -> Self {
        LogSink {
            target: fmi2_logger::Target { sink: log_sink },
            records: Mutex::default(),
        }
    }
}

impl LogSink {
    /// A copy of the messages received so far.
    pub fn records(&self) -> Vec<LogRecord> {
        self.records.lock().map(|r| r.clone()).unwrap_or_default()
    }

    /// Forgets the messages received so far.
    pub fn clear(&self) {
        if let Ok(mut r) = self.records.lock() {
            r.clear();
        }
    }
}

fn c_text(p: *const c_char) -> String {
    if p.is_null() {
        return "<NULL>".into();
    }
    // SAFETY: the FMU passes NUL-terminated strings valid for the duration of the call.
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

/// Receives every FMU log message after the C logger has formatted its printf arguments.
/// `component_environment` must be a `*const LogSink` (or NULL, then the message is dropped).
pub extern "C" fn log_sink(
    component_environment: *mut c_void,
    instance_name: *const c_char,
    status: c_int,
    category: *const c_char,
    formatted: *const c_char,
) {
    let record = LogRecord {
        instance_name: c_text(instance_name),
        status: fmi2Status(status),
        category: c_text(category),
        message: c_text(formatted),
    };
    if component_environment.is_null() {
        return;
    }
    // SAFETY: the importer always passes a pointer to a live `LogSink` as the environment.
    let sink = unsafe { &*component_environment.cast::<LogSink>() };
    if let Ok(mut r) = sink.records.lock() {
        r.push(record);
    }
}

/// The C logger as an `fmi2CallbackLogger`.
pub fn c_logger() -> fmi2CallbackLogger {
    fmi2_logger::logger()
}

/// Resolves one symbol into a typed function pointer.
macro_rules! sym {
    ($lib:expr, $name:ident : $ty:ty) => {{
        // SAFETY: the symbol's type is the FMI 2.0 signature from fmi-sys.
        let s: libloading::Symbol<$ty> =
            unsafe { $lib.get(concat!(stringify!($name), "\0").as_bytes()) }
                .map_err(|e| format!("symbol {} is missing: {e}", stringify!($name)))?;
        *s
    }};
}

/// Every FMI 2.0 Co-Simulation function of the loaded binary.
#[allow(missing_docs, non_snake_case)]
#[derive(Clone, Copy)]
pub struct Functions {
    pub fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE,
    pub fmi2GetVersion: fmi2GetVersionTYPE,
    pub fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE,
    pub fmi2Instantiate: fmi2InstantiateTYPE,
    pub fmi2FreeInstance: fmi2FreeInstanceTYPE,
    pub fmi2SetupExperiment: fmi2SetupExperimentTYPE,
    pub fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE,
    pub fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE,
    pub fmi2Terminate: fmi2TerminateTYPE,
    pub fmi2Reset: fmi2ResetTYPE,
    pub fmi2GetReal: fmi2GetRealTYPE,
    pub fmi2GetInteger: fmi2GetIntegerTYPE,
    pub fmi2GetBoolean: fmi2GetBooleanTYPE,
    pub fmi2GetString: fmi2GetStringTYPE,
    pub fmi2SetReal: fmi2SetRealTYPE,
    pub fmi2SetInteger: fmi2SetIntegerTYPE,
    pub fmi2SetBoolean: fmi2SetBooleanTYPE,
    pub fmi2SetString: fmi2SetStringTYPE,
    pub fmi2GetFMUstate: fmi2GetFMUstateTYPE,
    pub fmi2SetFMUstate: fmi2SetFMUstateTYPE,
    pub fmi2FreeFMUstate: fmi2FreeFMUstateTYPE,
    pub fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE,
    pub fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE,
    pub fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE,
    pub fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE,
    pub fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE,
    pub fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE,
    pub fmi2DoStep: fmi2DoStepTYPE,
    pub fmi2CancelStep: fmi2CancelStepTYPE,
    pub fmi2GetStatus: fmi2GetStatusTYPE,
    pub fmi2GetRealStatus: fmi2GetRealStatusTYPE,
    pub fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE,
    pub fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE,
    pub fmi2GetStringStatus: fmi2GetStringStatusTYPE,
    pub fmi2EnterEventMode: fmi2EnterEventModeTYPE,
    pub fmi2NewDiscreteStates: fmi2NewDiscreteStatesTYPE,
    pub fmi2EnterContinuousTimeMode: fmi2EnterContinuousTimeModeTYPE,
    pub fmi2CompletedIntegratorStep: fmi2CompletedIntegratorStepTYPE,
    pub fmi2SetTime: fmi2SetTimeTYPE,
    pub fmi2SetContinuousStates: fmi2SetContinuousStatesTYPE,
    pub fmi2GetDerivatives: fmi2GetDerivativesTYPE,
    pub fmi2GetEventIndicators: fmi2GetEventIndicatorsTYPE,
    pub fmi2GetContinuousStates: fmi2GetContinuousStatesTYPE,
    pub fmi2GetNominalsOfContinuousStates: fmi2GetNominalsOfContinuousStatesTYPE,
}

/// An unpacked and loaded FMU.
pub struct Fmu {
    /// Every FMI function of the binary.
    pub f: Functions,
    /// The text of `modelDescription.xml`.
    pub xml: String,
    /// `modelDescription.xml`, read with the project's one reader.
    pub md: fmi_interface::ModelDescription,
    /// The guid from `modelDescription.xml`.
    pub guid: String,
    /// Where the archive was unpacked.
    pub dir: PathBuf,
    _lib: libloading::Library,
}

static UNPACK_COUNTER: AtomicU64 = AtomicU64::new(0);

/// The FMU the tests use: `$NWS_FMU`, or `build/NoseWheelSteering.fmu` in the repository.
pub fn default_fmu_path() -> PathBuf {
    match std::env::var_os("NWS_FMU") {
        Some(p) => PathBuf::from(p),
        None => Path::new(env!("CARGO_MANIFEST_DIR")).join("../build/NoseWheelSteering.fmu"),
    }
}

/// The PilotCommand FMU: `$PILOT_FMU`, or `PilotCommand.fmu` beside the NoseWheelSteering FMU
/// the tests use.
pub fn pilot_fmu_path() -> PathBuf {
    match std::env::var_os("PILOT_FMU") {
        Some(p) => PathBuf::from(p),
        None => default_fmu_path().with_file_name("PilotCommand.fmu"),
    }
}

impl Fmu {
    /// Unpacks `fmu` into a fresh directory and loads `binaries/linux64/<id>.so`.
    pub fn load(fmu: &Path) -> Result<Fmu, String> {
        let file = std::fs::File::open(fmu).map_err(|e| {
            format!(
                "cannot open {}: {e} (build it with scripts/build-fmu)",
                fmu.display()
            )
        })?;
        let mut archive = zip::ZipArchive::new(file).map_err(|e| format!("not a zip: {e}"))?;
        let dir = std::env::temp_dir().join(format!(
            "nws-fmu-{}-{}",
            std::process::id(),
            UNPACK_COUNTER.fetch_add(1, Ordering::SeqCst)
        ));
        let _ = std::fs::remove_dir_all(&dir);
        archive
            .extract(&dir)
            .map_err(|e| format!("cannot unpack: {e}"))?;
        let xml = std::fs::read_to_string(dir.join("modelDescription.xml"))
            .map_err(|e| format!("no modelDescription.xml: {e}"))?;
        let md = fmi_interface::ModelDescription::from_xml(&xml)
            .map_err(|e| format!("modelDescription.xml: {e}"))?;
        let guid = md.guid.clone();
        let id = md
            .co_simulation
            .clone()
            .ok_or("modelDescription.xml has no <CoSimulation>")?;
        let so = dir.join(format!("binaries/linux64/{id}.so"));
        // SAFETY: loading the FMU's own binary; its initialisers are Rust's std only.
        let lib = unsafe { libloading::Library::new(&so) }
            .map_err(|e| format!("cannot load {}: {e}", so.display()))?;
        let f = Functions {
            fmi2GetTypesPlatform: sym!(lib, fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE),
            fmi2GetVersion: sym!(lib, fmi2GetVersion: fmi2GetVersionTYPE),
            fmi2SetDebugLogging: sym!(lib, fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE),
            fmi2Instantiate: sym!(lib, fmi2Instantiate: fmi2InstantiateTYPE),
            fmi2FreeInstance: sym!(lib, fmi2FreeInstance: fmi2FreeInstanceTYPE),
            fmi2SetupExperiment: sym!(lib, fmi2SetupExperiment: fmi2SetupExperimentTYPE),
            fmi2EnterInitializationMode: sym!(lib, fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE),
            fmi2ExitInitializationMode: sym!(lib, fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE),
            fmi2Terminate: sym!(lib, fmi2Terminate: fmi2TerminateTYPE),
            fmi2Reset: sym!(lib, fmi2Reset: fmi2ResetTYPE),
            fmi2GetReal: sym!(lib, fmi2GetReal: fmi2GetRealTYPE),
            fmi2GetInteger: sym!(lib, fmi2GetInteger: fmi2GetIntegerTYPE),
            fmi2GetBoolean: sym!(lib, fmi2GetBoolean: fmi2GetBooleanTYPE),
            fmi2GetString: sym!(lib, fmi2GetString: fmi2GetStringTYPE),
            fmi2SetReal: sym!(lib, fmi2SetReal: fmi2SetRealTYPE),
            fmi2SetInteger: sym!(lib, fmi2SetInteger: fmi2SetIntegerTYPE),
            fmi2SetBoolean: sym!(lib, fmi2SetBoolean: fmi2SetBooleanTYPE),
            fmi2SetString: sym!(lib, fmi2SetString: fmi2SetStringTYPE),
            fmi2GetFMUstate: sym!(lib, fmi2GetFMUstate: fmi2GetFMUstateTYPE),
            fmi2SetFMUstate: sym!(lib, fmi2SetFMUstate: fmi2SetFMUstateTYPE),
            fmi2FreeFMUstate: sym!(lib, fmi2FreeFMUstate: fmi2FreeFMUstateTYPE),
            fmi2SerializedFMUstateSize: sym!(lib, fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE),
            fmi2SerializeFMUstate: sym!(lib, fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE),
            fmi2DeSerializeFMUstate: sym!(lib, fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE),
            fmi2GetDirectionalDerivative: sym!(lib, fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE),
            fmi2SetRealInputDerivatives: sym!(lib, fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE),
            fmi2GetRealOutputDerivatives: sym!(lib, fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE),
            fmi2DoStep: sym!(lib, fmi2DoStep: fmi2DoStepTYPE),
            fmi2CancelStep: sym!(lib, fmi2CancelStep: fmi2CancelStepTYPE),
            fmi2GetStatus: sym!(lib, fmi2GetStatus: fmi2GetStatusTYPE),
            fmi2GetRealStatus: sym!(lib, fmi2GetRealStatus: fmi2GetRealStatusTYPE),
            fmi2GetIntegerStatus: sym!(lib, fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE),
            fmi2GetBooleanStatus: sym!(lib, fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE),
            fmi2GetStringStatus: sym!(lib, fmi2GetStringStatus: fmi2GetStringStatusTYPE),
            fmi2EnterEventMode: sym!(lib, fmi2EnterEventMode: fmi2EnterEventModeTYPE),
            fmi2NewDiscreteStates: sym!(lib, fmi2NewDiscreteStates: fmi2NewDiscreteStatesTYPE),
            fmi2EnterContinuousTimeMode: sym!(lib, fmi2EnterContinuousTimeMode: fmi2EnterContinuousTimeModeTYPE),
            fmi2CompletedIntegratorStep: sym!(lib, fmi2CompletedIntegratorStep: fmi2CompletedIntegratorStepTYPE),
            fmi2SetTime: sym!(lib, fmi2SetTime: fmi2SetTimeTYPE),
            fmi2SetContinuousStates: sym!(lib, fmi2SetContinuousStates: fmi2SetContinuousStatesTYPE),
            fmi2GetDerivatives: sym!(lib, fmi2GetDerivatives: fmi2GetDerivativesTYPE),
            fmi2GetEventIndicators: sym!(lib, fmi2GetEventIndicators: fmi2GetEventIndicatorsTYPE),
            fmi2GetContinuousStates: sym!(lib, fmi2GetContinuousStates: fmi2GetContinuousStatesTYPE),
            fmi2GetNominalsOfContinuousStates: sym!(lib, fmi2GetNominalsOfContinuousStates: fmi2GetNominalsOfContinuousStatesTYPE),
        };
        Ok(Fmu {
            f,
            xml,
            md,
            guid,
            dir,
            _lib: lib,
        })
    }

    /// The value reference of the variable called `name`, from `modelDescription.xml`.
    pub fn vr(&self, name: &str) -> fmi2ValueReference {
        self.md.vr(name).unwrap_or_else(|e| panic!("{e}"))
    }

    /// A new Co-Simulation instance with the file's guid and the C logger.
    pub fn instantiate(&self, name: &str, logging_on: bool) -> Result<Instance<'_>, String> {
        self.instantiate_with(name, fmi2Type::CoSimulation, &self.guid, logging_on)
    }

    /// A new instance with the given type and guid (for testing refusals).
    pub fn instantiate_with(
        &self,
        name: &str,
        kind: fmi2Type,
        guid: &str,
        logging_on: bool,
    ) -> Result<Instance<'_>, String> {
        let sink = Box::new(LogSink::default());
        let callbacks = fmi2CallbackFunctions {
            logger: c_logger(),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: (&*sink as *const LogSink).cast_mut().cast(),
        };
        let cname = CString::new(name).map_err(|e| e.to_string())?;
        let cguid = CString::new(guid).map_err(|e| e.to_string())?;
        let resources = CString::new(format!("file://{}/resources", self.dir.display()))
            .map_err(|e| e.to_string())?;
        // SAFETY: every pointer is valid for the call; the callbacks struct is copied by the FMU
        // and the sink it points to outlives the instance (owned by `Instance`).
        let c = unsafe {
            (self.f.fmi2Instantiate)(
                cname.as_ptr(),
                kind,
                cguid.as_ptr(),
                resources.as_ptr(),
                &callbacks,
                fmi2False,
                if logging_on { fmi2True } else { fmi2False },
            )
        };
        if c.is_null() {
            let why: Vec<String> = sink.records().into_iter().map(|r| r.message).collect();
            return Err(format!("fmi2Instantiate returned NULL: {}", why.join("; ")));
        }
        Ok(Instance { fmu: self, c, sink })
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // The library stays mapped until `_lib` drops after this; its file can go now.
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// The Boolean outputs that say a result left the model's validity (docs/model.md §7).
pub const VALIDITY_FLAGS: [&str; 3] = [
    "above_critical_speed",
    "pressure_above_supply",
    "slip_beyond_linear",
];

/// One live FMU instance; freed on drop.
pub struct Instance<'a> {
    /// The FMU it belongs to.
    pub fmu: &'a Fmu,
    /// The component pointer.
    pub c: fmi2Component,
    /// The messages the FMU logged for this instance.
    pub sink: Box<LogSink>,
}

// SAFETY: an FMI 2.0 instance may be used from any one thread at a time; the sink is Sync.
unsafe impl Send for Instance<'_> {}

impl Instance<'_> {
    /// `fmi2SetupExperiment(start)` and `fmi2EnterInitializationMode`: ready for parameters.
    pub fn enter_initialization(&self, start: f64) -> Result<(), String> {
        let f = &self.fmu.f;
        // SAFETY: `self.c` is live.
        unsafe {
            check(
                (f.fmi2SetupExperiment)(self.c, fmi2False, 0.0, start, fmi2False, 0.0),
                "setup",
            )?;
            check((f.fmi2EnterInitializationMode)(self.c), "enter init")
        }
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization(&self) -> fmi2Status {
        // SAFETY: `self.c` is live.
        unsafe { (self.fmu.f.fmi2ExitInitializationMode)(self.c) }
    }

    /// `fmi2SetupExperiment(start)`, `fmi2EnterInitializationMode`, `fmi2ExitInitializationMode`.
    pub fn initialize(&self, start: f64) -> Result<(), String> {
        self.enter_initialization(start)?;
        check(self.exit_initialization(), "exit init")
    }

    /// `fmi2DoStep(t, h)`.
    pub fn do_step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: `self.c` is live.
        unsafe { (self.fmu.f.fmi2DoStep)(self.c, t, h, fmi2True) }
    }

    /// `fmi2DoStep`, which must succeed: `fmi2OK`, or `fmi2Warning` whose message names a
    /// validity flag (the paper's own default experiment leaves the model's validity range:
    /// its transient needs more than the supply pressure and its steady turn takes the main
    /// tyre past the linear slip limit, docs/model.md §7). Anything else is an error.
    pub fn try_step(&self, t: f64, h: f64) -> Result<fmi2Status, String> {
        match self.do_step(t, h) {
            fmi2Status::OK => Ok(fmi2Status::OK),
            fmi2Status::Warning => {
                let why = self.sink.records().last().map(|r| r.message.clone());
                match why {
                    Some(m) if VALIDITY_FLAGS.iter().any(|f| m.contains(f)) => {
                        Ok(fmi2Status::Warning)
                    }
                    other => Err(format!("fmi2DoStep at t = {t} warned: {other:?}")),
                }
            }
            s => Err(format!("fmi2DoStep at t = {t} returned {s:?}")),
        }
    }

    /// [`Instance::try_step`], panicking on an error.
    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        self.try_step(t, h).unwrap_or_else(|e| panic!("{e}"))
    }

    /// `fmi2GetReal` of several variables.
    pub fn get_reals(&self, vrs: &[fmi2ValueReference], out: &mut [f64]) -> fmi2Status {
        assert_eq!(vrs.len(), out.len());
        // SAFETY: both arrays have `vrs.len()` elements.
        unsafe { (self.fmu.f.fmi2GetReal)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }
    }

    /// `fmi2GetReal` of one variable; panics on a non-OK status.
    pub fn real(&self, vr: fmi2ValueReference) -> f64 {
        let mut v = [f64::NAN];
        let s = self.get_reals(&[vr], &mut v);
        assert_eq!(
            s,
            fmi2Status::OK,
            "fmi2GetReal({vr}): {:?}",
            self.sink.records()
        );
        v[0]
    }

    /// `fmi2GetBoolean` of one variable; panics on a non-OK status.
    pub fn boolean(&self, vr: fmi2ValueReference) -> bool {
        let mut v = [-1];
        // SAFETY: one-element arrays.
        let s = unsafe { (self.fmu.f.fmi2GetBoolean)(self.c, &vr, 1, v.as_mut_ptr()) };
        assert_eq!(s, fmi2Status::OK);
        v[0] != fmi2False
    }

    /// `fmi2SetReal` of one variable.
    pub fn set_real(&self, vr: fmi2ValueReference, value: f64) -> fmi2Status {
        // SAFETY: one-element arrays.
        unsafe { (self.fmu.f.fmi2SetReal)(self.c, &vr, 1, &value) }
    }

    /// `fmi2SetInteger` of one variable.
    pub fn set_integer(&self, vr: fmi2ValueReference, value: i32) -> fmi2Status {
        // SAFETY: one-element arrays.
        unsafe { (self.fmu.f.fmi2SetInteger)(self.c, &vr, 1, &value) }
    }

    /// `fmi2SetBoolean` of one variable.
    pub fn set_boolean(&self, vr: fmi2ValueReference, value: bool) -> fmi2Status {
        let v = if value { fmi2True } else { fmi2False };
        // SAFETY: one-element arrays.
        unsafe { (self.fmu.f.fmi2SetBoolean)(self.c, &vr, 1, &v) }
    }

    /// `fmi2Terminate`.
    pub fn terminate(&self) -> fmi2Status {
        // SAFETY: `self.c` is live.
        unsafe { (self.fmu.f.fmi2Terminate)(self.c) }
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: `self.c` came from fmi2Instantiate and is freed exactly once, here.
        unsafe { (self.fmu.f.fmi2FreeInstance)(self.c) }
    }
}

fn check(status: fmi2Status, what: &str) -> Result<(), String> {
    if status == fmi2Status::OK {
        Ok(())
    } else {
        Err(format!("{what} returned {status:?}"))
    }
}

/// The 5° hand-wheel step of docs/model.md §11 driven through the C API: returns the rows
/// `[time, values of vrs...]` after every step of `h`, and the instance for further reads.
pub fn run_default_experiment<'a>(
    fmu: &'a Fmu,
    name: &str,
    h: f64,
    vrs: &[fmi2ValueReference],
) -> Result<(Vec<Vec<f64>>, Instance<'a>), String> {
    run_experiment(fmu, name, h, vrs, &[])
}

/// [`run_default_experiment`] with Integer parameters set in initialization mode (e.g.
/// `hydraulic_model` = 1).
pub fn run_experiment<'a>(
    fmu: &'a Fmu,
    name: &str,
    h: f64,
    vrs: &[fmi2ValueReference],
    integers: &[(&str, i32)],
) -> Result<(Vec<Vec<f64>>, Instance<'a>), String> {
    let inst = fmu.instantiate(name, false)?;
    inst.enter_initialization(0.0)?;
    for (n, v) in integers {
        check(inst.set_integer(fmu.vr(n), *v), n)?;
    }
    check(inst.exit_initialization(), "fmi2ExitInitializationMode")?;
    let cmd = fmu.vr("handwheel_cmd");
    let n = (20.0 / h).round() as u64;
    let step_at = (1.0 / h).round() as u64;
    let mut rows = Vec::with_capacity(n as usize + 1);
    let mut values = vec![0.0; vrs.len()];
    let mut record = |t: f64, inst: &Instance| -> Result<(), String> {
        if inst.get_reals(vrs, &mut values) != fmi2Status::OK {
            return Err("fmi2GetReal failed".into());
        }
        let mut row = Vec::with_capacity(vrs.len() + 1);
        row.push(t);
        row.extend_from_slice(&values);
        rows.push(row);
        Ok(())
    };
    record(0.0, &inst)?;
    for k in 0..n {
        let t = k as f64 * h;
        if k == step_at {
            check(inst.set_real(cmd, 5f64.to_radians()), "set handwheel_cmd")?;
        }
        inst.try_step(t, h)?;
        record((k + 1) as f64 * h, &inst)?;
    }
    Ok((rows, inst))
}
