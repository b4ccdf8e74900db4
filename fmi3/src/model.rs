//! The model type `export_fmu!` exports: [`Fmu3`], implementing fmi-export's traits by hand
//! (no `#[derive(FmuModel)]`: its field attributes cannot declare units, and the variables
//! come from the FMI 2.0 table, not from struct fields).
//!
//! An `Fmu3` holds one instance of the FMI 2.0 layer (`fmi2_export::Instance`) of the same
//! model and forwards every read, write and step to it, element by element of an array. So the
//! two variants compute the same numbers, and refuse the same values with the same sentences:
//! the FMI 2.0 layer checks type, causality/variability, finiteness, `min`/`max` and
//! enumeration items before the model sees a value. Its statuses become FMI 3.0 ones
//! (fmi-export returns `fmi3Error` for every refused get or set; a step returns the status as
//! it is: `fmi3Discard`, `fmi3Error`).
//!
//! Every method catches panics (fmi-export's C functions catch none: a panic would abort the
//! importer); a caught panic is `fmi3Fatal` where fmi-export passes the status on, `fmi3Error`
//! where it does not, and poisons the instance.

use std::cell::RefCell;
use std::fmt;
use std::marker::PhantomData;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::rc::Rc;
use std::str::FromStr;

use fmi::fmi3::{binding, Fmi3Error, Fmi3Res, Fmi3Status};
use fmi2_export::instance::FmiResult;
use fmi2_export::{Fmi2Status, Instance, LogSink, MachineState, ModelEntry, Refusal};
use fmi_export::fmi3::{
    CSDoStepResult, Context, Model, ModelGetSet, ModelGetSetStates, ModelLoggingCategory, UserModel,
};

use crate::interface::{Interface, Kind, Var3};

/// What names one FMI 3.0 model: implemented by a unit type per exported model.
pub trait Spec: 'static {
    /// `modelName` = `modelIdentifier`, as in FMI 2.0.
    const NAME: &'static str;
    /// The instantiation token, equal to [`crate::xml::token`] of the interface (a test
    /// checks it; fmi-export wants it as a constant).
    const TOKEN: &'static str;
    /// The FMI 2.0 model it is made of.
    const ENTRY: ModelEntry;
    /// Its FMI 3.0 interface (built once).
    fn interface() -> &'static Interface;
}

/// A message of the FMI 2.0 layer, waiting to go to the importer's logger.
type Message = (Fmi2Status, String, String);

/// Collects the FMI 2.0 layer's messages until a call with a context forwards them.
struct Queue(Rc<RefCell<Vec<Message>>>);

impl LogSink for Queue {
    fn log(&self, status: Fmi2Status, category: &str, message: &str) {
        self.0
            .borrow_mut()
            .push((status, category.to_owned(), message.replace("fmi2", "fmi3")));
    }
}

/// One FMI 3.0 co-simulation instance of the model `S`.
pub struct Fmu3<S: Spec> {
    inner: RefCell<Instance>,
    messages: Rc<RefCell<Vec<Message>>>,
    spec: PhantomData<S>,
}

impl<S: Spec> Default for Fmu3<S> {
    fn default() -> Self {
        let messages = Rc::new(RefCell::new(Vec::new()));
        let sink = Box::new(Queue(Rc::clone(&messages)));
        Self {
            inner: RefCell::new(Instance::new(S::NAME, S::ENTRY, true, sink)),
            messages,
            spec: PhantomData,
        }
    }
}

/// The log categories (those of the FMI 2.0 variant).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Default)]
pub enum Category {
    /// `logEvents`.
    #[default]
    LogEvents,
    /// `logStatusWarning`.
    LogStatusWarning,
    /// `logStatusDiscard`.
    LogStatusDiscard,
    /// `logStatusError`.
    LogStatusError,
    /// `logStatusFatal`.
    LogStatusFatal,
    /// `logAll`.
    LogAll,
}

const CATEGORIES: [(Category, &str); 6] = [
    (Category::LogEvents, "logEvents"),
    (Category::LogStatusWarning, "logStatusWarning"),
    (Category::LogStatusDiscard, "logStatusDiscard"),
    (Category::LogStatusError, "logStatusError"),
    (Category::LogStatusFatal, "logStatusFatal"),
    (Category::LogAll, "logAll"),
];

impl fmt::Display for Category {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = CATEGORIES
            .iter()
            .find(|(c, _)| c == self)
            .map_or("logAll", |(_, n)| n);
        f.write_str(name)
    }
}

impl FromStr for Category {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        CATEGORIES
            .iter()
            .find(|(_, n)| *n == s)
            .map(|(c, _)| *c)
            .ok_or_else(|| format!("unknown log category `{s}`"))
    }
}

impl ModelLoggingCategory for Category {
    fn all_categories() -> impl Iterator<Item = Self> {
        CATEGORIES.iter().map(|(c, _)| *c)
    }
    fn trace_category() -> Self {
        Self::LogEvents
    }
    fn error_category() -> Self {
        Self::LogStatusError
    }
}

fn status3(s: Fmi2Status) -> Fmi3Status {
    match s {
        Fmi2Status::Ok => Fmi3Res::OK.into(),
        Fmi2Status::Warning => Fmi3Res::Warning.into(),
        Fmi2Status::Discard => Fmi3Error::Discard.into(),
        Fmi2Status::Error => Fmi3Error::Error.into(),
        Fmi2Status::Fatal => Fmi3Error::Fatal.into(),
    }
}

fn error3(s: Fmi2Status) -> Fmi3Error {
    match s {
        Fmi2Status::Discard => Fmi3Error::Discard,
        Fmi2Status::Fatal => Fmi3Error::Fatal,
        Fmi2Status::Ok | Fmi2Status::Warning | Fmi2Status::Error => Fmi3Error::Error,
    }
}

/// The refusal of a value reference that is not a variable of `kind`.
fn not_of_kind(vr: u32, kind: &str) -> Refusal {
    Refusal::error(format!(
        "value reference {} is not a variable of type {kind}.",
        vr + 1
    ))
}

impl<S: Spec> Fmu3<S> {
    /// Runs `f` on the FMI 2.0 instance, catching panics; forwards the messages to the
    /// importer's logger, and turns a refusal into its FMI 3.0 status (logged by the FMI 2.0
    /// layer as `"<function>: <sentence>"`).
    fn call<T>(
        &self,
        context: &dyn Context<Self>,
        function: &str,
        f: impl FnOnce(&mut Instance) -> FmiResult<T>,
    ) -> Result<T, Fmi3Error> {
        let outcome = catch_unwind(AssertUnwindSafe(|| {
            let mut inner = self.inner.borrow_mut();
            match f(&mut inner) {
                Ok(v) => Ok(v),
                Err(r) => Err(inner.finish(function, Err(r))),
            }
        }));
        let result = match outcome {
            Ok(Ok(v)) => Ok(v),
            Ok(Err(status)) => Err(error3(status)),
            Err(_) => {
                if let Ok(mut inner) = self.inner.try_borrow_mut() {
                    inner.poison();
                }
                self.queue(
                    Fmi2Status::Fatal,
                    &format!("{function}: the model panicked; the instance can only be freed."),
                );
                Err(Fmi3Error::Fatal)
            }
        };
        self.forward(context);
        result
    }

    fn queue(&self, status: Fmi2Status, message: &str) {
        if let Ok(mut m) = self.messages.try_borrow_mut() {
            m.push((status, "logStatusFatal".into(), message.into()));
        }
    }

    /// Sends the queued messages through the context (which filters them by category).
    fn forward(&self, context: &dyn Context<Self>) {
        let Ok(mut queue) = self.messages.try_borrow_mut() else {
            return;
        };
        for (status, category, message) in queue.drain(..) {
            // Under its own category when that is on, else under `logAll` when that is.
            let category = category.parse().unwrap_or(Category::LogAll);
            let category = if context.logging_on(category) {
                category
            } else {
                Category::LogAll
            };
            context.log(status3(status), category, format_args!("{message}"));
        }
    }

    /// The variable of FMI 3.0 value reference `index + 1` if it is of a kind `accepts`.
    fn var(index: u32, kind: &str, accepts: fn(Kind) -> bool) -> FmiResult<&'static Var3> {
        S::interface()
            .var(index + 1)
            .filter(|v| accepts(v.kind))
            .ok_or_else(|| not_of_kind(index, kind))
    }
}

/// Leaves Instantiated for initialisation mode with the importer's start and stop times: the
/// FMI 2.0 layer computes outputs only from there (fmi-export gives the model no hook at
/// `fmi3EnterInitializationMode`, so this happens at the first read, or at the exit).
fn initialising<S: Spec>(inner: &mut Instance, context: &dyn Context<Fmu3<S>>) -> FmiResult<()> {
    if inner.state() == MachineState::Instantiated {
        inner.setup_experiment(context.time(), context.stop_time())?;
        inner.enter_initialization_mode()?;
    }
    Ok(())
}

/// Reads the elements of `v` as FMI 2.0 `T`s into `out` (the first `v.len()` slots).
fn read<T: Copy + Default>(
    inner: &mut Instance,
    v: &Var3,
    out: &mut [T],
    get: fn(&mut Instance, &[u32], &mut [T]) -> FmiResult<()>,
) -> FmiResult<usize> {
    let n = v.len();
    let slots = out.get_mut(..n).ok_or_else(|| {
        Refusal::error(format!(
            "`{}` has {n} elements, more than the values passed.",
            v.name
        ))
    })?;
    get(inner, &v.members, slots)?;
    Ok(n)
}

/// Writes the first `v.len()` values of `values` to the elements of `v`.
fn write<T: Copy>(
    inner: &mut Instance,
    v: &Var3,
    values: &[T],
    set: fn(&mut Instance, &[u32], &[T]) -> FmiResult<()>,
) -> FmiResult<usize> {
    let n = v.len();
    let given = values.get(..n).ok_or_else(|| {
        Refusal::error(format!(
            "`{}` has {n} elements, more than the values passed.",
            v.name
        ))
    })?;
    set(inner, &v.members, given)?;
    Ok(n)
}

fn get_real(i: &mut Instance, vrs: &[u32], out: &mut [f64]) -> FmiResult<()> {
    i.get_real(vrs, out)
}
fn set_real(i: &mut Instance, vrs: &[u32], v: &[f64]) -> FmiResult<()> {
    i.set_real(vrs, v)
}
fn get_integer(i: &mut Instance, vrs: &[u32], out: &mut [i32]) -> FmiResult<()> {
    i.get_integer(vrs, out)
}
fn set_integer(i: &mut Instance, vrs: &[u32], v: &[i32]) -> FmiResult<()> {
    i.set_integer(vrs, v)
}
fn get_boolean(i: &mut Instance, vrs: &[u32], out: &mut [bool]) -> FmiResult<()> {
    i.get_boolean(vrs, out)
}
fn set_boolean(i: &mut Instance, vrs: &[u32], v: &[bool]) -> FmiResult<()> {
    i.set_boolean(vrs, v)
}

/// Reads an Enumeration as FMI 3.0 Int64s.
fn get_enumeration(i: &mut Instance, vrs: &[u32], out: &mut [i64]) -> FmiResult<()> {
    let mut codes = vec![0i32; vrs.len()];
    i.get_integer(vrs, &mut codes)?;
    for (o, c) in out.iter_mut().zip(codes) {
        *o = i64::from(c);
    }
    Ok(())
}

/// Writes an Enumeration from FMI 3.0 Int64s (out of the Integer range: not an item).
fn set_enumeration(i: &mut Instance, vrs: &[u32], values: &[i64]) -> FmiResult<()> {
    let mut codes = Vec::with_capacity(values.len());
    for &x in values {
        codes.push(
            i32::try_from(x)
                .map_err(|_| Refusal::error(format!("{x} is not an item of the enumeration.")))?,
        );
    }
    i.set_integer(vrs, &codes)
}

fn is_float(k: Kind) -> bool {
    k == Kind::Float64
}
fn is_int32(k: Kind) -> bool {
    k == Kind::Int32
}
fn is_boolean(k: Kind) -> bool {
    k == Kind::Boolean
}
fn is_enumeration(k: Kind) -> bool {
    matches!(k, Kind::Enumeration(_))
}

impl<S: Spec> Model for Fmu3<S> {
    const MODEL_NAME: &'static str = S::NAME;
    const INSTANTIATION_TOKEN: &'static str = S::TOKEN;
    const MAX_EVENT_INDICATORS: usize = 0;
    const SUPPORTS_MODEL_EXCHANGE: bool = false;
    const SUPPORTS_CO_SIMULATION: bool = true;
    const SUPPORTS_SCHEDULED_EXECUTION: bool = false;

    fn build_metadata(
        variables: &mut fmi::schema::fmi3::ModelVariables,
        model_structure: &mut fmi::schema::fmi3::ModelStructure,
        vr_offset: u32,
        prefix: Option<&str>,
    ) -> u32 {
        crate::metadata::build(
            S::interface(),
            variables,
            model_structure,
            vr_offset,
            prefix,
        )
    }

    fn set_start_values(&mut self) {
        // fmi-export calls this after `default()` and at `fmi3Reset`: a fresh FMI 2.0
        // instance holds the start values.
        *self = Self::default();
    }
}

impl<S: Spec> UserModel for Fmu3<S> {
    type LoggingCategory = Category;

    fn configurate(&mut self, context: &dyn Context<Self>) -> Result<(), Fmi3Error> {
        self.call(context, "fmi3ExitInitializationMode", |inner| {
            initialising(inner, context)?;
            inner.exit_initialization_mode()
        })
    }

    fn do_step(
        &mut self,
        context: &mut dyn Context<Self>,
        current_communication_point: f64,
        communication_step_size: f64,
        _no_set_fmu_state_prior_to_current_point: bool,
    ) -> Result<CSDoStepResult, Fmi3Error> {
        let reached = self.call(&*context, "fmi3DoStep", |inner| {
            inner.do_step(current_communication_point, communication_step_size)?;
            Ok(inner.time())
        })?;
        context.set_time(reached);
        Ok(CSDoStepResult::completed(reached))
    }
}

/// A `ModelGetSet` getter and setter pair over the FMI 2.0 instance.
macro_rules! get_set {
    ($get:ident, $set:ident, $ty:ty, $kind:literal, $accepts:ident, $read:ident, $write:ident) => {
        fn $get(
            &self,
            vr: binding::fmi3ValueReference,
            values: &mut [$ty],
            context: &dyn Context<Self>,
        ) -> Result<usize, Fmi3Error> {
            self.call(context, concat!("fmi3Get", $kind), |inner| {
                let v = Self::var(vr, $kind, $accepts)?;
                initialising(inner, context)?;
                read(inner, v, values, $read)
            })
        }

        fn $set(
            &mut self,
            vr: binding::fmi3ValueReference,
            values: &[$ty],
            context: &dyn Context<Self>,
        ) -> Result<usize, Fmi3Error> {
            self.call(context, concat!("fmi3Set", $kind), |inner| {
                let v = Self::var(vr, $kind, $accepts)?;
                write(inner, v, values, $write)
            })
        }
    };
}

impl<S: Spec> ModelGetSet<Self> for Fmu3<S> {
    const FIELD_COUNT: usize = 0;

    get_set!(
        get_float64,
        set_float64,
        f64,
        "Float64",
        is_float,
        get_real,
        set_real
    );
    get_set!(
        get_int32,
        set_int32,
        i32,
        "Int32",
        is_int32,
        get_integer,
        set_integer
    );
    get_set!(
        get_boolean,
        set_boolean,
        bool,
        "Boolean",
        is_boolean,
        get_boolean,
        set_boolean
    );
    get_set!(
        get_int64,
        set_int64,
        i64,
        "Int64",
        is_enumeration,
        get_enumeration,
        set_enumeration
    );
}

impl<S: Spec> ModelGetSetStates for Fmu3<S> {
    // Co-Simulation only: no continuous states are exposed.
    const NUM_STATES: usize = 0;

    fn get_continuous_states(&self, _states: &mut [f64]) -> Result<(), Fmi3Error> {
        Err(Fmi3Error::Error)
    }

    fn set_continuous_states(&mut self, _states: &[f64]) -> Result<(), Fmi3Error> {
        Err(Fmi3Error::Error)
    }

    fn get_continuous_state_derivatives(
        &mut self,
        _derivatives: &mut [f64],
    ) -> Result<(), Fmi3Error> {
        Err(Fmi3Error::Error)
    }
}
