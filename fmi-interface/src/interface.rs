//! Everything that defines an FMU's interface: what its `modelDescription.xml` says, and what
//! its GUID hashes.

use crate::capabilities::{Capabilities, ModelExchange};
use crate::units::Unit;
use crate::variable::{TableModel, Variable};

/// Everything that defines an FMU's interface. Each FMU's crate has one, as a `static`;
/// tests build modified copies to check that the GUID follows every field.
pub struct Interface<'a, M: TableModel> {
    /// `modelName` and `modelIdentifier` (also the binary's name).
    pub model_name: &'a str,
    /// The `description` attribute of `<fmiModelDescription>`.
    pub description: &'a str,
    /// The FMU's version.
    pub version: &'a str,
    /// The variables, in `<ModelVariables>` order and increasing value reference. The accessors
    /// are not hashed.
    pub variables: &'a [Variable<M>],
    /// The position of each value reference among `variables` ([`crate::vr_index`]), for
    /// lookups in constant time; empty: by binary search. Not hashed.
    pub vr_index: &'a [u16],
    /// The unit definitions.
    pub units: &'a [Unit],
    /// The capability flags (of `<CoSimulation>`).
    pub capabilities: &'a Capabilities,
    /// Model Exchange, if the binary implements it.
    pub model_exchange: Option<&'a ModelExchange>,
    /// The log categories (name, description).
    pub log_categories: &'a [(&'a str, &'a str)],
    /// The default experiment (start time, stop time, step size).
    pub default_experiment: (f64, f64, f64),
}

impl<M: TableModel> Clone for Interface<'_, M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M: TableModel> Copy for Interface<'_, M> {}

impl<M: TableModel> Interface<'_, M> {
    /// The variable with value reference `vr`, if any.
    pub fn by_vr(&self, vr: u32) -> Option<&Variable<M>> {
        crate::variable::by_vr_indexed(self.variables, self.vr_index, vr)
    }

    /// Whether `vr` is a continuous state or a state derivative of Model Exchange.
    pub fn is_state_or_derivative(&self, vr: u32) -> bool {
        self.model_exchange
            .is_some_and(|me| me.is_state_or_derivative(vr))
    }

    /// The variable called `name`, if any.
    pub fn by_name(&self, name: &str) -> Option<&Variable<M>> {
        crate::variable::by_name(self.variables, name)
    }

    /// The GUID of this interface.
    pub fn guid(&self) -> String {
        crate::guid::guid_of(self)
    }
}
