//! Bad parameters and inputs are refused with the parameter's name, never a panic or a NaN.

mod common;
use common::*;
use fmu_core::{Model, Params, SteeringMode, StepError};

fn refused(set: impl Fn(&mut Params), name: &str) {
    let mut p = Params::DEFAULT;
    set(&mut p);
    let err = Model::new(p).expect_err(name);
    assert_eq!(err.name, name);
    let msg = err.to_string();
    assert!(
        msg.contains(name) && msg.contains(&err.value.to_string()),
        "{msg}"
    );
    // The same parameter set after construction is caught at initialization and at every step,
    // and the state is left untouched.
    let mut m = Model::new(Params::DEFAULT).unwrap();
    set(&mut m.params);
    assert!(matches!(m.initialize(0.0), Err(StepError::Param(e)) if e.name == name));
    let before = *m.state();
    assert!(matches!(m.do_step(1e-3), Err(StepError::Param(e)) if e.name == name));
    assert_eq!(*m.state(), before);
    assert_eq!(m.time(), 0.0);
}

#[test]
fn non_positive_physical_parameters_are_refused() {
    refused(|p| p.mass = 0.0, "mass");
    refused(|p| p.mass = -1.0, "mass");
    refused(|p| p.inertia = 0.0, "inertia");
    refused(|p| p.izz = -5.0, "izz");
    refused(|p| p.piston_area = 0.0, "piston_area");
    refused(|p| p.pinion_radius = 0.0, "pinion_radius");
    refused(|p| p.bulk_modulus = 0.0, "bulk_modulus");
    refused(|p| p.actuator_volume = -1e-3, "actuator_volume");
    refused(|p| p.max_internal_step = 0.0, "max_internal_step");
    refused(|p| p.vx_min = 0.0, "vx_min");
}

#[test]
fn negative_damping_is_refused() {
    refused(|p| p.damping = -1.0, "damping");
    refused(|p| p.castor_damping = -1.0, "castor_damping");
    refused(|p| p.kd = -1.0, "kd");
}

#[test]
fn non_finite_parameters_are_refused() {
    refused(|p| p.mass = f64::NAN, "mass");
    refused(|p| p.kp = f64::INFINITY, "kp");
    refused(|p| p.load_stiffness = f64::NEG_INFINITY, "load_stiffness");
    refused(|p| p.max_internal_step = f64::NAN, "max_internal_step");
}

#[test]
fn bad_inputs_and_step_sizes_change_nothing() {
    let mut m = step5(Params::DEFAULT, 1e-3, 2.0);
    let snapshot = m.clone();
    for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert!(matches!(m.do_step(h), Err(StepError::InvalidStepSize(_))));
        assert_eq!(m, snapshot);
    }
    m.inputs.vx = -1.0;
    let err = m.do_step(1e-3).unwrap_err();
    assert!(err.to_string().contains("vx"), "{err}");
    m.inputs.vx = 3.0;
    m.inputs.handwheel_cmd = f64::NAN;
    assert!(m
        .do_step(1e-3)
        .unwrap_err()
        .to_string()
        .contains("handwheel_cmd"));
    m.inputs.handwheel_cmd = 5.0 * DEG;
    assert_eq!(m, snapshot);
}

#[test]
fn a_diverging_step_is_refused_and_leaves_the_state() {
    // A substep far beyond the gear's stability limit blows the fixed RK4 (integrator = 0) up;
    // the model refuses the step rather than storing inf/NaN.
    let rk4 = Params {
        integrator: 0,
        ..Params::DEFAULT
    };
    let mut m = step5(rk4, 1e-3, 1.2);
    m.params.max_internal_step = 10.0;
    let before = m.clone();
    let mut refused = false;
    for _ in 0..50 {
        match m.do_step(10.0) {
            Ok(_) => {}
            Err(StepError::NonFiniteState(_) | StepError::NonFiniteOutput(_)) => {
                refused = true;
                break;
            }
            Err(e) => panic!("{e}"),
        }
    }
    assert!(refused);
    assert!(m.state().iter().all(|v| v.is_finite()));
    assert!(m.outputs().first_non_finite().is_none());
    assert!(m.time() >= before.time());
}

#[test]
fn the_error_controlled_integrator_refuses_an_unstable_fallback() {
    // The same 10 s steps with integrator = 1: its fallback to the fixed substeps (10 s each)
    // would diverge as above; it is undone and the error-controlled method, whose step follows
    // the stability limit, takes the steps, so they succeed and stay finite. The command is
    // tracked to its 5° in the end.
    let mut m = step5(Params::DEFAULT, 1e-3, 1.2);
    m.params.max_internal_step = 10.0;
    for _ in 0..3 {
        m.do_step(10.0).unwrap();
    }
    assert!(m.state().iter().all(|v| v.is_finite()));
    let out = m.outputs();
    assert!(out.first_non_finite().is_none());
    assert!(
        (out.steer_angle - 5.0 * DEG).abs() < 1e-3 * DEG,
        "{}",
        out.steer_angle
    );
}

#[test]
fn absurd_substep_counts_are_refused() {
    let mut m = model_with(Params::DEFAULT);
    let before = m.clone();
    assert!(matches!(
        m.do_step(1e12),
        Err(StepError::TooManySubsteps { .. })
    ));
    m.params.max_internal_step = 1e-300;
    assert!(matches!(
        m.do_step(1e-3),
        Err(StepError::TooManySubsteps { .. })
    ));
    m.params.max_internal_step = before.params.max_internal_step;
    assert_eq!(m, before);
}

#[test]
fn defaults_are_valid_and_match_model_md() {
    let p = Params::default();
    p.validate().unwrap();
    assert_eq!(p.mass, 17690.0);
    assert_eq!(p.nose_wheels, 2);
    assert!((p.handwheel_limit - 1.2217305).abs() < 1e-7);
    assert!((p.pedal_limit - 0.10471976).abs() < 1e-8);
    assert!((p.max_steer_rate - 0.34906585).abs() < 1e-8);
    assert_eq!(p.system_pressure, 21e6);
    assert!(!p.limit_torque);
    assert!((p.torque_limit() - 21e6 * 0.0053 * 0.1).abs() < 1e-9);
}

#[test]
fn valve_model_and_validity_parameters_outside_their_ranges_are_refused() {
    // The "Bad input", each with the parameter's name and value.
    refused(|p| p.valve_rated_flow = 0.0, "valve_rated_flow");
    refused(|p| p.valve_rated_flow = -5e-4, "valve_rated_flow");
    refused(
        |p| p.valve_rated_pressure_drop = 0.0,
        "valve_rated_pressure_drop",
    );
    refused(|p| p.pressure_gain = -1e-6, "pressure_gain");
    refused(|p| p.pressure_gain = 0.0, "pressure_gain");
    refused(|p| p.relief_conductance = 0.0, "relief_conductance");
    refused(|p| p.leakage_coefficient = -1e-13, "leakage_coefficient");
    refused(|p| p.return_pressure = 21e6, "return_pressure");
    refused(|p| p.return_pressure = 3e7, "return_pressure");
    refused(|p| p.return_pressure = -1e5, "return_pressure");
    refused(|p| p.relief_pressure = 20e6, "relief_pressure");
    refused(|p| p.hydraulic_model = 2, "hydraulic_model");
    refused(|p| p.hydraulic_model = -1, "hydraulic_model");
    refused(|p| p.on_invalid = 3, "on_invalid");
    refused(|p| p.on_invalid = -1, "on_invalid");
    refused(|p| p.linear_slip_limit = 0.0, "linear_slip_limit");
    // The bypass conductance (A r)² / castor_damping needs a damper.
    refused(
        |p| {
            p.hydraulic_model = 1;
            p.castor_damping = 0.0;
        },
        "castor_damping",
    );
    for (name, set) in [
        (
            "return_pressure",
            (|p: &mut Params| p.return_pressure = f64::NAN) as fn(&mut Params),
        ),
        ("valve_rated_flow", |p| p.valve_rated_flow = f64::INFINITY),
        ("valve_rated_pressure_drop", |p| {
            p.valve_rated_pressure_drop = f64::NAN
        }),
        ("pressure_gain", |p| p.pressure_gain = f64::INFINITY),
        ("leakage_coefficient", |p| p.leakage_coefficient = f64::NAN),
        ("relief_pressure", |p| p.relief_pressure = f64::INFINITY),
        ("relief_conductance", |p| p.relief_conductance = f64::NAN),
        ("linear_slip_limit", |p| p.linear_slip_limit = f64::NAN),
    ] {
        refused(set, name);
    }
    // Equal to the system pressure is allowed for the relief, as is a return at 0 Pa.
    Params {
        relief_pressure: 21e6,
        return_pressure: 0.0,
        ..Params::DEFAULT
    }
    .validate()
    .unwrap();
}

#[test]
fn valve_model_defaults_are_the_documented_ones() {
    let p = Params::DEFAULT;
    assert_eq!((p.hydraulic_model, p.on_invalid), (0, 0));
    assert_eq!(p.return_pressure, 5e5);
    assert_eq!(p.valve_rated_flow, 5e-4);
    assert_eq!(p.valve_rated_pressure_drop, 7e6);
    assert_eq!(p.pressure_gain, 1e-6);
    assert_eq!(p.leakage_coefficient, 1e-13);
    assert_eq!(p.relief_pressure, 2.4e7);
    assert_eq!(p.relief_conductance, 1e-10);
    assert!((p.linear_slip_limit - 0.0872665).abs() < 1e-7);
    valve(p).validate().unwrap();
}

#[test]
fn a_far_too_stiff_step_is_refused_after_a_bounded_effort() {
    // The valve model in free castor with a 1 m² piston: the bypass's time constant
    // C castor_damping / (A r)² is 1e4 times shorter than at the 1 000 cm² top of the sizing
    // bracket (about 26 ns), so the error-controlled steps, which follow it, would need some
    // 70 000 evaluations per 1 ms. The step is refused as too stiff after STIFF_BUDGET times
    // the cost of the default fixed substeps, and the model is left as it was.
    let p = valve(Params {
        piston_area: 1.0,
        ..Params::DEFAULT
    });
    let mut m = model_with(p);
    m.inputs.steering_mode = SteeringMode::Off;
    let mut x = *m.state();
    x[fmu_core::state::DELTA] = 0.2;
    m.set_state(x).unwrap();
    let before = m.clone();
    match m.do_step(1e-3) {
        Err(e @ StepError::TooStiff { evaluations, .. }) => {
            let cap = fmu_core::adaptive::STIFF_BUDGET * 41;
            assert!(
                evaluations > cap && evaluations < cap + 100,
                "{evaluations}"
            );
            let text = e.to_string();
            assert!(
                text.contains("stiffer") && text.contains("not taken"),
                "{text}"
            );
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(m, before);
    // A 1 000 cm² piston, the top of the sizing bracket, takes the same castor step.
    let mut m = model_with(valve(Params {
        piston_area: 0.1,
        ..Params::DEFAULT
    }));
    m.inputs.steering_mode = SteeringMode::Off;
    m.set_state(x).unwrap();
    let mut most = 0;
    for _ in 0..100 {
        m.do_step(1e-3).unwrap();
        most = most.max(m.last_step_stats().evaluations);
    }
    assert!(m.outputs().first_non_finite().is_none());
    // Far below the budget (measured: at most 990, in the first step).
    assert!((300..2_000).contains(&most), "{most} evaluations in a step");
}
