//! The FMI 2.0 Co-Simulation calling sequence, table-driven: every function that takes an
//! instance is called, with valid arguments, on a fresh instance in every reachable state of the
//! standard's state machine, and the result is checked against the standard's table of allowed
//! calls (FMI 2.0, section 4.2.4 "State Machine of Calling Sequence from Master to Slave").
//! The table below is written from the standard, independently of the FMU's own table in
//! `fmu-runtime/src/state_machine.rs`, so that a wrong entry there shows up here.
//!
//! Which states of the standard's machine this FMU can be driven into, and how:
//!
//! - `instantiated`: after `fmi2Instantiate` (and after `fmi2Reset`).
//! - `initializationMode`: after `fmi2SetupExperiment` and `fmi2EnterInitializationMode`.
//! - `stepComplete`: after `fmi2ExitInitializationMode`, and after every OK step.
//! - `stepFailed`: after an `fmi2DoStep` that returned `fmi2Discard`. The FMU discards a step
//!   that would make a state non-finite (docs/model.md, "Integration"). With the fixed
//!   parameters `integrator` = 0 (the fixed RK4 substeps; the error-controlled one follows
//!   the stability limit by itself) and `max_internal_step` = 5 s set in initialization mode,
//!   RK4 is far outside its stability region for the ~1000 rad/s steering loop, and with a
//!   steer command the state overflows within a few 50 s steps; the step that would overflow
//!   is discarded.
//! - `terminated`: after `fmi2Terminate`.
//! - `stepInProgress` and `stepCanceled`: unreachable. This FMU steps synchronously
//!   (`canRunAsynchronuously="false"`): `fmi2DoStep` never returns `fmi2Pending`, so no step is
//!   ever in progress and `fmi2CancelStep` never has a step to cancel.
//! - `error`: unreachable by design. The standard lets an FMU go to `error` once a call returned
//!   `fmi2Error`; this FMU refuses a forbidden call or a bad argument with `fmi2Error` and a
//!   logged reason *without changing anything* (`fmu-runtime/src/guard.rs` logs and returns;
//!   `fmu-runtime/src/instance.rs` never sets `FmuState::Error`), so the instance stays where it
//!   was and remains usable (checked by `refused_calls_leave_the_state_unchanged`). Being more
//!   permissive than `error` requires is harmless to a master that follows the standard.
//! - `fatal`: entered only when a function body panics (the guard catches the unwind at the C
//!   boundary and marks the instance fatal). No call through the C API, valid or not, is meant
//!   to panic, so a test cannot drive an instance there; its column is in the table for
//!   completeness but not exercised.

mod common;

use std::ffi::CStr;
use std::ptr::null_mut;

use common::{exit_init, fmu, free_instance, setup_and_enter, start_value};
use fmi_sys::*;
use fmu_tests::{Fmu, Instance, LogRecord};

/// The states of the standard's Co-Simulation state machine, in the table's column order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
}

use State::*;

/// The table's columns.
const COLUMNS: [State; 9] = [
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
];

/// The states this FMU can be driven into (see the module documentation for the others).
const REACHABLE: [State; 5] = [
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
];

impl State {
    /// The state's name as the standard writes it.
    fn name(self) -> &'static str {
        match self {
            Instantiated => "instantiated",
            InitializationMode => "initializationMode",
            StepComplete => "stepComplete",
            StepInProgress => "stepInProgress",
            StepFailed => "stepFailed",
            StepCanceled => "stepCanceled",
            Terminated => "terminated",
            Error => "error",
            Fatal => "fatal",
        }
    }
}

/// Every FMI 2.0 Co-Simulation function that takes an instance and returns a status.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Call {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

/// The standard's table of allowed calls per state, for the functions that take an instance:
/// `x` where the standard allows the call, `.` where it does not. Summary of the rules:
///
/// - logging can be switched in every state of a live instance except `fatal`;
/// - the experiment is set up and initialization entered only in `instantiated`, and left only
///   from `initializationMode`;
/// - `fmi2Terminate` ends a simulation that has been initialized and is not busy: after a
///   completed or a failed step;
/// - `fmi2Reset` (like `fmi2FreeInstance`) is allowed in every state except while a step is in
///   progress and in `fatal`;
/// - variables are read once initialization has been entered, in every later state except
///   while a step is in progress (and never in `fatal`);
/// - variables are written in `instantiated`, `initializationMode` and `stepComplete` (which
///   variables in which state is a second, per-variable rule; the test sets inputs, which are
///   writable in all three);
/// - the FMU-state functions (get, set, free, size, serialize, deserialize) are allowed wherever
///   `fmi2Reset` is;
/// - directional derivatives are available wherever variables can be read;
/// - input derivatives are set wherever variables can be written; output derivatives are read
///   once a step has been computed: in `stepComplete`, `stepFailed`, `stepCanceled`,
///   `terminated` and `error`;
/// - `fmi2DoStep` only in `stepComplete`; `fmi2CancelStep` only in `stepInProgress`;
/// - the status queries in `stepComplete`, `stepInProgress`, `stepFailed` and `terminated`.
///
/// The `stepInProgress`, `stepCanceled` and `fatal` columns are not exercised (unreachable, see
/// above); `stepCanceled` for `fmi2Terminate` and the status queries is as the FMI project's
/// Reference FMUs read the standard (not allowed).
#[rustfmt::skip]
const TABLE: &[(Call, &str)] = &[
    //                                     inst init comp prog fail canc term err  fatal
    (Call::SetDebugLogging,               "x    x    x    x    x    x    x    x    ."),
    (Call::SetupExperiment,               "x    .    .    .    .    .    .    .    ."),
    (Call::EnterInitializationMode,       "x    .    .    .    .    .    .    .    ."),
    (Call::ExitInitializationMode,        ".    x    .    .    .    .    .    .    ."),
    (Call::Terminate,                     ".    .    x    .    x    .    .    .    ."),
    (Call::Reset,                         "x    x    x    .    x    x    x    x    ."),
    (Call::GetReal,                       ".    x    x    .    x    x    x    x    ."),
    (Call::GetInteger,                    ".    x    x    .    x    x    x    x    ."),
    (Call::GetBoolean,                    ".    x    x    .    x    x    x    x    ."),
    (Call::GetString,                     ".    x    x    .    x    x    x    x    ."),
    (Call::SetReal,                       "x    x    x    .    .    .    .    .    ."),
    (Call::SetInteger,                    "x    x    x    .    .    .    .    .    ."),
    (Call::SetBoolean,                    "x    x    x    .    .    .    .    .    ."),
    (Call::SetString,                     "x    x    x    .    .    .    .    .    ."),
    (Call::GetFMUstate,                   "x    x    x    .    x    x    x    x    ."),
    (Call::SetFMUstate,                   "x    x    x    .    x    x    x    x    ."),
    (Call::FreeFMUstate,                  "x    x    x    .    x    x    x    x    ."),
    (Call::SerializedFMUstateSize,        "x    x    x    .    x    x    x    x    ."),
    (Call::SerializeFMUstate,             "x    x    x    .    x    x    x    x    ."),
    (Call::DeSerializeFMUstate,           "x    x    x    .    x    x    x    x    ."),
    (Call::GetDirectionalDerivative,      ".    x    x    .    x    x    x    x    ."),
    (Call::SetRealInputDerivatives,       "x    x    x    .    .    .    .    .    ."),
    (Call::GetRealOutputDerivatives,      ".    .    x    .    x    x    x    x    ."),
    (Call::DoStep,                        ".    .    x    .    .    .    .    .    ."),
    (Call::CancelStep,                    ".    .    .    x    .    .    .    .    ."),
    (Call::GetStatus,                     ".    .    x    x    x    .    x    .    ."),
    (Call::GetRealStatus,                 ".    .    x    x    x    .    x    .    ."),
    (Call::GetIntegerStatus,              ".    .    x    x    x    .    x    .    ."),
    (Call::GetBooleanStatus,              ".    .    x    x    x    .    x    .    ."),
    (Call::GetStringStatus,               ".    .    x    x    x    .    x    .    ."),
];

/// `fmi2FreeInstance` returns nothing, so it is not in `TABLE`; the standard allows it in
/// these states (the same as `fmi2Reset`). It is checked for not crashing in every state.
const FREE_INSTANCE_ALLOWED: &str = "x    x    x    .    x    x    x    x    .";

/// Whether the marks `row` allow `state`.
fn marks_allow(row: &str, state: State) -> bool {
    let marks: Vec<&str> = row.split_whitespace().collect();
    assert_eq!(marks.len(), COLUMNS.len(), "row {row:?}");
    let i = COLUMNS.iter().position(|s| *s == state).unwrap();
    match marks[i] {
        "x" => true,
        "." => false,
        m => panic!("bad mark {m:?} in row {row:?}"),
    }
}

/// Whether the standard allows `call` in `state`.
fn allowed(call: Call, state: State) -> bool {
    let rows: Vec<&str> = TABLE
        .iter()
        .filter(|(c, _)| *c == call)
        .map(|(_, r)| *r)
        .collect();
    assert_eq!(rows.len(), 1, "{call:?} must have exactly one row");
    marks_allow(rows[0], state)
}

impl Call {
    /// The C name of the function.
    fn c_name(self) -> String {
        format!("fmi2{self:?}")
    }

    /// Whether this is one of the `fmi2Get*Status` queries.
    fn is_status_query(self) -> bool {
        matches!(
            self,
            Call::GetStatus
                | Call::GetRealStatus
                | Call::GetIntegerStatus
                | Call::GetBooleanStatus
                | Call::GetStringStatus
        )
    }
}

/// Value references of the variables the calls use.
struct Vrs {
    vx: fmi2ValueReference,
    handwheel_cmd: fmi2ValueReference,
    steering_mode: fmi2ValueReference,
    fault: fmi2ValueReference,
    kp: fmi2ValueReference,
    max_internal_step: fmi2ValueReference,
    integrator: fmi2ValueReference,
    steer_angle: fmi2ValueReference,
    slip_angle_nose: fmi2ValueReference,
}

impl Vrs {
    fn of(fmu: &Fmu) -> Vrs {
        Vrs {
            vx: fmu.vr("vx"),
            handwheel_cmd: fmu.vr("handwheel_cmd"),
            steering_mode: fmu.vr("steering_mode"),
            fault: fmu.vr("fault"),
            kp: fmu.vr("kp"),
            max_internal_step: fmu.vr("max_internal_step"),
            integrator: fmu.vr("integrator"),
            steer_angle: fmu.vr("steer_angle"),
            slip_angle_nose: fmu.vr("slip_angle_nose"),
        }
    }
}

/// A fresh instance brought to a state, with its current communication time.
struct Reached<'a> {
    inst: Instance<'a>,
    time: f64,
}

/// A fresh instance of `fmu` in `state` (one of `REACHABLE`).
fn reach<'a>(fmu: &'a Fmu, v: &Vrs, state: State, name: &str, logging_on: bool) -> Reached<'a> {
    let inst = fmu
        .instantiate(name, logging_on)
        .unwrap_or_else(|e| panic!("{e}"));
    if state == Instantiated {
        return Reached { inst, time: 0.0 };
    }
    setup_and_enter(&inst, 0.0);
    if state == InitializationMode {
        return Reached { inst, time: 0.0 };
    }
    if state == StepFailed {
        // A fixed parameter, so set before initialization ends; and a command, so that the
        // unstable integration has something to amplify.
        assert_eq!(inst.set_integer(v.integrator, 0), fmi2Status::OK);
        assert_eq!(inst.set_real(v.max_internal_step, 5.0), fmi2Status::OK);
        assert_eq!(inst.set_real(v.handwheel_cmd, 0.1), fmi2Status::OK);
    }
    exit_init(&inst);
    match state {
        StepComplete => Reached { inst, time: 0.0 },
        Terminated => {
            assert_eq!(inst.terminate(), fmi2Status::OK);
            Reached { inst, time: 0.0 }
        }
        StepFailed => {
            let h = 50.0;
            let mut t = 0.0;
            for _ in 0..50 {
                match inst.do_step(t, h) {
                    fmi2Status::OK | fmi2Status::Warning => t += h,
                    fmi2Status::Discard => return Reached { inst, time: t },
                    s => panic!(
                        "fmi2DoStep({t}, {h}) returned {s:?}: {:?}",
                        inst.sink.records()
                    ),
                }
            }
            panic!(
                "no fmi2Discard after 50 steps of {h} s with integrator 0, max_internal_step = 5 s"
            );
        }
        s => panic!("state {s:?} is not reachable"),
    }
}

/// What a call did: its status and the messages it logged.
struct Outcome {
    status: fmi2Status,
    log: Vec<LogRecord>,
    /// Why valid arguments could not be prepared, if they could not.
    note: Option<String>,
}

/// Clears `inst`'s log, runs `f` (the call under test) and collects its status and messages.
fn observe(inst: &Instance<'_>, f: impl FnOnce() -> fmi2Status) -> Outcome {
    inst.sink.clear();
    let status = f();
    Outcome {
        status,
        log: inst.sink.records(),
        note: None,
    }
}

/// An FMU state of `inst` itself (`fmi2GetFMUstate`), or NULL if the FMU does not give one.
fn own_state(inst: &Instance<'_>) -> fmi2FMUstate {
    let mut s: fmi2FMUstate = null_mut();
    // SAFETY: `s` is a valid out-pointer for one FMU state.
    let status = unsafe { (inst.fmu.f.fmi2GetFMUstate)(inst.c, &mut s) };
    if status == fmi2Status::OK {
        s
    } else {
        null_mut()
    }
}

/// Frees an FMU state that `inst` created (no-op for NULL).
fn free_state(inst: &Instance<'_>, s: &mut fmi2FMUstate) {
    if !s.is_null() {
        // SAFETY: `*s` was created by this FMU for `inst` and is freed once; the FMU sets it
        // to NULL.
        unsafe { (inst.fmu.f.fmi2FreeFMUstate)(inst.c, s) };
        *s = null_mut();
    }
}

/// A second instance of the same FMU in `stepComplete` (after a few steps), with an FMU state
/// and its serialized bytes, for `fmi2SetFMUstate` and `fmi2DeSerializeFMUstate`.
struct Donor<'a> {
    inst: Instance<'a>,
    state: fmi2FMUstate,
    bytes: Vec<fmi2Byte>,
    /// Why there is no state or no bytes, if so.
    problem: Option<String>,
}

impl<'a> Donor<'a> {
    fn new(fmu: &'a Fmu, v: &Vrs) -> Donor<'a> {
        let inst = fmu.instantiate("donor", false).unwrap();
        inst.initialize(0.0).unwrap();
        assert_eq!(inst.set_real(v.handwheel_cmd, 0.05), fmi2Status::OK);
        for k in 0..10 {
            assert_eq!(inst.do_step(f64::from(k) * 1e-3, 1e-3), fmi2Status::OK);
        }
        let mut donor = Donor {
            inst,
            state: null_mut(),
            bytes: Vec::new(),
            problem: None,
        };
        let f = &fmu.f;
        let c = donor.inst.c;
        // SAFETY: `donor.state` and `size` are valid out-pointers; `bytes` has `size` elements.
        unsafe {
            let s = (f.fmi2GetFMUstate)(c, &mut donor.state);
            if s != fmi2Status::OK {
                donor.state = null_mut();
                donor.problem = Some(format!(
                    "the donor's fmi2GetFMUstate returned {s:?}: {}",
                    messages(&donor.inst.sink.records())
                ));
                return donor;
            }
            let mut size = 0usize;
            let s = (f.fmi2SerializedFMUstateSize)(c, donor.state, &mut size);
            if s != fmi2Status::OK {
                donor.problem = Some(format!(
                    "the donor's fmi2SerializedFMUstateSize returned {s:?}"
                ));
                return donor;
            }
            let mut bytes = vec![0 as fmi2Byte; size];
            let s = (f.fmi2SerializeFMUstate)(c, donor.state, bytes.as_mut_ptr(), size);
            if s != fmi2Status::OK {
                donor.problem = Some(format!("the donor's fmi2SerializeFMUstate returned {s:?}"));
                return donor;
            }
            donor.bytes = bytes;
        }
        donor
    }
}

impl Drop for Donor<'_> {
    fn drop(&mut self) {
        free_state(&self.inst, &mut self.state);
    }
}

/// The messages of `log`, joined for assertion texts.
fn messages(log: &[LogRecord]) -> String {
    log.iter()
        .map(|r| format!("[{:?} {}] {}", r.status, r.category, r.message))
        .collect::<Vec<_>>()
        .join(" | ")
}

/// Calls `call` on `r.inst` with valid arguments and returns what it did. Arguments that need
/// an FMU state of the instance itself are prepared before the log is cleared, and what the
/// call creates (an FMU state) is released after its messages were collected.
fn invoke(call: Call, r: &Reached<'_>, v: &Vrs, donor: &Donor<'_>) -> Outcome {
    let inst = &r.inst;
    let f = &inst.fmu.f;
    let c = inst.c;
    match call {
        Call::SetDebugLogging => {
            let cats = [c"logEvents".as_ptr(), c"logStatusError".as_ptr()];
            // SAFETY: two NUL-terminated category names.
            observe(inst, || unsafe {
                (f.fmi2SetDebugLogging)(c, fmi2True, cats.len(), cats.as_ptr())
            })
        }
        Call::SetupExperiment => observe(inst, || {
            // SAFETY: `c` is a live instance; no other argument is a pointer.
            unsafe { (f.fmi2SetupExperiment)(c, fmi2False, 0.0, 0.0, fmi2True, 20.0) }
        }),
        Call::EnterInitializationMode => observe(inst, || {
            // SAFETY: `c` is a live instance.
            unsafe { (f.fmi2EnterInitializationMode)(c) }
        }),
        Call::ExitInitializationMode => observe(inst, || {
            // SAFETY: `c` is a live instance.
            unsafe { (f.fmi2ExitInitializationMode)(c) }
        }),
        Call::Terminate => observe(inst, || {
            // SAFETY: `c` is a live instance.
            unsafe { (f.fmi2Terminate)(c) }
        }),
        Call::Reset => observe(inst, || {
            // SAFETY: `c` is a live instance.
            unsafe { (f.fmi2Reset)(c) }
        }),
        Call::GetReal => {
            let mut out = [f64::NAN];
            // SAFETY: one value reference and room for one value.
            observe(inst, || unsafe {
                (f.fmi2GetReal)(c, &v.vx, 1, out.as_mut_ptr())
            })
        }
        Call::GetInteger => {
            let mut out = [0];
            // SAFETY: one value reference and room for one value.
            observe(inst, || unsafe {
                (f.fmi2GetInteger)(c, &v.steering_mode, 1, out.as_mut_ptr())
            })
        }
        Call::GetBoolean => {
            let mut out = [0];
            // SAFETY: one value reference and room for one value.
            observe(inst, || unsafe {
                (f.fmi2GetBoolean)(c, &v.fault, 1, out.as_mut_ptr())
            })
        }
        Call::GetString => {
            // The FMU has no String variables: nvr = 0 is the valid call.
            let mut out: [fmi2String; 1] = [std::ptr::null()];
            // SAFETY: nvr = 0, so neither array is read or written.
            observe(inst, || unsafe {
                (f.fmi2GetString)(c, std::ptr::null(), 0, out.as_mut_ptr())
            })
        }
        Call::SetReal => {
            // An input: the per-variable rule allows it in every state where SetReal is.
            let value = [2.5];
            // SAFETY: one value reference and one value.
            observe(inst, || unsafe {
                (f.fmi2SetReal)(c, &v.vx, 1, value.as_ptr())
            })
        }
        Call::SetInteger => {
            let value = [1];
            // SAFETY: one value reference and one value.
            observe(inst, || unsafe {
                (f.fmi2SetInteger)(c, &v.steering_mode, 1, value.as_ptr())
            })
        }
        Call::SetBoolean => {
            let value = [fmi2False];
            // SAFETY: one value reference and one value.
            observe(inst, || unsafe {
                (f.fmi2SetBoolean)(c, &v.fault, 1, value.as_ptr())
            })
        }
        Call::SetString => {
            let value: [fmi2String; 1] = [c"".as_ptr()];
            // SAFETY: nvr = 0, so neither array is read.
            observe(inst, || unsafe {
                (f.fmi2SetString)(c, std::ptr::null(), 0, value.as_ptr())
            })
        }
        Call::GetFMUstate => {
            let mut s: fmi2FMUstate = null_mut();
            // SAFETY: `s` is a valid out-pointer.
            let out = observe(inst, || unsafe { (f.fmi2GetFMUstate)(c, &mut s) });
            if out.status != fmi2Status::OK {
                s = null_mut();
            }
            free_state(inst, &mut s);
            out
        }
        Call::SetFMUstate => {
            let mut out = observe(inst, || {
                // SAFETY: `donor.state` is NULL or a live state of another instance of the
                // same FMU, which the standard allows to be set.
                unsafe { (f.fmi2SetFMUstate)(c, donor.state) }
            });
            out.note = donor.problem.clone();
            out
        }
        Call::FreeFMUstate => {
            let mut s = own_state(inst);
            let had_state = !s.is_null();
            // SAFETY: `s` is a state of this instance (or NULL); the FMU frees it and sets the
            // pointer to NULL.
            let mut out = observe(inst, || unsafe { (f.fmi2FreeFMUstate)(c, &mut s) });
            if out.status != fmi2Status::OK && had_state {
                // Not freed by the call under test: do not leak it. (Never reached when the
                // FMU works; `free_state` would be refused in the same way.)
                free_state(inst, &mut s);
            }
            if !had_state {
                out.note = Some("fmi2GetFMUstate gave no state to free".into());
            }
            out
        }
        Call::SerializedFMUstateSize => {
            let mut s = own_state(inst);
            let mut size = 0usize;
            // SAFETY: `s` is a state of this instance (or NULL); `size` is a valid out-pointer.
            let mut out = observe(inst, || unsafe {
                (f.fmi2SerializedFMUstateSize)(c, s, &mut size)
            });
            if s.is_null() {
                out.note = Some("fmi2GetFMUstate gave no state to measure".into());
            }
            free_state(inst, &mut s);
            out
        }
        Call::SerializeFMUstate => {
            let mut s = own_state(inst);
            let mut size = 0usize;
            // SAFETY: `s` is a state of this instance (or NULL); `size` is a valid out-pointer.
            unsafe { (f.fmi2SerializedFMUstateSize)(c, s, &mut size) };
            let mut bytes = vec![0 as fmi2Byte; size.max(1)];
            // SAFETY: `bytes` has room for `size` bytes.
            let mut out = observe(inst, || unsafe {
                (f.fmi2SerializeFMUstate)(c, s, bytes.as_mut_ptr(), size)
            });
            if s.is_null() {
                out.note = Some("fmi2GetFMUstate gave no state to serialize".into());
            }
            free_state(inst, &mut s);
            out
        }
        Call::DeSerializeFMUstate => {
            let mut s: fmi2FMUstate = null_mut();
            let bytes = if donor.bytes.is_empty() {
                vec![0 as fmi2Byte; 1]
            } else {
                donor.bytes.clone()
            };
            // SAFETY: `bytes` holds `donor.bytes.len()` bytes; `s` is a valid out-pointer
            // (NULL: the FMU allocates a new state).
            let mut out = observe(inst, || unsafe {
                (f.fmi2DeSerializeFMUstate)(c, bytes.as_ptr(), donor.bytes.len(), &mut s)
            });
            if out.status != fmi2Status::OK {
                s = null_mut();
            }
            free_state(inst, &mut s);
            out.note = donor.problem.clone();
            out
        }
        Call::GetDirectionalDerivative => {
            let (unknown, known, seed) = ([v.slip_angle_nose], [v.vx], [1.0]);
            let mut out = [f64::NAN];
            // SAFETY: one unknown, one known, one seed and room for one result.
            observe(inst, || unsafe {
                (f.fmi2GetDirectionalDerivative)(
                    c,
                    unknown.as_ptr(),
                    1,
                    known.as_ptr(),
                    1,
                    seed.as_ptr(),
                    out.as_mut_ptr(),
                )
            })
        }
        Call::SetRealInputDerivatives => {
            let (vr, order, value) = ([v.handwheel_cmd], [1], [0.01]);
            // SAFETY: one value reference, one order and one value.
            observe(inst, || unsafe {
                (f.fmi2SetRealInputDerivatives)(c, vr.as_ptr(), 1, order.as_ptr(), value.as_ptr())
            })
        }
        Call::GetRealOutputDerivatives => {
            let (vr, order) = ([v.steer_angle], [1]);
            let mut out = [f64::NAN];
            // SAFETY: one value reference, one order and room for one value.
            observe(inst, || unsafe {
                (f.fmi2GetRealOutputDerivatives)(
                    c,
                    vr.as_ptr(),
                    1,
                    order.as_ptr(),
                    out.as_mut_ptr(),
                )
            })
        }
        Call::DoStep => observe(inst, || {
            // SAFETY: `c` is a live instance; no other argument is a pointer.
            unsafe { (f.fmi2DoStep)(c, r.time, 1e-3, fmi2True) }
        }),
        Call::CancelStep => observe(inst, || {
            // SAFETY: `c` is a live instance.
            unsafe { (f.fmi2CancelStep)(c) }
        }),
        Call::GetStatus => {
            let mut out = fmi2Status::Pending;
            // SAFETY: room for one value.
            observe(inst, || unsafe {
                (f.fmi2GetStatus)(c, fmi2StatusKind::DoStepStatus, &mut out)
            })
        }
        Call::GetRealStatus => {
            let mut out = f64::NAN;
            // SAFETY: room for one value.
            observe(inst, || unsafe {
                (f.fmi2GetRealStatus)(c, fmi2StatusKind::LastSuccessfulTime, &mut out)
            })
        }
        Call::GetIntegerStatus => {
            let mut out = 0;
            // SAFETY: room for one value.
            observe(inst, || unsafe {
                (f.fmi2GetIntegerStatus)(c, fmi2StatusKind::DoStepStatus, &mut out)
            })
        }
        Call::GetBooleanStatus => {
            let mut out = -1;
            // SAFETY: room for one value.
            observe(inst, || unsafe {
                (f.fmi2GetBooleanStatus)(c, fmi2StatusKind::Terminated, &mut out)
            })
        }
        Call::GetStringStatus => {
            let mut out: fmi2String = std::ptr::null();
            // SAFETY: room for one value.
            observe(inst, || unsafe {
                (f.fmi2GetStringStatus)(c, fmi2StatusKind::PendingStatus, &mut out)
            })
        }
    }
}

/// Every function of `TABLE`, in table order.
fn all_calls() -> Vec<Call> {
    TABLE.iter().map(|(c, _)| *c).collect()
}

/// One checked case of the table.
struct Case {
    call: Call,
    state: State,
    allowed: bool,
    outcome: Outcome,
}

/// Runs every function in every reachable state, each on a fresh instance.
fn run_table(fmu: &Fmu) -> Vec<Case> {
    let v = Vrs::of(fmu);
    let donor = Donor::new(fmu, &v);
    let mut cases = Vec::new();
    for state in REACHABLE {
        for call in all_calls() {
            let name = format!("{}-{}", call.c_name(), state.name());
            let r = reach(fmu, &v, state, &name, false);
            let outcome = invoke(call, &r, &v, &donor);
            cases.push(Case {
                call,
                state,
                allowed: allowed(call, state),
                outcome,
            });
        }
    }
    cases
}

/// The phrase the FMU's calling-sequence refusal contains.
const SEQUENCE_REFUSAL: &str = "is not allowed in state";

fn describe(case: &Case) -> String {
    let note = case
        .outcome
        .note
        .as_ref()
        .map(|n| format!(" (note: {n})"))
        .unwrap_or_default();
    format!(
        "{} in {}: {:?}; log: {}{note}",
        case.call.c_name(),
        case.state.name(),
        case.outcome.status,
        messages(&case.outcome.log)
    )
}

#[test]
fn the_table_has_one_row_per_function_and_a_mark_per_state() {
    assert_eq!(TABLE.len(), 30);
    for (call, row) in TABLE {
        assert_eq!(
            TABLE.iter().filter(|(c, _)| c == call).count(),
            1,
            "{call:?}"
        );
        for state in COLUMNS {
            marks_allow(row, state);
        }
    }
    for state in COLUMNS {
        marks_allow(FREE_INSTANCE_ALLOWED, state);
    }
    // Spot checks of the standard's rules that a master relies on most.
    assert!(allowed(Call::DoStep, StepComplete) && !allowed(Call::DoStep, StepFailed));
    assert!(allowed(Call::GetReal, StepFailed) && !allowed(Call::GetReal, Instantiated));
    assert!(allowed(Call::Terminate, StepFailed) && !allowed(Call::Terminate, Terminated));
    assert!(allowed(Call::Reset, Terminated) && !allowed(Call::Reset, Fatal));
}

#[test]
fn forbidden_calls_return_error_and_log_the_call_and_the_state() {
    let fmu = fmu();
    let cases = run_table(&fmu);
    let forbidden: Vec<&Case> = cases.iter().filter(|c| !c.allowed).collect();
    assert!(forbidden.len() > 40, "{} forbidden cases", forbidden.len());
    let wrong: Vec<String> = forbidden
        .iter()
        .filter(|case| {
            let (name, state) = (case.call.c_name(), case.state.name());
            let logged = case.outcome.log.iter().any(|r| {
                r.status == fmi2Status::Error
                    && r.category == "logStatusError"
                    && r.message.contains(&name)
                    && r.message.contains(state)
            });
            case.outcome.status != fmi2Status::Error || !logged
        })
        .map(|c| describe(c))
        .collect();
    assert!(
        wrong.is_empty(),
        "{} of {} calls the standard forbids were not refused with fmi2Error and a message \
         naming the call and the state:\n  {}",
        wrong.len(),
        forbidden.len(),
        wrong.join("\n  ")
    );
}

#[test]
fn allowed_calls_are_never_refused_by_the_call_sequence() {
    let fmu = fmu();
    let cases = run_table(&fmu);
    let wrong: Vec<String> = cases
        .iter()
        .filter(|c| c.allowed)
        .filter(|c| {
            c.outcome
                .log
                .iter()
                .any(|r| r.message.contains(SEQUENCE_REFUSAL))
        })
        .map(describe)
        .collect();
    assert!(
        wrong.is_empty(),
        "{} calls the standard allows were refused as out of sequence:\n  {}",
        wrong.len(),
        wrong.join("\n  ")
    );
}

#[test]
fn allowed_calls_with_valid_arguments_succeed() {
    let fmu = fmu();
    let cases = run_table(&fmu);
    let wrong: Vec<String> = cases
        .iter()
        .filter(|c| c.allowed)
        .filter(|c| {
            let s = c.outcome.status;
            let ok = s == fmi2Status::OK
                // A status kind that does not apply to a query may be answered with Discard
                // (FMI 2.0: "fmi2Discard is returned also if the slave is not able to return
                // the required status information").
                || (c.call.is_status_query() && s == fmi2Status::Discard);
            !ok
        })
        .map(describe)
        .collect();
    assert!(
        wrong.is_empty(),
        "{} calls the standard allows, made with valid arguments, did not succeed:\n  {}",
        wrong.len(),
        wrong.join("\n  ")
    );
}

#[test]
fn step_failed_is_reached_by_a_discarded_step_and_behaves_as_the_standard_says() {
    let fmu = fmu();
    let v = Vrs::of(&fmu);
    // With logging on, so that the fmi2Discard (category logStatusDiscard) reaches the logger.
    let r = reach(&fmu, &v, StepFailed, "step-failed", true);
    let inst = &r.inst;
    eprintln!(
        "stepFailed reached: fmi2Discard for the step from t = {} s",
        r.time
    );
    let discard = inst.sink.records();
    let last = discard.last().expect("the discarded step was logged");
    assert_eq!(last.status, fmi2Status::Discard, "{}", messages(&discard));
    assert!(last.message.contains("fmi2DoStep"), "{}", last.message);
    let mut step_status = fmi2Status::Pending;
    // SAFETY: room for one value.
    let s =
        unsafe { (fmu.f.fmi2GetStatus)(inst.c, fmi2StatusKind::DoStepStatus, &mut step_status) };
    assert_eq!((s, step_status), (fmi2Status::OK, fmi2Status::Discard));
    // The time of the last completed communication point is where the failed step started.
    let (s, t) = common::last_successful_time(inst);
    assert_eq!((s, t), (fmi2Status::OK, r.time));
    // Outputs can still be read, stepping on is refused, and the simulation can be terminated.
    let _ = inst.real(v.steer_angle);
    assert_eq!(inst.do_step(r.time, 1e-3), fmi2Status::Error);
    assert_eq!(inst.terminate(), fmi2Status::OK);
}

#[test]
fn free_instance_is_safe_in_every_reachable_state() {
    let fmu = fmu();
    let v = Vrs::of(&fmu);
    for logging_on in [false, true] {
        for state in REACHABLE {
            assert!(marks_allow(FREE_INSTANCE_ALLOWED, state));
            let r = reach(
                &fmu,
                &v,
                state,
                &format!("free-{}", state.name()),
                logging_on,
            );
            free_instance(r.inst);
        }
    }
    // The library is still healthy: a new instance runs.
    let inst = fmu.instantiate("after-frees", false).unwrap();
    inst.initialize(0.0).unwrap();
    assert_eq!(inst.do_step(0.0, 1e-3), fmi2Status::OK);
}

#[test]
fn terminate_then_free_instance_is_always_safe() {
    let fmu = fmu();
    let v = Vrs::of(&fmu);
    for state in REACHABLE {
        let r = reach(
            &fmu,
            &v,
            state,
            &format!("term-free-{}", state.name()),
            true,
        );
        let s = r.inst.terminate();
        if allowed(Call::Terminate, state) {
            assert_eq!(s, fmi2Status::OK, "{}", messages(&r.inst.sink.records()));
        } else {
            assert_eq!(s, fmi2Status::Error, "fmi2Terminate in {}", state.name());
        }
        free_instance(r.inst);
    }
}

#[test]
fn reset_returns_to_instantiated_with_start_values() {
    let fmu = fmu();
    let v = Vrs::of(&fmu);
    let (vx0, kp0, cmd0) = (
        start_value(&fmu, "vx"),
        start_value(&fmu, "kp"),
        start_value(&fmu, "handwheel_cmd"),
    );
    assert_eq!(
        (vx0, kp0, cmd0),
        (3.0, 1e6, 0.0),
        "the interface's start values"
    );

    let inst = fmu.instantiate("reset", false).unwrap();
    inst.initialize(0.0).unwrap();
    assert_eq!(inst.set_real(v.vx, 2.0), fmi2Status::OK);
    assert_eq!(inst.set_real(v.kp, 2e6), fmi2Status::OK);
    assert_eq!(
        inst.set_real(v.handwheel_cmd, 3.0 * common::DEG),
        fmi2Status::OK
    );
    for k in 0..200 {
        assert_eq!(inst.do_step(f64::from(k) * 1e-3, 1e-3), fmi2Status::OK);
    }
    assert_eq!(inst.real(v.vx), 2.0);
    assert_eq!(inst.real(v.kp), 2e6);
    assert!(inst.real(v.steer_angle) > 0.5 * common::DEG);

    // SAFETY: `inst.c` is live.
    assert_eq!(unsafe { (fmu.f.fmi2Reset)(inst.c) }, fmi2Status::OK);

    // Back in instantiated: reading and stepping are refused as out of sequence...
    inst.sink.clear();
    let mut out = [f64::NAN];
    // SAFETY: one value reference and room for one value.
    let s = unsafe { (fmu.f.fmi2GetReal)(inst.c, &v.vx, 1, out.as_mut_ptr()) };
    assert_eq!(s, fmi2Status::Error);
    assert_eq!(inst.do_step(0.2, 1e-3), fmi2Status::Error);
    let log = messages(&inst.sink.records());
    assert!(
        log.contains("fmi2GetReal is not allowed in state instantiated")
            && log.contains("fmi2DoStep is not allowed in state instantiated"),
        "{log}"
    );
    // ...and the experiment can be set up and initialization entered again.
    setup_and_enter(&inst, 0.0);
    assert_eq!(inst.real(v.vx), vx0);
    assert_eq!(inst.real(v.kp), kp0);
    assert_eq!(inst.real(v.handwheel_cmd), cmd0);
    exit_init(&inst);
    assert_eq!(common::last_successful_time(&inst), (fmi2Status::OK, 0.0));
    for name in [
        "steer_angle",
        "steer_rate",
        "peak_load_pressure",
        "peak_flow_rate",
    ] {
        assert_eq!(inst.real(fmu.vr(name)), 0.0, "{name} after reset");
    }

    // The reset instance runs exactly like a new one.
    let fresh = fmu.instantiate("fresh", false).unwrap();
    fresh.initialize(0.0).unwrap();
    let outputs: Vec<fmi2ValueReference> = common::real_output_names(&fmu)
        .iter()
        .map(|n| fmu.vr(n))
        .collect();
    for k in 0..500 {
        if k == 100 {
            for i in [&inst, &fresh] {
                assert_eq!(
                    i.set_real(v.handwheel_cmd, 2.0 * common::DEG),
                    fmi2Status::OK
                );
            }
        }
        let t = f64::from(k) * 1e-3;
        assert_eq!(inst.do_step(t, 1e-3), fmi2Status::OK);
        assert_eq!(fresh.do_step(t, 1e-3), fmi2Status::OK);
    }
    let (mut a, mut b) = (vec![0.0; outputs.len()], vec![0.0; outputs.len()]);
    assert_eq!(inst.get_reals(&outputs, &mut a), fmi2Status::OK);
    assert_eq!(fresh.get_reals(&outputs, &mut b), fmi2Status::OK);
    let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a), bits(&b), "reset instance vs new instance");
}

#[test]
fn reset_from_every_reachable_state_gives_instantiated() {
    let fmu = fmu();
    let v = Vrs::of(&fmu);
    for state in REACHABLE {
        let r = reach(&fmu, &v, state, &format!("reset-{}", state.name()), false);
        // SAFETY: `r.inst.c` is live.
        let s = unsafe { (fmu.f.fmi2Reset)(r.inst.c) };
        assert_eq!(s, fmi2Status::OK, "fmi2Reset in {}", state.name());
        // Only instantiated allows fmi2SetupExperiment and fmi2EnterInitializationMode.
        setup_and_enter(&r.inst, 0.0);
        assert_eq!(r.inst.real(v.vx), 3.0);
        assert_eq!(
            r.inst.real(v.max_internal_step),
            1e-4,
            "after {}",
            state.name()
        );
        exit_init(&r.inst);
        assert_eq!(r.inst.do_step(0.0, 1e-3), fmi2Status::OK);
    }
}

#[test]
fn refused_calls_leave_the_state_unchanged() {
    // Why `error` is not reachable: a refused call (bad argument, or out of sequence) changes
    // nothing, so the instance is still in the state it was in, not in `error`.
    let fmu = fmu();
    let v = Vrs::of(&fmu);
    let r = reach(&fmu, &v, StepComplete, "refusals", false);
    let inst = &r.inst;
    assert_eq!(
        inst.set_real(v.vx, -1.0),
        fmi2Status::Error,
        "vx below its min"
    );
    assert_eq!(inst.do_step(5.0, 1e-3), fmi2Status::Error, "wrong time");
    // SAFETY: `inst.c` is live.
    let s = unsafe { (fmu.f.fmi2EnterInitializationMode)(inst.c) };
    assert_eq!(s, fmi2Status::Error, "out of sequence");
    // Still stepComplete: DoStep (allowed there only) works, and the refused value is not set.
    assert_eq!(inst.do_step(0.0, 1e-3), fmi2Status::OK);
    assert_eq!(inst.real(v.vx), 3.0);
    let log = inst.sink.records();
    assert_eq!(log.len(), 3, "one reason per refusal: {}", messages(&log));
    assert!(log.iter().all(|r| r.status == fmi2Status::Error));
}

#[test]
fn debug_logging_accepts_all_categories_none_and_log_all() {
    // Besides the category list of the table test: an empty list (all), off, and logAll.
    let fmu = fmu();
    let v = Vrs::of(&fmu);
    let r = reach(&fmu, &v, StepComplete, "logging", false);
    assert_eq!(
        common::set_debug_logging(&r.inst, true, &[]),
        fmi2Status::OK
    );
    assert_eq!(
        common::set_debug_logging(&r.inst, false, &[]),
        fmi2Status::OK
    );
    let all: [&CStr; 1] = [c"logAll"];
    assert_eq!(
        common::set_debug_logging(&r.inst, true, &all),
        fmi2Status::OK
    );
}
