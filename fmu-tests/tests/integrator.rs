//! The error-controlled integrator through the C API of the shipped binary, with logging off
//! (docs/model.md §8): its parameters' refusals, a step it cannot take within the tolerance,
//! its agreement with the fixed-substep RK4, and its determinism across FMU states and their
//! bytes (format 3 carries the step-size controller).

mod common;

use std::ptr::null_mut;

use common::{deserialize, exit_init, get_state, serialize, set_state};
use fmi_sys::*;
use fmu_tests::{default_fmu_path, Fmu, Instance};

/// One degree (rad).
const DEG: f64 = std::f64::consts::PI / 180.0;

fn fmu() -> Fmu {
    Fmu::load(&default_fmu_path()).unwrap_or_else(|e| panic!("{e}"))
}

/// An instance in initialization mode with logging off.
fn configuring(fmu: &Fmu) -> Instance<'_> {
    let inst = fmu.instantiate("integrator", false).expect("instantiate");
    inst.enter_initialization(0.0).unwrap();
    inst
}

fn last_message(inst: &Instance) -> String {
    inst.sink
        .records()
        .last()
        .map(|r| r.message.clone())
        .unwrap_or_default()
}

/// Steps in 1 ms steps from `t` to `t_end` with the 5° command from 1 s; all must be OK.
fn steps(fmu: &Fmu, inst: &Instance, t: f64, t_end: f64) {
    let k0 = (t / 1e-3).round() as u64;
    let k1 = (t_end / 1e-3).round() as u64;
    for k in k0..k1 {
        if k == 1000 {
            assert_eq!(
                inst.set_real(fmu.vr("handwheel_cmd"), 5.0 * DEG),
                fmi2Status::OK
            );
        }
        let s = inst.do_step(k as f64 * 1e-3, 1e-3);
        assert!(
            s == fmi2Status::OK || s == fmi2Status::Warning,
            "step at {k} ms: {s:?} {}",
            last_message(inst)
        );
    }
}

#[test]
fn integrator_1_is_the_default_and_its_parameters_are_in_the_interface() {
    let fmu = fmu();
    for (name, unit) in [
        ("integrator", None),
        ("rel_tol", None),
        ("abs_tol", None),
        ("min_step", Some("s")),
        ("max_step", Some("s")),
    ] {
        let v = fmu
            .md
            .variables
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("{name} in modelDescription.xml"));
        assert_eq!(v.causality, fmi_interface::Causality::Parameter, "{name}");
        assert_eq!(v.unit.as_deref(), unit, "{name}");
    }
    let inst = configuring(&fmu);
    exit_init(&inst);
    let (s, v) = common::get_integer(&inst, fmu.vr("integrator"));
    assert_eq!((s, v), (fmi2Status::OK, 1));
}

#[test]
fn bad_tolerances_steps_and_integrators_are_refused_with_their_names() {
    let fmu = fmu();
    // Out of range: refused by the setter, the value unchanged, with the name (logging off).
    for (name, value) in [
        ("rel_tol", 0.0),
        ("rel_tol", -1e-9),
        ("rel_tol", f64::NAN),
        ("abs_tol", 0.0),
        ("abs_tol", f64::INFINITY),
        ("min_step", 0.0),
        ("max_step", -1e-3),
    ] {
        let inst = configuring(&fmu);
        let before = inst.real(fmu.vr(name));
        assert_eq!(inst.set_real(fmu.vr(name), value), fmi2Status::Error);
        assert!(last_message(&inst).contains(name), "{name}");
        assert_eq!(inst.real(fmu.vr(name)).to_bits(), before.to_bits());
    }
    for value in [2, -1] {
        let inst = configuring(&fmu);
        assert_eq!(
            inst.set_integer(fmu.vr("integrator"), value),
            fmi2Status::Error
        );
        assert!(last_message(&inst).contains("integrator"));
    }
    // Each valid alone, refused together at fmi2ExitInitializationMode.
    let inst = configuring(&fmu);
    assert_eq!(inst.set_real(fmu.vr("min_step"), 1e-2), fmi2Status::OK);
    assert_eq!(inst.set_real(fmu.vr("max_step"), 1e-3), fmi2Status::OK);
    assert_eq!(inst.exit_initialization(), fmi2Status::Error);
    let msg = last_message(&inst);
    assert!(
        msg.contains("min_step") && msg.contains("max_step"),
        "{msg}"
    );
}

#[test]
fn a_step_that_cannot_meet_the_tolerance_above_min_step_is_discarded_with_a_message() {
    let fmu = fmu();
    let inst = configuring(&fmu);
    for (name, v) in [("rel_tol", 1e-14), ("abs_tol", 1e-14), ("min_step", 1e-4)] {
        assert_eq!(inst.set_real(fmu.vr(name), v), fmi2Status::OK);
    }
    exit_init(&inst);
    steps(&fmu, &inst, 0.0, 0.5);
    let before = inst.real(fmu.vr("steer_angle")).to_bits();
    assert_eq!(
        inst.set_real(fmu.vr("handwheel_cmd"), 5.0 * DEG),
        fmi2Status::OK
    );
    assert_eq!(inst.do_step(0.5, 1e-3), fmi2Status::Discard);
    let msg = last_message(&inst);
    for part in ["cannot meet", "min_step", "rel_tol", "not taken"] {
        assert!(msg.contains(part), "{msg}");
    }
    assert_eq!(inst.real(fmu.vr("steer_angle")).to_bits(), before);
}

#[test]
fn a_far_too_stiff_castor_step_is_discarded_with_a_message() {
    // The valve model with a 1 m² piston: the castor bypass's time constant is some 26 ns, and
    // integrator 1, which cannot hand such a step over to the fixed substeps, refuses it after
    // its budget (docs/model.md §8.2) instead of running for minutes.
    let fmu = fmu();
    let inst = configuring(&fmu);
    assert_eq!(
        inst.set_integer(fmu.vr("hydraulic_model"), 1),
        fmi2Status::OK
    );
    assert_eq!(inst.set_real(fmu.vr("piston_area"), 1.0), fmi2Status::OK);
    assert_eq!(
        inst.set_real(fmu.vr("handwheel_cmd"), 10.0 * DEG),
        fmi2Status::OK
    );
    exit_init(&inst);
    let mut t = 0.0;
    let mut discarded = None;
    for k in 0..2000 {
        if k == 1000 {
            assert_eq!(inst.set_integer(fmu.vr("steering_mode"), 0), fmi2Status::OK);
        }
        match inst.do_step(t, 1e-3) {
            fmi2Status::OK | fmi2Status::Warning => t = (k + 1) as f64 * 1e-3,
            fmi2Status::Discard => {
                discarded = Some(k);
                break;
            }
            s => panic!("step {k}: {s:?} {}", last_message(&inst)),
        }
    }
    let k = discarded.expect("a discarded step");
    assert!(k >= 1000, "discarded at step {k}, before free castor");
    let msg = last_message(&inst);
    for part in ["integrator 1", "stiffer", "piston_area", "not taken"] {
        assert!(msg.contains(part), "{msg}");
    }
}

#[test]
fn both_integrators_agree_on_the_default_experiment() {
    let fmu = fmu();
    let run = |integrator: i32| {
        let inst = configuring(&fmu);
        assert_eq!(
            inst.set_integer(fmu.vr("integrator"), integrator),
            fmi2Status::OK
        );
        exit_init(&inst);
        steps(&fmu, &inst, 0.0, 3.0);
        ["steer_angle", "load_pressure", "peak_load_pressure"].map(|n| inst.real(fmu.vr(n)))
    };
    let (rk4, dopri) = (run(0), run(1));
    assert!((rk4[0] - dopri[0]).abs() < 1e-9, "{rk4:?} vs {dopri:?}");
    assert!((rk4[1] - dopri[1]).abs() < 1e-6 * rk4[2]);
    assert!((rk4[2] - dopri[2]).abs() < 1e-6 * rk4[2]);
}

#[test]
fn a_restored_state_continues_bit_for_bit_in_memory_and_from_its_bytes() {
    let fmu = fmu();
    let inst = configuring(&fmu);
    exit_init(&inst);
    // Mid-transient, 5 ms after the command step: the controller holds a step of its own.
    steps(&fmu, &inst, 0.0, 1.005);
    let s = get_state(&fmu, &inst);
    let bytes = serialize(&fmu, &inst, s);
    assert_eq!(
        u32::from_le_bytes(bytes[8..12].try_into().unwrap()),
        3,
        "format 3"
    );
    steps(&fmu, &inst, 1.005, 2.0);
    let names = [
        "steer_angle",
        "yaw_rate",
        "load_pressure",
        "peak_load_pressure",
        "peak_flow_rate",
    ];
    let ahead = names.map(|n| inst.real(fmu.vr(n)).to_bits());
    // Back in the same instance.
    assert_eq!(set_state(&fmu, &inst, s), fmi2Status::OK);
    steps(&fmu, &inst, 1.005, 2.0);
    assert_eq!(names.map(|n| inst.real(fmu.vr(n)).to_bits()), ahead);
    // From the bytes, in a fresh instance.
    let other = configuring(&fmu);
    let mut t: fmi2FMUstate = null_mut();
    assert_eq!(deserialize(&fmu, &other, &bytes, &mut t), fmi2Status::OK);
    assert_eq!(set_state(&fmu, &other, t), fmi2Status::OK);
    steps(&fmu, &other, 1.005, 2.0);
    assert_eq!(names.map(|n| other.real(fmu.vr(n)).to_bits()), ahead);
    // The controller is in the bytes: a state whose controller's step size is ten times
    // larger continues differently.
    let at = step_size_offset(&bytes);
    let h = f64::from_le_bytes(bytes[at..at + 8].try_into().unwrap());
    assert!(
        h > 0.0 && h < 1e-2 && h != 1e-4,
        "the controller's step size {h}"
    );
    let mut forged = bytes.clone();
    forged[at..at + 8].copy_from_slice(&(10.0 * h).to_le_bytes());
    repair_checksum(&mut forged);
    let third = configuring(&fmu);
    let mut f: fmi2FMUstate = null_mut();
    assert_eq!(deserialize(&fmu, &third, &forged, &mut f), fmi2Status::OK);
    assert_eq!(set_state(&fmu, &third, f), fmi2Status::OK);
    steps(&fmu, &third, 1.005, 2.0);
    let differs = names.map(|n| third.real(fmu.vr(n)).to_bits()) != ahead;
    assert!(
        differs,
        "the controller's step size changes the continuation"
    );
}

/// Where the controller's step size is in a serialized format-3 state (snapshot.rs): after
/// the frame's head (magic, version, guid, payload length), the payload's fixed head
/// (sequence state u16 and status i32, mode i32, castor u8, 3 validity bytes, start and time
/// f64, stop flag u8 and f64) and 11 states, 4 peaks and 3 input rates.
fn step_size_offset(bytes: &[u8]) -> usize {
    let guid_len = u16::from_le_bytes(bytes[12..14].try_into().unwrap()) as usize;
    let payload = 14 + guid_len + 4;
    let head = 2 + 4 + 4 + 1 + 3 + 8 + 8 + 1 + 8;
    payload + head + 8 * (11 + 4 + 3)
}

/// Rewrites the FNV-1a checksum at the end of a framed state.
fn repair_checksum(bytes: &mut [u8]) {
    let n = bytes.len() - 8;
    let sum = bytes[..n].iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    });
    bytes[n..].copy_from_slice(&sum.to_le_bytes());
}
