//! The interface of a model as data: its variables, units and enumeration types, from which
//! `modelDescription.xml` is written and the model's GUID derived. It is the single source of
//! truth for value references, start values and the checks the layer makes before a model sees
//! a value. Models usually build it with [`crate::table`] rather than by hand.

use std::fmt::Write as _;

use crate::hash::{fnv1a_128, guid_string};

/// A value of one of the FMI 2.0 scalar types the layer supports (enumerations travel as
/// integers, as in `fmi2GetInteger`/`fmi2SetInteger`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// `fmi2Real`.
    Real(f64),
    /// `fmi2Integer`, also an Enumeration's item number.
    Integer(i32),
    /// `fmi2Boolean`.
    Boolean(bool),
}

/// FMI base type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    /// `<Real>`.
    Real,
    /// `<Integer>`.
    Integer,
    /// `<Boolean>`.
    Boolean,
    /// `<Enumeration declaredType=...>`, naming one of the description's enumeration types.
    Enumeration(&'static str),
}

/// FMI 2.0 `causality`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Set by the user before initialisation (or while running, when tunable).
    Parameter,
    /// Computed from parameters during initialisation.
    CalculatedParameter,
    /// Set by the master between steps.
    Input,
    /// Computed by the model.
    Output,
    /// Internal, visible for inspection.
    Local,
}

/// FMI 2.0 `variability`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Never changes.
    Constant,
    /// Set before initialisation, then frozen.
    Fixed,
    /// May change between steps (parameters the user may retune).
    Tunable,
    /// Changes only at communication points (Booleans, integers, enumerations).
    Discrete,
    /// Real signals.
    Continuous,
}

/// FMI 2.0 `initial`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    /// The start value is the value.
    Exact,
    /// The start value is a guess, refined during initialisation.
    Approx,
    /// Computed during initialisation; no start value.
    Calculated,
}

/// Which inputs an output depends on directly (the `dependencies` of `<ModelStructure>`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Dependencies {
    /// Not declared: the output may depend on every input.
    All,
    /// On these inputs' value references only (empty: on none, e.g. a state).
    On(Vec<u32>),
}

/// One scalar variable of a model; its value reference is its position in the table.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Name, e.g. `f_cmd[1]`.
    pub name: String,
    /// FMI base type.
    pub kind: VarType,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// Start value (required unless `initial` is calculated).
    pub start: Option<Value>,
    /// Unit name, one of the description's units (Real only).
    pub unit: Option<&'static str>,
    /// Smallest admissible value (Real, and Integer codes); the layer refuses smaller ones.
    pub min: Option<f64>,
    /// Largest admissible value (Real, and Integer codes); the layer refuses larger ones.
    pub max: Option<f64>,
    /// One sentence on what it is.
    pub description: String,
    /// For outputs: the inputs it depends on directly.
    pub dependencies: Dependencies,
    /// For the Integer code of an Enumeration (see [`crate::table`], "Integer codes"): the
    /// value reference of that Enumeration. `None` for every other variable.
    pub code_of: Option<u32>,
}

impl Variable {
    /// Whether `x` is a value this Real variable can hold: a finite number, or `+INF` when the
    /// variable declares `max = INF` (a limit that may be switched off, such as a servo rate).
    pub fn admits(&self, x: f64) -> bool {
        x.is_finite() || (x == f64::INFINITY && self.max == Some(f64::INFINITY))
    }

    /// The `initial` attribute this variable has (FMI 2.0 table of defaults: constants,
    /// parameters and inputs exact, other outputs calculated, or approx with a start value).
    pub fn initial(&self) -> Initial {
        if self.variability == Variability::Constant {
            return Initial::Exact;
        }
        match self.causality {
            Causality::Parameter | Causality::Input => Initial::Exact,
            Causality::CalculatedParameter | Causality::Output | Causality::Local => {
                if self.start.is_some() {
                    Initial::Approx
                } else {
                    Initial::Calculated
                }
            }
        }
    }

    /// Whether the master may set this variable in the given phase of the instance.
    pub fn settable(&self, phase: Phase) -> bool {
        let exact_or_approx = matches!(self.initial(), Initial::Exact | Initial::Approx);
        match phase {
            Phase::BeforeInitialization => {
                self.variability != Variability::Constant && exact_or_approx
            }
            Phase::Initialization => {
                self.variability != Variability::Constant
                    && (self.initial() == Initial::Exact || self.causality == Causality::Input)
            }
            Phase::Running => {
                self.causality == Causality::Input
                    || (self.causality == Causality::Parameter
                        && self.variability == Variability::Tunable)
            }
        }
    }
}

/// The phase of an instance, as far as setting variables is concerned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Instantiated, before `fmi2EnterInitializationMode`.
    BeforeInitialization,
    /// In initialisation mode.
    Initialization,
    /// After `fmi2ExitInitializationMode`.
    Running,
}

/// A unit and its SI base-unit exponents (`<BaseUnit kg m s A K mol cd rad factor>`).
#[derive(Debug, Clone, PartialEq)]
pub struct Unit {
    /// Name used by variables' `unit` attribute.
    pub name: &'static str,
    /// Exponents of kg, m, s, A, K, mol, cd, rad.
    pub exponents: [i8; 8],
    /// Factor to the base unit (1 for coherent SI units).
    pub factor: f64,
}

impl Unit {
    /// A coherent SI unit with exponents of kg, m, s and rad.
    pub const fn si(name: &'static str, kg: i8, m: i8, s: i8, rad: i8) -> Self {
        Self {
            name,
            exponents: [kg, m, s, 0, 0, 0, 0, rad],
            factor: 1.0,
        }
    }
}

/// An enumeration type (`<SimpleType><Enumeration>` in `<TypeDefinitions>`).
#[derive(Debug, Clone, PartialEq)]
pub struct EnumerationType {
    /// Type name, referenced by [`VarType::Enumeration`].
    pub name: &'static str,
    /// One sentence.
    pub description: &'static str,
    /// Items `(name, description)`, numbered 1, 2, ... in this order.
    pub items: Vec<(&'static str, &'static str)>,
}

impl EnumerationType {
    /// The items as `1 = name, 2 = name, ...`, for messages and descriptions.
    pub fn item_list(&self) -> String {
        let items: Vec<String> = (1..)
            .zip(&self.items)
            .map(|(k, (name, _))| format!("{k} = {name}"))
            .collect();
        items.join(", ")
    }
}

/// The log categories every model of the layer declares and `fmi2SetDebugLogging` honours.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logEvents",
        "Lifecycle events: instantiation, initialisation, reset, termination",
    ),
    ("logStatusWarning", "Messages with status fmi2Warning"),
    ("logStatusDiscard", "Messages with status fmi2Discard"),
    ("logStatusError", "Messages with status fmi2Error"),
    ("logStatusFatal", "Messages with status fmi2Fatal"),
    ("logAll", "All of the above"),
];

/// `<DefaultExperiment>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    /// Start time, s.
    pub start_time: f64,
    /// Stop time, s.
    pub stop_time: f64,
    /// Communication step, s.
    pub step_size: f64,
}

/// Everything `modelDescription.xml` says about one model.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    /// `modelName`.
    pub model_name: &'static str,
    /// `modelIdentifier`, also the shared library's file name.
    pub model_identifier: &'static str,
    /// One paragraph.
    pub description: &'static str,
    /// `generationTool`: what wrote the description (the model crate, say).
    pub generation_tool: &'static str,
    /// Units used by the variables.
    pub units: Vec<Unit>,
    /// Enumeration types used by the variables.
    pub enumerations: Vec<EnumerationType>,
    /// Default experiment.
    pub default_experiment: DefaultExperiment,
    /// The variables; a variable's value reference is its index here.
    pub variables: Vec<Variable>,
}

/// An inconsistency in a model's own table (a bug of the model, found by its tests).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DescriptionError {
    /// Two variables share a name.
    #[error("variable name `{0}` is used twice")]
    DuplicateName(String),
    /// A variable uses a unit the description does not define.
    #[error("variable `{0}` uses unit `{1}`, which is not among the unit definitions")]
    UnknownUnit(String, &'static str),
    /// A variable uses an enumeration type the description does not define.
    #[error("variable `{0}` uses enumeration type `{1}`, which is not defined")]
    UnknownEnumeration(String, &'static str),
    /// Start value missing, present where forbidden, or of the wrong type.
    #[error("variable `{0}` has a missing, forbidden or mistyped start value")]
    BadStart(String),
    /// An output depends on something that is not an input.
    #[error("output `{0}` lists a dependency that is not an input")]
    BadDependency(String),
    /// An Integer code does not mirror its Enumeration (type, causality, variability, range
    /// 0..=items, start 0).
    #[error("variable `{0}` is not a valid Integer code of an Enumeration variable")]
    BadCode(String),
}

impl ModelDescription {
    /// Checks the table's internal consistency.
    pub fn validate(&self) -> Result<(), DescriptionError> {
        let mut names = std::collections::HashSet::new();
        for v in &self.variables {
            if !names.insert(v.name.as_str()) {
                return Err(DescriptionError::DuplicateName(v.name.clone()));
            }
            if let Some(u) = v.unit {
                if !self.units.iter().any(|d| d.name == u) {
                    return Err(DescriptionError::UnknownUnit(v.name.clone(), u));
                }
            }
            if let VarType::Enumeration(t) = v.kind {
                if !self.enumerations.iter().any(|e| e.name == t) {
                    return Err(DescriptionError::UnknownEnumeration(v.name.clone(), t));
                }
            }
            let typed = match (v.kind, v.start) {
                (_, None) => v.initial() == Initial::Calculated,
                (VarType::Real, Some(Value::Real(x))) => v.admits(x),
                (VarType::Integer | VarType::Enumeration(_), Some(Value::Integer(_))) => true,
                (VarType::Boolean, Some(Value::Boolean(_))) => true,
                _ => false,
            };
            if !typed {
                return Err(DescriptionError::BadStart(v.name.clone()));
            }
            if let Dependencies::On(deps) = &v.dependencies {
                let ok = deps.iter().all(|&d| {
                    self.variables
                        .get(d as usize)
                        .is_some_and(|x| x.causality == Causality::Input)
                });
                if !ok {
                    return Err(DescriptionError::BadDependency(v.name.clone()));
                }
            }
            if !self.is_valid_code(v) {
                return Err(DescriptionError::BadCode(v.name.clone()));
            }
        }
        Ok(())
    }

    /// The enumeration type of the Enumeration variable at value reference `vr`.
    pub fn enumeration_of(&self, vr: u32) -> Option<&EnumerationType> {
        match self.variables.get(vr as usize)?.kind {
            VarType::Enumeration(t) => self.enumerations.iter().find(|e| e.name == t),
            _ => None,
        }
    }

    /// A variable that is no Integer code, or a code that mirrors its Enumeration: an Integer of
    /// the same causality and variability, range 0..=items, start 0.
    fn is_valid_code(&self, v: &Variable) -> bool {
        let Some(of) = v.code_of else {
            return true;
        };
        let (Some(e), Some(target)) = (self.enumeration_of(of), self.variables.get(of as usize))
        else {
            return false;
        };
        v.kind == VarType::Integer
            && v.causality == target.causality
            && v.variability == target.variability
            && v.min == Some(0.0)
            && v.max == Some(e.items.len() as f64)
            && v.start == Some(Value::Integer(0))
    }

    /// The model's GUID: a hash of the interface (the XML written with an empty GUID), so it
    /// changes exactly when the interface does.
    pub fn guid(&self) -> String {
        guid_string(fnv1a_128(self.xml_with_guid("").as_bytes()))
    }

    /// The complete `modelDescription.xml`.
    pub fn to_xml(&self) -> String {
        self.xml_with_guid(&self.guid())
    }

    /// Value reference of the variable called `name`.
    pub fn value_reference(&self, name: &str) -> Option<u32> {
        self.variables
            .iter()
            .position(|v| v.name == name)
            .and_then(|i| u32::try_from(i).ok())
    }

    /// Value reference and name of every variable of `causality` and type `kind`, in
    /// value-reference order (the Real outputs, say, for a master that records them all).
    pub fn variables_of(&self, causality: Causality, kind: VarType) -> Vec<(u32, &str)> {
        (0u32..)
            .zip(&self.variables)
            .filter(|(_, v)| v.causality == causality && v.kind == kind)
            .map(|(vr, v)| (vr, v.name.as_str()))
            .collect()
    }

    fn xml_with_guid(&self, guid: &str) -> String {
        let mut x = String::new();
        // `write!` into a String cannot fail; the results are ignored on purpose.
        let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
        let _ = writeln!(
            x,
            r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{}" description="{}" generationTool="{}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
            esc(self.model_name),
            esc(guid),
            esc(self.description),
            esc(self.generation_tool)
        );
        let _ = writeln!(
            x,
            r#"  <CoSimulation modelIdentifier="{}" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivative="false"/>"#,
            esc(self.model_identifier)
        );
        self.write_units(&mut x);
        self.write_types(&mut x);
        let _ = writeln!(x, "  <LogCategories>");
        for (name, desc) in LOG_CATEGORIES {
            let _ = writeln!(
                x,
                r#"    <Category name="{name}" description="{}"/>"#,
                esc(desc)
            );
        }
        let _ = writeln!(x, "  </LogCategories>");
        let d = self.default_experiment;
        let _ = writeln!(
            x,
            r#"  <DefaultExperiment startTime="{}" stopTime="{}" stepSize="{}"/>"#,
            num(d.start_time),
            num(d.stop_time),
            num(d.step_size)
        );
        let _ = writeln!(x, "  <ModelVariables>");
        for (vr, v) in self.variables.iter().enumerate() {
            write_variable(&mut x, vr, v);
        }
        let _ = writeln!(x, "  </ModelVariables>");
        self.write_structure(&mut x);
        let _ = writeln!(x, "</fmiModelDescription>");
        x
    }

    fn write_units(&self, x: &mut String) {
        if self.units.is_empty() {
            return;
        }
        const BASE: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];
        let _ = writeln!(x, "  <UnitDefinitions>");
        for u in &self.units {
            let mut attrs = String::new();
            for (name, e) in BASE.iter().zip(u.exponents) {
                if e != 0 {
                    let _ = write!(attrs, r#" {name}="{e}""#);
                }
            }
            if u.factor != 1.0 {
                let _ = write!(attrs, r#" factor="{}""#, num(u.factor));
            }
            let _ = writeln!(x, r#"    <Unit name="{}">"#, esc(u.name));
            let _ = writeln!(x, r#"      <BaseUnit{attrs}/>"#);
            let _ = writeln!(x, "    </Unit>");
        }
        let _ = writeln!(x, "  </UnitDefinitions>");
    }

    fn write_types(&self, x: &mut String) {
        if self.enumerations.is_empty() {
            return;
        }
        let _ = writeln!(x, "  <TypeDefinitions>");
        for e in &self.enumerations {
            let _ = writeln!(
                x,
                r#"    <SimpleType name="{}" description="{}">"#,
                esc(e.name),
                esc(e.description)
            );
            let _ = writeln!(x, "      <Enumeration>");
            for (i, (name, desc)) in e.items.iter().enumerate() {
                let _ = writeln!(
                    x,
                    r#"        <Item name="{}" value="{}" description="{}"/>"#,
                    esc(name),
                    i + 1,
                    esc(desc)
                );
            }
            let _ = writeln!(x, "      </Enumeration>");
            let _ = writeln!(x, "    </SimpleType>");
        }
        let _ = writeln!(x, "  </TypeDefinitions>");
    }

    fn write_structure(&self, x: &mut String) {
        let _ = writeln!(x, "  <ModelStructure>");
        let outputs: Vec<(usize, &Variable)> = self
            .variables
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == Causality::Output)
            .collect();
        if !outputs.is_empty() {
            let _ = writeln!(x, "    <Outputs>");
            for (vr, v) in &outputs {
                let deps = match &v.dependencies {
                    Dependencies::All => String::new(),
                    Dependencies::On(list) => {
                        let idx: Vec<String> = list.iter().map(|d| (d + 1).to_string()).collect();
                        format!(r#" dependencies="{}""#, idx.join(" "))
                    }
                };
                let _ = writeln!(x, r#"      <Unknown index="{}"{deps}/>"#, vr + 1);
            }
            let _ = writeln!(x, "    </Outputs>");
        }
        let initial: Vec<usize> = self
            .variables
            .iter()
            .enumerate()
            .filter(|(_, v)| {
                matches!(
                    v.causality,
                    Causality::Output | Causality::CalculatedParameter
                ) && matches!(v.initial(), Initial::Approx | Initial::Calculated)
            })
            .map(|(vr, _)| vr)
            .collect();
        if !initial.is_empty() {
            let _ = writeln!(x, "    <InitialUnknowns>");
            for vr in initial {
                let _ = writeln!(x, r#"      <Unknown index="{}"/>"#, vr + 1);
            }
            let _ = writeln!(x, "    </InitialUnknowns>");
        }
        let _ = writeln!(x, "  </ModelStructure>");
    }
}

impl Causality {
    /// The attribute value in `modelDescription.xml`.
    pub fn name(self) -> &'static str {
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
    /// The attribute value in `modelDescription.xml`.
    pub fn name(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

impl VarType {
    /// The type element's name in `modelDescription.xml`.
    pub fn element(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::Enumeration(_) => "Enumeration",
        }
    }
}

fn write_variable(x: &mut String, vr: usize, v: &Variable) {
    let causality = v.causality.name();
    let variability = v.variability.name();
    let initial = match (v.causality, v.initial()) {
        // Written only where it differs from the default of the causality/variability pair.
        (
            Causality::CalculatedParameter | Causality::Output | Causality::Local,
            Initial::Approx,
        ) => r#" initial="approx""#,
        _ => "",
    };
    let _ = writeln!(
        x,
        r#"    <ScalarVariable name="{}" valueReference="{vr}" description="{}" causality="{causality}" variability="{variability}"{initial}>"#,
        esc(&v.name),
        esc(&v.description)
    );
    let mut attrs = String::new();
    if let Some(u) = v.unit {
        let _ = write!(attrs, r#" unit="{}""#, esc(u));
    }
    if let Some(m) = v.min {
        let _ = write!(attrs, r#" min="{}""#, bound(v.kind, m));
    }
    if let Some(m) = v.max {
        let _ = write!(attrs, r#" max="{}""#, bound(v.kind, m));
    }
    if let VarType::Enumeration(t) = v.kind {
        let _ = write!(attrs, r#" declaredType="{}""#, esc(t));
    }
    match v.start {
        Some(Value::Real(s)) => {
            let _ = write!(attrs, r#" start="{}""#, num(s));
        }
        Some(Value::Integer(s)) => {
            let _ = write!(attrs, r#" start="{s}""#);
        }
        Some(Value::Boolean(s)) => {
            let _ = write!(attrs, r#" start="{s}""#);
        }
        None => {}
    }
    let _ = writeln!(x, "      <{}{attrs}/>", v.kind.element());
    let _ = writeln!(x, "    </ScalarVariable>");
}

/// A Real as XML: Rust's shortest representation that reads back to the same f64.
pub(crate) fn num(v: f64) -> String {
    // xs:double spells the infinities INF and -INF (Rust's Debug writes inf).
    if v.is_infinite() {
        (if v > 0.0 { "INF" } else { "-INF" }).to_string()
    } else {
        format!("{v:?}")
    }
}

/// A `min`/`max` bound: an integer for an Integer variable (`xs:int` in the schema), a Real
/// otherwise.
pub(crate) fn bound(kind: VarType, v: f64) -> String {
    match kind {
        // The bounds of Integer variables are integers by construction (table.rs).
        VarType::Integer => format!("{}", v as i64),
        _ => num(v),
    }
}

/// Text escaped for XML and HTML attribute values and content.
pub(crate) fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
