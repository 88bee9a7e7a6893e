//! Bad input through the FMI 3.0 C API, as `bad_input.rs` and `boundary.rs` do for FMI 2.0:
//! every refusal returns fmi3Error with a logged reason, changes nothing, and never crashes.
//! Both FMUs are loaded in one process (an SSP importer's situation): an instance of one FMU,
//! or of the other FMI version of the same binary, is refused by every function.

use std::ptr::{null, null_mut};

use fmi_sys::fmi3::*;
use fmu_tests::fmi3::{default_fmu3_path, pilot_fmu3_path, Fmu3, Instance3};
use fmu_tests::{default_fmu_path, Fmu};

fn load(path: std::path::PathBuf) -> Fmu3 {
    Fmu3::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn initialized<'a>(fmu: &'a Fmu3, name: &str) -> Instance3<'a> {
    let inst = fmu.instantiate(name, false).expect("instantiate");
    inst.initialize(0.0).expect("initialize");
    inst
}

/// Outputs, inputs and parameters as bits, to check that a refused call changed nothing.
fn snapshot(fmu: &Fmu3, inst: &Instance3) -> Vec<u64> {
    [
        "steer_angle",
        "steer_rate",
        "load_pressure",
        "flow_rate",
        "yaw_rate",
        "vx",
        "handwheel_cmd",
        "kp",
        "mass",
    ]
    .iter()
    .map(|n| inst.real(fmu.vr(n)).to_bits())
    .chain([inst.real(0).to_bits()])
    .collect()
}

fn last_error(inst: &Instance3) -> String {
    let records = inst.sink.records();
    let r = records.last().expect("a message was logged");
    assert_eq!(r.status.0, fmi3Status::Error.0, "{records:?}");
    assert_eq!(r.category, "logStatusError");
    r.message.clone()
}

/// Calls every FMI 3.0 function that takes an instance with `c` (NULL, or an instance of
/// another FMU or FMI version) and requires fmi3Error from each; fmi3FreeInstance last, which
/// must ignore it.
fn assert_every_call_refused(fmu: &Fmu3, c: fmi3Instance, what: &str) {
    let f = &fmu.f;
    let vr = 1;
    let (mut x, mut i, mut b) = (0.0, 0, false);
    let mut s: fmi3FMUState = null_mut();
    let mut n = 0usize;
    let (mut b1, mut b2, mut b3) = (false, false, false);
    let mut str_: fmi3String = null();
    // SAFETY: `c` is NULL or a live instance of something else; every array is valid for its
    // length. The FMU must refuse the instance before touching anything else.
    let statuses = unsafe {
        [
            (f.fmi3SetDebugLogging)(c, true, 0, null()),
            (f.fmi3EnterInitializationMode)(c, false, 0.0, 0.0, false, 0.0),
            (f.fmi3ExitInitializationMode)(c),
            (f.fmi3EnterEventMode)(c),
            (f.fmi3Terminate)(c),
            (f.fmi3Reset)(c),
            (f.fmi3GetFloat64)(c, &vr, 1, &mut x, 1),
            (f.fmi3GetInt32)(c, &vr, 1, &mut i, 1),
            (f.fmi3GetBoolean)(c, &vr, 1, &mut b, 1),
            (f.fmi3GetString)(c, &vr, 1, &mut str_, 1),
            (f.fmi3SetFloat64)(c, &vr, 1, &x, 1),
            (f.fmi3SetInt32)(c, &vr, 1, &i, 1),
            (f.fmi3SetBoolean)(c, &vr, 1, &b, 1),
            (f.fmi3GetClock)(c, &vr, 1, &mut b),
            (f.fmi3GetFMUState)(c, &mut s),
            (f.fmi3SetFMUState)(c, s),
            (f.fmi3FreeFMUState)(c, &mut s),
            (f.fmi3SerializedFMUStateSize)(c, s, &mut n),
            (f.fmi3SerializeFMUState)(c, s, null_mut(), 0),
            (f.fmi3DeserializeFMUState)(c, null(), 0, &mut s),
            (f.fmi3GetDirectionalDerivative)(c, null(), 0, null(), 0, null(), 0, null_mut(), 0),
            (f.fmi3GetAdjointDerivative)(c, null(), 0, null(), 0, null(), 0, null_mut(), 0),
            (f.fmi3GetOutputDerivatives)(c, null(), 0, null(), null_mut(), 0),
            (f.fmi3DoStep)(c, 0.0, 1e-3, true, &mut b1, &mut b2, &mut b3, &mut x),
            (f.fmi3EnterStepMode)(c),
            (f.fmi3EnterConfigurationMode)(c),
            (f.fmi3GetNumberOfVariableDependencies)(c, vr, &mut n),
            (f.fmi3SetTime)(c, 0.0),
        ]
    };
    for (k, s) in statuses.iter().enumerate() {
        assert_eq!(*s, fmi3Status::Error, "{what}: call {k}");
    }
    // SAFETY: as above; a foreign or NULL pointer is ignored.
    unsafe { (f.fmi3FreeInstance)(c) };
}

#[test]
fn null_instances_and_null_arguments_never_crash() {
    let fmu = load(default_fmu3_path());
    assert_every_call_refused(&fmu, null_mut(), "NULL");
    let inst = initialized(&fmu, "nulls");
    let vr = fmu.vr("vx");
    let mut x = 0.0;
    let f = &fmu.f;
    // SAFETY: deliberately NULL arrays and output arguments; the FMU must refuse them.
    unsafe {
        assert_eq!(
            (f.fmi3GetFloat64)(inst.c, null(), 1, &mut x, 1),
            fmi3Status::Error
        );
        assert_eq!(
            (f.fmi3GetFloat64)(inst.c, &vr, 1, null_mut(), 1),
            fmi3Status::Error
        );
        assert_eq!(
            (f.fmi3SetFloat64)(inst.c, &vr, 1, null(), 1),
            fmi3Status::Error
        );
        assert_eq!(
            (f.fmi3SetDebugLogging)(inst.c, true, 2, null()),
            fmi3Status::Error
        );
        let (mut a, mut b) = (false, false);
        assert_eq!(
            (f.fmi3DoStep)(inst.c, 0.0, 1e-3, true, &mut a, &mut b, null_mut(), &mut x),
            fmi3Status::Error
        );
        assert!(last_error(&inst).contains("earlyReturn is NULL"));
        assert_eq!(
            (f.fmi3DoStep)(inst.c, 0.0, 1e-3, true, &mut a, &mut b, &mut a, null_mut()),
            fmi3Status::Error
        );
        // Empty arrays may be NULL.
        assert_eq!(
            (f.fmi3GetFloat64)(inst.c, null(), 0, null_mut(), 0),
            fmi3Status::OK
        );
    }
    // The refused steps did not step.
    let r = inst.step(0.0, 1e-3);
    assert_eq!((r.status, r.last_successful_time), (fmi3Status::OK, 1e-3));
    assert!(!r.event_handling_needed && !r.terminate_simulation && !r.early_return);
}

#[test]
fn instantiation_refuses_a_wrong_token_event_mode_and_intermediate_variables() {
    let fmu = load(default_fmu3_path());
    let err = fmu
        .instantiate_with("x", "{00000000-0000-0000-0000-000000000000}", false, false)
        .err()
        .expect("NULL for a wrong token");
    assert!(
        err.contains("instantiationToken") && err.contains("does not match"),
        "{err}"
    );
    let err = fmu
        .instantiate_with("x", &fmu.token, true, false)
        .err()
        .expect("NULL");
    assert!(err.contains("hasEventMode"), "{err}");
    for name in ["", "   "] {
        let err = fmu
            .instantiate(name, false)
            .err()
            .expect("NULL for a blank name");
        assert!(err.contains("instanceName"), "{err}");
    }
    let token = std::ffi::CString::new(fmu.token.clone()).unwrap();
    let vr = [fmu.vr("vx")];
    // SAFETY: valid pointers; NULL token and a logger that is NULL are allowed to the caller.
    unsafe {
        let f = fmu.f.fmi3InstantiateCoSimulation;
        let env = null_mut();
        assert!(f(
            c"x".as_ptr(),
            null(),
            null(),
            false,
            false,
            false,
            false,
            null(),
            0,
            env,
            None,
            None
        )
        .is_null());
        assert!(f(
            c"x".as_ptr(),
            token.as_ptr(),
            null(),
            false,
            false,
            false,
            false,
            vr.as_ptr(),
            1,
            env,
            None,
            None
        )
        .is_null());
        // Without a logger the FMU still works; it just cannot tell anything.
        let c = f(
            c"quiet".as_ptr(),
            token.as_ptr(),
            null(),
            false,
            true,
            false,
            true,
            null(),
            0,
            env,
            None,
            None,
        );
        assert!(!c.is_null());
        assert_eq!(
            (fmu.f.fmi3DoStep)(
                c,
                0.0,
                1e-3,
                true,
                null_mut(),
                null_mut(),
                null_mut(),
                null_mut()
            ),
            fmi3Status::Error
        );
        (fmu.f.fmi3FreeInstance)(c);
        (fmu.f.fmi3FreeInstance)(c);
    }
}

#[test]
fn unknown_references_wrong_types_and_wrong_sizes_are_refused_and_change_nothing() {
    let fmu = load(default_fmu3_path());
    let inst = initialized(&fmu, "vr");
    assert_eq!(inst.do_step(0.0, 1e-3), fmi3Status::OK);
    let before = snapshot(&fmu, &inst);
    let f = &fmu.f;
    let (vx, mode) = (fmu.vr("vx"), fmu.vr("steering_mode"));
    let bad = [vx, 9999];
    let mut out = [0.0; 2];
    let mut i = [0i32; 2];
    // SAFETY: arrays of the lengths passed (or longer).
    unsafe {
        assert_eq!(
            (f.fmi3SetFloat64)(inst.c, bad.as_ptr(), 2, [2.0, 1.0].as_ptr(), 2),
            fmi3Status::Error
        );
        assert!(last_error(&inst).contains("9999"));
        assert_eq!(
            (f.fmi3GetFloat64)(inst.c, bad.as_ptr(), 2, out.as_mut_ptr(), 2),
            fmi3Status::Error
        );
        // A Float64 read as Int32, an Int32 written as Float64.
        assert_eq!(
            (f.fmi3GetInt32)(inst.c, &vx, 1, i.as_mut_ptr(), 1),
            fmi3Status::Error
        );
        assert!(last_error(&inst).contains("is a Float64, not a Int32"));
        assert_eq!(
            (f.fmi3SetFloat64)(inst.c, &mode, 1, &1.0, 1),
            fmi3Status::Error
        );
        assert!(last_error(&inst).contains("is a Int32, not a Float64"));
        // Types the FMU has no variable of.
        let mut u8v = [0u8];
        assert_eq!(
            (f.fmi3GetUInt8)(inst.c, &vx, 1, u8v.as_mut_ptr(), 1),
            fmi3Status::Error
        );
        assert!(last_error(&inst).contains("not a UInt8"));
        // nValues ≠ nValueReferences: every variable is a scalar.
        for n in [0, 2, usize::MAX] {
            assert_eq!(
                (f.fmi3GetFloat64)(inst.c, &vx, 1, out.as_mut_ptr(), n),
                fmi3Status::Error
            );
            assert!(last_error(&inst).contains("nValues"));
            assert_eq!(
                (f.fmi3SetFloat64)(inst.c, &vx, 1, [2.0, 2.0].as_ptr(), n),
                fmi3Status::Error
            );
            assert_eq!(
                (f.fmi3SetInt32)(inst.c, &mode, 1, [2, 2].as_ptr(), n),
                fmi3Status::Error
            );
        }
        let mut dd = [0.0; 2];
        let q = fmu.vr("flow_rate");
        assert_eq!(
            (f.fmi3GetDirectionalDerivative)(
                inst.c,
                &q,
                1,
                &vx,
                1,
                [1.0, 1.0].as_ptr(),
                2,
                dd.as_mut_ptr(),
                1
            ),
            fmi3Status::Error
        );
        assert!(last_error(&inst).contains("nSeed"));
        assert_eq!(
            (f.fmi3GetAdjointDerivative)(inst.c, &q, 1, &vx, 1, &1.0, 1, dd.as_mut_ptr(), 2),
            fmi3Status::Error
        );
        assert_eq!(
            (f.fmi3GetOutputDerivatives)(inst.c, &q, 1, &1, dd.as_mut_ptr(), 2),
            fmi3Status::Error
        );
        // time is read, never set.
        assert_eq!(
            (f.fmi3SetFloat64)(inst.c, &0, 1, &5.0, 1),
            fmi3Status::Error
        );
        assert!(last_error(&inst).contains("independent variable"));
    }
    assert_eq!(inst.real(0), 1e-3, "time is readable");
    assert_eq!(snapshot(&fmu, &inst), before);
    assert_eq!(inst.do_step(1e-3, 1e-3), fmi3Status::OK);
}

#[test]
fn non_finite_and_out_of_range_values_and_steps_are_refused() {
    let fmu = load(default_fmu3_path());
    let inst = initialized(&fmu, "range");
    let before = snapshot(&fmu, &inst);
    for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -1.0] {
        assert_eq!(inst.set_real(fmu.vr("vx"), v), fmi3Status::Error);
        assert!(last_error(&inst).contains("vx"));
    }
    assert_eq!(inst.set_int(fmu.vr("steering_mode"), 3), fmi3Status::Error);
    assert_eq!(
        inst.set_real(fmu.vr("mass"), 2e4),
        fmi3Status::Error,
        "fixed after initialization"
    );
    assert!(last_error(&inst).contains("Step Mode"));
    assert_eq!(
        inst.set_real(fmu.vr("steer_angle"), 1.0),
        fmi3Status::Error,
        "an output"
    );
    let q = fmu.vr("flow_rate");
    let vx = fmu.vr("vx");
    let mut d = [0.0];
    // SAFETY: one-element arrays.
    unsafe {
        assert_eq!(
            (fmu.f.fmi3GetDirectionalDerivative)(
                inst.c,
                &q,
                1,
                &vx,
                1,
                &f64::NAN,
                1,
                d.as_mut_ptr(),
                1
            ),
            fmi3Status::Error
        );
        assert!(last_error(&inst).contains("seed"));
    }
    for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert_eq!(inst.do_step(0.0, h), fmi3Status::Error);
        assert!(last_error(&inst).contains("communicationStepSize"));
    }
    assert_eq!(inst.do_step(0.5, 1e-3), fmi3Status::Error);
    assert!(last_error(&inst).contains("currentCommunicationPoint"));
    assert_eq!(snapshot(&fmu, &inst), before);
    // A tunable parameter may be set in Step Mode; a Boolean as any non-zero byte.
    assert_eq!(inst.set_real(fmu.vr("kp"), 2e6), fmi3Status::OK);
    let byte = 7u8;
    let fault = fmu.vr("fault");
    // SAFETY: one one-byte value (deliberately not 0 or 1).
    let s = unsafe { (fmu.f.fmi3SetBoolean)(inst.c, &fault, 1, (&byte as *const u8).cast(), 1) };
    assert_eq!(s, fmi3Status::OK);
    assert!(inst.boolean(fault));
}

#[test]
fn an_instance_of_the_other_fmu_or_of_fmi2_is_refused_by_every_function() {
    let nws = load(default_fmu3_path());
    let pilot = load(pilot_fmu3_path());
    let nws2 = Fmu::load(&default_fmu_path()).unwrap_or_else(|e| panic!("{e}"));
    let a = initialized(&nws, "nws");
    let b = initialized(&pilot, "pilot");
    let old = nws2.instantiate("nws-fmi2", false).unwrap();
    old.initialize(0.0).unwrap();
    assert_every_call_refused(
        &nws,
        b.c,
        "a PilotCommand FMI 3.0 instance given to NoseWheelSteering",
    );
    assert_every_call_refused(
        &pilot,
        a.c,
        "a NoseWheelSteering instance given to PilotCommand",
    );
    assert_every_call_refused(
        &nws,
        old.c,
        "an FMI 2.0 instance given to the FMI 3.0 functions",
    );
    // And the other way round: an FMI 3.0 instance is no FMI 2.0 component.
    // SAFETY: a live instance of the same binary's other interface; it must be refused.
    unsafe {
        assert_eq!(
            (nws2.f.fmi2DoStep)(a.c, 0.0, 1e-3, 1),
            fmi_sys::fmi2Status::Error
        );
        (nws2.f.fmi2FreeInstance)(a.c);
    }
    assert_eq!(a.do_step(0.0, 1e-3), fmi3Status::OK);
    assert_eq!(b.do_step(0.0, 1e-3), fmi3Status::OK);
    assert_eq!(old.do_step(0.0, 1e-3), fmi_sys::fmi2Status::OK);
}

#[test]
fn forged_foreign_and_stale_states_are_refused() {
    let fmu = load(default_fmu3_path());
    let nws2 = Fmu::load(&default_fmu_path()).unwrap_or_else(|e| panic!("{e}"));
    let inst = initialized(&fmu, "states");
    let old = nws2.instantiate("fmi2", false).unwrap();
    old.initialize(0.0).unwrap();
    let f = &fmu.f;
    let mut junk = [0u64; 16];
    let mut fmi2_state: fmi_sys::fmi2FMUstate = null_mut();
    // SAFETY: deliberately foreign, stale and forged states; the FMU must refuse them.
    unsafe {
        assert_eq!(
            (nws2.f.fmi2GetFMUstate)(old.c, &mut fmi2_state),
            fmi_sys::fmi2Status::OK
        );
        for (what, s) in [
            ("junk", junk.as_mut_ptr().cast()),
            ("an FMI 2.0 state", fmi2_state),
            ("an instance", inst.c),
        ] {
            assert_eq!((f.fmi3SetFMUState)(inst.c, s), fmi3Status::Error, "{what}");
            assert!(last_error(&inst).contains("not an FMI 3.0 state"), "{what}");
            let mut p = s;
            assert_eq!(
                (f.fmi3FreeFMUState)(inst.c, &mut p),
                fmi3Status::Error,
                "{what}"
            );
            assert_eq!(p, s, "{what}: left alone");
        }
        let mut s: fmi3FMUState = null_mut();
        assert_eq!((f.fmi3GetFMUState)(inst.c, &mut s), fmi3Status::OK);
        // An FMI 3.0 state is no FMI 2.0 state either.
        assert_eq!(
            (nws2.f.fmi2SetFMUstate)(old.c, s),
            fmi_sys::fmi2Status::Error
        );
        let mut copy = s;
        assert_eq!((f.fmi3FreeFMUState)(inst.c, &mut s), fmi3Status::OK);
        assert!(s.is_null());
        assert_eq!(
            (f.fmi3FreeFMUState)(inst.c, &mut copy),
            fmi3Status::Error,
            "stale copy"
        );
        assert_eq!((f.fmi3SetFMUState)(inst.c, copy), fmi3Status::Error);
        let mut none: fmi3FMUState = null_mut();
        assert_eq!(
            (f.fmi3FreeFMUState)(inst.c, &mut none),
            fmi3Status::OK,
            "NULL is a no-op"
        );
        (nws2.f.fmi2FreeFMUstate)(old.c, &mut fmi2_state);
    }
    // Forged bytes: empty, truncated, corrupted, another FMU's guid.
    let mut s: fmi3FMUState = null_mut();
    let good = unsafe {
        // SAFETY: valid out-pointers and buffer.
        assert_eq!((f.fmi3GetFMUState)(inst.c, &mut s), fmi3Status::OK);
        let mut n = 0usize;
        assert_eq!(
            (f.fmi3SerializedFMUStateSize)(inst.c, s, &mut n),
            fmi3Status::OK
        );
        let mut b = vec![0u8; n];
        assert_eq!(
            (f.fmi3SerializeFMUState)(inst.c, s, b.as_mut_ptr(), n - 1),
            fmi3Status::Error,
            "too small"
        );
        assert_eq!(
            (f.fmi3SerializeFMUState)(inst.c, s, b.as_mut_ptr(), n),
            fmi3Status::OK
        );
        b
    };
    let mut corrupted = good.clone();
    corrupted[good.len() / 2] ^= 0x40;
    let mut version = good.clone();
    version[8] = 9;
    let before = snapshot(&fmu, &inst);
    for (what, bytes, why) in [
        ("empty", Vec::new(), "too few"),
        ("truncated", good[..good.len() - 3].to_vec(), "refused"),
        ("corrupted", corrupted, "checksum"),
        ("version", version, "version"),
        (
            "not ours",
            b"PK\x03\x04 not an FMU state at all".to_vec(),
            "not a serialized",
        ),
    ] {
        let mut out: fmi3FMUState = null_mut();
        // SAFETY: `bytes` has the length passed.
        let st =
            unsafe { (f.fmi3DeserializeFMUState)(inst.c, bytes.as_ptr(), bytes.len(), &mut out) };
        assert_eq!(st, fmi3Status::Error, "{what}");
        assert!(out.is_null(), "{what}");
        assert!(
            last_error(&inst).contains(why),
            "{what}: {}",
            inst.last_message()
        );
    }
    assert_eq!(snapshot(&fmu, &inst), before);
    // SAFETY: the state made above, freed once.
    unsafe { assert_eq!((f.fmi3FreeFMUState)(inst.c, &mut s), fmi3Status::OK) };
}

#[test]
fn steps_past_a_defined_stop_time_are_errors_rounding_is_not() {
    for path in [default_fmu3_path(), pilot_fmu3_path()] {
        let fmu = load(path);
        let inst = fmu.instantiate("stop", false).unwrap();
        assert_eq!(inst.enter_initialization(0.0, Some(1.0)), fmi3Status::OK);
        assert_eq!(inst.exit_initialization(), fmi3Status::OK);
        assert_eq!(inst.do_step(0.0, 0.5), fmi3Status::OK);
        assert_eq!(inst.do_step(0.5, 0.5), fmi3Status::OK);
        // FMI 3.0, fmi3EnterInitializationMode: computing past stopTime is an error.
        let r = inst.step(1.0, 0.5);
        assert_eq!(r.status, fmi3Status::Error);
        let why = last_error(&inst);
        assert!(
            why.contains("stopTime")
                && why.contains("1.5")
                && why.contains("fmi3EnterInitializationMode"),
            "{why}"
        );
        assert_eq!(r.last_successful_time, 1.0, "the time reached");
        assert_eq!(inst.real(0), 1.0);
    }
    // 1000 steps of 1 ms summed by the importer end a few ulps from 1 s: accepted.
    let fmu = load(default_fmu3_path());
    let inst = fmu.instantiate("rounding", false).unwrap();
    assert_eq!(inst.enter_initialization(0.0, Some(1.0)), fmi3Status::OK);
    assert_eq!(inst.exit_initialization(), fmi3Status::OK);
    let mut t = 0.0;
    for _ in 0..1000 {
        assert_eq!(inst.do_step(t, 1e-3), fmi3Status::OK, "t = {t}");
        t += 1e-3;
    }
    assert!(t != 1.0);
    // A stop time before the start time is refused and changes nothing.
    let inst = fmu.instantiate("backwards", false).unwrap();
    assert_eq!(inst.enter_initialization(2.0, Some(1.0)), fmi3Status::Error);
    assert!(last_error(&inst).contains("fmi3False"));
    assert_eq!(inst.enter_initialization(0.0, Some(1.0)), fmi3Status::OK);
}

#[test]
fn a_discarded_step_leaves_the_fmu_as_before_in_step_mode() {
    // With integrator = 0 and max_internal_step = 5 s the RK4 integration of the ~1000 rad/s loop is unstable and
    // overflows within a few 50 s steps; the step that would overflow is discarded. FMI 3.0:
    // the FMU is then as before the call (no stepFailed state) and may try a shorter step.
    let fmu = load(default_fmu3_path());
    let inst = fmu.instantiate("discard", true).unwrap();
    assert_eq!(inst.enter_initialization(0.0, None), fmi3Status::OK);
    assert_eq!(inst.set_int(fmu.vr("integrator"), 0), fmi3Status::OK);
    assert_eq!(
        inst.set_real(fmu.vr("max_internal_step"), 5.0),
        fmi3Status::OK
    );
    assert_eq!(inst.set_real(fmu.vr("handwheel_cmd"), 0.1), fmi3Status::OK);
    assert_eq!(inst.exit_initialization(), fmi3Status::OK);
    let mut t = 0.0;
    let mut discarded = None;
    for _ in 0..50 {
        let r = inst.step(t, 50.0);
        match r.status {
            fmi3Status::OK | fmi3Status::Warning => t += 50.0,
            fmi3Status::Discard => {
                discarded = Some(r);
                break;
            }
            s => panic!("{s:?}: {:?}", inst.sink.records()),
        }
    }
    let r = discarded.expect("a discarded step");
    assert_eq!(r.last_successful_time, t);
    let records = inst.sink.records();
    let last = records.last().unwrap();
    assert_eq!(
        (last.status.0, last.category.as_str()),
        (fmi3Status::Discard.0, "logStatusDiscard")
    );
    assert_eq!(inst.real(0), t, "time is where the step started");
    let angle = inst.real(fmu.vr("steer_angle"));
    assert!(angle.is_finite());
    // Still in Step Mode: a shorter step is allowed, and so is terminating.
    let s = inst.do_step(t, 1e-3);
    assert!(matches!(s, fmi3Status::OK | fmi3Status::Discard), "{s:?}");
    assert_eq!(inst.terminate(), fmi3Status::OK);
}

#[test]
fn an_absurd_category_count_is_refused_without_allocating() {
    let fmu = load(default_fmu3_path());
    let inst = initialized(&fmu, "categories");
    let one = [c"logEvents".as_ptr()];
    // SAFETY: the counts are deliberately far larger than the array; refused by the count.
    unsafe {
        for n in [1usize << 31, usize::MAX] {
            assert_eq!(
                (fmu.f.fmi3SetDebugLogging)(inst.c, true, n, one.as_ptr()),
                fmi3Status::Error
            );
            assert!(last_error(&inst).contains("nCategories"));
        }
        let bogus = [c"logNothing".as_ptr()];
        assert_eq!(
            (fmu.f.fmi3SetDebugLogging)(inst.c, true, 1, bogus.as_ptr()),
            fmi3Status::Error
        );
        assert_eq!(
            (fmu.f.fmi3SetDebugLogging)(inst.c, true, 1, one.as_ptr()),
            fmi3Status::OK
        );
    }
    // logEvents on: engaging castor is reported through the FMI 3.0 logger.
    inst.sink.clear();
    assert_eq!(inst.set_boolean(fmu.vr("fault"), true), fmi3Status::OK);
    assert_eq!(inst.do_step(0.0, 1e-3), fmi3Status::OK);
    let records = inst.sink.records();
    assert_eq!(records.len(), 1, "{records:?}");
    assert_eq!(records[0].category, "logEvents");
    assert!(records[0].message.contains("castor engaged"));
}
