//! The FMI 3.0 interface of a model, derived from its FMI 2.0 table (`fmu::MODELS`): the same
//! variables in the same order, with every per-propeller family `name[1]` ... `name[4]` (four
//! consecutive scalars of one type, causality, variability, unit and range) folded into one
//! array variable `name` of dimension 4. Value reference 0 is `time` (fmi-export reserves it);
//! the others follow from 1 in table order. Each FMI 3.0 variable remembers the FMI 2.0 value
//! references it stands for, so reads and writes go to the FMI 2.0 layer's checked values.

use fmi2_export::description::{
    Causality, Dependencies, Initial, ModelDescription, Value, VarType, Variability, Variable,
};

/// The FMI 3.0 type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// `<Float64>` (an FMI 2.0 Real).
    Float64,
    /// `<Int32>` (an FMI 2.0 Integer: seeds, the Integer codes of enumerations).
    Int32,
    /// `<Boolean>`.
    Boolean,
    /// `<Enumeration declaredType=...>` (read and written as Int64 in FMI 3.0).
    Enumeration(&'static str),
}

/// One FMI 3.0 variable: a scalar, or an array of the FMI 2.0 scalars `members`.
#[derive(Debug, Clone, PartialEq)]
pub struct Var3 {
    /// Name: the FMI 2.0 name, without the index for an array.
    pub name: String,
    /// FMI 3.0 value reference (1, 2, ...; 0 is `time`).
    pub vr: u32,
    /// Type.
    pub kind: Kind,
    /// The FMI 2.0 value references, one per element (one for a scalar).
    pub members: Vec<u32>,
    /// Whether it is declared with a `<Dimension>` (an array), even of one element.
    pub array: bool,
    /// Causality, as in FMI 2.0 (the FMI 3.0 names are the same for these five).
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// `initial` (as FMI 2.0 defines it; written when it is not the FMI 3.0 default).
    pub initial: Initial,
    /// Start values, one per element (empty when `initial` is calculated).
    pub start: Vec<Value>,
    /// Unit (Float64 only).
    pub unit: Option<&'static str>,
    /// `min`.
    pub min: Option<f64>,
    /// `max`.
    pub max: Option<f64>,
    /// One sentence (the first member's, with its index removed for an array).
    pub description: String,
    /// For outputs: the FMI 3.0 value references of the inputs it depends on (`None`: all).
    pub dependencies: Option<Vec<u32>>,
}

impl Var3 {
    /// Number of elements.
    pub fn len(&self) -> usize {
        self.members.len()
    }

    /// Whether it has no element (never: every variable has at least one).
    pub fn is_empty(&self) -> bool {
        self.members.is_empty()
    }
}

/// The FMI 3.0 interface of one model.
#[derive(Debug, Clone, PartialEq)]
pub struct Interface {
    /// The FMI 2.0 description it is made from (units, enumerations, header).
    pub fmi2: &'static ModelDescription,
    /// The variables, `vars[k]` having value reference `k + 1`.
    pub vars: Vec<Var3>,
}

impl Interface {
    /// Folds the families of `fmi2` into arrays.
    pub fn of(fmi2: &'static ModelDescription) -> Self {
        let mut vars: Vec<Var3> = Vec::new();
        let mut of_fmi2 = vec![0u32; fmi2.variables.len()];
        let mut k = 0;
        while k < fmi2.variables.len() {
            let family = family_length(&fmi2.variables[k..]);
            let (n, array) = if family == 0 {
                (1, false)
            } else {
                (family, true)
            };
            let vr = u32::try_from(vars.len() + 1).unwrap_or(u32::MAX);
            let members: Vec<u32> = (k..k + n)
                .map(|j| u32::try_from(j).unwrap_or(u32::MAX))
                .collect();
            of_fmi2[k..k + n].fill(vr);
            vars.push(fold(&fmi2.variables[k..k + n], vr, members, array));
            k += n;
        }
        for v in &mut vars {
            let members = v.members.iter().map(|&m| &fmi2.variables[m as usize]);
            v.dependencies = dependencies(members, &of_fmi2);
        }
        Self { fmi2, vars }
    }

    /// The variable of value reference `vr` (not `time`).
    pub fn var(&self, vr: u32) -> Option<&Var3> {
        self.vars.get(usize::try_from(vr).ok()?.checked_sub(1)?)
    }

    /// The variable called `name`.
    pub fn by_name(&self, name: &str) -> Option<&Var3> {
        self.vars.iter().find(|v| v.name == name)
    }
}

/// `base` and the index of a name `base[i]`.
fn split_index(name: &str) -> Option<(&str, usize)> {
    let open = name.strip_suffix(']')?.rfind('[')?;
    let index = name[open + 1..name.len() - 1].parse().ok()?;
    Some((&name[..open], index))
}

/// How many variables from `rest[0]` form one family `base[1]`, `base[2]`, ... of identical
/// declarations, folded into an array: 0 for a scalar, and for a family whose members differ
/// (the axis vectors `D[1..4]`, say, three forces in N and a moment in N.m, which an FMI 3.0
/// array of one unit cannot hold): those stay scalars, under their FMI 2.0 names.
fn family_length(rest: &[Variable]) -> usize {
    let Some((base, 1)) = split_index(&rest[0].name) else {
        return 0;
    };
    let same = |a: &Variable, b: &Variable| {
        a.kind == b.kind
            && a.causality == b.causality
            && a.variability == b.variability
            && a.unit == b.unit
            && a.min == b.min
            && a.max == b.max
            && a.initial() == b.initial()
            && a.code_of.is_none()
            && b.code_of.is_none()
    };
    let named = rest
        .iter()
        .enumerate()
        .take_while(|(j, v)| split_index(&v.name) == Some((base, j + 1)))
        .count();
    if rest[..named].iter().all(|v| same(&rest[0], v)) {
        named
    } else {
        0
    }
}

/// The FMI 3.0 variable standing for `family` (one variable, or the members of an array).
fn fold(family: &[Variable], vr: u32, members: Vec<u32>, array: bool) -> Var3 {
    let first = &family[0];
    let name = match split_index(&first.name) {
        Some((base, _)) if array => base.to_owned(),
        _ => first.name.clone(),
    };
    let kind = match first.kind {
        VarType::Real => Kind::Float64,
        VarType::Integer => Kind::Int32,
        VarType::Boolean => Kind::Boolean,
        VarType::Enumeration(t) => Kind::Enumeration(t),
    };
    Var3 {
        name,
        vr,
        kind,
        members,
        array,
        causality: first.causality,
        variability: first.variability,
        initial: first.initial(),
        start: family.iter().filter_map(|v| v.start).collect(),
        unit: first.unit,
        min: first.min,
        max: first.max,
        description: if array {
            without_index(&first.description)
        } else {
            first.description.clone()
        },
        dependencies: None,
    }
}

/// The first member's description for its array: propeller 1 becomes propeller i.
fn without_index(description: &str) -> String {
    description
        .replace("propeller 1", "propeller i")
        .replace("Propeller 1", "Propeller i")
        .replace("[1]", "[i]")
}

/// The FMI 3.0 inputs an output depends on: the union over its members' FMI 2.0
/// dependencies (`None` when one of them may depend on every input).
fn dependencies<'a>(
    members: impl Iterator<Item = &'a Variable>,
    of_fmi2: &[u32],
) -> Option<Vec<u32>> {
    let mut vrs = Vec::new();
    for v in members {
        match &v.dependencies {
            Dependencies::All => return None,
            Dependencies::On(deps) => vrs.extend(deps.iter().map(|&d| of_fmi2[d as usize])),
        }
    }
    vrs.sort_unstable();
    vrs.dedup();
    Some(vrs)
}
