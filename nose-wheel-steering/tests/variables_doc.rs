//! `docs/variables.md` is generated from the table and kept up to date; the table's order is
//! the one the runtime's binary search needs, its value-reference index agrees with it, and
//! every parameter counts for the model's "changed since validation" check.

use fmi_interface::{by_vr, Interface};
use NoseWheelSteering::table::{variables_doc, INTERFACE, VARIABLES};

#[test]
fn docs_variables_md_is_up_to_date() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/variables.md");
    let committed = std::fs::read_to_string(path).expect("docs/variables.md exists");
    assert!(
        committed == variables_doc(),
        "docs/variables.md is stale: run `cargo run -p nose-wheel-steering --bin write-variables-doc`"
    );
}

#[test]
fn value_references_increase_so_lookups_can_binary_search() {
    assert!(VARIABLES.windows(2).all(|w| w[0].vr < w[1].vr));
    for v in VARIABLES {
        assert_eq!(INTERFACE.by_vr(v.vr).map(|x| x.name), Some(v.name));
    }
    assert!(INTERFACE.by_vr(9999).is_none());
}

#[test]
fn the_value_reference_index_finds_what_the_binary_search_finds() {
    assert!(!INTERFACE.vr_index.is_empty());
    let last = VARIABLES.last().unwrap().vr;
    for vr in 0..=last + 10 {
        let indexed = INTERFACE.by_vr(vr).map(|v| (v.vr, v.name));
        assert_eq!(
            indexed,
            by_vr(VARIABLES, vr).map(|v| (v.vr, v.name)),
            "vr {vr}"
        );
    }
    assert!(INTERFACE.by_vr(u32::MAX).is_none());
    // An index of other variables (here: one with a value reference moved) is never trusted.
    let mut moved = VARIABLES.to_vec();
    let mass = moved.iter().position(|v| v.name == "mass").unwrap();
    let old = moved[mass].vr;
    moved[mass].vr = last + 5;
    moved.sort_by_key(|v| v.vr);
    let stale = Interface {
        variables: &moved,
        ..INTERFACE
    };
    assert!(stale.by_vr(old).is_none());
    assert_eq!(stale.by_vr(last + 5).map(|v| v.name), Some("mass"));
    for v in &moved {
        assert_eq!(stale.by_vr(v.vr).map(|x| x.name), Some(v.name));
    }
}

#[test]
fn every_parameter_the_table_sets_counts_for_the_models_change_check() {
    use fmi_interface::{Causality, Setter};
    use fmu_core::{Model, Params};
    use NoseWheelSteering::table::Steering;
    // `Params::same_bits` is the model's "changed since validation?" check; a parameter it left
    // out would skip its validation after a change. Each parameter moved alone must count.
    let mut checked = 0;
    for v in VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
    {
        let mut m = Steering(Model::new(Params::DEFAULT).unwrap());
        let start = m.params;
        let s = v.start.map_or(0.0, |s| s.as_f64());
        let set = match v.set.as_ref() {
            // A larger value, else a smaller one where the range ends above.
            Some(Setter::Real(f)) => f(&mut m, (s * 1.5).max(1e-7)).or_else(|_| f(&mut m, s * 0.9)),
            Some(Setter::Integer(f)) => f(&mut m, i32::from(s == 0.0)),
            Some(Setter::Boolean(f)) => f(&mut m, s == 0.0),
            None => panic!("parameter {} has no setter", v.name),
        };
        set.unwrap_or_else(|e| panic!("{}: {e}", v.name));
        assert_ne!(m.params, start, "{} did not change the parameters", v.name);
        assert!(
            !m.params.same_bits(&start),
            "{} is not in Params::same_bits",
            v.name
        );
        assert!(start.same_bits(&Params::DEFAULT));
        checked += 1;
    }
    assert!(checked >= 50, "{checked} parameters");
}
