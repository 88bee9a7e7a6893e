//! `Model::outputs` after a step reuses the step's end evaluation; it must be, to the bit, the
//! right-hand side evaluated afresh at the current state and inputs (`fmu_core::evaluate`),
//! for every actuator, both integrators, across a command step, a ramp, free castor and a
//! parameter changed between steps.

mod common;
use common::*;
use fmu_core::rhs::evaluate;
use fmu_core::{InputRates, Model, Params, SteeringMode};

fn assert_fresh(m: &Model, what: &str) {
    let cached = m.outputs();
    let fresh = evaluate(&m.params, &m.inputs, m.state()).1;
    let bits = |o| reals(o).map(f64::to_bits);
    assert_eq!(
        bits(&cached),
        bits(&fresh),
        "{what} at t = {}: {cached:?} against {fresh:?}",
        m.time()
    );
    assert_eq!(
        cached.validity,
        fresh.validity,
        "{what} at t = {}",
        m.time()
    );
}

#[test]
fn the_outputs_after_a_step_are_those_of_a_fresh_evaluation() {
    let base = Params::DEFAULT;
    let cases = [
        ("ideal actuator", base),
        (
            "supply flow limit",
            Params {
                supply_flow_limit: 6.0 / 6e4,
                ..base
            },
        ),
        ("valve actuator", valve(base)),
        (
            "saturating tyre and scrub",
            Params {
                tyre_model: 1,
                scrub_model: 1,
                ..base
            },
        ),
        (
            "limit_torque",
            Params {
                limit_torque: true,
                ..base
            },
        ),
    ];
    for (name, p) in cases {
        for integrator in [0, 1] {
            let what = format!("{name}, integrator {integrator}");
            let mut m = model_with(Params { integrator, ..p });
            let mut checked = 0;
            run_for(&mut m, 0.2, 1e-3, |m| assert_fresh(m, &what));
            m.inputs.handwheel_cmd = 30.0 * DEG;
            run_for(&mut m, 0.3, 1e-3, |m| {
                assert_fresh(m, &what);
                checked += 1;
            });
            // A ramp (no end evaluation is kept) and its end.
            m.input_rates = InputRates {
                handwheel_cmd: -20.0 * DEG,
                ..InputRates::ZERO
            };
            run_for(&mut m, 0.1, 1e-3, |m| assert_fresh(m, &what));
            m.input_rates = InputRates::ZERO;
            run_for(&mut m, 0.05, 1e-3, |m| assert_fresh(m, &what));
            // A tunable parameter changed after a step: the kept evaluation no longer applies.
            m.params.kp *= 1.5;
            assert_fresh(&m, &what);
            run_for(&mut m, 0.05, 1e-3, |m| assert_fresh(m, &what));
            // An input changed after a step.
            m.inputs.vx = 1.0;
            assert_fresh(&m, &what);
            // Free castor, and back.
            m.inputs.steering_mode = SteeringMode::Off;
            assert_fresh(&m, &what);
            run_for(&mut m, 0.1, 1e-3, |m| assert_fresh(m, &what));
            m.inputs.steering_mode = SteeringMode::HandWheel;
            run_for(&mut m, 0.1, 1e-3, |m| assert_fresh(m, &what));
            assert_eq!(checked, 300, "{what}");
        }
    }
}
