//! `modelDescription.xml` (FMI 3.0) of an [`Interface`], written from the FMI 2.0 table.
//!
//! Why not the XML of fmi-export: `export_fmu!` exports only `model_metadata()` (variables,
//! structure, terminals; `fmi-export` 0.3.0 `src/fmi3/export.rs`), and the schema types it
//! builds them from (`fmi-schema` 0.8.0) have no `unit` attribute on a variable and no
//! `<Enumeration>` variable at all (`src/fmi3/variable/mod.rs` `impl_float_type!`,
//! `src/fmi3/variable/model_variables.rs` `ModelVariables`), while the unit and type
//! definitions are left to the packager (`cargo fmi`). A Float64 variable's unit is given
//! through its declared type (a `<Float64Type>` per unit, named as the unit): standard FMI 3.0,
//! and the form fmi-schema reads. The header, units, enumeration types,
//! log categories and default experiment are those of the FMI 2.0 description; the variables
//! are [`Interface::vars`].

use std::fmt::Write as _;

use fmi2_export::description::{Causality, Initial, Value, Variability, LOG_CATEGORIES};
use fmi2_export::hash::{fnv1a_128, guid_string};

use crate::interface::{Interface, Kind, Var3};

/// The instantiation token of `interface`: a hash of its XML written with an empty token, so
/// it changes exactly when the FMI 3.0 interface does.
pub fn token(interface: &Interface) -> String {
    guid_string(fnv1a_128(write(interface, "").as_bytes()))
}

/// The complete `modelDescription.xml`, with instantiation token `token`.
pub fn write(interface: &Interface, token: &str) -> String {
    let d = interface.fmi2;
    let mut x = String::new();
    // `write!` into a String cannot fail; the results are ignored on purpose.
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="3.0" modelName="{}" instantiationToken="{}" description="{}" generationTool="{} (FMI 3.0 through fmi-export)" variableNamingConvention="structured">"#,
        esc(d.model_name),
        esc(token),
        esc(d.description),
        esc(d.generation_tool)
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{}" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="false" canSerializeFMUState="false" canBeInstantiatedOnlyOncePerProcess="false" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" providesEvaluateDiscreteStates="false"/>"#,
        esc(d.model_identifier)
    );
    write_units(&mut x, interface);
    write_types(&mut x, interface);
    let _ = writeln!(x, "  <LogCategories>");
    for (name, desc) in LOG_CATEGORIES {
        let _ = writeln!(
            x,
            r#"    <Category name="{name}" description="{}"/>"#,
            esc(&desc.replace("fmi2", "fmi3"))
        );
    }
    let _ = writeln!(x, "  </LogCategories>");
    let e = d.default_experiment;
    let _ = writeln!(
        x,
        r#"  <DefaultExperiment startTime="{}" stopTime="{}" stepSize="{}"/>"#,
        num(e.start_time),
        num(e.stop_time),
        num(e.step_size)
    );
    let _ = writeln!(x, "  <ModelVariables>");
    let _ = writeln!(
        x,
        r#"    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" declaredType="s" description="Simulation time"/>"#
    );
    for v in &interface.vars {
        write_variable(&mut x, v);
    }
    let _ = writeln!(x, "  </ModelVariables>");
    write_structure(&mut x, interface);
    let _ = writeln!(x, "</fmiModelDescription>");
    x
}

fn write_units(x: &mut String, interface: &Interface) {
    const BASE: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];
    let units = &interface.fmi2.units;
    let _ = writeln!(x, "  <UnitDefinitions>");
    let has_s = units.iter().any(|u| u.name == "s");
    if !has_s {
        // `time` is in seconds.
        let _ = writeln!(x, r#"    <Unit name="s"><BaseUnit s="1"/></Unit>"#);
    }
    for u in units {
        let mut attrs = String::new();
        for (name, e) in BASE.iter().zip(u.exponents) {
            if e != 0 {
                let _ = write!(attrs, r#" {name}="{e}""#);
            }
        }
        if u.factor != 1.0 {
            let _ = write!(attrs, r#" factor="{}""#, num(u.factor));
        }
        let _ = writeln!(
            x,
            r#"    <Unit name="{}"><BaseUnit{attrs}/></Unit>"#,
            esc(u.name)
        );
    }
    let _ = writeln!(x, "  </UnitDefinitions>");
}

/// The units of the Float64 variables, each once, in order of first use after `time`'s `s`.
fn used_units(interface: &Interface) -> Vec<&'static str> {
    let mut units: Vec<&'static str> = vec!["s"];
    for u in interface.vars.iter().filter_map(|v| v.unit) {
        if !units.contains(&u) {
            units.push(u);
        }
    }
    units
}

/// One `<Float64Type>` per unit (named as the unit), which the Float64 variables of that unit
/// declare as their type, and the enumeration types.
fn write_types(x: &mut String, interface: &Interface) {
    let enumerations = &interface.fmi2.enumerations;
    let _ = writeln!(x, "  <TypeDefinitions>");
    for u in used_units(interface) {
        let _ = writeln!(x, r#"    <Float64Type name="{0}" unit="{0}"/>"#, esc(u));
    }
    for e in enumerations {
        let _ = writeln!(
            x,
            r#"    <EnumerationType name="{}" description="{}">"#,
            esc(e.name),
            esc(e.description)
        );
        for (i, (name, desc)) in e.items.iter().enumerate() {
            let _ = writeln!(
                x,
                r#"      <Item name="{}" value="{}" description="{}"/>"#,
                esc(name),
                i + 1,
                esc(desc)
            );
        }
        let _ = writeln!(x, "    </EnumerationType>");
    }
    let _ = writeln!(x, "  </TypeDefinitions>");
}

/// The element name of a kind.
fn element(kind: Kind) -> &'static str {
    match kind {
        Kind::Float64 => "Float64",
        Kind::Int32 => "Int32",
        Kind::Boolean => "Boolean",
        Kind::Enumeration(_) => "Enumeration",
    }
}

/// A start value as XML.
fn start_text(s: &Value) -> String {
    match *s {
        Value::Real(x) => num(x),
        Value::Integer(i) => i.to_string(),
        Value::Boolean(b) => b.to_string(),
    }
}

/// A `min`/`max` bound: an integer for Int32 and Enumeration variables.
fn bound(kind: Kind, v: f64) -> String {
    match kind {
        // The bounds of Integer variables are integers by construction (fmi2-export table.rs).
        Kind::Int32 | Kind::Enumeration(_) => format!("{}", v as i64),
        Kind::Float64 | Kind::Boolean => num(v),
    }
}

fn write_variable(x: &mut String, v: &Var3) {
    let mut attrs = format!(
        r#"name="{}" valueReference="{}" description="{}" causality="{}" variability="{}""#,
        esc(&v.name),
        v.vr,
        esc(&v.description),
        v.causality.name(),
        v.variability.name()
    );
    if v.initial == Initial::Approx
        && matches!(
            v.causality,
            Causality::CalculatedParameter | Causality::Output | Causality::Local
        )
    {
        attrs.push_str(r#" initial="approx""#);
    }
    if let Kind::Enumeration(t) = v.kind {
        let _ = write!(attrs, r#" declaredType="{}""#, esc(t));
    }
    if let Some(u) = v.unit {
        // The unit through the declared type: fmi-schema 0.8.0, which the Rust `fmi` importer
        // reads descriptions with, refuses a `unit` attribute on a variable.
        let _ = write!(attrs, r#" declaredType="{}""#, esc(u));
    }
    if let Some(m) = v.min {
        let _ = write!(attrs, r#" min="{}""#, bound(v.kind, m));
    }
    if let Some(m) = v.max {
        let _ = write!(attrs, r#" max="{}""#, bound(v.kind, m));
    }
    if !v.start.is_empty() {
        let starts: Vec<String> = v.start.iter().map(start_text).collect();
        let _ = write!(attrs, r#" start="{}""#, starts.join(" "));
    }
    let tag = element(v.kind);
    if v.array {
        let _ = writeln!(x, "    <{tag} {attrs}>");
        let _ = writeln!(x, r#"      <Dimension start="{}"/>"#, v.len());
        let _ = writeln!(x, "    </{tag}>");
    } else {
        let _ = writeln!(x, "    <{tag} {attrs}/>");
    }
}

fn write_structure(x: &mut String, interface: &Interface) {
    let _ = writeln!(x, "  <ModelStructure>");
    for v in interface
        .vars
        .iter()
        .filter(|v| v.causality == Causality::Output)
    {
        let deps = match &v.dependencies {
            None => String::new(),
            Some(list) => {
                let vrs: Vec<String> = list.iter().map(u32::to_string).collect();
                format!(r#" dependencies="{}""#, vrs.join(" "))
            }
        };
        let _ = writeln!(x, r#"    <Output valueReference="{}"{deps}/>"#, v.vr);
    }
    for v in interface.vars.iter().filter(|v| is_initial_unknown(v)) {
        let _ = writeln!(x, r#"    <InitialUnknown valueReference="{}"/>"#, v.vr);
    }
    let _ = writeln!(x, "  </ModelStructure>");
}

/// Outputs and calculated parameters computed at initialisation (FMI 3.0 section 2.4.8).
pub fn is_initial_unknown(v: &Var3) -> bool {
    matches!(
        v.causality,
        Causality::Output | Causality::CalculatedParameter
    ) && matches!(v.initial, Initial::Approx | Initial::Calculated)
        && v.variability != Variability::Constant
}

/// A Real as XML: Rust's shortest representation that reads back to the same f64.
fn num(v: f64) -> String {
    // xs:double spells the infinities INF and -INF (Rust's Debug writes inf).
    if v.is_infinite() {
        (if v > 0.0 { "INF" } else { "-INF" }).to_string()
    } else {
        format!("{v:?}")
    }
}

/// Text escaped for XML attribute values.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
