//! Helpers shared by the call-sequence, thread and memory tests (each test file uses a part).
#![allow(dead_code)]

use std::mem::ManuallyDrop;

use fmi_sys::*;
use fmu_tests::{default_fmu_path, Fmu, Instance};
use std::ptr::null_mut;

/// One degree in radians.
pub const DEG: f64 = std::f64::consts::PI / 180.0;

/// The FMU under test (`$NWS_FMU` or `build/NoseWheelSteering.fmu`), unpacked and loaded.
pub fn fmu() -> Fmu {
    Fmu::load(&default_fmu_path()).unwrap_or_else(|e| panic!("{e}"))
}

/// Calls `fmi2FreeInstance` on `inst` now, instead of when it is dropped, and then drops its
/// log sink (after the free, so that a message logged while freeing still has a sink).
pub fn free_instance(inst: Instance<'_>) {
    let inst = ManuallyDrop::new(inst);
    // SAFETY: `inst.c` came from `fmi2Instantiate` and was not freed: `Instance`'s own `Drop`
    // (the only other place that frees it) is suppressed by `ManuallyDrop`.
    unsafe { (inst.fmu.f.fmi2FreeInstance)(inst.c) };
    // SAFETY: the sink is moved out of the `ManuallyDrop` exactly once and `inst` is not used
    // afterwards, so the box is dropped exactly once; the FMU no longer holds its address.
    drop(unsafe { std::ptr::read(&inst.sink) });
}

/// `fmi2SetupExperiment(start)` and `fmi2EnterInitializationMode`, both required to be OK.
pub fn setup_and_enter(inst: &Instance<'_>, start: f64) {
    let f = &inst.fmu.f;
    // SAFETY: `inst.c` is a live instance.
    unsafe {
        assert_eq!(
            (f.fmi2SetupExperiment)(inst.c, fmi2False, 0.0, start, fmi2False, 0.0),
            fmi2Status::OK,
            "fmi2SetupExperiment: {:?}",
            inst.sink.records()
        );
        assert_eq!(
            (f.fmi2EnterInitializationMode)(inst.c),
            fmi2Status::OK,
            "fmi2EnterInitializationMode: {:?}",
            inst.sink.records()
        );
    }
}

/// `fmi2ExitInitializationMode`, required to be OK.
pub fn exit_init(inst: &Instance<'_>) {
    // SAFETY: `inst.c` is a live instance.
    let s = unsafe { (inst.fmu.f.fmi2ExitInitializationMode)(inst.c) };
    assert_eq!(
        s,
        fmi2Status::OK,
        "fmi2ExitInitializationMode: {:?}",
        inst.sink.records()
    );
}

/// `fmi2GetInteger` of one variable.
pub fn get_integer(inst: &Instance<'_>, vr: fmi2ValueReference) -> (fmi2Status, i32) {
    let mut v = [i32::MIN];
    // SAFETY: one-element arrays.
    let s = unsafe { (inst.fmu.f.fmi2GetInteger)(inst.c, &vr, 1, v.as_mut_ptr()) };
    (s, v[0])
}

/// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`.
pub fn last_successful_time(inst: &Instance<'_>) -> (fmi2Status, f64) {
    let mut t = f64::NAN;
    // SAFETY: room for one value.
    let s = unsafe {
        (inst.fmu.f.fmi2GetRealStatus)(inst.c, fmi2StatusKind::LastSuccessfulTime, &mut t)
    };
    (s, t)
}

/// `fmi2SetDebugLogging(on, categories)`.
pub fn set_debug_logging(
    inst: &Instance<'_>,
    on: bool,
    categories: &[&std::ffi::CStr],
) -> fmi2Status {
    let ptrs: Vec<fmi2String> = categories.iter().map(|c| c.as_ptr()).collect();
    // SAFETY: `ptrs` holds `ptrs.len()` NUL-terminated strings that outlive the call.
    unsafe {
        (inst.fmu.f.fmi2SetDebugLogging)(
            inst.c,
            if on { fmi2True } else { fmi2False },
            ptrs.len(),
            ptrs.as_ptr(),
        )
    }
}

/// The `start` attribute of variable `name` in the FMU's `modelDescription.xml`.
pub fn start_value(fmu: &Fmu, name: &str) -> f64 {
    fmu.md
        .variable(name)
        .and_then(|v| v.start)
        .map(|s| s.as_f64())
        .unwrap_or_else(|| panic!("{name} has no start value"))
}

/// One variable of `modelDescription.xml`: name, causality, and type element (`Real`, ...).
pub struct Var {
    /// The variable's name.
    pub name: String,
    /// Its causality.
    pub causality: fmi_interface::Causality,
    /// Its base type.
    pub kind: fmi_interface::Kind,
}

/// Every variable of the FMU's `modelDescription.xml`, in file order.
pub fn variables(fmu: &Fmu) -> Vec<Var> {
    fmu.md
        .variables
        .iter()
        .map(|v| Var {
            name: v.name.clone(),
            causality: v.causality,
            kind: v.kind,
        })
        .collect()
}

/// Names of the Real outputs, in `modelDescription.xml` order.
pub fn real_output_names(fmu: &Fmu) -> Vec<String> {
    variables(fmu)
        .into_iter()
        .filter(|v| {
            v.causality == fmi_interface::Causality::Output && v.kind == fmi_interface::Kind::Real
        })
        .map(|v| v.name)
        .collect()
}

/// The resident set size of this process in KiB (`VmRSS` of `/proc/self/status`).
pub fn vm_rss_kib() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").expect("read /proc/self/status");
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .expect("VmRSS in /proc/self/status")
}

/// Calls every FMI function that takes a component with `c` (NULL, or an instance of another
/// FMU) and NULL or empty arguments, and requires `fmi2Error` from each: the guard refuses the
/// pointer before anything else. `fmi2FreeInstance(c)` last, which must ignore it.
pub fn assert_every_call_refused(fmu: &Fmu, c: fmi2Component, what: &str) {
    let vr = 0;
    let mut x = 0.0;
    let mut status = fmi2Status::OK;
    let mut b = 0;
    let mut i = 0;
    let mut s: fmi2String = std::ptr::null();
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    let mut size = 0usize;
    let n = c;
    use std::ptr::{null, null_mut};
    // SAFETY: `c` is NULL or a live instance of another FMU; every array argument is valid for
    // its length. The FMU must refuse the component before touching anything.
    unsafe {
        let f = &fmu.f;
        assert_eq!(
            (f.fmi2SetDebugLogging)(n, 1, 0, null()),
            fmi2Status::Error,
            "{what}"
        );
        assert_eq!(
            (f.fmi2SetupExperiment)(n, 0, 0.0, 0.0, 0, 0.0),
            fmi2Status::Error,
            "{what}"
        );
        assert_eq!(
            (f.fmi2EnterInitializationMode)(n),
            fmi2Status::Error,
            "{what}"
        );
        assert_eq!(
            (f.fmi2ExitInitializationMode)(n),
            fmi2Status::Error,
            "{what}"
        );
        assert_eq!((f.fmi2Terminate)(n), fmi2Status::Error, "{what}");
        assert_eq!((f.fmi2Reset)(n), fmi2Status::Error, "{what}");
        assert_eq!(
            (f.fmi2GetReal)(n, &vr, 1, &mut x),
            fmi2Status::Error,
            "{what}"
        );
        assert_eq!(
            (f.fmi2GetInteger)(n, &vr, 1, &mut i),
            fmi2Status::Error,
            "{what}"
        );
        assert_eq!(
            (f.fmi2GetBoolean)(n, &vr, 1, &mut b),
            fmi2Status::Error,
            "{what}"
        );
        assert_eq!(
            (f.fmi2GetString)(n, &vr, 1, &mut s),
            fmi2Status::Error,
            "{what}"
        );
        assert_eq!((f.fmi2SetReal)(n, &vr, 1, &x), fmi2Status::Error, "{what}");
        assert_eq!(
            (f.fmi2SetInteger)(n, &vr, 1, &i),
            fmi2Status::Error,
            "{what}"
        );
        assert_eq!(
            (f.fmi2SetBoolean)(n, &vr, 1, &b),
            fmi2Status::Error,
            "{what}"
        );
        assert_eq!(
            (f.fmi2SetString)(n, &vr, 1, &s),
            fmi2Status::Error,
            "{what}"
        );
        assert_eq!(
            (f.fmi2GetFMUstate)(n, &mut state),
            fmi2Status::Error,
            "{what}"
        );
        assert_eq!((f.fmi2SetFMUstate)(n, state), fmi2Status::Error, "{what}");
        assert_eq!(
            (f.fmi2FreeFMUstate)(n, &mut state),
            fmi2Status::Error,
            "{what}"
        );
        assert_eq!(
            (f.fmi2SerializedFMUstateSize)(n, state, &mut size),
            fmi2Status::Error,
            "{what}"
        );
        assert_eq!(
            (f.fmi2SerializeFMUstate)(n, state, null_mut(), 0),
            fmi2Status::Error,
            "{what}"
        );
        assert_eq!(
            (f.fmi2DeSerializeFMUstate)(n, null(), 0, &mut state),
            fmi2Status::Error,
            "{what}"
        );
        assert_eq!(
            (f.fmi2GetDirectionalDerivative)(n, null(), 0, null(), 0, null(), null_mut()),
            fmi2Status::Error,
            "{what}"
        );
        assert_eq!(
            (f.fmi2SetRealInputDerivatives)(n, null(), 0, null(), null()),
            fmi2Status::Error,
            "{what}"
        );
        assert_eq!(
            (f.fmi2GetRealOutputDerivatives)(n, null(), 0, null(), null_mut()),
            fmi2Status::Error,
            "{what}"
        );
        assert_eq!((f.fmi2DoStep)(n, 0.0, 1e-3, 0), fmi2Status::Error, "{what}");
        assert_eq!((f.fmi2CancelStep)(n), fmi2Status::Error, "{what}");
        assert_eq!(
            (f.fmi2GetStatus)(n, fmi2StatusKind::DoStepStatus, &mut status),
            fmi2Status::Error,
            "{what}"
        );
        assert_eq!(
            (f.fmi2GetRealStatus)(n, fmi2StatusKind::LastSuccessfulTime, &mut x),
            fmi2Status::Error,
            "{what}"
        );
        assert_eq!(
            (f.fmi2GetIntegerStatus)(n, fmi2StatusKind::DoStepStatus, &mut i),
            fmi2Status::Error,
            "{what}"
        );
        assert_eq!(
            (f.fmi2GetBooleanStatus)(n, fmi2StatusKind::Terminated, &mut b),
            fmi2Status::Error,
            "{what}"
        );
        assert_eq!(
            (f.fmi2GetStringStatus)(n, fmi2StatusKind::PendingStatus, &mut s),
            fmi2Status::Error,
            "{what}"
        );
        // The Model Exchange functions.
        let mut v = [0.0; 16];
        let mut info = fmi2EventInfo::default();
        let (mut enter, mut stop) = (0, 0);
        let me = [
            (f.fmi2EnterEventMode)(n),
            (f.fmi2NewDiscreteStates)(n, &mut info),
            (f.fmi2EnterContinuousTimeMode)(n),
            (f.fmi2CompletedIntegratorStep)(n, 1, &mut enter, &mut stop),
            (f.fmi2SetTime)(n, 0.0),
            (f.fmi2SetContinuousStates)(n, v.as_ptr(), 1),
            (f.fmi2GetDerivatives)(n, v.as_mut_ptr(), 1),
            (f.fmi2GetEventIndicators)(n, v.as_mut_ptr(), 1),
            (f.fmi2GetContinuousStates)(n, v.as_mut_ptr(), 1),
            (f.fmi2GetNominalsOfContinuousStates)(n, v.as_mut_ptr(), 1),
        ];
        assert_eq!(me, [fmi2Status::Error; 10], "{what}: Model Exchange");
        assert_eq!(v, [0.0; 16], "{what}: nothing written");
        (f.fmi2FreeInstance)(n);
    }
}

/// `fmi2GetFMUstate` into a new state, required to be OK.
pub fn get_state(fmu: &Fmu, inst: &Instance) -> fmi2FMUstate {
    let mut s: fmi2FMUstate = null_mut();
    // SAFETY: valid out-pointer.
    assert_eq!(
        unsafe { (fmu.f.fmi2GetFMUstate)(inst.c, &mut s) },
        fmi2Status::OK
    );
    assert!(!s.is_null());
    s
}

/// `fmi2SetFMUstate`.
pub fn set_state(fmu: &Fmu, inst: &Instance, s: fmi2FMUstate) -> fmi2Status {
    // SAFETY: `s` came from fmi2GetFMUstate or is deliberately foreign.
    unsafe { (fmu.f.fmi2SetFMUstate)(inst.c, s) }
}

/// `fmi2FreeFMUstate`, required to be OK and to clear the handle.
pub fn free_state(fmu: &Fmu, inst: &Instance, mut s: fmi2FMUstate) {
    // SAFETY: `s` came from fmi2GetFMUstate.
    assert_eq!(
        unsafe { (fmu.f.fmi2FreeFMUstate)(inst.c, &mut s) },
        fmi2Status::OK
    );
    assert!(s.is_null());
}

/// The serialized bytes of `s`.
pub fn serialize(fmu: &Fmu, inst: &Instance, s: fmi2FMUstate) -> Vec<u8> {
    let mut size = 0usize;
    // SAFETY: valid pointers; the buffer has the size the FMU asked for.
    unsafe {
        assert_eq!(
            (fmu.f.fmi2SerializedFMUstateSize)(inst.c, s, &mut size),
            fmi2Status::OK
        );
        let mut bytes = vec![0u8; size];
        assert_eq!(
            (fmu.f.fmi2SerializeFMUstate)(inst.c, s, bytes.as_mut_ptr().cast(), size),
            fmi2Status::OK
        );
        bytes
    }
}

/// `fmi2DeSerializeFMUstate` of `bytes` into `*s`.
pub fn deserialize(fmu: &Fmu, inst: &Instance, bytes: &[u8], s: &mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: `bytes` has `bytes.len()` elements; `s` is a valid out-pointer.
    unsafe { (fmu.f.fmi2DeSerializeFMUstate)(inst.c, bytes.as_ptr().cast(), bytes.len(), s) }
}

/// `f64::from_bits` of a hex-float text as Python's `float.hex()` writes it (the recorded
/// outputs of `tests/data/state_v*.json`).
pub fn from_hex(s: &str) -> f64 {
    let neg = s.starts_with('-');
    let s = s.trim_start_matches('-').trim_start_matches("0x");
    let (mantissa, exp) = s.split_once('p').unwrap();
    let (int, frac) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    let mut m = u64::from_str_radix(int, 16).unwrap() as f64;
    let mut scale = 1.0 / 16.0;
    for c in frac.chars() {
        m += c.to_digit(16).unwrap() as f64 * scale;
        scale /= 16.0;
    }
    let x = m * 2f64.powi(exp.parse().unwrap());
    if neg {
        -x
    } else {
        x
    }
}

/// The strings of the flat list `"key": [...]` in the small JSON files of `tests/data`.
pub fn json_list(json: &str, key: &str) -> Vec<String> {
    let at = json.find(&format!("\"{key}\": [")).unwrap();
    let body = &json[at..];
    let body = &body[body.find('[').unwrap() + 1..body.find(']').unwrap()];
    body.split(',')
        .map(|s| s.trim().trim_matches('"').to_string())
        .filter(|s| !s.is_empty())
        .collect()
}
