//! The generic layer with a model of its own, a first-order lag `tau y' = u - y`, declared
//! with a block: tunable parameters and enumerations pass the layer's checks while running,
//! fixed ones do not, inputs are held over a step (exact solution
//! `y(h) = u + (y0 - u) exp(-h / tau)`), and the XML declares the enumeration type.

use std::cell::RefCell;
use std::rc::Rc;
use std::sync::LazyLock;

use fmi2_export::block;
use fmi2_export::instance::{Fmi2Status, Instance, LogSink, MachineState};
use fmi2_export::model::{Model, ModelEntry, ModelError};
use fmi2_export::table::{
    constant, input, output, parameter, tunable, Enum, Enumeration, Header, Real, Table,
};
use fmi2_export::Values;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Method {
    Exact,
    Euler,
}

static METHOD: Enumeration<Method> = Enumeration::new(
    "Method",
    "Integration method",
    &[
        (Method::Exact, "exact", "Exact discretisation"),
        (Method::Euler, "euler", "One explicit Euler step"),
    ],
);

block! {
    /// The lag's variables.
    struct Vars {
        u: Real = input("u", 0.0) => "Input",
        tau: Real = tunable("tau", 1.0).min(1e-6) => "Time constant",
        method: Enum<Method> = METHOD.parameter("method", Method::Exact).tunable() => "Method",
        y0: Real = parameter("y0", 0.0) => "Initial output",
        y: Real = output("y") => "Output",
        order: Real = constant("order", 1.0) => "Order of the lag",
    }
}

static TABLE: LazyLock<Table<Vars>> = LazyLock::new(|| {
    let mut header = Header::new("Lag", "First-order lag");
    header.default_experiment.step_size = 0.1;
    Table::built(header, |t| {
        let v: Vars = t.block();
        t.depends(v.y.vr()..v.y.vr() + 1, &[]);
        v
    })
});

const U: u32 = 0;
const TAU: u32 = 1;
const METHOD_VR: u32 = 2;
const Y0: u32 = 3;
const Y: u32 = 4;
const ORDER: u32 = 5;

#[derive(Default)]
struct Lag {
    y: f64,
}

impl Model for Lag {
    fn initialize(&mut self, values: &mut Values) -> Result<(), ModelError> {
        self.y = values.get(&TABLE.vars.y0)?;
        Ok(values.set(&TABLE.vars.y, &self.y)?)
    }
    fn update_outputs(&mut self, values: &mut Values) -> Result<(), ModelError> {
        Ok(values.set(&TABLE.vars.y, &self.y)?)
    }
    fn do_step(&mut self, values: &mut Values, _t: f64, h: f64) -> Result<(), ModelError> {
        let v = &TABLE.vars;
        let (u, tau) = (values.get(&v.u)?, values.get(&v.tau)?);
        self.y = match values.get(&v.method)? {
            Method::Exact => u + (self.y - u) * (-h / tau).exp(),
            Method::Euler => self.y + h * (u - self.y) / tau,
        };
        Ok(values.set(&v.y, &self.y)?)
    }
    fn save_internal(&self) -> Vec<u8> {
        self.y.to_le_bytes().to_vec()
    }
    fn restore_internal(&mut self, _values: &Values, bytes: &[u8]) -> Result<(), ModelError> {
        let b: [u8; 8] = bytes
            .try_into()
            .map_err(|_| ModelError::InvalidState("not 8 bytes".into()))?;
        self.y = f64::from_le_bytes(b);
        Ok(())
    }
}

const ENTRY: ModelEntry = ModelEntry::of::<Lag>(|| &TABLE.info);

#[derive(Clone, Default)]
struct Collect(Rc<RefCell<Vec<String>>>);

impl LogSink for Collect {
    fn log(&self, _status: Fmi2Status, _category: &str, message: &str) {
        self.0.borrow_mut().push(message.to_owned());
    }
}

fn running() -> (Instance, Collect) {
    let log = Collect::default();
    let mut i = Instance::new("lag", ENTRY, false, Box::new(log.clone()));
    i.set_real(&[Y0], &[2.0]).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    (i, log)
}

#[test]
fn the_table_is_consistent_and_declares_the_enumeration() {
    let d = &TABLE.info.description;
    assert_eq!(d.validate(), Ok(()));
    let names: Vec<&str> = d.variables.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, ["u", "tau", "method", "y0", "y", "order"]);
    assert_eq!(
        (TABLE.vars.method.vr(), TABLE.vars.order.vr()),
        (METHOD_VR, ORDER)
    );
    let xml = &TABLE.info.xml;
    assert!(xml.contains(r#"<Item name="euler" value="2""#));
    assert!(xml.contains(r#"<Enumeration declaredType="Method" start="1"/>"#));
    assert!(xml.contains(r#"variability="tunable""#));
    // A constant takes the default initial="exact" (not written) and keeps its start value.
    assert!(xml.contains(
        r#"causality="output" variability="constant">
      <Real start="1.0"/>"#
    ));
}

#[test]
fn constants_cannot_be_set_in_any_state() {
    let log = Collect::default();
    let mut i = Instance::new("lag", ENTRY, false, Box::new(log));
    for phase in 0..3 {
        let r = i.set_real(&[ORDER], &[2.0]).unwrap_err();
        assert!(
            r.message.contains("is a constant; it cannot be set"),
            "{}",
            r.message
        );
        match phase {
            0 => i.enter_initialization_mode().unwrap(),
            1 => i.exit_initialization_mode().unwrap(),
            _ => {}
        }
    }
    let mut order = [0.0];
    i.get_real(&[ORDER], &mut order).unwrap();
    assert_eq!(order, [1.0]);
}

#[test]
fn inputs_are_held_over_a_step_with_the_exact_lag_solution() {
    let (mut i, _) = running();
    i.set_real(&[U], &[1.0]).unwrap();
    i.do_step(0.0, 0.5).unwrap();
    let mut y = [0.0];
    i.get_real(&[Y], &mut y).unwrap();
    // y(0.5) = 1 + (2 - 1) exp(-0.5 / 1)
    assert!((y[0] - (1.0 + (-0.5f64).exp())).abs() < 1e-15);
}

#[test]
fn tunable_parameters_and_enumerations_change_while_running_fixed_ones_do_not() {
    let (mut i, log) = running();
    i.set_real(&[TAU], &[0.5]).unwrap();
    i.set_integer(&[METHOD_VR], &[2]).unwrap();
    let mut m = [0];
    i.get_integer(&[METHOD_VR], &mut m).unwrap();
    assert_eq!(m, [2]);
    let r = i.set_integer(&[METHOD_VR], &[3]).unwrap_err();
    assert!(
        r.message
            .contains("not an item of enumeration `Method` (1..2)"),
        "{}",
        r.message
    );
    let r = i.set_real(&[Y0], &[1.0]).unwrap_err();
    assert!(r.message.contains("fixed parameter"), "{}", r.message);
    let r = i.set_real(&[TAU], &[0.0]).unwrap_err();
    assert!(r.message.contains("outside its range"), "{}", r.message);
    assert_eq!(i.state(), MachineState::StepComplete);
    // Euler with u = 0, tau = 0.5, h = 0.1: y = 2 + 0.1 (0 - 2) / 0.5 = 1.6.
    i.do_step(0.0, 0.1).unwrap();
    let mut y = [0.0];
    i.get_real(&[Y], &mut y).unwrap();
    assert!((y[0] - 1.6).abs() < 1e-15);
    assert!(
        log.0.borrow().is_empty(),
        "refusals are logged by `finish`, not here"
    );
}

#[test]
fn a_saved_state_restores_the_models_internal_bytes() {
    let (mut i, _) = running();
    i.set_real(&[U], &[1.0]).unwrap();
    i.do_step(0.0, 0.1).unwrap();
    let saved = i.save_state().unwrap();
    i.do_step(0.1, 0.1).unwrap();
    let mut y1 = [0.0];
    i.get_real(&[Y], &mut y1).unwrap();
    i.restore_state(&saved).unwrap();
    assert_eq!(i.time(), 0.1);
    i.do_step(0.1, 0.1).unwrap();
    let mut y2 = [0.0];
    i.get_real(&[Y], &mut y2).unwrap();
    assert_eq!(y1[0].to_bits(), y2[0].to_bits());
    // A blob of another model is refused.
    let blob = fmi2_export::blob::decode(&saved, i.guid()).unwrap();
    let other = fmi2_export::blob::encode("{other}", &blob);
    let r = i.restore_state(&other).unwrap_err();
    assert!(
        r.message.contains("belongs to model {other}"),
        "{}",
        r.message
    );
}
