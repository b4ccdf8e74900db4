//! `Model::build_metadata` of fmi-export for an [`Interface`]: the variables as fmi-schema
//! values, which is what `export_fmu!`'s `model_metadata()` returns (and `cargo fmi` would
//! write). It says less than [`crate::xml`], which is what the FMUs ship: fmi-schema 0.8.0 has
//! no `unit` attribute on a variable and no Enumeration variable (so Enumerations are left
//! out here), and `ModelMetadata` has no place for unit or type definitions.

use fmi::schema::fmi3::{
    AppendToModelVariables, Causality, Dimension, FmiBoolean, FmiFloat64, FmiInt32, Initial,
    ModelStructure, ModelVariables, Variability,
};
use fmi2_export::description::{self as d, Value};

use crate::interface::{Interface, Kind, Var3};

fn causality(c: d::Causality) -> Causality {
    match c {
        d::Causality::Parameter => Causality::Parameter,
        d::Causality::CalculatedParameter => Causality::CalculatedParameter,
        d::Causality::Input => Causality::Input,
        d::Causality::Output => Causality::Output,
        d::Causality::Local => Causality::Local,
    }
}

fn variability(v: d::Variability) -> Variability {
    match v {
        d::Variability::Constant => Variability::Constant,
        d::Variability::Fixed => Variability::Fixed,
        d::Variability::Tunable => Variability::Tunable,
        d::Variability::Discrete => Variability::Discrete,
        d::Variability::Continuous => Variability::Continuous,
    }
}

fn initial(i: d::Initial) -> Initial {
    match i {
        d::Initial::Exact => Initial::Exact,
        d::Initial::Approx => Initial::Approx,
        d::Initial::Calculated => Initial::Calculated,
    }
}

fn starts<T>(v: &Var3, pick: fn(&Value) -> Option<T>) -> Option<Vec<T>> {
    let xs: Vec<T> = v.start.iter().filter_map(pick).collect();
    (!xs.is_empty()).then_some(xs)
}

fn dims(v: &Var3) -> Vec<Dimension> {
    if v.array {
        vec![Dimension::Fixed(v.len() as u64)]
    } else {
        Vec::new()
    }
}

/// Appends the variables of `interface` (Enumerations excepted) with value references from
/// `vr_offset` (fmi-export passes 1: 0 is `time`); returns how many value references it used.
pub fn build(
    interface: &Interface,
    variables: &mut ModelVariables,
    _structure: &mut ModelStructure,
    vr_offset: u32,
    prefix: Option<&str>,
) -> u32 {
    for v in &interface.vars {
        let name = prefix.map_or_else(|| v.name.clone(), |p| format!("{p}.{}", v.name));
        let vr = vr_offset + v.vr - 1;
        let desc = Some(v.description.clone());
        let (c, var, init) = (
            causality(v.causality),
            variability(v.variability),
            initial(v.initial),
        );
        let init = Some(init);
        match v.kind {
            Kind::Float64 => {
                let start = starts(v, |s| match s {
                    Value::Real(x) => Some(*x),
                    _ => None,
                });
                let mut f = FmiFloat64::new(name, vr, desc, c, var, start, init);
                (f.min, f.max, f.dimensions) = (v.min, v.max, dims(v));
                f.append_to_variables(variables);
            }
            Kind::Int32 => {
                let start = starts(v, |s| match s {
                    Value::Integer(x) => Some(*x),
                    _ => None,
                });
                let mut f = FmiInt32::new(name, vr, desc, c, var, start, init);
                f.min = v.min.map(|m| m as i32);
                f.max = v.max.map(|m| m as i32);
                f.dimensions = dims(v);
                f.append_to_variables(variables);
            }
            Kind::Boolean => {
                let start = starts(v, |s| match s {
                    Value::Boolean(x) => Some(*x),
                    _ => None,
                });
                let mut f = FmiBoolean::new(name, vr, desc, c, var, start, init);
                f.dimensions = dims(v);
                f.append_to_variables(variables);
            }
            // fmi-schema has no Enumeration variable.
            Kind::Enumeration(_) => {}
        }
    }
    u32::try_from(interface.vars.len()).unwrap_or(u32::MAX)
}
