//! The static description of an FMU: its variables, types, units and capabilities.
//!
//! One [`ModelInfo`] per FMU is the single source of truth: the export layer checks every
//! get/set against it, and `modelDescription.xml` and `documentation/index.html` are generated
//! from it (see [`super::xml`]), so code and XML cannot disagree.
#![forbid(unsafe_code)]

/// FMI 2.0 value reference.
pub type ValueRef = u32;

/// `causality` of a ScalarVariable (only the ones our FMUs use).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
}

/// `variability` of a ScalarVariable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Set before the end of initialization, constant afterwards.
    Fixed,
    /// May be changed between communication steps.
    Tunable,
    /// A real variable that changes continuously in time.
    Continuous,
    /// Changes only at communication points (integers, booleans, enumerations).
    Discrete,
}

/// A unit with its SI base-unit exponents (written to `<UnitDefinitions>`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    pub name: &'static str,
    /// Exponents of kg, m, s, A, K, mol, cd, rad (the FMI 2.0 BaseUnit attributes).
    pub base: [i8; 8],
}

impl Unit {
    /// Declares a unit from its exponents of kg, m, s and rad (all our units need).
    pub const fn si(name: &'static str, kg: i8, m: i8, s: i8, rad: i8) -> Self {
        Self {
            name,
            base: [kg, m, s, 0, 0, 0, 0, rad],
        }
    }
}

/// One item of an enumeration type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnumItem {
    pub name: &'static str,
    pub value: i32,
    pub description: &'static str,
}

/// An enumeration `<SimpleType>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnumType {
    pub name: &'static str,
    pub description: &'static str,
    pub items: &'static [EnumItem],
}

impl EnumType {
    /// The item with `value`, if any.
    pub fn item(&self, value: i32) -> Option<&'static EnumItem> {
        self.items.iter().find(|item| item.value == value)
    }
}

/// Type of a variable with its start value (`None` for calculated outputs). `min` and `max`
/// are the range the model accepts, inclusive as in FMI 2.0 (written to modelDescription.xml
/// so that tools show and enforce it); `nominal` is the typical magnitude, for scaling.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VarType {
    Real {
        unit: Option<&'static Unit>,
        start: Option<f64>,
        min: Option<f64>,
        max: Option<f64>,
        nominal: Option<f64>,
    },
    Integer {
        start: Option<i32>,
        min: Option<i32>,
        max: Option<i32>,
    },
    Boolean {
        start: Option<bool>,
    },
    Enumeration {
        declared: &'static EnumType,
        start: Option<i32>,
    },
}

/// The four FMI 2.0 access families (fmi2GetReal/Integer/Boolean/String).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Access {
    Real,
    Integer,
    Boolean,
    String,
}

impl VarType {
    /// Which fmi2Get/Set family reads and writes this type (enumerations are integers).
    pub fn access(&self) -> Access {
        match self {
            VarType::Real { .. } => Access::Real,
            VarType::Integer { .. } | VarType::Enumeration { .. } => Access::Integer,
            VarType::Boolean { .. } => Access::Boolean,
        }
    }
}

/// One ScalarVariable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    pub vr: ValueRef,
    pub description: &'static str,
    pub causality: Causality,
    pub variability: Variability,
    pub ty: VarType,
    /// For outputs: the inputs (by value reference) the output depends on at run time
    /// (ModelStructure/Outputs). Empty for parameters and inputs.
    pub depends_on: &'static [ValueRef],
}

/// The smallest declarable minimum of a strictly positive Real: FMI's `min` is inclusive, and
/// the smallest normal double excludes 0 while admitting every ordinary positive value.
pub const POSITIVE: f64 = f64::MIN_POSITIVE;

impl Variable {
    /// The same Real variable with the accepted range `min..=max`.
    pub const fn real_range(mut self, min: Option<f64>, max: Option<f64>) -> Self {
        match &mut self.ty {
            VarType::Real {
                min: low,
                max: high,
                ..
            } => {
                *low = min;
                *high = max;
            }
            _ => panic!("real_range on a variable that is not Real"),
        }
        self
    }

    /// The same Integer variable with the accepted range `min..=max`.
    pub const fn integer_range(mut self, min: Option<i32>, max: Option<i32>) -> Self {
        match &mut self.ty {
            VarType::Integer {
                min: low,
                max: high,
                ..
            } => {
                *low = min;
                *high = max;
            }
            _ => panic!("integer_range on a variable that is not Integer"),
        }
        self
    }

    /// The same Real variable with a nominal value (> 0).
    pub const fn nominal(mut self, value: f64) -> Self {
        match &mut self.ty {
            VarType::Real { nominal, .. } => *nominal = Some(value),
            _ => panic!("nominal on a variable that is not Real"),
        }
        self
    }
}

/// `<DefaultExperiment>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub tolerance: f64,
    pub step_size: f64,
}

/// Everything the export layer and the XML generator know about one FMU.
#[derive(Debug)]
pub struct ModelInfo {
    pub model_name: &'static str,
    /// Names the binary `binaries/linux64/<model_identifier>.so`.
    pub model_identifier: &'static str,
    /// Checked at fmi2Instantiate; selects this model in the registry.
    pub guid: &'static str,
    pub description: &'static str,
    pub units: &'static [&'static Unit],
    pub enum_types: &'static [&'static EnumType],
    pub variables: &'static [Variable],
    pub default_experiment: DefaultExperiment,
    pub provides_directional_derivative: bool,
    /// Extra HTML (conventions, references) for documentation/index.html.
    pub documentation_html: &'static str,
}

impl ModelInfo {
    /// The variable with value reference `vr` in access family `access`.
    ///
    /// Every table lists its variables by strictly increasing value reference (checked by a
    /// test over the registry), so value references are unique across types and a lookup is a
    /// binary search: fmi2Get/SetReal calls it for every element on every step.
    pub fn variable(&self, access: Access, vr: ValueRef) -> Option<&'static Variable> {
        let variables: &'static [Variable] = self.variables;
        self.index_of(access, vr).map(|index| &variables[index - 1])
    }

    /// 1-based index in `<ModelVariables>`, as ModelStructure refers to variables.
    pub fn index_of(&self, access: Access, vr: ValueRef) -> Option<usize> {
        let i = self.variables.binary_search_by_key(&vr, |v| v.vr).ok()?;
        (self.variables[i].ty.access() == access).then_some(i + 1)
    }
}
