//! [`crate::export_fmi2!`]: the `#[no_mangle]` C symbols of a model library.

/// Emits the FMI 2.0 co-simulation C API of a model library, as a public module `ffi` at the
/// place of invocation, serving the models of the slice `$models` (a `&[ModelEntry]`, written
/// as an absolute path or expression such as `crate::MODELS`, since it is evaluated inside
/// that module). `fmi2Instantiate` picks the model whose GUID the master passes.
///
/// Every symbol forwards to the function of the same name in [`crate::ffi`], which catches
/// panics; its signature is checked at compile time against the FMI 2.0 header's function
/// type (`fmi2DoStepTYPE` and so on, from `fmi-sys`). Invoke it once per library (a `cdylib`);
/// two invocations in one binary would export each symbol twice.
///
/// ```ignore
/// pub const MODELS: &[fmi2_export::ModelEntry] = &[my_model::ENTRY];
/// fmi2_export::export_fmi2!(crate::MODELS);
/// ```
#[macro_export]
macro_rules! export_fmi2 {
    ($models:expr) => {
        /// The exported FMI 2.0 co-simulation C API (emitted by `fmi2_export::export_fmi2!`).
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub mod ffi {
            use $crate::ffi::sys::*;

            /// `fmi2Instantiate`: the model whose GUID the master passes.
            ///
            /// # Safety
            /// Pointer arguments are null or valid as the FMI 2.0 standard requires.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(
                instanceName: fmi2String,
                fmuType: fmi2Type,
                fmuGUID: fmi2String,
                fmuResourceLocation: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                loggingOn: fmi2Boolean,
            ) -> fmi2Component {
                // SAFETY: the caller's FMI 2.0 contract is forwarded unchanged.
                unsafe {
                    $crate::ffi::instantiate(
                        $models,
                        instanceName,
                        fmuType,
                        fmuGUID,
                        fmuResourceLocation,
                        functions,
                        visible,
                        loggingOn,
                    )
                }
            }
            const _: fmi2InstantiateTYPE = Some(fmi2Instantiate);

            $crate::__fmi2_forward! {
                fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE(c: fmi2Component, loggingOn: fmi2Boolean, nCategories: usize, categories: *const fmi2String) -> fmi2Status;
                fmi2FreeInstance: fmi2FreeInstanceTYPE(c: fmi2Component);
                fmi2SetupExperiment: fmi2SetupExperimentTYPE(c: fmi2Component, toleranceDefined: fmi2Boolean, tolerance: fmi2Real, startTime: fmi2Real, stopTimeDefined: fmi2Boolean, stopTime: fmi2Real) -> fmi2Status;
                fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE(c: fmi2Component) -> fmi2Status;
                fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE(c: fmi2Component) -> fmi2Status;
                fmi2Terminate: fmi2TerminateTYPE(c: fmi2Component) -> fmi2Status;
                fmi2Reset: fmi2ResetTYPE(c: fmi2Component) -> fmi2Status;
                fmi2GetReal: fmi2GetRealTYPE(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Real) -> fmi2Status;
                fmi2GetInteger: fmi2GetIntegerTYPE(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Integer) -> fmi2Status;
                fmi2GetBoolean: fmi2GetBooleanTYPE(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Boolean) -> fmi2Status;
                fmi2GetString: fmi2GetStringTYPE(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2String) -> fmi2Status;
                fmi2SetReal: fmi2SetRealTYPE(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Real) -> fmi2Status;
                fmi2SetInteger: fmi2SetIntegerTYPE(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Integer) -> fmi2Status;
                fmi2SetBoolean: fmi2SetBooleanTYPE(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Boolean) -> fmi2Status;
                fmi2SetString: fmi2SetStringTYPE(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2String) -> fmi2Status;
                fmi2GetFMUstate: fmi2GetFMUstateTYPE(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status;
                fmi2SetFMUstate: fmi2SetFMUstateTYPE(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status;
                fmi2FreeFMUstate: fmi2FreeFMUstateTYPE(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status;
                fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE(c: fmi2Component, FMUstate: fmi2FMUstate, size: *mut usize) -> fmi2Status;
                fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE(c: fmi2Component, FMUstate: fmi2FMUstate, serializedState: *mut fmi2Byte, size: usize) -> fmi2Status;
                fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE(c: fmi2Component, serializedState: *const fmi2Byte, size: usize, FMUstate: *mut fmi2FMUstate) -> fmi2Status;
                fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE(c: fmi2Component, vUnknown_ref: *const fmi2ValueReference, nUnknown: usize, vKnown_ref: *const fmi2ValueReference, nKnown: usize, dvKnown: *const fmi2Real, dvUnknown: *mut fmi2Real) -> fmi2Status;
                fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *const fmi2Real) -> fmi2Status;
                fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *mut fmi2Real) -> fmi2Status;
                fmi2DoStep: fmi2DoStepTYPE(c: fmi2Component, currentCommunicationPoint: fmi2Real, communicationStepSize: fmi2Real, noSetFMUStatePriorToCurrentPoint: fmi2Boolean) -> fmi2Status;
                fmi2CancelStep: fmi2CancelStepTYPE(c: fmi2Component) -> fmi2Status;
                fmi2GetStatus: fmi2GetStatusTYPE(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status;
                fmi2GetRealStatus: fmi2GetRealStatusTYPE(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status;
                fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status;
                fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status;
                fmi2GetStringStatus: fmi2GetStringStatusTYPE(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status;
            }

            /// `fmi2GetTypesPlatform`.
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
                $crate::ffi::fmi2GetTypesPlatform()
            }
            const _: fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);

            /// `fmi2GetVersion`.
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
                $crate::ffi::fmi2GetVersion()
            }
            const _: fmi2GetVersionTYPE = Some(fmi2GetVersion);
        }
    };
}

/// One forwarding `#[no_mangle]` symbol per line, checked against its FMI function type.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_forward {
    ($( $name:ident : $checked:ident ( $($arg:ident : $ty:ty),* ) $(-> $ret:ty)? ; )*) => {
        $(
            #[doc = concat!("`", stringify!($name), "`, forwarded to `fmi2_export::ffi::", stringify!($name), "`.")]
            ///
            /// # Safety
            /// Arguments are null or valid as the FMI 2.0 standard requires.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $name($($arg: $ty),*) $(-> $ret)? {
                // SAFETY: the caller's FMI 2.0 contract is forwarded unchanged.
                unsafe { $crate::ffi::$name($($arg),*) }
            }
            const _: $checked = Some($name);
        )*
    };
}
