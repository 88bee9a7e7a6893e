//! What nws-case knows of an FMU's `modelDescription.xml`: the guid, the model name, the
//! Co-Simulation `modelIdentifier`, and every variable with its value reference, causality,
//! variability, type, unit, min, max and start, in document order.
//!
//! The XML is read by the project's one reader, [`fmi_interface::ModelDescription`]; this
//! module only narrows it to the runner's view.

use std::collections::BTreeMap;

use fmi_interface::{Kind, ModelDescription as Read};
use fmi_sys::fmi2ValueReference;

/// The type element of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ty {
    Real,
    Integer,
    Boolean,
}

impl Ty {
    /// The name the XML uses.
    pub fn name(self) -> &'static str {
        match self {
            Ty::Real => "Real",
            Ty::Integer => "Integer",
            Ty::Boolean => "Boolean",
        }
    }
}

/// One `<ScalarVariable>`. Numbers are f64 (Booleans 0/1); `min`/`max` only for Real and
/// Integer, as the standard allows them only there.
#[derive(Clone, Debug)]
pub struct Var {
    pub name: String,
    pub vr: fmi2ValueReference,
    pub ty: Ty,
    pub causality: String,
    pub variability: String,
    pub description: String,
    pub unit: String,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub start: Option<f64>,
}

/// What nws-case knows of an FMU.
#[derive(Clone, Debug)]
pub struct ModelDescription {
    pub model_name: String,
    pub guid: String,
    /// The `modelIdentifier` of `<CoSimulation>`: the binary is `binaries/linux64/<id>.so`.
    pub model_identifier: String,
    /// `canInterpolateInputs` of `<CoSimulation>`: the FMU takes input rates
    /// (`fmi2SetRealInputDerivatives`) for its continuous Real inputs.
    pub can_interpolate_inputs: bool,
    pub vars: Vec<Var>,
    by_name: BTreeMap<String, usize>,
}

impl ModelDescription {
    /// The index of the variable called `name`.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.by_name.get(name).copied()
    }

    /// The variable called `name`, or an error naming it.
    pub fn get(&self, name: &str) -> Result<&Var, String> {
        self.index(name)
            .map(|i| &self.vars[i])
            .ok_or_else(|| format!("the FMU has no variable {name}"))
    }
}

/// Reads the text of `modelDescription.xml` (FMI 2.0, Co-Simulation).
pub fn parse(xml: &str) -> Result<ModelDescription, String> {
    let md = Read::from_xml(xml).map_err(|e| format!("modelDescription.xml: {e}"))?;
    if !md.fmi_version.starts_with("2.") {
        return Err(format!(
            "modelDescription.xml is FMI {}; nws-case runs FMI 2.0 FMUs",
            md.fmi_version
        ));
    }
    let model_identifier = md
        .co_simulation
        .clone()
        .ok_or("modelDescription.xml has no <CoSimulation modelIdentifier=...>")?;
    let can_interpolate_inputs = md
        .document
        .root
        .all("CoSimulation")
        .next()
        .and_then(|cs| cs.attr("canInterpolateInputs"))
        .is_some_and(|v| v == "true");
    let vars: Vec<Var> = md
        .variables
        .iter()
        .map(|v| {
            let ty = match v.kind {
                Kind::Real => Ty::Real,
                Kind::Integer => Ty::Integer,
                Kind::Boolean => Ty::Boolean,
            };
            let ranged = matches!(ty, Ty::Real | Ty::Integer);
            Var {
                name: v.name.clone(),
                vr: v.value_reference,
                ty,
                causality: v.causality.xml_name().into(),
                variability: v.variability.xml_name().into(),
                description: v.description.clone().unwrap_or_default(),
                unit: v.unit.clone().unwrap_or_default(),
                min: v.min.filter(|_| ranged),
                max: v.max.filter(|_| ranged),
                start: v.start.map(|s| s.as_f64()),
            }
        })
        .collect();
    if vars.is_empty() {
        return Err("modelDescription.xml declares no variables".into());
    }
    let by_name = vars
        .iter()
        .enumerate()
        .map(|(i, v)| (v.name.clone(), i))
        .collect();
    Ok(ModelDescription {
        model_name: md.model_name,
        guid: md.guid,
        model_identifier,
        can_interpolate_inputs,
        vars,
        by_name,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Toy" guid="{abc}">
  <CoSimulation modelIdentifier="ToyId" canHandleVariableCommunicationStepSize="true"/>
  <ModelVariables>
    <ScalarVariable name="k" valueReference="3" causality="parameter" variability="fixed" description="a &amp; b">
      <Real unit="N/m" min="0" max="1e3" start="2.5"/>
    </ScalarVariable>
    <ScalarVariable name="on" valueReference="7" causality="input" variability="discrete">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="mode" valueReference="8" causality="input" variability="discrete">
      <Integer min="0" max="2" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="9" causality="output">
      <Real/>
    </ScalarVariable>
  </ModelVariables>
</fmiModelDescription>"#;

    #[test]
    fn reads_every_field_the_runner_uses() {
        let md = parse(XML).unwrap();
        assert_eq!(md.guid, "{abc}");
        assert_eq!(md.model_name, "Toy");
        assert_eq!(md.model_identifier, "ToyId");
        assert!(!md.can_interpolate_inputs);
        let interpolating = XML.replace(
            "canHandleVariableCommunicationStepSize=\"true\"",
            "canInterpolateInputs=\"true\"",
        );
        assert!(parse(&interpolating).unwrap().can_interpolate_inputs);
        assert_eq!(md.vars.len(), 4);
        let k = md.get("k").unwrap();
        assert_eq!(
            (k.vr, k.ty, k.causality.as_str(), k.unit.as_str()),
            (3, Ty::Real, "parameter", "N/m")
        );
        assert_eq!((k.min, k.max, k.start), (Some(0.0), Some(1e3), Some(2.5)));
        assert_eq!(k.description, "a & b");
        assert_eq!(k.variability, "fixed");
        let on = md.get("on").unwrap();
        assert_eq!((on.ty, on.start, on.min), (Ty::Boolean, Some(1.0), None));
        let mode = &md.vars[md.index("mode").unwrap()];
        assert_eq!(
            (mode.min, mode.max, mode.start),
            (Some(0.0), Some(2.0), Some(1.0))
        );
        let y = md.get("y").unwrap();
        assert_eq!(
            (y.causality.as_str(), y.variability.as_str()),
            ("output", "continuous")
        );
        assert!(md.get("nope").is_err());
    }

    #[test]
    fn refuses_what_it_cannot_use() {
        assert!(parse("<a").is_err());
        assert!(parse(&XML.replace(" guid=\"{abc}\"", "")).is_err());
        assert!(parse(&XML.replace("modelIdentifier=\"ToyId\" ", "")).is_err());
        assert!(parse(&XML.replace(" valueReference=\"3\"", "")).is_err());
    }
}
