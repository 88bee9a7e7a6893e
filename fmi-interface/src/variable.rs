//! One scalar variable of an FMU: its metadata (what `modelDescription.xml` says of it) and its
//! accessors (how the runtime reads and writes it), generic over the model type the FMU's table
//! reads and writes.

/// A model type a variable table reads and writes: what its getters see besides the model.
pub trait TableModel: 'static {
    /// The outputs computed from the model's state and inputs.
    type Outputs: 'static;
    /// Extra quantities a getter may read (running maxima); `()` when there are none.
    type Peaks: 'static;
    /// Names the model's continuous Real inputs, for input and directional derivatives; `()`
    /// for a model without continuous inputs.
    type RealInput: Copy + PartialEq + std::fmt::Debug + 'static;
}

/// What a getter reads from: the model, and the outputs and peaks that go with it. For output
/// derivatives and directional derivatives the same getters read the derivatives instead.
pub struct View<'a, M: TableModel> {
    /// The model (parameters and inputs).
    pub model: &'a M,
    /// The outputs (or their derivatives).
    pub out: &'a M::Outputs,
    /// The peaks (or their derivatives).
    pub peaks: &'a M::Peaks,
}

impl<M: TableModel> Clone for View<'_, M> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<M: TableModel> Copy for View<'_, M> {}

impl<M: TableModel> std::fmt::Debug for View<'_, M> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("View")
    }
}

/// The FMI base type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// `<Real>` (FMI 2) / `<Float64>` (FMI 3), f64.
    Real,
    /// `<Integer>` (FMI 2) / `<Int32>` (FMI 3), i32.
    Integer,
    /// `<Boolean>`.
    Boolean,
}

/// Causality.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Set by the user before or, when tunable, during the simulation.
    Parameter,
    /// Computed from parameters during initialization.
    CalculatedParameter,
    /// Set by the importer at communication points.
    Input,
    /// Computed by the FMU.
    Output,
    /// Internal to the FMU, exposed for Model Exchange: a continuous state or its derivative.
    Local,
}

/// Variability.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Fixed after initialization.
    Fixed,
    /// May change at communication points (event instants).
    Tunable,
    /// Changes only at communication points.
    Discrete,
    /// May change at any time.
    Continuous,
}

impl Causality {
    /// The attribute value `modelDescription.xml` uses.
    pub fn xml_name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        }
    }
}

impl Variability {
    /// The attribute value `modelDescription.xml` uses.
    pub fn xml_name(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// `initial`; inputs carry none, as FMI 2.0 requires.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    /// The start value is the initial value.
    Exact,
    /// Computed during initialization; no start value.
    Calculated,
}

/// A start value of the variable's type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    /// Start of a Real.
    Real(f64),
    /// Start of an Integer.
    Integer(i32),
    /// Start of a Boolean.
    Boolean(bool),
}

impl Start {
    /// The start value as a number (a Boolean as 0 or 1).
    pub fn as_f64(self) -> f64 {
        match self {
            Start::Real(x) => x,
            Start::Integer(i) => f64::from(i),
            Start::Boolean(b) => f64::from(u8::from(b)),
        }
    }
}

/// A lower or upper bound of a Real or Integer variable. The XML's `min`/`max` are inclusive;
/// an exclusive bound is written as that value there (the standard has no exclusive bound) and
/// the FMU refuses the bound itself.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bound {
    /// The bound's value.
    pub value: f64,
    /// Whether the value itself is refused.
    pub exclusive: bool,
}

impl Bound {
    /// A bound the value may equal.
    pub const fn inclusive(value: f64) -> Bound {
        Bound {
            value,
            exclusive: false,
        }
    }

    /// A bound the value must stay strictly beyond.
    pub const fn exclusive(value: f64) -> Bound {
        Bound {
            value,
            exclusive: true,
        }
    }

    /// The lower bound of a model's parameter range, if it has one.
    pub const fn min_of(r: param_range::Range) -> Option<Bound> {
        match r.min {
            Some(value) => Some(Bound {
                value,
                exclusive: r.min_exclusive,
            }),
            None => None,
        }
    }

    /// The upper bound of a model's parameter range, if it has one.
    pub const fn max_of(r: param_range::Range) -> Option<Bound> {
        match r.max {
            Some(value) => Some(Bound {
                value,
                exclusive: r.max_exclusive,
            }),
            None => None,
        }
    }

    /// Whether `x` satisfies this bound as a lower bound.
    pub fn admits_above(self, x: f64) -> bool {
        if self.exclusive {
            x > self.value
        } else {
            x >= self.value
        }
    }

    /// Whether `x` satisfies this bound as an upper bound.
    pub fn admits_below(self, x: f64) -> bool {
        if self.exclusive {
            x < self.value
        } else {
            x <= self.value
        }
    }
}

/// Reads the variable from the model and its current outputs.
pub enum Getter<M: TableModel> {
    /// Real reader.
    Real(fn(&View<M>) -> f64),
    /// Integer reader.
    Integer(fn(&View<M>) -> i32),
    /// Boolean reader.
    Boolean(fn(&View<M>) -> bool),
}

/// Writes the variable into the model; an `Err` explains why the value is refused.
pub enum Setter<M: TableModel> {
    /// Real writer.
    Real(fn(&mut M, f64) -> Result<(), &'static str>),
    /// Integer writer.
    Integer(fn(&mut M, i32) -> Result<(), &'static str>),
    /// Boolean writer.
    Boolean(fn(&mut M, bool) -> Result<(), &'static str>),
}

// Function pointers are `Copy` whatever `M` is, so these are written out instead of derived
// (a derive would ask `M: Copy`).
impl<M: TableModel> Clone for Getter<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M: TableModel> Copy for Getter<M> {}
impl<M: TableModel> std::fmt::Debug for Getter<M> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Getter::Real(_) => "Getter::Real",
            Getter::Integer(_) => "Getter::Integer",
            Getter::Boolean(_) => "Getter::Boolean",
        })
    }
}
impl<M: TableModel> Clone for Setter<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M: TableModel> Copy for Setter<M> {}
impl<M: TableModel> std::fmt::Debug for Setter<M> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Setter::Real(_) => "Setter::Real",
            Setter::Integer(_) => "Setter::Integer",
            Setter::Boolean(_) => "Setter::Boolean",
        })
    }
}

/// One scalar variable of an FMU whose model type is `M`.
#[derive(Debug)]
pub struct Variable<M: TableModel> {
    /// Name, exactly as in the interface.
    pub name: &'static str,
    /// Value reference, unique over all variables and stable across versions.
    pub vr: u32,
    /// Base type.
    pub kind: Kind,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// `initial`, `None` for inputs.
    pub initial: Option<Initial>,
    /// Unit name, one of the FMU's unit definitions, if any.
    pub unit: Option<&'static str>,
    /// Start value, present exactly where FMI requires one.
    pub start: Option<Start>,
    /// Smallest allowed value, as Real or Integer.
    pub min: Option<Bound>,
    /// Largest allowed value, as Real or Integer.
    pub max: Option<Bound>,
    /// One-line description.
    pub description: &'static str,
    /// For outputs: the inputs (by name) the output depends on algebraically.
    pub depends_on: &'static [&'static str],
    /// For continuous Real inputs: which one, for input and directional derivatives.
    pub real_input: Option<M::RealInput>,
    /// For a state derivative (Model Exchange): the value reference of its state.
    pub derivative_of: Option<u32>,
    /// The variable's nominal value (the scale of a continuous state), if given.
    pub nominal: Option<f64>,
    /// Reader.
    pub get: Getter<M>,
    /// Writer, for parameters and inputs.
    pub set: Option<Setter<M>>,
}

impl<M: TableModel> Clone for Variable<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M: TableModel> Copy for Variable<M> {}

impl<M: TableModel> Variable<M> {
    /// Why `x` is not an allowed value of this variable (non-finite, or beyond a bound), if it
    /// is not.
    pub fn refuses(&self, x: f64) -> Option<String> {
        if !x.is_finite() {
            return Some(format!("{} = {x} is not a finite number", self.name));
        }
        if let Some(min) = self.min.filter(|b| !b.admits_above(x)) {
            let rel = if min.exclusive {
                "at or below"
            } else {
                "below"
            };
            return Some(format!(
                "{} = {x} is {rel} its min {}",
                self.name, min.value
            ));
        }
        if let Some(max) = self.max.filter(|b| !b.admits_below(x)) {
            let rel = if max.exclusive {
                "at or above"
            } else {
                "above"
            };
            return Some(format!(
                "{} = {x} is {rel} its max {}",
                self.name, max.value
            ));
        }
        None
    }
}

/// The length of a [`vr_index`] of `variables`: one more than their largest value reference.
pub const fn vr_index_len<M: TableModel>(variables: &[Variable<M>]) -> usize {
    let mut len = 0;
    let mut i = 0;
    while i < variables.len() {
        let next = variables[i].vr as usize + 1;
        if next > len {
            len = next;
        }
        i += 1;
    }
    len
}

/// The position of each value reference among `variables` (`u16::MAX` where there is none),
/// built at compile time for an FMU's table, so that the FMI getters and setters find a
/// variable in constant time: `static VR_INDEX: [u16; vr_index_len(VARIABLES)] =
/// vr_index(VARIABLES);`. Panics (at compile time) if `N` is too short or there are more
/// variables than a `u16` counts.
pub const fn vr_index<M: TableModel, const N: usize>(variables: &[Variable<M>]) -> [u16; N] {
    assert!(
        variables.len() < u16::MAX as usize,
        "too many variables for a u16 index"
    );
    let mut index = [u16::MAX; N];
    let mut i = 0;
    while i < variables.len() {
        let vr = variables[i].vr as usize;
        assert!(
            vr < N,
            "the index is shorter than the largest value reference"
        );
        index[vr] = i as u16;
        i += 1;
    }
    index
}

/// The variable with value reference `vr` in `variables`, by `index` (a [`vr_index`] of them)
/// where it names it, else by binary search: `variables` are in increasing value reference
/// (each FMU's tests check it). An index of other variables is never trusted: the entry it
/// gives must carry `vr`.
pub fn by_vr_indexed<'v, M: TableModel>(
    variables: &'v [Variable<M>],
    index: &[u16],
    vr: u32,
) -> Option<&'v Variable<M>> {
    if let Some(v) = index
        .get(vr as usize)
        .and_then(|&i| variables.get(usize::from(i)))
        .filter(|v| v.vr == vr)
    {
        return Some(v);
    }
    by_vr(variables, vr)
}

/// The variable with value reference `vr` in `variables`, which are in increasing value
/// reference (each FMU's tests check it), found by binary search.
pub fn by_vr<M: TableModel>(variables: &[Variable<M>], vr: u32) -> Option<&Variable<M>> {
    variables
        .binary_search_by_key(&vr, |v| v.vr)
        .ok()
        .map(|i| &variables[i])
}

/// The variable called `name` in `variables`, if any.
pub fn by_name<'a, M: TableModel>(
    variables: &'a [Variable<M>],
    name: &str,
) -> Option<&'a Variable<M>> {
    variables.iter().find(|v| v.name == name)
}
