//! What the shipped FMUs log, through the C API (docs/fmi.md, "Logging"):
//!
//! - `loggingOn = fmi2True` and no `fmi2SetDebugLogging`: model events (`logEvents`) and the
//!   reasons of warnings, discards and errors; not the trace of every call (`logCalls`). An
//!   importer that instantiates with logging on — libcosim does, through FMI Library — gets a
//!   handful of lines for a whole run, not one per call.
//! - `logCalls` only when the importer names it, or `logAll`, or calls `fmi2SetDebugLogging`
//!   with `loggingOn = fmi2True` and no categories (FMI 2.0: then all debug messages).
//! - `loggingOn = fmi2False`: no events, still the reasons of warnings, discards and errors.
//!
//! Each scenario counts what the logger received against the calls the test made.

mod common;

use std::cell::Cell;
use std::ffi::CStr;

use common::{set_debug_logging, DEG};
use fmi_sys::*;
use fmu_tests::{default_fmu_path, pilot_fmu_path, Fmu, Instance, LogRecord};

fn load(path: std::path::PathBuf) -> Fmu {
    Fmu::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// How `fmi2SetDebugLogging` is called after `fmi2Instantiate`, if at all.
#[derive(Clone, Copy)]
enum Debug<'a> {
    /// Not called.
    NotCalled,
    /// `fmi2SetDebugLogging(fmi2True, n, categories)`.
    On(&'a [&'a CStr]),
}

/// What one scenario logged, by category, and how many FMI calls it made after the
/// `fmi2SetDebugLogging` call (or after `fmi2Instantiate`).
#[derive(Debug, Default)]
struct Counts {
    calls_made: usize,
    events: usize,
    warnings: usize,
    discards: usize,
    errors: usize,
    call_trace: usize,
    other: Vec<LogRecord>,
}

fn count(records: Vec<LogRecord>, calls_made: usize) -> Counts {
    let mut c = Counts {
        calls_made,
        ..Counts::default()
    };
    for r in records {
        match r.category.as_str() {
            "logEvents" => c.events += 1,
            "logStatusWarning" => c.warnings += 1,
            "logStatusDiscard" => c.discards += 1,
            "logStatusError" => c.errors += 1,
            "logCalls" => c.call_trace += 1,
            _ => c.other.push(r),
        }
    }
    c
}

/// 300 steps of 1 ms of NoseWheelSteering with two mode events (rudder pedals at step 50,
/// free castor at step 100), one refused value (an error) and a speed above the critical speed
/// (one warning) at step 150.
fn nws_scenario(fmu: &Fmu, logging_on: bool, debug: Debug) -> Counts {
    let inst = fmu.instantiate("logging", logging_on).unwrap();
    if let Debug::On(categories) = debug {
        assert_eq!(
            set_debug_logging(&inst, true, categories),
            fmi2Status::OK,
            "{:?}",
            inst.sink.records()
        );
    }
    let calls = Cell::new(0);
    let call = |s: fmi2Status| {
        calls.set(calls.get() + 1);
        s
    };
    inst.sink.clear();
    let f = &fmu.f;
    // SAFETY: `inst.c` is a live instance; no other argument is a pointer.
    unsafe {
        assert_eq!(
            call((f.fmi2SetupExperiment)(inst.c, 0, 0.0, 0.0, 0, 0.0)),
            fmi2Status::OK
        );
        assert_eq!(
            call((f.fmi2EnterInitializationMode)(inst.c)),
            fmi2Status::OK
        );
        assert_eq!(call((f.fmi2ExitInitializationMode)(inst.c)), fmi2Status::OK);
    }
    let (mode, fault, vx, pedal) = (
        fmu.vr("steering_mode"),
        fmu.vr("fault"),
        fmu.vr("vx"),
        fmu.vr("pedal_cmd"),
    );
    for k in 0..300 {
        match k {
            50 => {
                assert_eq!(call(inst.set_real(pedal, 2.0 * DEG)), fmi2Status::OK);
                assert_eq!(call(inst.set_integer(mode, 2)), fmi2Status::OK);
            }
            100 => assert_eq!(call(inst.set_boolean(fault, true)), fmi2Status::OK),
            150 => {
                assert_eq!(call(inst.set_real(vx, -1.0)), fmi2Status::Error);
                assert_eq!(call(inst.set_real(vx, 5.0)), fmi2Status::OK);
            }
            _ => {}
        }
        let want = if k == 150 {
            fmi2Status::Warning
        } else {
            fmi2Status::OK
        };
        assert_eq!(
            call(inst.do_step(f64::from(k) * 1e-3, 1e-3)),
            want,
            "k = {k}"
        );
    }
    assert_eq!(call(inst.terminate()), fmi2Status::OK);
    count(inst.sink.records(), calls.get())
}

#[test]
fn logging_on_logs_events_warnings_and_errors_not_every_call() {
    let fmu = load(default_fmu_path());
    let c = nws_scenario(&fmu, true, Debug::NotCalled);
    assert_eq!(c.call_trace, 0, "{c:?}");
    assert_eq!(c.events, 2, "the two mode changes: {c:?}");
    assert_eq!((c.warnings, c.errors), (1, 1), "{c:?}");
    assert!(c.other.is_empty(), "{c:?}");
    assert!(c.calls_made > 300);
}

#[test]
fn a_step_discarded_with_logging_on_is_logged_in_its_category() {
    let fmu = load(default_fmu_path());
    let inst = fmu.instantiate("discard", true).unwrap();
    inst.enter_initialization(0.0).unwrap();
    // As in call_sequence.rs: the fixed RK4 substeps (integrator 0) far outside its stability region overflows, and the step
    // that would overflow is discarded.
    assert_eq!(inst.set_integer(fmu.vr("integrator"), 0), fmi2Status::OK);
    assert_eq!(
        inst.set_real(fmu.vr("max_internal_step"), 5.0),
        fmi2Status::OK
    );
    assert_eq!(inst.set_real(fmu.vr("handwheel_cmd"), 0.1), fmi2Status::OK);
    assert_eq!(inst.exit_initialization(), fmi2Status::OK);
    let mut t = 0.0;
    let mut discarded = false;
    for _ in 0..50 {
        match inst.do_step(t, 50.0) {
            fmi2Status::OK | fmi2Status::Warning => t += 50.0,
            fmi2Status::Discard => {
                discarded = true;
                break;
            }
            s => panic!("{s:?}: {:?}", inst.sink.records()),
        }
    }
    assert!(discarded, "no fmi2Discard: {:?}", inst.sink.records());
    let c = count(inst.sink.records(), 0);
    assert_eq!(c.discards, 1, "{c:?}");
    assert_eq!(c.call_trace, 0, "{c:?}");
}

#[test]
fn log_calls_only_when_named() {
    let fmu = load(default_fmu_path());
    // logCalls alone: one line per call, and no events (not named); the reasons of warnings
    // and errors are delivered whatever is enabled.
    let c = nws_scenario(&fmu, true, Debug::On(&[c"logCalls"]));
    assert_eq!(c.call_trace, c.calls_made, "{c:?}");
    assert_eq!(c.events, 0, "{c:?}");
    assert_eq!((c.warnings, c.errors), (1, 1), "{c:?}");
    // logAll and the empty list: everything.
    for (what, debug) in [
        ("logAll", Debug::On(&[c"logAll"])),
        ("no categories", Debug::On(&[])),
    ] {
        let c = nws_scenario(&fmu, true, debug);
        assert_eq!(c.call_trace, c.calls_made, "{what}: {c:?}");
        assert_eq!((c.events, c.warnings, c.errors), (2, 1, 1), "{what}: {c:?}");
    }
    // loggingOn = false and then logCalls named: the importer's word counts.
    let c = nws_scenario(&fmu, false, Debug::On(&[c"logCalls", c"logEvents"]));
    assert_eq!((c.call_trace, c.events), (c.calls_made, 2), "{c:?}");
}

#[test]
fn logging_off_keeps_the_reasons_of_warnings_and_errors_only() {
    let fmu = load(default_fmu_path());
    let c = nws_scenario(&fmu, false, Debug::NotCalled);
    assert_eq!((c.call_trace, c.events), (0, 0), "{c:?}");
    assert_eq!((c.warnings, c.errors), (1, 1), "{c:?}");
}

#[test]
fn pilot_command_with_logging_on_is_silent_for_a_whole_run() {
    let fmu = load(pilot_fmu_path());
    let inst: Instance = fmu.instantiate("pilot-logging", true).unwrap();
    inst.initialize(0.0).unwrap();
    let outs = [fmu.vr("handwheel_cmd"), fmu.vr("pedal_cmd")];
    let mut x = [0.0; 2];
    for k in 0..20_000 {
        assert_eq!(inst.do_step(f64::from(k) * 1e-3, 1e-3), fmi2Status::OK);
        assert_eq!(inst.get_reals(&outs, &mut x), fmi2Status::OK);
    }
    assert_eq!(inst.terminate(), fmi2Status::OK);
    assert!(inst.sink.records().is_empty(), "{:?}", inst.sink.records());
    // Named, the trace is there: one line per call.
    let all: [&CStr; 1] = [c"logCalls"];
    assert_eq!(set_debug_logging(&inst, true, &all), fmi2Status::OK);
    inst.sink.clear();
    // SAFETY: `inst.c` is live.
    assert_eq!(unsafe { (fmu.f.fmi2Reset)(inst.c) }, fmi2Status::OK);
    let records = inst.sink.records();
    assert_eq!(records.len(), 1, "{records:?}");
    assert!(records[0].message.contains("fmi2Reset"), "{records:?}");
}
