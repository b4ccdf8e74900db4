//! Declarative variable tables: each group of variables is declared once, and that declaration
//! yields the `<ModelVariables>` entries, the value references and typed reads and writes.
//!
//! A model's variables are declared in [blocks](crate::block!): a struct of typed handles
//! ([`Real`], [`Reals`], [`Boolean`], [`Booleans`], [`Integer`], [`Enum`], [`Fields`]), each
//! with its [`Spec`] (name, causality, variability, start, unit, range, description). Declaring
//! a block appends its variables to a [`TableBuilder`]; value references are assigned in
//! declaration order, so a model made of several blocks is *declared* by listing them, and the
//! same block can serve several models (each gets its own handles). A handle reads and writes
//! through [`Values::get`]/[`Values::set`]; its type is fixed at compile time and it remembers
//! its table, so a mix-up is an error, never a silent 0.
//!
//! Enumerations are declared once as [`Enumeration`] statics over a Rust enum: item numbers
//! (1, 2, ... in declaration order), names and descriptions come from that one list.
//!
//! **Integer codes.** Every Enumeration variable `name` gets an Integer twin `name_code`,
//! appended after every declared variable (no declared variable's value reference moves), of
//! the same causality and variability, range `0..=items` and start 0: masters that do not read
//! Enumeration variables (Ecos and libcosim drop them) set the switch through it. 0 leaves the
//! Enumeration in force; an item number selects that item and takes precedence over the
//! Enumeration, whose handle ([`Enum`]) reads the switch in force. The code has its own value
//! reference: it is not an alias of the Enumeration, because FMI 2.0 (section 2.2.7) makes
//! Integer and Enumeration one value-reference space in which variables sharing a value
//! reference are aliases, and forbids two aliases that can both be set with `fmi2SetXXX`, or
//! that both have a start value (see the crate README, "Integer codes of Enumerations").
//!
//! ```
//! use fmi2_export::block;
//! use fmi2_export::table::{input, output, parameter, Real, Reals, Table, Header};
//!
//! block! {
//!     /// A toy block.
//!     pub struct Toy {
//!         k: Real = parameter("k", 2.0).unit("1/s") => "Gain",
//!         u: Reals<2> = input("u", 0.0) => "Input {i}",
//!         y: Real = output("y") => "Output",
//!     }
//! }
//! let table = Table::build(Header::new("Toy", "A toy model").unit("1/s", [0, 0, -1, 0]), |t| t.block::<Toy>())?;
//! let d = &table.info.description;
//! assert_eq!(d.variables[2].name, "u[2]");
//! assert_eq!(table.vars.u.vr(1), 2);
//! # Ok::<(), fmi2_export::table::TableError>(())
//! ```

use std::marker::PhantomData;
use std::ops::Range;

use crate::description::{
    Causality, DefaultExperiment, Dependencies, DescriptionError, EnumerationType,
    ModelDescription, Unit, Value, VarType, Variability, Variable,
};
use crate::hash::fnv1a_64;
pub use crate::values::Scalar;
use crate::values::{Access, Values, VarError};

/// Identifies the table (model) a handle or a value store belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TableId(u64);

impl TableId {
    /// The id of the model with this `modelIdentifier`.
    pub fn of(model_identifier: &str) -> Self {
        Self(fnv1a_64(model_identifier.as_bytes()))
    }
}

/// An enumeration type over the Rust enum `T`: its items, numbered 1, 2, ... in this order.
#[derive(Debug)]
pub struct Enumeration<T: 'static> {
    /// Type name (`<SimpleType name=...>`).
    pub name: &'static str,
    /// One sentence.
    pub description: &'static str,
    /// `(value, item name, item description)`.
    pub items: &'static [(T, &'static str, &'static str)],
}

impl<T: Copy + PartialEq + 'static> Enumeration<T> {
    /// Declares the type.
    pub const fn new(
        name: &'static str,
        description: &'static str,
        items: &'static [(T, &'static str, &'static str)],
    ) -> Self {
        Self {
            name,
            description,
            items,
        }
    }

    /// The item number of `value` (1-based), if it is an item.
    pub fn item(&self, value: T) -> Option<i32> {
        let k = self.items.iter().position(|(v, _, _)| *v == value)?;
        i32::try_from(k + 1).ok()
    }

    /// The value of item number `item`.
    pub fn value(&self, item: i32) -> Option<T> {
        let k = usize::try_from(item).ok()?.checked_sub(1)?;
        self.items.get(k).map(|(v, _, _)| *v)
    }

    /// The value whose item is called `name`.
    pub fn by_name(&self, name: &str) -> Option<T> {
        self.items.iter().find(|(_, n, _)| *n == name).map(|i| i.0)
    }

    /// The item name of `value`.
    pub fn name_of(&self, value: T) -> Option<&'static str> {
        self.items.iter().find(|(v, _, _)| *v == value).map(|i| i.1)
    }
}

impl<T: 'static> Enumeration<T> {
    fn to_type(&self) -> EnumerationType {
        EnumerationType {
            name: self.name,
            description: self.description,
            items: self.items.iter().map(|(_, n, d)| (*n, *d)).collect(),
        }
    }
}

#[derive(Debug, Clone)]
enum Names {
    /// `base[1]`, `base[2]`, ...
    Indexed(String),
    /// One name per variable.
    List(Vec<String>),
}

/// The declaration of a group of variables of one type (`T`: `f64`, `bool`, `i32` or an
/// enumeration's Rust type): made by [`input`], [`parameter`], [`tunable`], [`output`],
/// [`constant`] or [`Enumeration::parameter`], refined by the builder methods.
///
/// In a description, `{i}` stands for the 1-based index of the variable in its group.
#[derive(Debug, Clone)]
pub struct Spec<T: 'static> {
    names: Names,
    causality: Causality,
    variability: Option<Variability>,
    kind: VarType,
    start: Vec<Value>,
    units: Vec<&'static str>,
    min: Option<f64>,
    max: Option<f64>,
    docs: Vec<String>,
    note: Option<String>,
    enumeration: Option<&'static Enumeration<T>>,
    _t: PhantomData<T>,
}

fn spec<T>(
    name: &str,
    causality: Causality,
    kind: VarType,
    start: Vec<Value>,
    enumeration: Option<&'static Enumeration<T>>,
) -> Spec<T> {
    Spec {
        names: Names::Indexed(name.to_owned()),
        causality,
        variability: None,
        kind,
        start,
        units: vec![],
        min: None,
        max: None,
        docs: vec![],
        note: None,
        enumeration,
        _t: PhantomData,
    }
}

/// Inputs set by the master between steps (continuous if Real, discrete otherwise), starting at
/// `start`.
pub fn input<T: Scalar>(name: &str, start: T) -> Spec<T> {
    spec(name, Causality::Input, T::KIND, vec![start.value()], None)
}

/// Fixed parameters (set before initialisation), starting at `start`.
pub fn parameter<T: Scalar>(name: &str, start: T) -> Spec<T> {
    spec(
        name,
        Causality::Parameter,
        T::KIND,
        vec![start.value()],
        None,
    )
    .variability(Variability::Fixed)
}

/// Tunable parameters (may change between steps), starting at `start`.
pub fn tunable<T: Scalar>(name: &str, start: T) -> Spec<T> {
    parameter(name, start).variability(Variability::Tunable)
}

/// Outputs computed by the model (continuous if Real, discrete otherwise).
pub fn output<T: Scalar>(name: &str) -> Spec<T> {
    spec(name, Causality::Output, T::KIND, vec![], None)
}

/// Constant outputs (their start value is their value).
pub fn constant<T: Scalar>(name: &str, value: T) -> Spec<T> {
    spec(name, Causality::Output, T::KIND, vec![value.value()], None)
        .variability(Variability::Constant)
}

impl<T: Copy + PartialEq + 'static> Enumeration<T> {
    /// A fixed Enumeration parameter of this type, starting at `start` (`.tunable()` to let it
    /// change between steps).
    pub fn parameter(&'static self, name: &str, start: T) -> Spec<T> {
        let item = self.item(start).unwrap_or(0);
        spec(
            name,
            Causality::Parameter,
            VarType::Enumeration(self.name),
            vec![Value::Integer(item)],
            Some(self),
        )
        .variability(Variability::Fixed)
    }
}

impl<T: 'static> Spec<T> {
    /// Sets the variability (default: fixed for parameters, continuous for Real inputs and
    /// outputs, discrete for the other types).
    pub fn variability(mut self, v: Variability) -> Self {
        self.variability = Some(v);
        self
    }

    /// A parameter the master may change between steps.
    pub fn tunable(self) -> Self {
        self.variability(Variability::Tunable)
    }

    /// One unit for every variable of the group.
    pub fn unit(mut self, unit: &'static str) -> Self {
        self.units = vec![unit];
        self
    }

    /// One unit per variable.
    pub fn units(mut self, units: &[&'static str]) -> Self {
        self.units = units.to_vec();
        self
    }

    /// The admissible range (Real only): the layer refuses values outside it.
    pub fn range(mut self, min: f64, max: f64) -> Self {
        self.min = Some(min);
        self.max = Some(max);
        self
    }

    /// The smallest admissible value (Real only).
    pub fn min(mut self, min: f64) -> Self {
        self.min = Some(min);
        self
    }

    /// The largest admissible value (Real only).
    pub fn max(mut self, max: f64) -> Self {
        self.max = Some(max);
        self
    }

    /// The description of every variable (`{i}`: its 1-based index in the group).
    pub fn doc(mut self, doc: impl Into<String>) -> Self {
        self.docs = vec![doc.into()];
        self
    }

    /// One description per variable.
    pub fn docs<S: Into<String>>(mut self, docs: impl IntoIterator<Item = S>) -> Self {
        self.docs = docs.into_iter().map(Into::into).collect();
        self
    }

    /// Sets the description unless one is set already (used by [`crate::block!`]).
    pub fn doc_or(self, doc: &str) -> Self {
        if self.docs.is_empty() {
            self.doc(doc)
        } else {
            self
        }
    }

    /// Appends ` (note)` to every description (for a block reused in another context).
    pub fn note(mut self, note: impl Into<String>) -> Self {
        self.note = Some(note.into());
        self
    }

    /// One name per variable instead of `name[1]`, `name[2]`, ...
    pub fn names<S: Into<String>>(mut self, names: impl IntoIterator<Item = S>) -> Self {
        self.names = Names::List(names.into_iter().map(Into::into).collect());
        self
    }
}

impl<T: Scalar> Spec<T> {
    /// One start value per variable.
    pub fn starts(mut self, starts: &[T]) -> Self {
        self.start = starts.iter().map(|s| s.value()).collect();
        self
    }
}

/// One field of a parameter struct `S` as a Real variable: how it is named, documented and
/// accessed. A list of them declares a [`Fields`] group once for every model that uses `S`.
#[derive(Debug)]
pub struct Field<S: 'static> {
    /// Variable name.
    pub name: &'static str,
    /// Unit, if any.
    pub unit: Option<&'static str>,
    /// Smallest admissible value, if any.
    pub min: Option<f64>,
    /// Largest admissible value, if any; `Some(f64::INFINITY)` also admits `+INF` itself
    /// ([`crate::description::Variable::admits`]).
    pub max: Option<f64>,
    /// One sentence.
    pub doc: &'static str,
    /// Reads the field.
    pub get: fn(&S) -> f64,
    /// Writes the field.
    pub set: fn(&mut S, f64),
}

/// The declaration of a [`Fields`] group: parameters that are the fields of `S`, starting at
/// `S::default()`.
#[derive(Debug)]
pub struct FieldsSpec<S: 'static> {
    fields: &'static [Field<S>],
    without: Vec<&'static str>,
    variability: Variability,
    note: Option<String>,
}

/// Fixed parameters made of the fields `list` of `S`.
pub fn fields<S>(list: &'static [Field<S>]) -> FieldsSpec<S> {
    FieldsSpec {
        fields: list,
        without: vec![],
        variability: Variability::Fixed,
        note: None,
    }
}

impl<S> FieldsSpec<S> {
    /// Leaves out the fields called `names` (they keep their `S::default()` value on reads).
    pub fn without(mut self, names: &[&'static str]) -> Self {
        self.without.extend_from_slice(names);
        self
    }

    /// Appends ` (note)` to every description.
    pub fn note(mut self, note: impl Into<String>) -> Self {
        self.note = Some(note.into());
        self
    }

    /// Tunable instead of fixed parameters.
    pub fn tunable(mut self) -> Self {
        self.variability = Variability::Tunable;
        self
    }

    /// Sets nothing: a field list carries its own descriptions (used by [`crate::block!`]).
    pub fn doc_or(self, _doc: &str) -> Self {
        self
    }
}

/// Why a table could not be built: an inconsistency in a model's own declarations (a bug of the
/// model, found by its tests).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TableError {
    /// A group's declaration does not fit its handle.
    #[error("variable group `{group}`: {reason}")]
    Group {
        /// The group's (first) name.
        group: String,
        /// What is wrong.
        reason: String,
    },
    /// The description is inconsistent (duplicate names, unknown units, ...).
    #[error("{0}")]
    Description(#[from] DescriptionError),
}

/// Collects the variables of a model in value-reference order.
#[derive(Debug)]
pub struct TableBuilder {
    id: TableId,
    vars: Vec<Variable>,
    enums: Vec<EnumerationType>,
    errors: Vec<TableError>,
    /// The value references of the Enumeration variables declared, in order: each gets its
    /// Integer code after every declared variable.
    switches: Vec<u32>,
}

impl TableBuilder {
    /// The value reference the next variable gets.
    pub fn next_vr(&self) -> u32 {
        u32::try_from(self.vars.len()).unwrap_or(u32::MAX)
    }

    /// The id of the table being built.
    pub fn id(&self) -> TableId {
        self.id
    }

    /// Declares one group: appends its variables and returns its handle.
    pub fn add<H: Declare>(&mut self, spec: H::Spec) -> H {
        H::declare(self, spec)
    }

    /// Declares a block (a struct of groups, see [`crate::block!`]).
    pub fn block<B: Block>(&mut self) -> B {
        B::declare(self)
    }

    /// Declares that the outputs `outputs` depend directly on the inputs `on` only (the
    /// `dependencies` of `<ModelStructure><Outputs>`; the default is "on every input").
    pub fn depends(&mut self, outputs: Range<u32>, on: &[u32]) {
        for vr in outputs {
            if let Some(v) = self.vars.get_mut(vr as usize) {
                v.dependencies = Dependencies::On(on.to_vec());
            }
        }
    }

    /// The variables declared so far.
    pub fn variables(&self) -> &[Variable] {
        &self.vars
    }

    fn fail(&mut self, group: &str, reason: impl Into<String>) {
        self.errors.push(TableError::Group {
            group: group.to_owned(),
            reason: reason.into(),
        });
    }

    fn register(&mut self, e: EnumerationType) {
        if !self.enums.iter().any(|x| x.name == e.name) {
            self.enums.push(e);
        }
    }

    /// Appends `n` variables of `spec`; returns the first value reference.
    fn push_group<T>(&mut self, spec: Spec<T>, n: usize) -> u32 {
        let first = self.next_vr();
        let group = match &spec.names {
            Names::Indexed(base) => base.clone(),
            Names::List(list) => list.first().cloned().unwrap_or_default(),
        };
        let fits = |len: usize| len <= 1 || len == n;
        let counts = [
            (spec.start.len(), "start values"),
            (spec.units.len(), "units"),
            (spec.docs.len(), "descriptions"),
        ];
        for (len, what) in counts {
            if !fits(len) {
                self.fail(&group, format!("{len} {what} for {n} variables"));
            }
        }
        if let Names::List(list) = &spec.names {
            if list.len() != n {
                self.fail(&group, format!("{} names for {n} variables", list.len()));
            }
        }
        if let Some(e) = spec.enumeration {
            self.register(e.to_type());
            self.switches.extend((first..).take(n));
        }
        let variability = spec
            .variability
            .unwrap_or(match (spec.causality, spec.kind) {
                (Causality::Parameter | Causality::CalculatedParameter, _) => Variability::Fixed,
                (_, VarType::Real) => Variability::Continuous,
                _ => Variability::Discrete,
            });
        for i in 0..n {
            let pick = |k: usize| if k == 1 { 0 } else { i };
            let name = match &spec.names {
                Names::Indexed(base) if n == 1 => base.clone(),
                Names::Indexed(base) => format!("{base}[{}]", i + 1),
                Names::List(list) => list.get(i).cloned().unwrap_or_default(),
            };
            let mut description = spec
                .docs
                .get(pick(spec.docs.len()))
                .map(|d| d.replace("{i}", &(i + 1).to_string()))
                .unwrap_or_default();
            if let Some(note) = &spec.note {
                description = format!("{description} ({note})");
            }
            self.vars.push(Variable {
                name,
                kind: spec.kind,
                causality: spec.causality,
                variability,
                start: spec.start.get(pick(spec.start.len())).copied(),
                unit: spec.units.get(pick(spec.units.len())).copied(),
                min: spec.min,
                max: spec.max,
                description,
                dependencies: Dependencies::All,
                code_of: None,
            });
        }
        first
    }

    /// Appends the Integer code of every Enumeration variable, after every declared variable
    /// (so that no declared variable's value reference depends on them): `<name>_code`, of the
    /// Enumeration's causality and variability, range 0..=items, start 0 (the Enumeration in
    /// force). See the module documentation, "Integer codes".
    fn append_codes(&mut self) {
        for vr in std::mem::take(&mut self.switches) {
            let target = self.vars[vr as usize].clone();
            let VarType::Enumeration(t) = target.kind else {
                continue;
            };
            let Some(e) = self.enums.iter().find(|e| e.name == t) else {
                continue;
            };
            let description = format!(
                "`{}` as an Integer, for masters that do not read Enumeration variables (Ecos, \
                 libcosim): 0 (the start) leaves `{}` in force; {} select that item and take \
                 precedence over `{}`",
                target.name,
                target.name,
                e.item_list(),
                target.name
            );
            self.vars.push(Variable {
                name: format!("{}_code", target.name),
                kind: VarType::Integer,
                start: Some(Value::Integer(0)),
                unit: None,
                min: Some(0.0),
                max: Some(e.items.len() as f64),
                description,
                dependencies: Dependencies::All,
                code_of: Some(vr),
                ..target
            });
        }
    }
}

/// A handle type that can be declared from its spec.
pub trait Declare: Sized {
    /// The declaration it is made from.
    type Spec;
    /// Appends the variables to `t` and returns the handle.
    fn declare(t: &mut TableBuilder, spec: Self::Spec) -> Self;
}

/// A struct of handles declared together (written with [`crate::block!`]).
pub trait Block: Sized {
    /// Declares every group of the block, in order.
    fn declare(t: &mut TableBuilder) -> Self;
}

/// Declares a block: a struct of variable handles whose groups are appended to a table in
/// field order, each field written `name: Handle = spec => "description"`.
///
/// The description is the field's documentation and the variables' description (unless the
/// spec gives its own with `.doc(...)`/`.docs(...)`; `{i}` stands for the 1-based index).
/// Earlier fields are in scope in later specs.
#[macro_export]
macro_rules! block {
    (
        $(#[$meta:meta])*
        $vis:vis struct $name:ident {
            $( $field:ident : $ty:ty = $spec:expr => $doc:literal ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone)]
        $vis struct $name {
            $( #[doc = $doc] pub $field: $ty, )*
        }

        impl $crate::table::Block for $name {
            fn declare(t: &mut $crate::table::TableBuilder) -> Self {
                $( let $field = t.add::<$ty>(($spec).doc_or($doc)); )*
                Self { $( $field ),* }
            }
        }
    };
}

/// Declares a struct of blocks (a model's whole table, say) and its [`Block`] impl: each field
/// is declared in field order, by [`TableBuilder::block`], or, for a field written
/// `name: Type = spec`, as one group by [`TableBuilder::add`] with that spec. Composition is
/// so declared: a model made of others' blocks lists them.
///
/// ```ignore
/// fmi2_export::blocks! {
///     /// The variables of the model.
///     pub struct Vars {
///         /// The inputs.
///         pub inputs: Inputs,
///         /// The parameters.
///         pub params: Fields<Params> = parameters(),
///     }
/// }
/// ```
#[macro_export]
macro_rules! blocks {
    (
        $(#[$meta:meta])*
        $vis:vis struct $name:ident {
            $( $(#[$fmeta:meta])* pub $field:ident : $ty:ty $(= $spec:expr)? ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone)]
        $vis struct $name {
            $( $(#[$fmeta])* pub $field: $ty, )*
        }

        impl $crate::table::Block for $name {
            fn declare(t: &mut $crate::table::TableBuilder) -> Self {
                $( let $field = $crate::__declare_part!(t $(, $spec)?); )*
                Self { $( $field ),* }
            }
        }
    };
}

/// One field of [`crate::blocks!`]: a block, or a group from its spec.
#[doc(hidden)]
#[macro_export]
macro_rules! __declare_part {
    ($t:ident) => {
        $t.block()
    };
    ($t:ident, $spec:expr) => {
        $t.add($spec)
    };
}

macro_rules! scalar_handle {
    ($(#[$doc:meta])* $name:ident, $t:ty, $read:ident, $value:ident) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy)]
        pub struct $name {
            vr: u32,
            table: TableId,
        }

        impl $name {
            /// Its value reference.
            pub fn vr(&self) -> u32 {
                self.vr
            }

            /// Its value reference, as a range.
            pub fn vrs(&self) -> Range<u32> {
                self.vr..self.vr + 1
            }
        }

        impl Declare for $name {
            type Spec = Spec<$t>;
            fn declare(t: &mut TableBuilder, spec: Spec<$t>) -> Self {
                Self {
                    vr: t.push_group(spec, 1),
                    table: t.id,
                }
            }
        }

        impl Access for $name {
            type Value = $t;
            fn table(&self) -> TableId {
                self.table
            }
            fn vrs(&self) -> Range<u32> {
                self.vr..self.vr + 1
            }
            fn read(&self, values: &Values) -> Result<$t, VarError> {
                values.$read(self.vr)
            }
            fn write(&self, values: &mut Values, value: &$t) -> Result<(), VarError> {
                values.put(self.vr, Value::$value(*value))
            }
        }
    };
}

macro_rules! array_handle {
    ($(#[$doc:meta])* $name:ident, $t:ty) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy)]
        pub struct $name<const N: usize> {
            first: u32,
            table: TableId,
        }

        impl<const N: usize> $name<N> {
            /// The value reference of element `i` (0-based).
            pub fn vr(&self, i: usize) -> u32 {
                self.first + i as u32
            }

            /// The value references of the group.
            pub fn vrs(&self) -> Range<u32> {
                self.first..self.first + N as u32
            }
        }

        impl<const N: usize> Declare for $name<N> {
            type Spec = Spec<$t>;
            fn declare(t: &mut TableBuilder, spec: Spec<$t>) -> Self {
                Self {
                    first: t.push_group(spec, N),
                    table: t.id,
                }
            }
        }

        impl<const N: usize> Access for $name<N> {
            type Value = [$t; N];
            fn table(&self) -> TableId {
                self.table
            }
            fn vrs(&self) -> Range<u32> {
                self.first..self.first + N as u32
            }
            fn read(&self, values: &Values) -> Result<[$t; N], VarError> {
                let slots = values.group(self.first, N)?;
                let mut out = [<$t>::default(); N];
                for (k, (o, slot)) in out.iter_mut().zip(slots).enumerate() {
                    // A slot of another type: the single read names it in its error.
                    *o = match <$t as Scalar>::of(slot) {
                        Some(x) => x,
                        None => values.scalar(self.first + k as u32)?,
                    };
                }
                Ok(out)
            }
            fn write(&self, values: &mut Values, value: &[$t; N]) -> Result<(), VarError> {
                let slots = values.group_mut(self.first, N)?;
                if slots.iter().all(|s| <$t as Scalar>::of(s).is_some()) {
                    for (slot, &x) in slots.iter_mut().zip(value) {
                        *slot = x.value();
                    }
                    return Ok(());
                }
                // A slot of another type: the error names it.
                for (i, &x) in value.iter().enumerate() {
                    values.put(self.first + i as u32, x.value())?;
                }
                Ok(())
            }
        }
    };
}

scalar_handle!(
    /// One Real variable.
    Real,
    f64,
    real,
    Real
);
scalar_handle!(
    /// One Boolean variable.
    Boolean,
    bool,
    boolean,
    Boolean
);
scalar_handle!(
    /// One Integer variable.
    Integer,
    i32,
    integer,
    Integer
);
array_handle!(
    /// `N` Real variables (`name[1]` ... `name[N]`, or the names of [`Spec::names`]).
    Reals,
    f64
);
array_handle!(
    /// `N` Boolean variables.
    Booleans,
    bool
);

/// One Enumeration variable holding a value of `T`.
#[derive(Debug, Clone, Copy)]
pub struct Enum<T: 'static> {
    vr: u32,
    table: TableId,
    decl: Option<&'static Enumeration<T>>,
}

impl<T: 'static> Enum<T> {
    /// Its value reference.
    pub fn vr(&self) -> u32 {
        self.vr
    }

    /// Its enumeration type (`None` only in a table that failed to build).
    pub fn enumeration(&self) -> Option<&'static Enumeration<T>> {
        self.decl
    }
}

impl<T: Copy + PartialEq + 'static> Declare for Enum<T> {
    type Spec = Spec<T>;
    fn declare(t: &mut TableBuilder, spec: Spec<T>) -> Self {
        let decl = spec.enumeration;
        if decl.is_none() {
            let group = match &spec.names {
                Names::Indexed(n) => n.clone(),
                Names::List(l) => l.first().cloned().unwrap_or_default(),
            };
            t.fail(
                &group,
                "an Enum handle needs a spec made by Enumeration::parameter",
            );
        }
        Self {
            vr: t.push_group(spec, 1),
            table: t.id,
            decl,
        }
    }
}

impl<T: Copy + PartialEq + 'static> Access for Enum<T> {
    type Value = T;
    fn table(&self) -> TableId {
        self.table
    }
    fn vrs(&self) -> Range<u32> {
        self.vr..self.vr + 1
    }
    fn read(&self, values: &Values) -> Result<T, VarError> {
        // The switch in force: the Integer code when set, else the Enumeration.
        let item = values.switch(self.vr)?;
        let name = self.decl.map_or("?", |d| d.name);
        self.decl
            .and_then(|d| d.value(item))
            .ok_or(VarError::NotAnItem {
                vr: self.vr,
                item,
                enumeration: name,
            })
    }
    fn write(&self, values: &mut Values, value: &T) -> Result<(), VarError> {
        let name = self.decl.map_or("?", |d| d.name);
        let item = self
            .decl
            .and_then(|d| d.item(*value))
            .ok_or(VarError::NoSuchItem {
                vr: self.vr,
                enumeration: name,
            })?;
        values.put(self.vr, Value::Integer(item))
    }
}

/// Parameters that are fields of a struct `S` (see [`Field`]): read as a whole `S`, the fields
/// left out keeping their `S::default()` values.
#[derive(Debug, Clone)]
pub struct Fields<S: 'static> {
    first: u32,
    table: TableId,
    fields: Vec<&'static Field<S>>,
}

impl<S: 'static> Fields<S> {
    /// The value references of the group.
    pub fn vrs(&self) -> Range<u32> {
        self.first..self.first + self.fields.len() as u32
    }

    /// The value reference of the field called `name`, if declared.
    pub fn vr_of(&self, name: &str) -> Option<u32> {
        let k = self.fields.iter().position(|f| f.name == name)?;
        Some(self.first + k as u32)
    }
}

impl<S: Default + 'static> Declare for Fields<S> {
    type Spec = FieldsSpec<S>;
    fn declare(t: &mut TableBuilder, spec: FieldsSpec<S>) -> Self {
        let first = t.next_vr();
        let defaults = S::default();
        let fields: Vec<&'static Field<S>> = spec
            .fields
            .iter()
            .filter(|f| !spec.without.contains(&f.name))
            .collect();
        for f in &fields {
            let mut s = parameter(f.name, (f.get)(&defaults))
                .variability(spec.variability)
                .doc(f.doc);
            if let Some(u) = f.unit {
                s = s.unit(u);
            }
            if let Some(m) = f.min {
                s = s.min(m);
            }
            if let Some(m) = f.max {
                s = s.max(m);
            }
            if let Some(n) = &spec.note {
                s = s.note(n.clone());
            }
            t.push_group(s, 1);
        }
        Self {
            first,
            table: t.id,
            fields,
        }
    }
}

impl<S: Default + 'static> Access for Fields<S> {
    type Value = S;
    fn table(&self) -> TableId {
        self.table
    }
    fn vrs(&self) -> Range<u32> {
        self.first..self.first + self.fields.len() as u32
    }
    fn read(&self, values: &Values) -> Result<S, VarError> {
        let mut s = S::default();
        for (k, f) in self.fields.iter().enumerate() {
            (f.set)(&mut s, values.real(self.first + k as u32)?);
        }
        Ok(s)
    }
    fn write(&self, values: &mut Values, value: &S) -> Result<(), VarError> {
        for (k, f) in self.fields.iter().enumerate() {
            values.put(self.first + k as u32, Value::Real((f.get)(value)))?;
        }
        Ok(())
    }
}

/// What a model says about itself besides its variables.
#[derive(Debug, Clone)]
pub struct Header {
    /// `modelName`.
    pub model_name: &'static str,
    /// `modelIdentifier` (also the shared library's name in the FMU).
    pub model_identifier: &'static str,
    /// One paragraph.
    pub description: &'static str,
    /// `generationTool`.
    pub generation_tool: &'static str,
    /// The units the variables use.
    pub units: Vec<Unit>,
    /// `<DefaultExperiment>`.
    pub default_experiment: DefaultExperiment,
}

impl Header {
    /// A header with `modelName` = `modelIdentifier` = `name`, no units and a default
    /// experiment of 1 s at 0.01 s steps.
    pub fn new(name: &'static str, description: &'static str) -> Self {
        Self {
            model_name: name,
            model_identifier: name,
            description,
            generation_tool: concat!("fmi2-export ", env!("CARGO_PKG_VERSION")),
            units: vec![],
            default_experiment: DefaultExperiment {
                start_time: 0.0,
                stop_time: 1.0,
                step_size: 0.01,
            },
        }
    }

    /// Adds a coherent SI unit with exponents of kg, m, s and rad.
    pub fn unit(mut self, name: &'static str, kg_m_s_rad: [i8; 4]) -> Self {
        let [kg, m, s, rad] = kg_m_s_rad;
        self.units.push(Unit::si(name, kg, m, s, rad));
        self
    }
}

/// What the layer needs of a built table: the description, its XML and GUID, built once.
#[derive(Debug, Clone)]
pub struct TableInfo {
    /// The description.
    pub description: ModelDescription,
    /// `modelDescription.xml`.
    pub xml: String,
    /// The GUID (a hash of the interface).
    pub guid: String,
    /// The table's id (handles and value stores carry it).
    pub id: TableId,
}

/// A model's table: its handles and its description.
#[derive(Debug, Clone)]
pub struct Table<V> {
    /// The handles.
    pub vars: V,
    /// The description, XML and GUID.
    pub info: TableInfo,
}

impl<V> Table<V> {
    /// Declares the variables with `declare` and checks the result.
    pub fn build(
        header: Header,
        declare: impl FnOnce(&mut TableBuilder) -> V,
    ) -> Result<Self, TableError> {
        let id = TableId::of(header.model_identifier);
        let mut t = TableBuilder {
            id,
            vars: vec![],
            enums: vec![],
            errors: vec![],
            switches: vec![],
        };
        let vars = declare(&mut t);
        t.append_codes();
        if let Some(e) = t.errors.into_iter().next() {
            return Err(e);
        }
        let description = ModelDescription {
            model_name: header.model_name,
            model_identifier: header.model_identifier,
            description: header.description,
            generation_tool: header.generation_tool,
            units: header.units,
            enumerations: t.enums,
            default_experiment: header.default_experiment,
            variables: t.vars,
        };
        description.validate()?;
        let guid = description.guid();
        let xml = description.to_xml();
        Ok(Self {
            vars,
            info: TableInfo {
                description,
                xml,
                guid,
                id,
            },
        })
    }

    /// [`Table::build`] for a `static` `LazyLock`: a table that does not build is a bug of the
    /// model's own declarations, which its tests find, so it panics with the reason.
    pub fn built(header: Header, declare: impl FnOnce(&mut TableBuilder) -> V) -> Self {
        match Self::build(header, declare) {
            Ok(t) => t,
            Err(e) => panic!("the variable table does not build: {e}"),
        }
    }

    /// Start values of this table.
    pub fn start_values(&self) -> Values {
        Values::start(&self.info.description, self.info.id)
    }
}
