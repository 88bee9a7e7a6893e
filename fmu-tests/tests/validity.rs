//! Results an engineer can trust, through the C API of the shipped binary with logging off (as
//! FMPy and most masters run it): the validity flags and their warnings, `on_invalid`, the
//! reasons of refused calls, the valve-controlled actuator's bounds, its parameters' refusals,
//! and FMU states of the new format and of the old one (docs/model.md §6, §7; docs/fmi.md).

mod common;

use std::ptr::null_mut;

use common::{
    deserialize, exit_init, from_hex, get_state, json_list, last_successful_time, serialize,
    set_state,
};
use fmi_sys::*;
use fmu_tests::{default_fmu_path, Fmu, Instance, LogRecord};

/// One degree (rad).
const DEG: f64 = std::f64::consts::PI / 180.0;

fn fmu() -> Fmu {
    Fmu::load(&default_fmu_path()).unwrap_or_else(|e| panic!("{e}"))
}

/// An instance in initialization mode with logging off and the given Real and Integer values.
fn configured<'a>(fmu: &'a Fmu, reals: &[(&str, f64)], ints: &[(&str, i32)]) -> Instance<'a> {
    let inst = fmu.instantiate("validity", false).expect("instantiate");
    inst.enter_initialization(0.0).unwrap();
    for (name, v) in reals {
        assert_eq!(inst.set_real(fmu.vr(name), *v), fmi2Status::OK, "{name}");
    }
    for (name, v) in ints {
        assert_eq!(inst.set_integer(fmu.vr(name), *v), fmi2Status::OK, "{name}");
    }
    inst
}

fn warnings(inst: &Instance) -> Vec<LogRecord> {
    inst.sink
        .records()
        .into_iter()
        .filter(|r| r.status == fmi2Status::Warning)
        .collect()
}

fn last_message(inst: &Instance) -> String {
    inst.sink
        .records()
        .last()
        .map(|r| r.message.clone())
        .unwrap_or_default()
}

/// Steps in 1 ms steps from `t` to `t_end`; the status of each step.
fn steps(inst: &Instance, t: f64, t_end: f64) -> Vec<fmi2Status> {
    let k0 = (t / 1e-3).round() as u64;
    let k1 = (t_end / 1e-3).round() as u64;
    (k0..k1)
        .map(|k| inst.do_step(k as f64 * 1e-3, 1e-3))
        .collect()
}

#[test]
fn a_30_degree_step_of_the_paper_actuator_warns_once_with_logging_off() {
    // 30° at 3 m/s needs about 1 240 bar from the ideal torque source: far above the 210 bar
    // supply (the figure). The flag turns on once during the ramp, the step that sees
    // it warns once, the output stays on while the pressure is above the supply.
    let fmu = fmu();
    let inst = configured(&fmu, &[], &[]);
    exit_init(&inst);
    assert!(inst.boolean(fmu.vr("model_valid")));
    assert_eq!(
        inst.set_real(fmu.vr("handwheel_cmd"), 30.0 * DEG),
        fmi2Status::OK
    );
    let statuses = steps(&inst, 0.0, 5.0);
    let warned: Vec<usize> = statuses
        .iter()
        .enumerate()
        .filter(|(_, s)| **s == fmi2Status::Warning)
        .map(|(k, _)| k)
        .collect();
    assert!(statuses
        .iter()
        .all(|s| matches!(*s, fmi2Status::OK | fmi2Status::Warning)));
    let w = warnings(&inst);
    let pressure: Vec<&LogRecord> = w
        .iter()
        .filter(|r| r.message.contains("pressure_above_supply"))
        .collect();
    assert_eq!(pressure.len(), 1, "one message per rising edge: {w:?}");
    assert_eq!(pressure[0].category, "logStatusWarning");
    let m = &pressure[0].message;
    assert!(
        m.contains("t = ") && m.contains("bar > system_pressure = 210.00 bar"),
        "{m}"
    );
    assert!(!warned.is_empty());
    // At 5 s the wheel holds 30°: the pressure is still far above the supply.
    assert!(inst.real(fmu.vr("load_pressure")) > 1000e5);
    assert!(inst.boolean(fmu.vr("pressure_above_supply")));
    assert!(!inst.boolean(fmu.vr("model_valid")));
}

#[test]
fn five_metres_a_second_flags_the_critical_speed_at_initialization() {
    // The linear bicycle model diverges above critical_speed (4.21 m/s with Table 1's data);
    // 5 m/s is an ordinary taxi speed. Flagged from the start, warned at
    // fmi2ExitInitializationMode, with logging off.
    let fmu = fmu();
    let inst = fmu.instantiate("fast", false).unwrap();
    inst.enter_initialization(0.0).unwrap();
    assert_eq!(inst.set_real(fmu.vr("vx"), 5.0), fmi2Status::OK);
    assert_eq!(inst.exit_initialization(), fmi2Status::Warning);
    let m = last_message(&inst);
    assert!(
        m.contains("above_critical_speed") && m.contains("vx = 5.0000 m/s"),
        "{m}"
    );
    assert!(inst.boolean(fmu.vr("above_critical_speed")));
    assert!(!inst.boolean(fmu.vr("model_valid")));
    // Back below it: the flag follows the input at once (it depends on vx algebraically), and
    // after a step at the lower speed it is off.
    assert_eq!(inst.set_real(fmu.vr("vx"), 3.0), fmi2Status::OK);
    assert_eq!(inst.do_step(0.0, 1e-3), fmi2Status::OK);
    assert_eq!(inst.do_step(1e-3, 1e-3), fmi2Status::OK);
    assert!(!inst.boolean(fmu.vr("above_critical_speed")));
    // Up again: a new rising edge, a new warning.
    assert_eq!(inst.set_real(fmu.vr("vx"), 5.0), fmi2Status::OK);
    assert_eq!(inst.do_step(2e-3, 1e-3), fmi2Status::Warning);
}

#[test]
fn on_invalid_1_discards_the_step_and_says_why_with_logging_off() {
    let fmu = fmu();
    let inst = configured(&fmu, &[], &[("on_invalid", 1)]);
    exit_init(&inst);
    assert_eq!(
        inst.set_real(fmu.vr("handwheel_cmd"), 30.0 * DEG),
        fmi2Status::OK
    );
    let saved = get_state(&fmu, &inst);
    let mut t = 0.0;
    let mut discarded = None;
    for k in 0..5000 {
        t = k as f64 * 1e-3;
        match inst.do_step(t, 1e-3) {
            fmi2Status::OK => {}
            fmi2Status::Discard => {
                discarded = Some(last_message(&inst));
                break;
            }
            s => panic!("step {k}: {s:?}"),
        }
    }
    let why = discarded.expect("a step is discarded when the pressure passes the supply");
    assert!(
        why.contains("pressure_above_supply") && why.contains("on_invalid = 1"),
        "{why}"
    );
    // The instance is at the end of the last valid step; the flag is not shown, since the
    // step that would have set it was not taken.
    assert_eq!(last_successful_time(&inst), (fmi2Status::OK, t));
    assert!(inst.real(fmu.vr("load_pressure")).abs() <= 210e5);
    assert!(inst.boolean(fmu.vr("model_valid")));
    // A call the state forbids repeats why the step was discarded.
    assert_eq!(
        inst.set_real(fmu.vr("handwheel_cmd"), 0.0),
        fmi2Status::Error
    );
    let refused = last_message(&inst);
    assert!(
        refused.contains("stepFailed") && refused.contains("pressure_above_supply"),
        "{refused}"
    );
    // Rolled back, the master can go on with a smaller command.
    assert_eq!(set_state(&fmu, &inst, saved), fmi2Status::OK);
    assert_eq!(
        inst.set_real(fmu.vr("handwheel_cmd"), 3.0 * DEG),
        fmi2Status::OK
    );
    assert!(steps(&inst, 0.0, 3.0).iter().all(|s| *s == fmi2Status::OK));
}

#[test]
fn on_invalid_2_refuses_the_step_as_an_error_and_changes_nothing() {
    let fmu = fmu();
    let inst = configured(&fmu, &[], &[("on_invalid", 2)]);
    exit_init(&inst);
    assert_eq!(
        inst.set_real(fmu.vr("handwheel_cmd"), 30.0 * DEG),
        fmi2Status::OK
    );
    let mut refused_at = None;
    for k in 0..5000 {
        let t = k as f64 * 1e-3;
        let before = inst.real(fmu.vr("steer_angle"));
        match inst.do_step(t, 1e-3) {
            fmi2Status::OK => {}
            fmi2Status::Error => {
                assert_eq!(inst.real(fmu.vr("steer_angle")).to_bits(), before.to_bits());
                refused_at = Some(t);
                break;
            }
            s => panic!("step {k}: {s:?}"),
        }
    }
    let t = refused_at.expect("the step is refused");
    let m = last_message(&inst);
    assert!(
        m.contains("pressure_above_supply") && m.contains("on_invalid = 2"),
        "{m}"
    );
    assert_eq!(last_successful_time(&inst), (fmi2Status::OK, t));
}

#[test]
fn on_invalid_refuses_to_start_outside_the_validity() {
    for policy in [1, 2] {
        let fmu = fmu();
        let inst = configured(&fmu, &[("vx", 5.0)], &[("on_invalid", policy)]);
        assert_eq!(inst.exit_initialization(), fmi2Status::Error);
        let m = last_message(&inst);
        assert!(
            m.contains("above_critical_speed") && m.contains("does not start"),
            "{m}"
        );
        // Still in initialization mode: the value can be corrected.
        assert_eq!(inst.set_real(fmu.vr("vx"), 3.0), fmi2Status::OK);
        assert_eq!(inst.exit_initialization(), fmi2Status::OK);
    }
}

#[test]
fn the_valve_actuator_stays_within_its_supply_through_the_c_api() {
    // Model 1, the default 5° step: the installed 53 cm² actuator saturates just below
    // system_pressure - return_pressure (205 bar) and lags; nothing exceeds the valve's
    // capacity at the supply's pressure drop.
    let fmu = fmu();
    let inst = configured(&fmu, &[], &[("hydraulic_model", 1)]);
    exit_init(&inst);
    let ps_pr = 21e6 - 5e5;
    // Q_v at full opening with the whole supply across the lands: 5e-4 sqrt(205/70) m³/s.
    let capacity = 5e-4 * (ps_pr / 7e6f64).sqrt();
    let mut max_error: f64 = 0.0;
    for k in 0..20_000u64 {
        if k == 1000 {
            assert_eq!(
                inst.set_real(fmu.vr("handwheel_cmd"), 5.0 * DEG),
                fmi2Status::OK
            );
        }
        let s = inst.do_step(k as f64 * 1e-3, 1e-3);
        assert!(matches!(s, fmi2Status::OK | fmi2Status::Warning), "{s:?}");
        let pl = inst.real(fmu.vr("load_pressure"));
        assert!(pl.abs() <= ps_pr * (1.0 + 1e-9), "Pl = {pl} Pa at step {k}");
        assert!(inst.real(fmu.vr("flow_rate")).abs() <= capacity * (1.0 + 1e-9));
        let u = inst.real(fmu.vr("valve_opening"));
        assert!((-1.0..=1.0).contains(&u));
        let e = inst.real(fmu.vr("steer_angle_ref")) - inst.real(fmu.vr("steer_angle"));
        max_error = max_error.max(e.abs());
    }
    assert!(!inst.boolean(fmu.vr("pressure_above_supply")));
    // The undersized actuator lags about a degree (fmu-core's tests give 1.075°).
    assert!(
        max_error > 0.8 * DEG && max_error < 1.3 * DEG,
        "{}",
        max_error / DEG
    );
    assert!((inst.real(fmu.vr("steer_angle")) - 5.0 * DEG).abs() < 0.01 * DEG);
    let peak_supply = inst.real(fmu.vr("peak_supply_flow"));
    assert!(peak_supply > 0.0 && peak_supply <= capacity * (1.0 + 1e-9));
    assert!(inst.real(fmu.vr("peak_load_pressure")) <= ps_pr * (1.0 + 1e-9));
}

#[test]
fn bad_valve_and_validity_parameters_are_refused_at_exit_with_their_names() {
    let fmu = fmu();
    // Each refused at fmi2ExitInitializationMode (the XML's bounds let the setter take it, or
    // only the combination is wrong), named with its value; the instance stays in
    // initialization mode and nothing else changed.
    let reals: [(&str, f64); 5] = [
        ("return_pressure", 21e6),
        ("return_pressure", 30e6),
        ("relief_pressure", 20e6),
        ("leakage_coefficient", -1e-13),
        ("system_pressure", 25e6),
    ];
    for (name, value) in reals {
        let inst = configured(&fmu, &[], &[]);
        let s = inst.set_real(fmu.vr(name), value);
        if s == fmi2Status::Error {
            // Outside the XML's own bounds: refused by the setter, naming it.
            assert!(last_message(&inst).contains(name), "{name}");
            continue;
        }
        assert_eq!(
            inst.exit_initialization(),
            fmi2Status::Error,
            "{name} = {value}"
        );
        let m = last_message(&inst);
        assert!(
            m.contains(name) || m.contains("relief_pressure"),
            "{name}: {m}"
        );
    }
    // Non-positive rated flow, rated pressure drop, pressure gain, relief conductance and slip
    // limit are outside the XML's exclusive bounds: the setter refuses them with the name.
    for name in [
        "valve_rated_flow",
        "valve_rated_pressure_drop",
        "pressure_gain",
        "relief_conductance",
        "linear_slip_limit",
    ] {
        for value in [0.0, -1.0] {
            let inst = configured(&fmu, &[], &[]);
            assert_eq!(
                inst.set_real(fmu.vr(name), value),
                fmi2Status::Error,
                "{name}"
            );
            assert!(last_message(&inst).contains(name), "{name}");
        }
    }
    for (name, value) in [
        ("hydraulic_model", 2),
        ("on_invalid", 3),
        ("on_invalid", -1),
    ] {
        let inst = configured(&fmu, &[], &[]);
        assert_eq!(
            inst.set_integer(fmu.vr(name), value),
            fmi2Status::Error,
            "{name}"
        );
        assert!(last_message(&inst).contains(name), "{name}");
    }
}

#[test]
fn a_valve_model_state_round_trips_through_its_bytes_bit_for_bit() {
    let fmu = fmu();
    let inst = configured(
        &fmu,
        &[("supply_flow_limit", 1e-4)],
        &[("hydraulic_model", 1)],
    );
    exit_init(&inst);
    assert_eq!(
        inst.set_real(fmu.vr("handwheel_cmd"), 20.0 * DEG),
        fmi2Status::OK
    );
    steps(&inst, 0.0, 0.5);
    let s = get_state(&fmu, &inst);
    let bytes = serialize(&fmu, &inst, s);
    assert_eq!(
        u32::from_le_bytes(bytes[8..12].try_into().unwrap()),
        3,
        "format 3 (issue 14 added the integrator's controller)"
    );
    steps(&inst, 0.5, 1.5);
    let ahead = inst.real(fmu.vr("steer_angle")).to_bits();
    let other = configured(&fmu, &[], &[]);
    let mut t: fmi2FMUstate = null_mut();
    assert_eq!(deserialize(&fmu, &other, &bytes, &mut t), fmi2Status::OK);
    assert_eq!(set_state(&fmu, &other, t), fmi2Status::OK);
    steps(&other, 0.5, 1.5);
    assert_eq!(other.real(fmu.vr("steer_angle")).to_bits(), ahead);
    assert_eq!(
        other.real(fmu.vr("peak_supply_flow")).to_bits(),
        inst.real(fmu.vr("peak_supply_flow")).to_bits()
    );
}

#[test]
fn a_state_serialized_by_the_format_1_binary_is_still_read() {
    // tests/data/state_v1.{bin,json}: bytes written by the binary of commit 89725de (the last
    // to write format 1) and its outputs at that state and 1 s later. The paper's actuator is
    // bit-identical since, so this binary must reproduce both exactly.
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data");
    let bytes = std::fs::read(format!("{dir}/state_v1.bin")).unwrap();
    let json = std::fs::read_to_string(format!("{dir}/state_v1.json")).unwrap();
    let list = |key: &str| json_list(&json, key);
    let (names, at, later) = (list("outputs"), list("at"), list("later"));
    let fmu = fmu();
    let inst = configured(&fmu, &[], &[]);
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(deserialize(&fmu, &inst, &bytes, &mut s), fmi2Status::OK);
    assert_eq!(set_state(&fmu, &inst, s), fmi2Status::OK);
    for (name, x) in names.iter().zip(&at) {
        assert_eq!(inst.real(fmu.vr(name)), from_hex(x), "{name} at the state");
    }
    steps(&inst, 1.5, 2.5);
    for (name, x) in names.iter().zip(&later) {
        assert_eq!(inst.real(fmu.vr(name)), from_hex(x), "{name} 1 s later");
    }
    // The earlier build's GUID is accepted with the format it wrote, never with this build's.
    // (This build writes format 3 since issue 14.)
    let mut forged = bytes.clone();
    forged[8..12].copy_from_slice(&3u32.to_le_bytes());
    let n = forged.len() - 8;
    let sum = forged[..n].iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    });
    forged[n..].copy_from_slice(&sum.to_le_bytes());
    let mut f: fmi2FMUstate = null_mut();
    assert_eq!(deserialize(&fmu, &inst, &forged, &mut f), fmi2Status::Error);
    assert!(last_message(&inst).contains("belongs to the FMU with guid"));
}
