//! The FMU as nws-case loads it: the archive unpacked into a fresh directory under
//! `$TMPDIR`, its `binaries/linux64/<modelIdentifier>.so` loaded with `libloading`, and the
//! FMI 2.0 Co-Simulation functions the runner calls, as typed function pointers.
//!
//! The variadic FMI logger is the project's C one (`fmi2-logger`); it formats each message and
//! hands the text to [`log_sink`], which keeps it in the instance's [`Messages`].

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use fmi_sys::*;

use crate::model_description::{self, ModelDescription};

/// The messages one instance logged since they were last taken: its component environment.
#[repr(C)]
#[derive(Debug)]
pub struct Messages {
    /// Where the C logger sends them: [`log_sink`] (first, as `fmi2-logger` needs).
    target: fmi2_logger::Target,
    list: Mutex<Vec<String>>,
}

impl Default for Messages {
    fn default() -> Self {
        Messages {
            target: fmi2_logger::Target { sink: log_sink },
            list: Mutex::default(),
        }
    }
}

impl Messages {
    /// The messages so far, joined with "; " ("no message" when there is none), and forgets them.
    pub fn take(&self) -> String {
        let m = match self.list.lock() {
            Ok(mut m) => std::mem::take(&mut *m),
            Err(_) => Vec::new(),
        };
        if m.is_empty() {
            "no message".into()
        } else {
            m.join("; ")
        }
    }
}

/// Receives every FMU log message after the C logger has formatted it (the instance name,
/// status and category are not kept). `component_environment` is the `*const Messages` of the
/// instance (NULL: dropped).
extern "C" fn log_sink(
    component_environment: *mut c_void,
    _instance_name: *const c_char,
    _status: c_int,
    _category: *const c_char,
    formatted: *const c_char,
) {
    if component_environment.is_null() || formatted.is_null() {
        return;
    }
    // SAFETY: the FMU passes the NUL-terminated text c/logger.c formatted, valid during the call.
    let text = unsafe { CStr::from_ptr(formatted) }
        .to_string_lossy()
        .into_owned();
    // SAFETY: every instance is created with a pointer to its live, boxed `Messages`.
    let messages = unsafe { &*component_environment.cast::<Messages>() };
    if let Ok(mut m) = messages.list.lock() {
        m.push(text);
    }
}

/// Resolves one symbol into a typed function pointer.
macro_rules! sym {
    ($lib:expr, $name:ident : $ty:ty) => {{
        // SAFETY: the symbol's type is the FMI 2.0 signature from fmi-sys.
        let s: libloading::Symbol<$ty> =
            unsafe { $lib.get(concat!(stringify!($name), "\0").as_bytes()) }
                .map_err(|e| format!("the FMU's binary has no {}: {e}", stringify!($name)))?;
        *s
    }};
}

/// The FMI functions the runner calls.
#[allow(non_snake_case)]
struct Functions {
    fmi2Instantiate: fmi2InstantiateTYPE,
    fmi2FreeInstance: fmi2FreeInstanceTYPE,
    fmi2SetupExperiment: fmi2SetupExperimentTYPE,
    fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE,
    fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE,
    fmi2Terminate: fmi2TerminateTYPE,
    fmi2GetReal: fmi2GetRealTYPE,
    fmi2GetInteger: fmi2GetIntegerTYPE,
    fmi2GetBoolean: fmi2GetBooleanTYPE,
    fmi2SetReal: fmi2SetRealTYPE,
    fmi2SetInteger: fmi2SetIntegerTYPE,
    fmi2SetBoolean: fmi2SetBooleanTYPE,
    fmi2DoStep: fmi2DoStepTYPE,
    fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE,
}

/// An unpacked and loaded FMU; its directory is removed on drop.
pub struct Fmu {
    f: Functions,
    /// The FMU's modelDescription.xml, as [`model_description::parse`] read it.
    pub md: ModelDescription,
    dir: PathBuf,
    _lib: libloading::Library,
}

impl Fmu {
    /// Unpacks `fmu` into a fresh directory of `$TMPDIR` and loads its binary.
    pub fn load(fmu: &Path) -> Result<Fmu, String> {
        let file = std::fs::File::open(fmu)
            .map_err(|e| format!("cannot open the FMU {}: {e}", fmu.display()))?;
        let mut archive = zip::ZipArchive::new(file)
            .map_err(|e| format!("{} is not an FMU (not a zip archive): {e}", fmu.display()))?;
        let dir = fresh_dir()?;
        let unpacked = archive
            .extract(&dir)
            .map_err(|e| format!("cannot unpack {}: {e}", fmu.display()))
            .and_then(|()| {
                std::fs::read_to_string(dir.join("modelDescription.xml"))
                    .map_err(|e| format!("{} has no modelDescription.xml: {e}", fmu.display()))
            })
            .and_then(|xml| model_description::parse(&xml));
        let md = match unpacked {
            Ok(md) => md,
            Err(e) => {
                let _ = std::fs::remove_dir_all(&dir);
                return Err(e);
            }
        };
        let so = dir.join(format!("binaries/linux64/{}.so", md.model_identifier));
        // SAFETY: loading the FMU's own binary, as every importer does; its initialisers run.
        let lib = match unsafe { libloading::Library::new(&so) } {
            Ok(lib) => lib,
            Err(e) => {
                let _ = std::fs::remove_dir_all(&dir);
                return Err(format!("cannot load {}: {e}", so.display()));
            }
        };
        let f = Functions {
            fmi2Instantiate: sym!(lib, fmi2Instantiate: fmi2InstantiateTYPE),
            fmi2FreeInstance: sym!(lib, fmi2FreeInstance: fmi2FreeInstanceTYPE),
            fmi2SetupExperiment: sym!(lib, fmi2SetupExperiment: fmi2SetupExperimentTYPE),
            fmi2EnterInitializationMode: sym!(lib, fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE),
            fmi2ExitInitializationMode: sym!(lib, fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE),
            fmi2Terminate: sym!(lib, fmi2Terminate: fmi2TerminateTYPE),
            fmi2GetReal: sym!(lib, fmi2GetReal: fmi2GetRealTYPE),
            fmi2GetInteger: sym!(lib, fmi2GetInteger: fmi2GetIntegerTYPE),
            fmi2GetBoolean: sym!(lib, fmi2GetBoolean: fmi2GetBooleanTYPE),
            fmi2SetReal: sym!(lib, fmi2SetReal: fmi2SetRealTYPE),
            fmi2SetInteger: sym!(lib, fmi2SetInteger: fmi2SetIntegerTYPE),
            fmi2SetBoolean: sym!(lib, fmi2SetBoolean: fmi2SetBooleanTYPE),
            fmi2DoStep: sym!(lib, fmi2DoStep: fmi2DoStepTYPE),
            fmi2SetRealInputDerivatives: sym!(lib, fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE),
        };
        Ok(Fmu {
            f,
            md,
            dir,
            _lib: lib,
        })
    }

    /// A new Co-Simulation instance (logging off) with the file's guid.
    pub fn instantiate(&self, name: &str) -> Result<Instance<'_>, String> {
        let messages = Box::new(Messages::default());
        let callbacks = fmi2CallbackFunctions {
            logger: fmi2_logger::logger(),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: (&*messages as *const Messages).cast_mut().cast(),
        };
        let cname = CString::new(name).map_err(|e| format!("instance name: {e}"))?;
        let cguid = CString::new(self.md.guid.as_str()).map_err(|e| format!("guid: {e}"))?;
        let resources = CString::new(format!("file://{}/resources", self.dir.display()))
            .map_err(|e| format!("resource location: {e}"))?;
        // SAFETY: every pointer is valid for the call; the FMU copies the callbacks, and the
        // messages they point to are owned by the `Instance`, which outlives the component.
        let c = unsafe {
            (self.f.fmi2Instantiate)(
                cname.as_ptr(),
                fmi2Type::CoSimulation,
                cguid.as_ptr(),
                resources.as_ptr(),
                &callbacks,
                fmi2False,
                fmi2False,
            )
        };
        if c.is_null() {
            return Err(format!(
                "fmi2Instantiate returned NULL: {}",
                messages.take()
            ));
        }
        Ok(Instance {
            fmu: self,
            c,
            messages,
        })
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // The library stays mapped until `_lib` drops after this; its file can go now.
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// A directory of its own under `$TMPDIR` (`std::env::temp_dir`).
fn fresh_dir() -> Result<PathBuf, String> {
    let base = std::env::temp_dir();
    for n in 0..1000u32 {
        let dir = base.join(format!("nws-case-{}-{n}", std::process::id()));
        match std::fs::create_dir(&dir) {
            Ok(()) => return Ok(dir),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => {
                return Err(format!(
                    "cannot create a directory in {}: {e}",
                    base.display()
                ))
            }
        }
    }
    Err(format!("no free directory name in {}", base.display()))
}

/// One live FMU instance; freed on drop.
pub struct Instance<'a> {
    fmu: &'a Fmu,
    c: fmi2Component,
    messages: Box<Messages>,
}

impl Instance<'_> {
    /// The messages the instance logged since the last call (see [`Messages::take`]).
    pub fn messages(&self) -> String {
        self.messages.take()
    }

    /// `fmi2SetupExperiment` without tolerance, from 0 s to `stop_time`.
    pub fn setup_experiment(&self, stop_time: f64) -> fmi2Status {
        // SAFETY: `self.c` is live.
        unsafe {
            (self.fmu.f.fmi2SetupExperiment)(self.c, fmi2False, 0.0, 0.0, fmi2True, stop_time)
        }
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization(&self) -> fmi2Status {
        // SAFETY: `self.c` is live.
        unsafe { (self.fmu.f.fmi2EnterInitializationMode)(self.c) }
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization(&self) -> fmi2Status {
        // SAFETY: `self.c` is live.
        unsafe { (self.fmu.f.fmi2ExitInitializationMode)(self.c) }
    }

    /// `fmi2DoStep(t, h)`, no earlier state discarded.
    pub fn do_step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: `self.c` is live.
        unsafe { (self.fmu.f.fmi2DoStep)(self.c, t, h, fmi2True) }
    }

    /// `fmi2Terminate`.
    pub fn terminate(&self) -> fmi2Status {
        // SAFETY: `self.c` is live.
        unsafe { (self.fmu.f.fmi2Terminate)(self.c) }
    }

    /// `fmi2GetReal` of several variables into `out` (same length as `vrs`).
    pub fn get_reals(&self, vrs: &[fmi2ValueReference], out: &mut [f64]) -> fmi2Status {
        if vrs.len() != out.len() {
            return fmi2Status::Error;
        }
        // SAFETY: both arrays have `vrs.len()` elements; `self.c` is live.
        unsafe { (self.fmu.f.fmi2GetReal)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }
    }

    /// `fmi2GetInteger` of one variable.
    pub fn get_integer(&self, vr: fmi2ValueReference) -> Result<i32, fmi2Status> {
        let mut v = [0];
        // SAFETY: one-element arrays; `self.c` is live.
        match unsafe { (self.fmu.f.fmi2GetInteger)(self.c, &vr, 1, v.as_mut_ptr()) } {
            fmi2Status::OK => Ok(v[0]),
            s => Err(s),
        }
    }

    /// `fmi2GetBoolean` of several variables into `out` (same length as `vrs`).
    pub fn get_booleans(&self, vrs: &[fmi2ValueReference], out: &mut [fmi2Boolean]) -> fmi2Status {
        if vrs.len() != out.len() {
            return fmi2Status::Error;
        }
        // SAFETY: both arrays have `vrs.len()` elements; `self.c` is live.
        unsafe { (self.fmu.f.fmi2GetBoolean)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }
    }

    /// `fmi2SetRealInputDerivatives` of order 1 for one continuous Real input: over the next
    /// steps the FMU ramps it at `rate` (its unit per second) until it is set again.
    pub fn set_real_input_rate(&self, vr: fmi2ValueReference, rate: f64) -> fmi2Status {
        let order: fmi2Integer = 1;
        // SAFETY: one-element arrays; `self.c` is live.
        unsafe { (self.fmu.f.fmi2SetRealInputDerivatives)(self.c, &vr, 1, &order, &rate) }
    }

    /// `fmi2GetBoolean` of one variable.
    pub fn get_boolean(&self, vr: fmi2ValueReference) -> Result<bool, fmi2Status> {
        let mut v = [fmi2False];
        // SAFETY: one-element arrays; `self.c` is live.
        match unsafe { (self.fmu.f.fmi2GetBoolean)(self.c, &vr, 1, v.as_mut_ptr()) } {
            fmi2Status::OK => Ok(v[0] != fmi2False),
            s => Err(s),
        }
    }

    /// `fmi2SetReal` of one variable.
    pub fn set_real(&self, vr: fmi2ValueReference, value: f64) -> fmi2Status {
        // SAFETY: one-element arrays; `self.c` is live.
        unsafe { (self.fmu.f.fmi2SetReal)(self.c, &vr, 1, &value) }
    }

    /// `fmi2SetInteger` of one variable.
    pub fn set_integer(&self, vr: fmi2ValueReference, value: i32) -> fmi2Status {
        // SAFETY: one-element arrays; `self.c` is live.
        unsafe { (self.fmu.f.fmi2SetInteger)(self.c, &vr, 1, &value) }
    }

    /// `fmi2SetBoolean` of one variable.
    pub fn set_boolean(&self, vr: fmi2ValueReference, value: bool) -> fmi2Status {
        let v = if value { fmi2True } else { fmi2False };
        // SAFETY: one-element arrays; `self.c` is live.
        unsafe { (self.fmu.f.fmi2SetBoolean)(self.c, &vr, 1, &v) }
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: `self.c` came from fmi2Instantiate and is freed exactly once, here.
        unsafe { (self.fmu.f.fmi2FreeInstance)(self.c) }
    }
}
