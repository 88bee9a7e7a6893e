//! A state serialized by the last build before the error-controlled integrator (format 2,
//! `tests/data/state_v2.{bin,json}`, recorded with the binary of commit 1567375) is read by this
//! build and continues exactly as that build continued it: with `integrator` = 0, the only
//! integrator then, bit for bit (docs/model.md §8.1; `nose-wheel-steering/src/snapshot.rs`).

mod common;

use std::ptr::null_mut;

use common::{deserialize, from_hex, get_integer, get_state, json_list, serialize, set_state};
use fmi_sys::*;
use fmu_tests::{default_fmu_path, Fmu};

#[test]
fn a_state_serialized_by_the_format_2_binary_continues_bit_for_bit_with_integrator_0() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data");
    let bytes = std::fs::read(format!("{dir}/state_v2.bin")).unwrap();
    assert_eq!(u32::from_le_bytes(bytes[8..12].try_into().unwrap()), 2);
    let json = std::fs::read_to_string(format!("{dir}/state_v2.json")).unwrap();
    let list = |key: &str| json_list(&json, key);
    let (names, at, later) = (list("outputs"), list("at"), list("later"));
    assert_eq!((names.len(), at.len(), later.len()), (24, 24, 24));
    let fmu = Fmu::load(&default_fmu_path()).unwrap_or_else(|e| panic!("{e}"));
    let inst = fmu.instantiate("state-v2", false).unwrap();
    inst.enter_initialization(0.0).unwrap();
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(deserialize(&fmu, &inst, &bytes, &mut s), fmi2Status::OK);
    assert_eq!(set_state(&fmu, &inst, s), fmi2Status::OK);
    assert_eq!(
        get_integer(&inst, fmu.vr("integrator")),
        (fmi2Status::OK, 0)
    );
    assert_eq!(
        get_integer(&inst, fmu.vr("hydraulic_model")),
        (fmi2Status::OK, 1)
    );
    for (name, x) in names.iter().zip(&at) {
        assert_eq!(
            inst.real(fmu.vr(name)).to_bits(),
            from_hex(x).to_bits(),
            "{name} at the state"
        );
    }
    // Saved again, it is written in format 3 and reads back to the same continuation.
    let again = serialize(&fmu, &inst, get_state(&fmu, &inst));
    assert_eq!(u32::from_le_bytes(again[8..12].try_into().unwrap()), 3);
    let other = fmu.instantiate("state-v3", false).unwrap();
    other.enter_initialization(0.0).unwrap();
    let mut t: fmi2FMUstate = null_mut();
    assert_eq!(deserialize(&fmu, &other, &again, &mut t), fmi2Status::OK);
    assert_eq!(set_state(&fmu, &other, t), fmi2Status::OK);
    for k in 500..1500 {
        let t = k as f64 * 1e-3;
        inst.try_step(t, 1e-3).unwrap();
        other.try_step(t, 1e-3).unwrap();
    }
    for (name, x) in names.iter().zip(&later) {
        assert_eq!(
            inst.real(fmu.vr(name)).to_bits(),
            from_hex(x).to_bits(),
            "{name} 1 s later"
        );
        assert_eq!(
            other.real(fmu.vr(name)).to_bits(),
            from_hex(x).to_bits(),
            "{name} 1 s later, through format 3"
        );
    }
}
