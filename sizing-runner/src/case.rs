//! Cases: the one validator of the sizing sweep, and the input programs.
//!
//! A case is one JSON object (SI units throughout):
//!
//! ```json
//! {"id": "hw/0001", "stop_time": 20, "step": 0.001,
//!  "parameters": {"limit_torque": true, "kp": 1e6},
//!  "inputs": {"handwheel_cmd": {"kind": "step", "t0": 1, "value": 0.0873},
//!             "pedal_cmd": {"kind": "ramp", "t0": 1, "value": 0.1, "rate": 0.2},
//!             "steering_mode": 1, "vx": 3.0,
//!             "fault": {"on": 5, "off": 6}}}
//! ```
//!
//! `parameters` sets variables of causality `parameter` before initialization; `inputs` gives
//! each input a program sampled at the start of every communication step: a constant, a
//! `step` (`from`, default 0, until `t0`, then `value`), a `ramp` (from `from` at `t0` towards
//! `value` at `rate` > 0, then held; given to an FMU with `canInterpolateInputs` as the value
//! and its rate over the step, `fmi2SetRealInputDerivatives`, so that it ramps within the step
//! too), a `schedule` (`at`: increasing times, `values`: the value
//! held from each time on; before the first, the variable's start value), or for a Boolean a
//! pulse `{"on": t1, "off": t2}` (true for t1 <= t < t2). `stop_time` (default 20 s) must be a
//! whole number of `step`s (default 1 ms). The id is a non-empty string without quotes, commas
//! or line breaks.
//!
//! Every name, type and value is checked against the FMU's `modelDescription.xml` (causality,
//! type, min and max), so a new parameter works in case files without a change here. Every
//! error of a case is reported, not only the first; a valid case also has a canonical form
//! (defaults filled in, Reals as floats, Integers as integers), which is what the sweep records.

use serde_json::{json, Map, Value};

use crate::model_description::{ModelDescription, Ty, Var};

/// The most communication steps one case may ask for.
const MAX_STEPS: f64 = 1e8;
const DEFAULT_STOP_TIME: f64 = 20.0;
const DEFAULT_STEP: f64 = 1e-3;
const KEYS: [&str; 6] = [
    "id",
    "description",
    "stop_time",
    "step",
    "parameters",
    "inputs",
];

/// One refusal: the field (a dotted path such as `inputs.handwheel_cmd.value` or
/// `inputs.steering_mode.values[1]`) and why.
#[derive(Clone, Debug, PartialEq)]
pub struct Bad {
    pub field: String,
    pub why: String,
}

pub fn bad(field: impl Into<String>, why: impl Into<String>) -> Bad {
    Bad {
        field: field.into(),
        why: why.into(),
    }
}

/// The value program of one input, in SI units (Booleans as 0/1).
#[derive(Clone, Debug)]
pub enum Program {
    Const(f64),
    Step {
        t0: f64,
        from: f64,
        value: f64,
    },
    Ramp {
        t0: f64,
        from: f64,
        value: f64,
        rate: f64,
    },
    Schedule {
        start: f64,
        at: Vec<f64>,
        values: Vec<f64>,
    },
}

/// Whether time `t` has reached the switching time `t0` (robust to `k * h` rounding).
fn reached(t: f64, t0: f64, h: f64) -> bool {
    t + 1e-6 * h >= t0
}

impl Program {
    /// For a ramp, its mean rate over the step from `t` (the chord of its values at `t` and
    /// `t + h`: the ramp itself except in the steps where it starts or ends); `None` for the
    /// programs whose value jumps.
    pub fn rate_over(&self, t: f64, h: f64) -> Option<f64> {
        match self {
            Program::Ramp { .. } => Some((self.at(t + h, h) - self.at(t, h)) / h),
            _ => None,
        }
    }

    /// The value at time `t` of a run with communication step `h`.
    pub fn at(&self, t: f64, h: f64) -> f64 {
        match self {
            Program::Const(v) => *v,
            Program::Step { t0, from, value } => {
                if reached(t, *t0, h) {
                    *value
                } else {
                    *from
                }
            }
            Program::Ramp {
                t0,
                from,
                value,
                rate,
            } => {
                if !reached(t, *t0, h) {
                    return *from;
                }
                let span = (value - from).abs();
                let moved = (rate * (t - t0).max(0.0)).min(span);
                from + moved * (value - from).signum()
            }
            Program::Schedule { start, at, values } => {
                let mut v = *start;
                for (ti, vi) in at.iter().zip(values) {
                    if reached(t, *ti, h) {
                        v = *vi;
                    }
                }
                v
            }
        }
    }
}

/// A validated case.
#[derive(Clone, Debug)]
pub struct Case {
    pub id: String,
    pub stop_time: f64,
    pub step: f64,
    pub steps: u64,
    /// (index into the variables, value)
    pub parameters: Vec<(usize, f64)>,
    /// (index into the variables, program)
    pub inputs: Vec<(usize, Program)>,
    /// The case with its defaults filled in and its numbers typed as the variables are.
    pub canonical: Value,
}

/// The id of a case line as far as it can be read, for messages about it.
pub fn id_hint(case: &Value) -> String {
    match case.get("id") {
        Some(Value::String(s)) => s.clone(),
        Some(v) => v.to_string(),
        None => "?".into(),
    }
}

/// Why `v` is not a number, in the words a case-file author understands.
fn not_a_number(v: &Value) -> String {
    match v {
        Value::String(s) => match s.trim().parse::<f64>() {
            Ok(x) if !x.is_finite() => format!("{s} is not a finite number"),
            Ok(_) => format!("{v} is a string, not a number; write it without quotes"),
            Err(_) => format!("{v} is not numeric (a string)"),
        },
        Value::Array(_) => format!("{v} is a list, not a single value"),
        Value::Object(_) => format!("{v} is a table, not a single value"),
        _ => format!("{v} is not a number"),
    }
}

/// A finite JSON number (not a Boolean).
fn number(v: &Value, field: &str) -> Result<f64, Bad> {
    match v.as_f64() {
        Some(x) if x.is_finite() => Ok(x),
        _ => Err(bad(field, not_a_number(v))),
    }
}

/// A time of an input program: finite and >= 0.
fn time(v: Option<&Value>, field: &str) -> Result<f64, Bad> {
    let v = v.ok_or_else(|| bad(field, "is missing"))?;
    let t = number(v, field)?;
    if t < 0.0 {
        return Err(bad(field, format!("{v} is negative")));
    }
    Ok(t)
}

/// " [unit]", or nothing for a variable without a unit.
fn unit_suffix(var: &Var) -> String {
    if var.unit.is_empty() {
        String::new()
    } else {
        format!(" [{}]", var.unit)
    }
}

/// A value of `var`: its type and min/max checked. Returns the value as f64 (Booleans 0/1)
/// and in canonical JSON.
fn value_of(var: &Var, v: &Value, field: &str) -> Result<(f64, Value), Bad> {
    let (x, canonical) = match var.ty {
        Ty::Boolean => match v {
            Value::Bool(b) => (f64::from(u8::from(*b)), Value::Bool(*b)),
            _ => {
                return Err(bad(
                    field,
                    format!("{v} is not a Boolean (true or false) for {}", var.name),
                ))
            }
        },
        Ty::Integer => {
            let x = number(v, field)?;
            if x.fract() != 0.0 || x.abs() > f64::from(i32::MAX) {
                return Err(bad(
                    field,
                    format!("{v} is not an integer ({} is Integer)", var.name),
                ));
            }
            (x, json!(x as i64))
        }
        Ty::Real => {
            let x = number(v, field)?;
            (x, json!(x))
        }
    };
    if let Some(min) = var.min.filter(|&m| x < m) {
        return Err(bad(
            field,
            format!(
                "{v} is below the minimum {min} of {}{}",
                var.name,
                unit_suffix(var)
            ),
        ));
    }
    if let Some(max) = var.max.filter(|&m| x > m) {
        return Err(bad(
            field,
            format!(
                "{v} is above the maximum {max} of {}{}",
                var.name,
                unit_suffix(var)
            ),
        ));
    }
    Ok((x, canonical))
}

/// Collects the refusals of one case.
#[derive(Default)]
struct Errors(Vec<Bad>);

impl Errors {
    fn take<T>(&mut self, r: Result<T, Bad>) -> Option<T> {
        r.map_err(|b| self.0.push(b)).ok()
    }
}

/// The program of input `var` (a constant or a program object) and its canonical JSON.
fn program(var: &Var, v: &Value, field: &str, errs: &mut Errors) -> Option<(Program, Value)> {
    let Value::Object(m) = v else {
        let (x, c) = errs.take(value_of(var, v, field))?;
        return Some((Program::Const(x), c));
    };
    let sub = |k: &str| format!("{field}.{k}");
    let kind = match m.get("kind") {
        None if m.contains_key("on") || m.contains_key("off") => "pulse",
        None => {
            errs.0.push(bad(
                sub("kind"),
                "is missing (step, ramp, schedule, or on/off for a pulse)",
            ));
            return None;
        }
        Some(Value::String(s)) => s.as_str(),
        Some(k) => {
            errs.0
                .push(bad(sub("kind"), format!("{k} is not a string")));
            return None;
        }
    };
    let allowed: &[&str] = match kind {
        "step" => &["kind", "t0", "from", "value"],
        "ramp" => &["kind", "t0", "from", "value", "rate"],
        "pulse" => &["kind", "on", "off"],
        "schedule" => &["kind", "at", "values"],
        other => {
            errs.0.push(bad(
                sub("kind"),
                format!("unknown kind {other:?} (step, ramp, schedule or pulse)"),
            ));
            return None;
        }
    };
    let before = errs.0.len();
    for k in m.keys().filter(|k| !allowed.contains(&k.as_str())) {
        errs.0.push(bad(
            sub(k),
            format!("unknown key; a {kind} takes {}", allowed.join(", ")),
        ));
    }
    let wrong_type = match kind {
        "step" if var.ty == Ty::Boolean => Some(format!(
            "{} is Boolean: use a pulse {{\"on\": t1, \"off\": t2}} or a schedule",
            var.name
        )),
        "ramp" if var.ty != Ty::Real => Some(format!(
            "a ramp needs a Real input; {} is {}",
            var.name,
            var.ty.name()
        )),
        "pulse" if var.ty != Ty::Boolean => Some(format!(
            "a pulse (on/off) needs a Boolean input; {} is {}",
            var.name,
            var.ty.name()
        )),
        _ => None,
    };
    if let Some(why) = wrong_type {
        errs.0.push(bad(sub("kind"), why));
        return None;
    }
    let mut out = Map::new();
    if kind != "pulse" {
        out.insert("kind".into(), json!(kind));
    }
    let mut val = |k: &str, required: bool, errs: &mut Errors| -> Option<f64> {
        match m.get(k) {
            Some(x) => {
                let (x, c) = errs.take(value_of(var, x, &sub(k)))?;
                out.insert(k.into(), c);
                Some(x)
            }
            None if required => {
                errs.0.push(bad(sub(k), "is missing"));
                None
            }
            None => Some(0.0),
        }
    };
    let program = match kind {
        "step" | "ramp" => {
            let t0 = errs.take(time(m.get("t0"), &sub("t0")));
            let from = val("from", false, errs);
            let value = val("value", true, errs);
            let rate = if kind == "ramp" {
                match m.get("rate") {
                    None => errs.take(Err(bad(sub("rate"), "is missing"))),
                    Some(r) => errs.take(number(r, &sub("rate")).and_then(|x| {
                        if x > 0.0 {
                            Ok(x)
                        } else {
                            Err(bad(sub("rate"), format!("{r} is not > 0")))
                        }
                    })),
                }
            } else {
                Some(0.0)
            };
            let (t0, from, value, rate) = (t0?, from?, value?, rate?);
            out.insert("t0".into(), json!(t0));
            if kind == "step" {
                Program::Step { t0, from, value }
            } else {
                out.insert("rate".into(), json!(rate));
                Program::Ramp {
                    t0,
                    from,
                    value,
                    rate,
                }
            }
        }
        "pulse" => {
            let on = errs.take(time(m.get("on"), &sub("on")))?;
            out.insert("on".into(), json!(on));
            let mut at = vec![on];
            let mut values = vec![1.0];
            if m.contains_key("off") {
                let off = errs.take(time(m.get("off"), &sub("off")))?;
                if off <= on {
                    errs.0
                        .push(bad(sub("off"), format!("{off} is not after on = {on}")));
                    return None;
                }
                out.insert("off".into(), json!(off));
                at.push(off);
                values.push(0.0);
            }
            Program::Schedule {
                start: 0.0,
                at,
                values,
            }
        }
        _ => {
            let (Some(Value::Array(at)), Some(Value::Array(vs))) = (m.get("at"), m.get("values"))
            else {
                errs.0.push(bad(
                    field,
                    "a schedule needs lists \"at\" (times) and \"values\"",
                ));
                return None;
            };
            if at.is_empty() || at.len() != vs.len() {
                errs.0.push(bad(
                    sub("values"),
                    format!(
                        "a schedule needs as many values as times, at least one ({} times, {} values)",
                        at.len(),
                        vs.len()
                    ),
                ));
                return None;
            }
            let mut times = Vec::with_capacity(at.len());
            let mut values = Vec::with_capacity(at.len());
            let (mut times_c, mut values_c) = (Vec::new(), Vec::new());
            for (i, (t, v)) in at.iter().zip(vs).enumerate() {
                let tf = format!("{field}.at[{i}]");
                if let Some(t) = errs.take(time(Some(t), &tf)) {
                    if times.last().is_some_and(|&p| t <= p) {
                        errs.0
                            .push(bad(tf, "the times of a schedule must increase"));
                    }
                    times.push(t);
                    times_c.push(json!(t));
                }
                if let Some((x, c)) = errs.take(value_of(var, v, &format!("{field}.values[{i}]"))) {
                    values.push(x);
                    values_c.push(c);
                }
            }
            out.insert("at".into(), Value::Array(times_c));
            out.insert("values".into(), Value::Array(values_c));
            Program::Schedule {
                start: var.start.unwrap_or(0.0),
                at: times,
                values,
            }
        }
    };
    (errs.0.len() == before).then_some((program, Value::Object(out)))
}

/// Words for a name the FMU does not have: up to three settable names close to it.
fn did_you_mean(md: &ModelDescription, name: &str) -> String {
    let mut close: Vec<(usize, &str)> = md
        .vars
        .iter()
        .filter(|v| matches!(v.causality.as_str(), "parameter" | "input"))
        .map(|v| (edit_distance(name, &v.name), v.name.as_str()))
        .filter(|&(d, n)| d <= (n.len().max(name.len()) / 3).max(1))
        .collect();
    close.sort();
    let names: Vec<&str> = close.iter().take(3).map(|&(_, n)| n).collect();
    if names.is_empty() {
        String::new()
    } else {
        format!(" (did you mean {}?)", names.join(", "))
    }
}

/// Levenshtein distance of two names.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

/// The variable `name` of `section` ("parameters" or "inputs"), if a case may set it there.
fn settable<'a>(
    md: &'a ModelDescription,
    section: &str,
    name: &str,
    field: &str,
) -> Result<(usize, &'a Var), Bad> {
    let (want, what) = if section == "parameters" {
        ("parameter", "parameter")
    } else {
        ("input", "input")
    };
    let Some(i) = md.index(name) else {
        return Err(bad(
            field,
            format!(
                "unknown {what} name {name:?}: the FMU has no such parameter or input{}",
                did_you_mean(md, name)
            ),
        ));
    };
    let var = &md.vars[i];
    if var.causality == want {
        return Ok((i, var));
    }
    let why = match var.causality.as_str() {
        "parameter" => format!("{name} is a parameter; set it under \"parameters\""),
        "input" => format!("{name} is an input; set it under \"inputs\""),
        c => format!(
            "{name} is not settable (causality {c}, type {}); a case sets parameters and inputs",
            var.ty.name()
        ),
    };
    Err(bad(field, why))
}

/// Validates one case line: every refusal, and the case made of its valid parts (defaults
/// where a field is refused), which can still be initialized to find what the FMU refuses.
pub fn validate(md: &ModelDescription, case: &Value) -> (Case, Vec<Bad>) {
    let empty = Map::new();
    let (m, mut errs) = match case {
        Value::Object(m) => (m, Errors::default()),
        _ => (
            &empty,
            Errors(vec![bad("(case)", "a case is a JSON object")]),
        ),
    };
    let id = match m.get("id") {
        Some(Value::String(s)) if !s.trim().is_empty() && !s.contains(['\n', '\r', '"', ',']) => {
            Some(s.clone())
        }
        Some(v) => errs.take(Err(bad(
            "id",
            format!(
                "{v} is not a usable id (a non-empty string without quotes, commas or line breaks)"
            ),
        ))),
        None => errs.take(Err(bad("id", "is missing"))),
    };
    for k in m.keys().filter(|k| !KEYS.contains(&k.as_str())) {
        errs.0.push(bad(
            k.clone(),
            format!("unknown key; a case has {}", KEYS.join(", ")),
        ));
    }
    let mut positive = |k: &str, default: f64| -> Option<f64> {
        let x = match m.get(k) {
            None => return Some(default),
            Some(v) => errs.take(number(v, k))?,
        };
        if x > 0.0 {
            Some(x)
        } else {
            errs.take(Err(bad(k, format!("{x} is not > 0"))))
        }
    };
    let stop_time = positive("stop_time", DEFAULT_STOP_TIME);
    let step = positive("step", DEFAULT_STEP);
    let mut steps = 0;
    if let (Some(stop_time), Some(step)) = (stop_time, step) {
        let n = stop_time / step;
        let field = if m.contains_key("stop_time") || !m.contains_key("step") {
            "stop_time"
        } else {
            "step"
        };
        if (n - n.round()).abs() > 1e-6 * n.max(1.0) || n.round() < 1.0 {
            errs.0.push(bad(
                field,
                format!("stop_time {stop_time} s is not a whole number of {step} s steps"),
            ));
        } else if n > MAX_STEPS {
            errs.0
                .push(bad(field, format!("{n:.0} steps; at most {MAX_STEPS:e}")));
        } else {
            steps = n.round() as u64;
        }
    }
    let mut section = |k: &str| -> Map<String, Value> {
        match m.get(k) {
            None => Map::new(),
            Some(Value::Object(o)) => o.clone(),
            Some(v) => {
                errs.0
                    .push(bad(k, format!("{v} is not a table of variable names")));
                Map::new()
            }
        }
    };
    let (params_in, inputs_in) = (section("parameters"), section("inputs"));
    let mut parameters = Vec::new();
    let mut params_c = Map::new();
    for (name, v) in &params_in {
        let field = format!("parameters.{name}");
        let Some((i, var)) = errs.take(settable(md, "parameters", name, &field)) else {
            continue;
        };
        if v.is_object() {
            errs.0.push(bad(
                &field,
                format!("{name} is a parameter: it takes one value, not a program"),
            ));
            continue;
        }
        if let Some((x, c)) = errs.take(value_of(var, v, &field)) {
            parameters.push((i, x));
            params_c.insert(name.clone(), c);
        }
    }
    let mut inputs = Vec::new();
    let mut inputs_c = Map::new();
    for (name, v) in &inputs_in {
        let field = format!("inputs.{name}");
        let Some((i, var)) = errs.take(settable(md, "inputs", name, &field)) else {
            continue;
        };
        if let Some((p, c)) = program(var, v, &field, &mut errs) {
            inputs.push((i, p));
            inputs_c.insert(name.clone(), c);
        }
    }
    let id = id.unwrap_or_else(|| id_hint(case));
    let (stop_time, step) = match (stop_time, step) {
        (Some(t), Some(h)) if steps > 0 => (t, h),
        _ => (DEFAULT_STOP_TIME, DEFAULT_STEP),
    };
    let case = Case {
        canonical: json!({
            "id": id,
            "stop_time": stop_time,
            "step": step,
            "parameters": params_c,
            "inputs": inputs_c,
        }),
        id,
        stop_time,
        step,
        steps: (stop_time / step).round() as u64,
        parameters,
        inputs,
    };
    (case, errs.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model_description::parse;

    /// Variables of the kinds a case sets, with ranges written here (not the FMU's).
    fn md() -> ModelDescription {
        parse(
            r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" guid="{g}" modelName="T"><CoSimulation modelIdentifier="T"/>
<ModelVariables>
<ScalarVariable name="kp" valueReference="1" causality="parameter"><Real min="0" max="10" start="1"/></ScalarVariable>
<ScalarVariable name="mode" valueReference="2" causality="input"><Integer min="0" max="2" start="1"/></ScalarVariable>
<ScalarVariable name="fault" valueReference="3" causality="input"><Boolean start="false"/></ScalarVariable>
<ScalarVariable name="cmd" valueReference="4" causality="input"><Real unit="rad" min="-1" max="1"/></ScalarVariable>
<ScalarVariable name="limit" valueReference="5" causality="parameter"><Boolean start="false"/></ScalarVariable>
<ScalarVariable name="out" valueReference="6" causality="output"><Real/></ScalarVariable>
</ModelVariables></fmiModelDescription>"#,
        )
        .unwrap()
    }

    fn check(case: Value) -> Result<Case, Vec<Bad>> {
        match validate(&md(), &case) {
            (c, e) if e.is_empty() => Ok(c),
            (_, e) => Err(e),
        }
    }

    fn fields(case: Value) -> Vec<String> {
        check(case)
            .unwrap_err()
            .into_iter()
            .map(|b| b.field)
            .collect()
    }

    #[test]
    fn canonical_form_fills_defaults_and_types_numbers() {
        let c = check(json!({"id": "a", "parameters": {"kp": 2, "limit": true},
            "inputs": {"mode": 1.0, "cmd": {"kind": "step", "t0": 1, "value": 0.5},
                       "fault": {"on": 2, "off": 3}}}))
        .unwrap();
        assert_eq!(c.steps, 20_000);
        assert_eq!(
            c.canonical.to_string(),
            r#"{"id":"a","inputs":{"cmd":{"kind":"step","t0":1.0,"value":0.5},"fault":{"off":3.0,"on":2.0},"mode":1},"parameters":{"kp":2.0,"limit":true},"step":0.001,"stop_time":20.0}"#
        );
    }

    #[test]
    fn every_error_of_a_case_is_reported() {
        let f = fields(json!({"id": "b", "stop_time": -1, "colour": 1,
            "parameters": {"kpp": 1, "kp": 11, "out": 1, "mode": 1},
            "inputs": {"cmd": {"kind": "ramp", "t0": -1, "value": 2}, "fault": 1,
                       "mode": {"kind": "schedule", "at": [0, 0], "values": [1, 3]}}}));
        assert_eq!(
            f,
            [
                "colour",
                "stop_time",
                "parameters.kp",
                "parameters.kpp",
                "parameters.mode",
                "parameters.out",
                "inputs.cmd.t0",
                "inputs.cmd.value",
                "inputs.cmd.rate",
                "inputs.fault",
                "inputs.mode.at[1]",
                "inputs.mode.values[1]",
            ]
        );
    }

    #[test]
    fn messages_name_the_rule() {
        let why = |case: Value| -> String {
            check(case)
                .unwrap_err()
                .into_iter()
                .map(|b| b.why)
                .collect::<Vec<_>>()
                .join(" | ")
        };
        assert!(why(json!({"id": "c", "parameters": {"kpp": 1}})).contains("did you mean kp?"));
        assert!(why(json!({"id": "c", "parameters": {"kp": "abc"}})).contains("not numeric"));
        assert!(why(json!({"id": "c", "parameters": {"kp": "2"}})).contains("without quotes"));
        assert!(why(json!({"id": "c", "parameters": {"kp": "inf"}})).contains("not a finite"));
        assert!(why(json!({"id": "c", "parameters": {"kp": -0.5}})).contains("below the minimum 0"));
        assert!(why(json!({"id": "c", "inputs": {"mode": 1.5}})).contains("not an integer"));
        assert!(why(json!({"id": "c", "inputs": {"fault": 1}})).contains("not a Boolean"));
        assert!(why(json!({"id": "c", "parameters": {"out": 1}})).contains("not settable"));
        assert!(why(json!({"id": "c", "inputs": {"cmd": {"on": 1}}})).contains("needs a Boolean"));
        assert!(
            why(json!({"id": "c", "inputs": {"fault": {"on": 2, "off": 1}}})).contains("not after")
        );
        assert!(why(json!({"id": "c", "stop_time": 1.0005})).contains("whole number"));
        assert!(why(json!({"id": "a,b"})).contains("not a usable id"));
        assert!(
            why(json!({"id": "c", "inputs": {"cmd": {"kind": "jump"}}})).contains("unknown kind")
        );
    }

    #[test]
    fn programs_follow_their_definitions() {
        let h = 1e-3;
        let ramp = Program::Ramp {
            t0: 1.0,
            from: 0.5,
            value: -0.5,
            rate: 0.25,
        };
        // from 0.5 towards -0.5 at 0.25 per second from t = 1 s: -0.5 is reached at 5 s
        assert_eq!(ramp.at(0.5, h), 0.5);
        assert_eq!(ramp.at(3.0, h), 0.0);
        assert_eq!(ramp.at(9.0, h), -0.5);
        let c = check(json!({"id": "s", "inputs": {"mode": {"kind": "schedule", "at": [2, 4], "values": [2, 0]}}}))
            .unwrap();
        let (_, p) = &c.inputs[0];
        // before the first time the start value (1), then each value from its time on
        let got: Vec<f64> = [0.0, 1.999, 2.0, 3.0, 4.0, 7.0]
            .iter()
            .map(|&t| p.at(t, h))
            .collect();
        assert_eq!(got, [1.0, 1.0, 2.0, 2.0, 0.0, 0.0]);
    }
}
