//! Declarative tables: one declaration gives names, value references, descriptions and typed
//! access, and every mix-up is an error rather than a silent value: a group whose lists do not
//! fit its count, a name used twice, an Enumeration handle without an enumeration, a handle of
//! another model's table, a slot of another type, an item number outside the enumeration; the
//! fields of a parameter struct left out of a table keep their defaults on reads.

use fmi2_export::block;
use fmi2_export::description::{Causality, Value, Variability};
use fmi2_export::table::{
    fields, input, output, parameter, Enum, Enumeration, Field, Fields, Header, Real, Reals, Table,
    TableError,
};
use fmi2_export::values::VarError;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Colour {
    Red,
    Green,
}

static COLOUR: Enumeration<Colour> = Enumeration::new(
    "Colour",
    "A colour",
    &[
        (Colour::Red, "red", "Red"),
        (Colour::Green, "green", "Green"),
    ],
);

block! {
    /// A block with every kind of group.
    struct Mixed {
        a: Reals<3> = input("a", 0.5).unit("m").names(["ax", "ay", "az"]).docs(["x", "y", "z"]) => "A",
        b: Reals<2> = output("b").doc("b number {i}") => "B",
        c: Enum<Colour> = COLOUR.parameter("colour", Colour::Green).tunable() => "Colour",
        d: Real = parameter("d", 2.0).min(0.0) => "D",
    }
}

fn mixed(name: &'static str) -> Table<Mixed> {
    Table::build(Header::new(name, "mixed").unit("m", [0, 1, 0, 0]), |t| {
        t.block()
    })
    .unwrap()
}

#[test]
fn a_block_declares_names_value_references_types_and_starts_in_order() {
    let t = mixed("M");
    let d = &t.info.description;
    let names: Vec<&str> = d.variables.iter().map(|v| v.name.as_str()).collect();
    // The Enumeration's Integer code comes after every declared variable.
    assert_eq!(
        names,
        [
            "ax",
            "ay",
            "az",
            "b[1]",
            "b[2]",
            "colour",
            "d",
            "colour_code"
        ]
    );
    assert_eq!(d.variables[7].code_of, Some(5));
    assert_eq!(d.variables[5].code_of, None);
    assert_eq!(
        (t.vars.a.vr(2), t.vars.b.vr(0), t.vars.c.vr(), t.vars.d.vr()),
        (2, 3, 5, 6)
    );
    assert_eq!(d.variables[1].description, "y");
    assert_eq!(d.variables[4].description, "b number 2");
    assert_eq!(d.variables[0].unit, Some("m"));
    assert_eq!(d.variables[0].start, Some(Value::Real(0.5)));
    assert_eq!(d.variables[3].causality, Causality::Output);
    assert_eq!(d.variables[3].variability, Variability::Continuous);
    // Items are numbered from 1 in declaration order: green is 2.
    assert_eq!(d.variables[5].start, Some(Value::Integer(2)));
    assert_eq!(d.variables[5].variability, Variability::Tunable);
    assert_eq!(d.enumerations.len(), 1);
    assert!(t
        .info
        .xml
        .contains(r#"<Item name="green" value="2" description="Green"/>"#));
}

#[test]
fn typed_reads_and_writes_round_trip() {
    let t = mixed("M");
    let mut v = t.start_values();
    assert_eq!(v.get(&t.vars.a), Ok([0.5; 3]));
    assert_eq!(v.get(&t.vars.c), Ok(Colour::Green));
    v.set(&t.vars.c, &Colour::Red).unwrap();
    assert_eq!(v.slots()[5], Value::Integer(1));
    v.set(&t.vars.b, &[1.0, -2.0]).unwrap();
    assert_eq!(v.get(&t.vars.b), Ok([1.0, -2.0]));
}

#[test]
fn the_enum_handle_reads_the_code_when_set_and_the_enumeration_otherwise() {
    let t = mixed("M");
    let mut v = t.start_values();
    // colour = green (2), colour_code = 0: green.
    assert_eq!(v.get(&t.vars.c), Ok(Colour::Green));
    v.put(7, Value::Integer(1)).unwrap();
    assert_eq!(v.get(&t.vars.c), Ok(Colour::Red));
    assert_eq!(v.switch(5), Ok(1));
    assert_eq!(
        v.integer(5),
        Ok(2),
        "the Enumeration keeps what was set to it"
    );
    v.put(7, Value::Integer(0)).unwrap();
    assert_eq!(v.get(&t.vars.c), Ok(Colour::Green));
}

#[test]
fn a_declared_variable_named_like_a_code_is_a_duplicate() {
    let r = Table::build(Header::new("D", "d"), |t| {
        let c: Enum<Colour> = t.add(COLOUR.parameter("colour", Colour::Red));
        let d: Real = t.add(parameter("colour_code", 0.0));
        (c, d)
    });
    assert!(
        matches!(&r, Err(TableError::Description(e)) if e.to_string().contains("`colour_code` is used twice")),
        "{:?}",
        r.err()
    );
}

#[test]
fn a_handle_of_another_table_is_refused() {
    let (one, two) = (mixed("One"), mixed("Two"));
    let v = two.start_values();
    assert_eq!(v.get(&one.vars.d), Err(VarError::OtherTable { vr: 6 }));
}

#[test]
fn a_slot_of_another_type_and_an_unknown_item_are_errors_not_values() {
    let t = mixed("M");
    let mut v = t.start_values();
    assert!(matches!(
        v.real(5),
        Err(VarError::WrongType {
            vr: 5,
            expected: "a Real",
            found: "an Integer"
        })
    ));
    assert!(matches!(
        v.put(0, Value::Boolean(true)),
        Err(VarError::WrongType { .. })
    ));
    assert!(matches!(
        v.real(99),
        Err(VarError::Unknown { vr: 99, count: 8 })
    ));
    v.put(5, Value::Integer(3)).unwrap();
    assert!(matches!(
        v.get(&t.vars.c),
        Err(VarError::NotAnItem {
            item: 3,
            enumeration: "Colour",
            ..
        })
    ));
}

#[test]
fn declarations_that_do_not_fit_are_refused_naming_the_group() {
    let too_few = Table::build(Header::new("T", "t"), |t| {
        t.add::<Reals<3>>(input("p", 0.0).names(["p1", "p2"]))
    });
    let Err(TableError::Group { group, reason }) = too_few else {
        panic!("accepted two names for three variables")
    };
    assert_eq!(
        (group.as_str(), reason.as_str()),
        ("p1", "2 names for 3 variables")
    );
    let twice = Table::build(Header::new("T", "t"), |t| {
        (
            t.add::<Real>(input("q", 0.0)),
            t.add::<Real>(input("q", 1.0)),
        )
    });
    assert!(
        matches!(twice, Err(TableError::Description(_))),
        "{twice:?}"
    );
    let unit = Table::build(Header::new("T", "t"), |t| {
        t.add::<Real>(input("r", 0.0).unit("furlong"))
    });
    assert!(matches!(unit, Err(TableError::Description(_))));
    // An Enum handle needs an enumeration; a Real spec cannot make one.
    let not_enum = Table::build(Header::new("T", "t"), |t| {
        t.add::<Enum<f64>>(input("s", 0.0))
    });
    assert!(matches!(not_enum, Err(TableError::Group { .. })));
}

#[derive(Debug, Default, Clone, PartialEq)]
struct Gains {
    p: f64,
    i: f64,
}

static GAINS: [Field<Gains>; 2] = [
    Field {
        name: "p",
        unit: None,
        min: Some(0.0),
        max: None,
        doc: "Proportional",
        get: |g| g.p,
        set: |g, x| g.p = x,
    },
    Field {
        name: "i",
        unit: None,
        min: None,
        max: None,
        doc: "Integral",
        get: |g| g.i,
        set: |g, x| g.i = x,
    },
];

#[test]
fn parameter_fields_read_as_a_struct_and_left_out_fields_keep_their_defaults() {
    let t = Table::build(Header::new("F", "f"), |t| {
        t.add::<Fields<Gains>>(fields(&GAINS).without(&["i"]).note("for a test"))
    })
    .unwrap();
    let d = &t.info.description;
    assert_eq!(d.variables.len(), 1);
    assert_eq!(d.variables[0].description, "Proportional (for a test)");
    assert_eq!(d.variables[0].min, Some(0.0));
    let mut v = t.start_values();
    v.put(0, Value::Real(3.0)).unwrap();
    assert_eq!(v.get(&t.vars), Ok(Gains { p: 3.0, i: 0.0 }));
    assert_eq!(t.vars.vr_of("p"), Some(0));
    assert_eq!(t.vars.vr_of("i"), None);
}
