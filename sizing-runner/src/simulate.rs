//! Running one validated case through the FMU: initialization, the fixed communication steps,
//! what the runner measures at the communication points, the result line and the time series.
//!
//! A result line holds the FMU's own peaks (`peak_applied_torque`, `peak_load_pressure`,
//! `peak_flow_rate`, `required_piston_area`), `max_tracking_error` (max |steer_angle_ref -
//! steer_angle| over the communication points), `max_steer_rate` (max |steer_rate|),
//! `max_slip_angle_nose` (max |slip_angle_nose|), `peak_flow_engaged` (max |flow_rate| at the
//! communication points and at the instants new inputs are applied, not while `castor_active`:
//! in free castor the actuator is back-driven through the bypass, not fed by the pump), the final
//! steer angle and load pressure, the case's `system_pressure`, `pinion_radius`,
//! `piston_area` and `torque_limit` as the FMU reports them, and `ever` and `always`: for every
//! Boolean output, whether it was true at any communication point, and at every one.
//!
//! For the pump: `peak_supply_flow` is the FMU's own peak of `supply_flow` (every internal
//! point, free castor excluded), and `settled_supply_flow` the largest `supply_flow` at the
//! communication points that lie at least [`SETTLE`] after the last change of an input: the
//! flow of the steady motion, without the compressibility spike of the paper's ideal torque
//! source at a command step (docs/model.md §5), which decays within a millisecond.
//!
//! For the sizing solver: `final_command_error` is |cmd - steer_angle| at the end, `cmd` the
//! pilot's command after its authority limit (docs/model.md §4: `clamp(handwheel_cmd,
//! ±handwheel_limit)` in hand-wheel mode, `clamp(pedal_cmd, ±pedal_limit)` with the pedals),
//! null when the case ends in free castor; and with [`Options::stop_above`] a run stops at the
//! first communication point whose tracking error exceeds it (`stopped_at`, else null): the
//! solver needs no more of a run that has failed its requirement. A case that the FMU refuses
//! gives `{"id": ..., "error": "...", "error_kind": "initialization" | "step"}`.

use std::io::Write;
use std::path::Path;

use fmi_sys::{fmi2Boolean, fmi2False, fmi2Status, fmi2ValueReference};
use serde_json::{json, Map, Value};

use crate::case::{bad, Bad, Case};
use crate::fmu::{Fmu, Instance};
use crate::model_description::{ModelDescription, Ty, Var};

/// Sets one variable of any supported type.
fn set(inst: &Instance, var: &Var, x: f64) -> fmi2Status {
    match var.ty {
        Ty::Real => inst.set_real(var.vr, x),
        Ty::Integer => inst.set_integer(var.vr, x as i32),
        Ty::Boolean => inst.set_boolean(var.vr, x != 0.0),
    }
}

/// Instantiates and initializes the FMU for `case`: parameters, then the inputs' values at
/// t = 0. A refusal names the field the FMU refused.
pub fn start<'a>(fmu: &'a Fmu, case: &Case) -> Result<Instance<'a>, Bad> {
    let md = &fmu.md;
    let inst = fmu
        .instantiate(&case.id)
        .map_err(|e| bad("(instantiate)", e))?;
    let s = inst.setup_experiment(case.stop_time);
    if s != fmi2Status::OK {
        return Err(bad(
            "stop_time",
            format!("fmi2SetupExperiment returned {s:?}: {}", inst.messages()),
        ));
    }
    for (i, x) in &case.parameters {
        let var = &md.vars[*i];
        if set(&inst, var, *x) != fmi2Status::OK {
            return Err(bad(
                format!("parameters.{}", var.name),
                format!("the FMU refused {x}: {}", inst.messages()),
            ));
        }
    }
    let s = inst.enter_initialization();
    if s != fmi2Status::OK {
        return Err(bad(
            "parameters",
            format!(
                "fmi2EnterInitializationMode returned {s:?}: {}",
                inst.messages()
            ),
        ));
    }
    for (i, p) in &case.inputs {
        let var = &md.vars[*i];
        let x = p.at(0.0, case.step);
        if set(&inst, var, x) != fmi2Status::OK {
            return Err(bad(
                format!("inputs.{}", var.name),
                format!("the FMU refused {x} at t = 0: {}", inst.messages()),
            ));
        }
    }
    let s = inst.exit_initialization();
    // A warning names a validity flag that is on from the start (docs/model.md §7); the flag
    // itself is read with the outputs and reported, so the case runs on.
    if !matches!(s, fmi2Status::OK | fmi2Status::Warning) {
        // The FMU's message names the parameter it refused ("parameter NAME = ...").
        let why = inst.messages();
        let field = why
            .split("parameter ")
            .nth(1)
            .and_then(|rest| {
                rest.split(|c: char| !(c.is_alphanumeric() || c == '_'))
                    .next()
            })
            .filter(|name| md.index(name).is_some())
            .map_or("parameters".to_string(), |name| {
                format!("parameters.{name}")
            });
        return Err(bad(
            field,
            format!("fmi2ExitInitializationMode returned {s:?}: {why}"),
        ));
    }
    Ok(inst)
}

/// How long after a change of an input the flow counts as the steady motion's (s).
pub const SETTLE: f64 = 0.01;

/// How a run goes, beyond its case.
#[derive(Clone, Copy, Debug, Default)]
pub struct Options {
    /// Stop at the first communication point where |steer_angle_ref - steer_angle| exceeds
    /// this (rad).
    pub stop_above: Option<f64>,
}

/// Why a case gave no result.
pub struct Failure {
    /// `initialization` (the FMU refused the case's parameters or inputs) or `step`.
    pub kind: &'static str,
    pub message: String,
}

impl Failure {
    fn step(message: String) -> Failure {
        Failure {
            kind: "step",
            message,
        }
    }
}

impl From<String> for Failure {
    fn from(message: String) -> Failure {
        Failure::step(message)
    }
}

/// The FMU outputs a result line reports at the end, as (result key, variable).
const FINALS: [(&str, &str); 11] = [
    ("peak_applied_torque", "peak_applied_torque"),
    ("peak_load_pressure", "peak_load_pressure"),
    ("peak_flow_rate", "peak_flow_rate"),
    ("peak_supply_flow", "peak_supply_flow"),
    ("required_piston_area", "required_piston_area"),
    ("final_steer_angle", "steer_angle"),
    ("final_load_pressure", "load_pressure"),
    ("system_pressure", "system_pressure"),
    ("pinion_radius", "pinion_radius"),
    ("piston_area", "piston_area"),
    ("torque_limit", "torque_limit"),
];

/// Value references the runner reads, resolved once.
pub struct Probe {
    /// steer_angle_ref, steer_angle, steer_rate, flow_rate, slip_angle_nose, supply_flow
    track: [fmi2ValueReference; 6],
    /// handwheel_limit, pedal_limit: the authority limits of the pilot's command.
    limits: [fmi2ValueReference; 2],
    /// Indices of handwheel_cmd, pedal_cmd, steering_mode and fault among the variables.
    command: [usize; 4],
    /// The names of the Boolean outputs and, in the same order, their value references (read
    /// in one call).
    boolean_names: Vec<String>,
    boolean_vrs: Vec<fmi2ValueReference>,
    /// Where `castor_active` is among them, when the FMU has it: flow in free castor is not
    /// pump flow.
    castor: Option<usize>,
    finals: Vec<(&'static str, fmi2ValueReference)>,
    /// The time series columns: every input and output.
    series: Vec<Var>,
}

impl Probe {
    pub fn new(md: &ModelDescription) -> Result<Probe, String> {
        let vr = |n: &str| md.get(n).map(|v| v.vr);
        let booleans: Vec<&Var> = md
            .vars
            .iter()
            .filter(|v| v.causality == "output" && v.ty == Ty::Boolean)
            .collect();
        Ok(Probe {
            track: [
                vr("steer_angle_ref")?,
                vr("steer_angle")?,
                vr("steer_rate")?,
                vr("flow_rate")?,
                vr("slip_angle_nose")?,
                vr("supply_flow")?,
            ],
            limits: [vr("handwheel_limit")?, vr("pedal_limit")?],
            command: [
                index(md, "handwheel_cmd")?,
                index(md, "pedal_cmd")?,
                index(md, "steering_mode")?,
                index(md, "fault")?,
            ],
            boolean_names: booleans.iter().map(|v| v.name.clone()).collect(),
            boolean_vrs: booleans.iter().map(|v| v.vr).collect(),
            castor: booleans.iter().position(|v| v.name == "castor_active"),
            finals: FINALS
                .iter()
                .map(|(key, var)| Ok((*key, vr(var)?)))
                .collect::<Result<_, String>>()?,
            series: md
                .vars
                .iter()
                .filter(|v| v.causality == "input" || v.causality == "output")
                .cloned()
                .collect(),
        })
    }

    /// The header line of a time series: `time [s]`, then `name [unit]` of each column.
    pub fn series_header(&self) -> String {
        let mut header = vec!["time [s]".to_string()];
        header.extend(self.series.iter().map(|v| {
            if v.unit.is_empty() {
                v.name.clone()
            } else {
                format!("{} [{}]", v.name, v.unit)
            }
        }));
        header.join(",")
    }
}

fn index(md: &ModelDescription, name: &str) -> Result<usize, String> {
    md.index(name)
        .ok_or_else(|| format!("no variable {name} in modelDescription.xml"))
}

/// What the runner measures itself, at the communication points.
struct Stats {
    max_err: f64,
    max_rate: f64,
    max_slip: f64,
    /// max |flow_rate| while the steering is engaged (not in free castor).
    peak_flow_engaged: f64,
    /// max supply_flow at the points at least SETTLE after the last input change.
    settled_supply_flow: f64,
    ever: Vec<bool>,
    always: Vec<bool>,
    /// The Boolean outputs as last read.
    now: Vec<fmi2Boolean>,
}

fn read_real(inst: &Instance, vr: fmi2ValueReference) -> Result<f64, String> {
    let mut v = [f64::NAN];
    match inst.get_reals(&[vr], &mut v) {
        fmi2Status::OK => Ok(v[0]),
        s => Err(format!("fmi2GetReal returned {s:?}")),
    }
}

fn read_bool(inst: &Instance, vr: fmi2ValueReference) -> Result<bool, String> {
    inst.get_boolean(vr)
        .map_err(|s| format!("fmi2GetBoolean returned {s:?}"))
}

impl Stats {
    /// Samples the flow only (after new inputs are set, before the step).
    fn flow(&mut self, inst: &Instance, probe: &Probe) -> Result<(), String> {
        let q = read_real(inst, probe.track[3])?;
        let engaged = match probe.castor {
            Some(i) => !read_bool(inst, probe.boolean_vrs[i])?,
            None => true,
        };
        if engaged {
            self.peak_flow_engaged = self.peak_flow_engaged.max(q.abs());
        }
        Ok(())
    }

    /// Samples everything (after a step); `settled`: the point lies SETTLE or more after the
    /// last change of an input.
    fn all(&mut self, inst: &Instance, probe: &Probe, t: f64, settled: bool) -> Result<(), String> {
        let mut v = [0.0; 6];
        if inst.get_reals(&probe.track, &mut v) != fmi2Status::OK {
            return Err(format!("fmi2GetReal at t = {t}: {}", inst.messages()));
        }
        self.max_err = self.max_err.max((v[0] - v[1]).abs());
        self.max_rate = self.max_rate.max(v[2].abs());
        self.max_slip = self.max_slip.max(v[4].abs());
        if inst.get_booleans(&probe.boolean_vrs, &mut self.now) != fmi2Status::OK {
            return Err(format!("fmi2GetBoolean at t = {t}: {}", inst.messages()));
        }
        for ((e, a), b) in self.ever.iter_mut().zip(&mut self.always).zip(&self.now) {
            let b = *b != fmi2False;
            *e |= b;
            *a &= b;
        }
        let castor = probe.castor.is_some_and(|i| self.now[i] != fmi2False);
        if settled {
            self.settled_supply_flow = self.settled_supply_flow.max(v[5]);
        }
        if !castor {
            self.peak_flow_engaged = self.peak_flow_engaged.max(v[3].abs());
        }
        Ok(())
    }
}

/// One row of the time series: every input and output.
fn series_row(inst: &Instance, probe: &Probe, t: f64, out: &mut String) -> Result<(), String> {
    use std::fmt::Write as _;
    out.clear();
    let _ = write!(out, "{t:e}");
    for var in &probe.series {
        match var.ty {
            Ty::Real => {
                let _ = write!(out, ",{:e}", read_real(inst, var.vr)?);
            }
            Ty::Integer => {
                let v = inst
                    .get_integer(var.vr)
                    .map_err(|s| format!("fmi2GetInteger({}) returned {s:?}", var.name))?;
                let _ = write!(out, ",{v}");
            }
            Ty::Boolean => {
                let _ = write!(out, ",{}", u8::from(read_bool(inst, var.vr)?));
            }
        }
    }
    out.push('\n');
    Ok(())
}

/// Runs one validated case; `series` receives the time series rows when given.
pub fn simulate(
    fmu: &Fmu,
    probe: &Probe,
    case: &Case,
    options: Options,
    mut series: Option<&mut dyn Write>,
) -> Result<Value, Failure> {
    let inst = start(fmu, case).map_err(|b| Failure {
        kind: "initialization",
        message: format!("{}: {}", b.field, b.why),
    })?;
    let h = case.step;
    let mut last: Vec<f64> = case.inputs.iter().map(|(_, p)| p.at(0.0, h)).collect();
    let mut stats = Stats {
        max_err: 0.0,
        max_rate: 0.0,
        max_slip: 0.0,
        peak_flow_engaged: 0.0,
        settled_supply_flow: 0.0,
        ever: vec![false; probe.boolean_vrs.len()],
        always: vec![true; probe.boolean_vrs.len()],
        now: vec![fmi2False; probe.boolean_vrs.len()],
    };
    // The ramps the FMU interpolates itself (its continuous Real inputs, when it can), with
    // the rate last given: a ramp fed as held values would be a small command step at every
    // communication point, each a transient for the FMU's integrator to resolve.
    let ramped: Vec<bool> = case
        .inputs
        .iter()
        .map(|(i, _)| {
            let var = &fmu.md.vars[*i];
            fmu.md.can_interpolate_inputs && var.ty == Ty::Real && var.variability == "continuous"
        })
        .collect();
    let mut rates = vec![0.0f64; case.inputs.len()];
    let mut row = String::new();
    let mut record = |inst: &Instance, t: f64| -> Result<(), String> {
        if let Some(w) = series.as_mut() {
            series_row(inst, probe, t, &mut row)?;
            w.write_all(row.as_bytes())
                .map_err(|e| format!("cannot write the series: {e}"))?;
        }
        Ok(())
    };
    // The inputs are set before initialization: t = 0 is their last change.
    let mut changed_at = 0.0;
    stats.all(&inst, probe, 0.0, false)?;
    record(&inst, 0.0)?;
    let mut stopped_at = None;
    for k in 0..case.steps {
        let t = k as f64 * h;
        let mut changed = false;
        for (j, ((i, p), prev)) in case.inputs.iter().zip(last.iter_mut()).enumerate() {
            let x = p.at(t, h);
            let var = &fmu.md.vars[*i];
            if x.to_bits() != prev.to_bits() {
                if set(&inst, var, x) != fmi2Status::OK {
                    return Err(Failure::step(format!(
                        "setting {} = {x} at t = {t}: {}",
                        var.name,
                        inst.messages()
                    )));
                }
                *prev = x;
                // Setting a value holds it: the FMU's rate of that input is 0 again.
                rates[j] = 0.0;
                changed = true;
            }
            if let Some(rate) = p.rate_over(t, h).filter(|_| ramped[j]) {
                if rate.to_bits() != rates[j].to_bits() {
                    if inst.set_real_input_rate(var.vr, rate) != fmi2Status::OK {
                        return Err(Failure::step(format!(
                            "setting der({}) = {rate} at t = {t}: {}",
                            var.name,
                            inst.messages()
                        )));
                    }
                    rates[j] = rate;
                    changed = true;
                }
            }
        }
        if changed {
            // The outputs follow the new inputs at once: the flow demanded at this instant.
            stats.flow(&inst, probe)?;
            changed_at = t;
        }
        let s = inst.do_step(t, h);
        // fmi2Warning: a validity flag turned on (its message is logged); the flags are
        // outputs, read at every communication point and reported with the case.
        if !matches!(s, fmi2Status::OK | fmi2Status::Warning) {
            return Err(Failure::step(format!(
                "fmi2DoStep at t = {t} returned {s:?}: {}",
                inst.messages()
            )));
        }
        let t1 = (k + 1) as f64 * h;
        stats.all(&inst, probe, t1, t1 - changed_at >= SETTLE - 1e-9 * h)?;
        record(&inst, t1)?;
        if options.stop_above.is_some_and(|tol| stats.max_err > tol) {
            stopped_at = Some(t1);
            break;
        }
    }
    let mut out = Map::new();
    out.insert("id".into(), json!(case.id));
    for (key, vr) in &probe.finals {
        out.insert((*key).into(), json!(read_real(&inst, *vr)?));
    }
    out.insert("max_tracking_error".into(), json!(stats.max_err));
    out.insert("max_steer_rate".into(), json!(stats.max_rate));
    out.insert("peak_flow_engaged".into(), json!(stats.peak_flow_engaged));
    out.insert(
        "settled_supply_flow".into(),
        json!(stats.settled_supply_flow),
    );
    out.insert("max_slip_angle_nose".into(), json!(stats.max_slip));
    out.insert("stop_time".into(), json!(case.stop_time));
    out.insert("stopped_at".into(), json!(stopped_at));
    let error = final_command(&inst, probe, fmu, case, &last)?
        .map(|cmd| (cmd - read_real(&inst, probe.track[1]).unwrap_or(f64::NAN)).abs());
    out.insert("final_command_error".into(), json!(error));
    let flags = |v: &[bool]| -> Value {
        let m: Map<String, Value> = probe
            .boolean_names
            .iter()
            .zip(v)
            .map(|(n, e)| (n.clone(), Value::Bool(*e)))
            .collect();
        Value::Object(m)
    };
    out.insert("ever".into(), flags(&stats.ever));
    out.insert("always".into(), flags(&stats.always));
    let _ = inst.terminate();
    Ok(Value::Object(out))
}

/// The pilot's command after its authority limit at the end of the run (docs/model.md §4),
/// from the inputs last set (`last`, in the order of `case.inputs`) or their start values;
/// `None` when the run ends in free castor (steering_mode 0 or a fault).
fn final_command(
    inst: &Instance,
    probe: &Probe,
    fmu: &Fmu,
    case: &Case,
    last: &[f64],
) -> Result<Option<f64>, String> {
    let value = |index: usize| -> f64 {
        case.inputs
            .iter()
            .zip(last)
            .find(|((i, _), _)| *i == index)
            .map_or_else(|| fmu.md.vars[index].start.unwrap_or(0.0), |(_, x)| *x)
    };
    let [hw, pedal, mode, fault] = probe.command.map(value);
    let (cmd, limit) = match (mode.round() as i64, fault != 0.0) {
        (_, true) | (0, _) => return Ok(None),
        (2, _) => (pedal, read_real(inst, probe.limits[1])?),
        _ => (hw, read_real(inst, probe.limits[0])?),
    };
    Ok(Some(cmd.clamp(-limit, limit)))
}

/// Creates the series file at `path` (and its folder) and writes its header.
pub fn open_series(
    path: &Path,
    probe: &Probe,
) -> Result<std::io::BufWriter<std::fs::File>, String> {
    if let Some(d) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(d).map_err(|e| format!("cannot create {}: {e}", d.display()))?;
    }
    let file = std::fs::File::create(path)
        .map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    let mut w = std::io::BufWriter::new(file);
    writeln!(w, "{}", probe.series_header())
        .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(w)
}
