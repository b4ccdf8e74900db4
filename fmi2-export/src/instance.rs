//! One FMU instance, in safe Rust: the FMI 2.0 co-simulation state machine, the checks made
//! against the variable table before the model sees a value, logging, and saved states. The C
//! shims in [`crate::ffi`] only convert pointers and forward here.

use crate::blob;
use crate::description::{
    Causality, ModelDescription, Phase, Value, VarType, Variability, Variable, LOG_CATEGORIES,
};
use crate::model::{Model, ModelEntry};
use crate::table::TableInfo;
use crate::values::Values;

/// FMI status of a call (the values of `fmi2Status`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Fmi2Status {
    /// `fmi2OK`.
    Ok,
    /// `fmi2Warning`.
    Warning,
    /// `fmi2Discard`.
    Discard,
    /// `fmi2Error`.
    Error,
    /// `fmi2Fatal`.
    Fatal,
}

/// Declares an enum without data and `ALL`, its variants in declaration order (the order
/// that gives each its code).
macro_rules! enum_with_all {
    ($(#[$m:meta])* pub enum $name:ident { $($(#[$doc:meta])* $v:ident,)* }) => {
        $(#[$m])*
        pub enum $name {
            $($(#[$doc])* $v,)*
        }

        impl $name {
            const ALL: &'static [Self] = &[$(Self::$v),*];
        }
    };
}

enum_with_all! {
    /// States of an FMI 2.0 co-simulation slave (the states of the standard's state machine
    /// that a synchronous slave can be in).
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    pub enum MachineState {
        /// After `fmi2Instantiate` or `fmi2Reset`.
        Instantiated,
        /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
        InitializationMode,
        /// Initialised, ready for `fmi2DoStep` (slaveInitialized / stepComplete).
        StepComplete,
        /// A step returned `fmi2Discard`.
        StepFailed,
        /// After `fmi2Terminate`.
        Terminated,
        /// A call returned `fmi2Error`: only reading, `fmi2SetFMUstate`, `fmi2Reset` and
        /// `fmi2FreeInstance` remain legal.
        Error,
        /// A call returned `fmi2Fatal` (a panic was caught): only `fmi2FreeInstance` remains.
        Fatal,
    }
}

impl MachineState {
    /// Its code in a saved state: its position in the declaration.
    pub(crate) fn code(self) -> u8 {
        self as u8
    }

    pub(crate) fn from_code(c: u8) -> Option<Self> {
        Self::ALL.get(c as usize).copied()
    }
}

/// A refused call: the status to return and the sentence to log.
#[derive(Debug, Clone, PartialEq)]
pub struct Refusal {
    /// Fmi2Status returned to the master.
    pub status: Fmi2Status,
    /// One sentence, logged prefixed with the function name.
    pub message: String,
    /// Whether the instance enters the Error state (a failure of the model, not a refused
    /// argument).
    pub enters_error: bool,
}

impl Refusal {
    /// A refusal with `fmi2Error`.
    pub fn error(message: impl Into<String>) -> Self {
        Self {
            status: Fmi2Status::Error,
            message: message.into(),
            enters_error: false,
        }
    }

    /// A failure of the model itself (`fmi2Error`, and the instance enters the Error state,
    /// from which `fmi2Reset` or `fmi2SetFMUstate` recover).
    pub fn failure(message: impl Into<String>) -> Self {
        Self {
            status: Fmi2Status::Error,
            message: message.into(),
            enters_error: true,
        }
    }

    /// A refusal with `fmi2Discard`.
    pub fn discard(message: impl Into<String>) -> Self {
        Self {
            status: Fmi2Status::Discard,
            message: message.into(),
            enters_error: false,
        }
    }
}

/// Result of a layer call.
pub type FmiResult<T> = Result<T, Refusal>;

/// Where log messages go (the master's `fmi2CallbackLogger`, or a test's collector).
pub trait LogSink {
    /// Delivers one message.
    fn log(&self, status: Fmi2Status, category: &str, message: &str);
}

/// Requested logging: off, or on for a subset of [`LOG_CATEGORIES`].
#[derive(Debug, Clone, PartialEq, Eq)]
struct LogFilter {
    on: bool,
    enabled: Vec<bool>,
}

impl LogFilter {
    fn new(on: bool) -> Self {
        Self {
            on,
            enabled: vec![true; LOG_CATEGORIES.len()],
        }
    }

    /// Errors and fatal errors always reach the master, so that no refusal is silent; other
    /// messages only with logging on and their category enabled.
    fn passes(&self, status: Fmi2Status, category: &str) -> bool {
        if status >= Fmi2Status::Error {
            return true;
        }
        self.on
            && LOG_CATEGORIES
                .iter()
                .zip(&self.enabled)
                .any(|((name, _), &on)| on && (*name == category || *name == "logAll"))
    }
}

fn category_of(status: Fmi2Status) -> &'static str {
    match status {
        Fmi2Status::Ok => "logEvents",
        Fmi2Status::Warning => "logStatusWarning",
        Fmi2Status::Discard => "logStatusDiscard",
        Fmi2Status::Error => "logStatusError",
        Fmi2Status::Fatal => "logStatusFatal",
    }
}

/// The calls of the FMI 2.0 co-simulation API whose legality depends on the state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call {
    /// `fmi2SetDebugLogging`.
    SetDebugLogging,
    /// `fmi2SetupExperiment`.
    SetupExperiment,
    /// `fmi2EnterInitializationMode`.
    EnterInitializationMode,
    /// `fmi2ExitInitializationMode`.
    ExitInitializationMode,
    /// `fmi2Terminate`.
    Terminate,
    /// `fmi2Reset`.
    Reset,
    /// `fmi2GetReal`/`Integer`/`Boolean`/`String`.
    Get,
    /// `fmi2SetReal` (and the other setters).
    Set,
    /// `fmi2GetFMUstate`, `fmi2SetFMUstate`, `fmi2FreeFMUstate`, serialisation.
    FmuState,
    /// `fmi2DoStep`.
    DoStep,
    /// `fmi2GetStatus` and its typed variants.
    GetStatus,
}

impl Call {
    /// The FMI function name used in messages.
    pub fn name(self) -> &'static str {
        match self {
            Call::SetDebugLogging => "fmi2SetDebugLogging",
            Call::SetupExperiment => "fmi2SetupExperiment",
            Call::EnterInitializationMode => "fmi2EnterInitializationMode",
            Call::ExitInitializationMode => "fmi2ExitInitializationMode",
            Call::Terminate => "fmi2Terminate",
            Call::Reset => "fmi2Reset",
            Call::Get => "fmi2GetXXX",
            Call::Set => "fmi2SetXXX",
            Call::FmuState => "fmi2XXXFMUstate",
            Call::DoStep => "fmi2DoStep",
            Call::GetStatus => "fmi2GetXXXStatus",
        }
    }

    /// Whether the call is legal in `state`: the FMI 2.0 co-simulation state table (section
    /// 4.2.4 of the standard), restricted to a synchronous slave.
    pub fn legal_in(self, state: MachineState) -> bool {
        use MachineState as S;
        match self {
            Call::SetDebugLogging | Call::Reset | Call::FmuState => state != S::Fatal,
            Call::SetupExperiment | Call::EnterInitializationMode => state == S::Instantiated,
            Call::ExitInitializationMode => state == S::InitializationMode,
            Call::Terminate => matches!(state, S::StepComplete | S::StepFailed),
            Call::Get => !matches!(state, S::Instantiated | S::Fatal),
            Call::Set => matches!(
                state,
                S::Instantiated | S::InitializationMode | S::StepComplete
            ),
            Call::DoStep => state == S::StepComplete,
            Call::GetStatus => matches!(state, S::StepComplete | S::StepFailed | S::Terminated),
        }
    }
}

/// Refuses `x` (shown as `shown`) outside the `[min, max]` of `v`.
fn in_range(v: &Variable, x: f64, shown: &dyn std::fmt::Display) -> FmiResult<()> {
    if v.min.is_some_and(|m| x < m) || v.max.is_some_and(|m| x > m) {
        return Err(Refusal::error(format!(
            "Value {shown} for `{}` is outside its range [{}, {}]; the previous value is kept.",
            v.name,
            v.min.map_or("-inf".into(), |m| m.to_string()),
            v.max.map_or("inf".into(), |m| m.to_string())
        )));
    }
    Ok(())
}

/// Relative tolerance on `currentCommunicationPoint` against the instance's time: masters add
/// or multiply step sizes, so the two clocks may differ by a few ulps over a long run.
const TIME_TOLERANCE: f64 = 1e-9;

/// One instance of a model.
pub struct Instance {
    name: String,
    entry: ModelEntry,
    info: &'static TableInfo,
    model: Box<dyn Model>,
    values: Values,
    state: MachineState,
    time: f64,
    stop_time: Option<f64>,
    /// Inputs or parameters changed since the outputs were last computed.
    dirty: bool,
    logging: LogFilter,
    sink: Box<dyn LogSink>,
}

impl Instance {
    /// A new instance of `entry` in state Instantiated, with the start values.
    pub fn new(name: &str, entry: ModelEntry, logging_on: bool, sink: Box<dyn LogSink>) -> Self {
        let info = (entry.info)();
        let instance = Self {
            name: name.to_owned(),
            entry,
            model: (entry.create)(),
            values: Values::start(&info.description, info.id),
            info,
            state: MachineState::Instantiated,
            time: 0.0,
            stop_time: None,
            dirty: true,
            logging: LogFilter::new(logging_on),
            sink,
        };
        instance.log(
            Fmi2Status::Ok,
            "logEvents",
            &format!(
                "fmi2Instantiate: instance `{name}` of {} created.",
                info.description.model_name
            ),
        );
        instance
    }

    /// The instance name given at instantiation.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The model's description.
    pub fn description(&self) -> &'static ModelDescription {
        &self.info.description
    }

    /// The model's GUID.
    pub fn guid(&self) -> &'static str {
        &self.info.guid
    }

    /// Current state of the state machine.
    pub fn state(&self) -> MachineState {
        self.state
    }

    /// Current simulation time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Logs `message` if the filter lets it through.
    pub fn log(&self, status: Fmi2Status, category: &str, message: &str) {
        if self.logging.passes(status, category) {
            self.sink.log(status, category, message);
        }
    }

    /// Turns a call's result into its status, logging a refusal as `"<fn>: <sentence>"`.
    ///
    /// A refused call (illegal in this state, bad argument or value) changes nothing, so the
    /// instance goes on as before, as in the Reference FMUs. A failure of the model
    /// ([`Refusal::failure`]: invalid parameters at initialisation, a failed step) moves it to
    /// the Error state, from which only reading, `fmi2Reset`, `fmi2SetFMUstate` and freeing
    /// lead on.
    pub fn finish(&mut self, function: &str, result: FmiResult<()>) -> Fmi2Status {
        match result {
            Ok(()) => Fmi2Status::Ok,
            Err(r) => {
                let text = format!("{function}: {}", r.message);
                self.log(r.status, category_of(r.status), &text);
                if r.enters_error && self.state != MachineState::Fatal {
                    self.state = MachineState::Error;
                }
                if r.status == Fmi2Status::Fatal {
                    self.state = MachineState::Fatal;
                }
                r.status
            }
        }
    }

    /// Marks the instance unusable after a caught panic.
    pub fn poison(&mut self) {
        self.state = MachineState::Fatal;
    }

    /// Refuses `call` unless it is legal in the current state.
    pub fn check(&self, call: Call) -> FmiResult<()> {
        if call.legal_in(self.state) {
            Ok(())
        } else if self.state == MachineState::Fatal {
            Err(Refusal {
                status: Fmi2Status::Fatal,
                message: "The instance had a fatal error and can only be freed.".into(),
                enters_error: false,
            })
        } else {
            Err(Refusal::error("Illegal call sequence."))
        }
    }

    /// `fmi2SetDebugLogging`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> FmiResult<()> {
        self.check(Call::SetDebugLogging)?;
        let mut enabled = vec![categories.is_empty(); LOG_CATEGORIES.len()];
        for c in categories {
            match LOG_CATEGORIES.iter().position(|(name, _)| name == c) {
                Some(i) => enabled[i] = true,
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                    return Err(Refusal::error(format!(
                        "Unknown log category `{c}`; the categories are {}.",
                        known.join(", ")
                    )));
                }
            }
        }
        self.logging = LogFilter { on, enabled };
        Ok(())
    }

    /// `fmi2SetupExperiment` (the tolerance is ignored: the model integrates with fixed RK4 steps).
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> FmiResult<()> {
        self.check(Call::SetupExperiment)?;
        if !start.is_finite() {
            return Err(Refusal::error(format!("startTime {start} is not finite.")));
        }
        if let Some(stop) = stop {
            if !stop.is_finite() || stop < start {
                return Err(Refusal::error(format!(
                    "stopTime {stop} is not a finite time at or after startTime {start}."
                )));
            }
        }
        self.time = start;
        self.stop_time = stop;
        Ok(())
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> FmiResult<()> {
        self.check(Call::EnterInitializationMode)?;
        self.state = MachineState::InitializationMode;
        self.dirty = true;
        self.log(
            Fmi2Status::Ok,
            "logEvents",
            "fmi2EnterInitializationMode: entered.",
        );
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: the model is built from the parameters (and refuses bad
    /// ones with a message naming them).
    pub fn exit_initialization_mode(&mut self) -> FmiResult<()> {
        self.check(Call::ExitInitializationMode)?;
        self.model
            .initialize(&mut self.values)
            .map_err(|e| Refusal::failure(format!("{e}.")))?;
        self.dirty = false;
        self.state = MachineState::StepComplete;
        self.log(
            Fmi2Status::Ok,
            "logEvents",
            "fmi2ExitInitializationMode: initialised.",
        );
        Ok(())
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> FmiResult<()> {
        self.check(Call::Terminate)?;
        self.state = MachineState::Terminated;
        self.log(Fmi2Status::Ok, "logEvents", "fmi2Terminate: terminated.");
        Ok(())
    }

    /// `fmi2Reset`: back to Instantiated with the start values, as if newly instantiated.
    pub fn reset(&mut self) -> FmiResult<()> {
        self.check(Call::Reset)?;
        self.model = (self.entry.create)();
        self.values = Values::start(&self.info.description, self.info.id);
        self.state = MachineState::Instantiated;
        self.time = 0.0;
        self.stop_time = None;
        self.dirty = true;
        self.log(
            Fmi2Status::Ok,
            "logEvents",
            "fmi2Reset: back to the start values.",
        );
        Ok(())
    }

    /// Brings the outputs up to date with the inputs set since they were last computed.
    fn refresh(&mut self) -> FmiResult<()> {
        if !self.dirty {
            return Ok(());
        }
        let result = match self.state {
            MachineState::InitializationMode => self.model.initialize(&mut self.values),
            MachineState::StepComplete => self.model.update_outputs(&mut self.values),
            // In the other readable states nothing can have been set since the last computation.
            _ => Ok(()),
        };
        result.map_err(|e| Refusal::error(format!("{e}.")))?;
        self.dirty = false;
        Ok(())
    }

    fn variable_checked(&self, vr: u32, wanted: &[VarType], type_name: &str) -> FmiResult<usize> {
        let Some(v) = self.info.description.variables.get(vr as usize) else {
            return Err(Refusal::error(format!(
                "Unknown value reference {vr} (the model has {} variables).",
                self.info.description.variables.len()
            )));
        };
        let ok = wanted.iter().any(|w| match (w, v.kind) {
            (VarType::Enumeration(_), VarType::Enumeration(_)) => true,
            (a, b) => *a == b,
        });
        if !ok {
            return Err(Refusal::error(format!(
                "Variable `{}` (value reference {vr}) is not of type {type_name}.",
                v.name
            )));
        }
        Ok(vr as usize)
    }

    /// Reads values of `vrs` of one base type into `out` via `read`.
    fn get_values<T>(
        &mut self,
        vrs: &[u32],
        out: &mut [T],
        wanted: &[VarType],
        type_name: &str,
        read: impl Fn(&Value) -> T,
    ) -> FmiResult<()> {
        self.check(Call::Get)?;
        for &vr in vrs {
            self.variable_checked(vr, wanted, type_name)?;
        }
        self.refresh()?;
        for (slot, &vr) in out.iter_mut().zip(vrs) {
            *slot = read(&self.values.slots()[vr as usize]);
        }
        Ok(())
    }

    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> FmiResult<()> {
        self.get_values(vrs, out, &[VarType::Real], "Real", |v| match v {
            Value::Real(x) => *x,
            _ => f64::NAN,
        })
    }

    /// `fmi2GetInteger` (Integer and Enumeration variables).
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> FmiResult<()> {
        let wanted = [VarType::Integer, VarType::Enumeration("")];
        self.get_values(vrs, out, &wanted, "Integer or Enumeration", |v| match v {
            Value::Integer(x) => *x,
            _ => 0,
        })
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> FmiResult<()> {
        self.get_values(vrs, out, &[VarType::Boolean], "Boolean", |v| {
            matches!(v, Value::Boolean(true))
        })
    }

    /// `fmi2GetString` and `fmi2SetString`: the models have no String variables, so any value
    /// reference is refused.
    pub fn string_access(&mut self, call: Call, vrs: &[u32]) -> FmiResult<()> {
        self.check(call)?;
        match vrs.first() {
            None => Ok(()),
            Some(&vr) => self.variable_checked(vr, &[], "String").map(|_| ()),
        }
    }

    /// Checks a value for variable `v` (value reference `vr`) as the setters do: a Real is
    /// finite and inside `[min, max]`, an enumeration value is one of its items.
    fn check_value(&self, v: &Variable, value: &Value) -> FmiResult<()> {
        if let Value::Real(x) = value {
            if !v.admits(*x) {
                return Err(Refusal::error(format!(
                    "Value {x} for `{}` is not finite; the previous value is kept.",
                    v.name
                )));
            }
            in_range(v, *x, x)?;
        }
        if let Value::Integer(k) = *value {
            self.check_integer(v, k)?;
        }
        Ok(())
    }

    /// An Enumeration value must be one of its items; an Integer code 0 or one of its
    /// Enumeration's items; another Integer inside its `[min, max]`, where it has them. The
    /// refusal names the valid items.
    fn check_integer(&self, v: &Variable, k: i32) -> FmiResult<()> {
        let d = &self.info.description;
        let (enumeration, lowest) = match (v.kind, v.code_of) {
            (VarType::Enumeration(t), _) => (d.enumerations.iter().find(|e| e.name == t), 1),
            (_, Some(of)) => (d.enumeration_of(of), 0),
            _ => return in_range(v, f64::from(k), &k),
        };
        let n = enumeration.map_or(0, |e| e.items.len());
        if k >= lowest && (k as usize) <= n {
            return Ok(());
        }
        let items = enumeration.map_or_else(String::new, |e| e.item_list());
        let name = enumeration.map_or("?", |e| e.name);
        Err(Refusal::error(match v.code_of {
            None => format!(
                "Value {k} for `{}` is not an item of enumeration `{name}` ({items}); the previous value is kept.",
                v.name
            ),
            Some(of) => {
                let target = &d.variables[of as usize].name;
                format!(
                    "Value {k} for `{}` is not a code of `{target}` (enumeration `{name}`): 0 keeps `{target}` in force, {items} select that item; the previous value is kept.",
                    v.name
                )
            }
        }))
    }

    /// Checks every value before storing any, so that a refused call leaves all values as they
    /// were.
    fn set_values(
        &mut self,
        vrs: &[u32],
        values: &[Value],
        wanted: &[VarType],
        type_name: &str,
    ) -> FmiResult<()> {
        self.check(Call::Set)?;
        let phase = match self.state {
            MachineState::Instantiated => Phase::BeforeInitialization,
            MachineState::InitializationMode => Phase::Initialization,
            _ => Phase::Running,
        };
        for (&vr, value) in vrs.iter().zip(values) {
            let i = self.variable_checked(vr, wanted, type_name)?;
            let v = &self.info.description.variables[i];
            if !v.settable(phase) {
                let what = match (v.causality, v.variability) {
                    (_, Variability::Constant) => "a constant",
                    (Causality::Output, _) => "an output",
                    (Causality::Parameter, Variability::Fixed) => {
                        "a fixed parameter, which cannot change after initialisation mode"
                    }
                    (Causality::CalculatedParameter, _) => "a calculated parameter",
                    _ => "not settable in this state",
                };
                return Err(Refusal::error(format!(
                    "Variable `{}` (value reference {vr}) is {what}; it cannot be set.",
                    v.name
                )));
            }
            self.check_value(v, value)?;
        }
        for (&vr, value) in vrs.iter().zip(values) {
            // The types were checked against the table above.
            let _ = self.values.put(vr, *value);
        }
        if !vrs.is_empty() {
            self.dirty = true;
        }
        Ok(())
    }

    /// `fmi2SetReal`.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> FmiResult<()> {
        let values: Vec<Value> = values.iter().map(|&x| Value::Real(x)).collect();
        self.set_values(vrs, &values, &[VarType::Real], "Real")
    }

    /// `fmi2SetInteger` (Integer and Enumeration variables).
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> FmiResult<()> {
        let values: Vec<Value> = values.iter().map(|&x| Value::Integer(x)).collect();
        let wanted = [VarType::Integer, VarType::Enumeration("")];
        self.set_values(vrs, &values, &wanted, "Integer or Enumeration")
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> FmiResult<()> {
        let values: Vec<Value> = values.iter().map(|&x| Value::Boolean(x)).collect();
        self.set_values(vrs, &values, &[VarType::Boolean], "Boolean")
    }

    /// `fmi2DoStep`: one communication step with the inputs held.
    pub fn do_step(&mut self, current: f64, step: f64) -> FmiResult<()> {
        self.check(Call::DoStep)?;
        if !(step.is_finite() && step > 0.0) {
            return Err(Refusal::error(format!(
                "communicationStepSize {step} is not a positive finite number."
            )));
        }
        if !current.is_finite()
            || (current - self.time).abs() > TIME_TOLERANCE * self.time.abs().max(1.0)
        {
            return Err(Refusal::error(format!(
                "currentCommunicationPoint {current} does not match the instance's time {}.",
                self.time
            )));
        }
        let end = current + step;
        if let Some(stop) = self.stop_time {
            if end > stop + TIME_TOLERANCE * stop.abs().max(1.0) {
                return Err(Refusal::error(format!(
                    "the step to {end} would pass stopTime {stop}."
                )));
            }
        }
        self.model
            .do_step(&mut self.values, current, step)
            .map_err(|e| Refusal::failure(format!("{e}.")))?;
        self.time = end;
        self.dirty = self.model.outputs_lazy_after_step();
        Ok(())
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`.
    pub fn last_successful_time(&self) -> FmiResult<f64> {
        self.check(Call::GetStatus)?;
        Ok(self.time)
    }

    /// The saved state of this instance, as a checked blob (see [`crate::blob`]).
    pub fn save_state(&self) -> FmiResult<Vec<u8>> {
        self.check(Call::FmuState)?;
        Ok(blob::encode(
            &self.info.guid,
            &blob::Snapshot {
                time: self.time,
                stop_time: self.stop_time,
                state: self.state,
                dirty: self.dirty,
                values: self.values.slots().to_vec(),
                internal: self.model.save_internal(),
            },
        ))
    }

    /// Checks a blob fully (format, model, checksum, every value against the table, the model's
    /// internal part) before touching the instance; a refused blob leaves it as it was.
    pub fn validate_state(&self, bytes: &[u8]) -> FmiResult<blob::Snapshot> {
        self.checked_state(bytes).map(|(snap, _, _)| snap)
    }

    /// [`Instance::validate_state`], also returning the model restored from the blob.
    fn checked_state(&self, bytes: &[u8]) -> FmiResult<(blob::Snapshot, Values, Box<dyn Model>)> {
        let snap =
            blob::decode(bytes, &self.info.guid).map_err(|e| Refusal::error(format!("{e}.")))?;
        if snap.values.len() != self.info.description.variables.len() {
            return Err(Refusal::error(
                "The saved state has the wrong number of variables.",
            ));
        }
        for (v, value) in self.info.description.variables.iter().zip(&snap.values) {
            let ok = matches!(
                (v.kind, value),
                (VarType::Real, Value::Real(_))
                    | (
                        VarType::Integer | VarType::Enumeration(_),
                        Value::Integer(_)
                    )
                    | (VarType::Boolean, Value::Boolean(_))
            );
            if !ok {
                return Err(Refusal::error(format!(
                    "The saved state holds a value of the wrong type for `{}`.",
                    v.name
                )));
            }
            // A blob whose checksum matches may still have been written by hand: the values
            // it holds must be ones the setters would accept (outputs only need to be finite).
            let stored = match (v.causality, value) {
                (Causality::Output, Value::Real(x)) if !x.is_finite() => Err(Refusal::error(
                    format!("Value {x} for `{}` is not finite.", v.name),
                )),
                (Causality::Output, _) => Ok(()),
                _ => self.check_value(v, value),
            };
            stored.map_err(|e| {
                Refusal::error(format!("The saved state is refused: {}", e.message))
            })?;
        }
        let times_finite = snap.time.is_finite() && snap.stop_time.is_none_or(f64::is_finite);
        if !times_finite || snap.state == MachineState::Fatal {
            return Err(Refusal::error(
                "The saved state has a non-finite time or the Fatal state, which no saved state can have.",
            ));
        }
        // The model's internal part must restore too, so that fmi2SetFMUstate cannot fail later.
        let values = Values::from_slots(&self.info.description, snap.values.clone(), self.info.id);
        let mut model = (self.entry.create)();
        model
            .restore_internal(&values, &snap.internal)
            .map_err(|e| Refusal::error(format!("The saved state is refused: {e}.")))?;
        Ok((snap, values, model))
    }

    /// Restores a blob made by [`Instance::save_state`] of an instance of the same model.
    pub fn restore_state(&mut self, bytes: &[u8]) -> FmiResult<()> {
        self.check(Call::FmuState)?;
        let (snap, values, model) = self.checked_state(bytes)?;
        self.model = model;
        self.values = values;
        self.time = snap.time;
        self.stop_time = snap.stop_time;
        self.state = snap.state;
        self.dirty = snap.dirty;
        Ok(())
    }
}
