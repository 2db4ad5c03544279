//! [`export_fmu!`]: the FMI 2.0 Co-Simulation and Model Exchange functions under their C names,
//! each forwarding to the generic body in [`crate::ffi`]. The symbols must be
//! defined in the FMU's own cdylib, hence a macro.

/// Exports `$model` (a type implementing [`crate::Model`]) as the FMI 2.0
/// Co-Simulation API of the crate it is invoked in (once per cdylib).
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        #[doc(hidden)]
        pub mod fmi2_exported {
            use super::*;
            use $crate::fmi_sys::fmi2::*;
            use $crate::ffi;
            use $crate::Type;

            type M = $model;

            /// The variable table while any instance of this FMU lives.
            static TABLE: $crate::TableCache<<$model as $crate::Model>::Binding> = $crate::TableCache::new();

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
                c"default".as_ptr()
            }

            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
                c"2.0".as_ptr()
            }

            /// # Safety
            /// Pointers as the FMI 2.0 standard defines them for `fmi2Instantiate`.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                instance_name: fmi2String,
                fmu_type: fmi2Type,
                guid: fmi2String,
                resource_location: fmi2String,
                functions: *const fmi2CallbackFunctions,
                _visible: fmi2Boolean,
                logging_on: fmi2Boolean,
            ) -> fmi2Component {
                // SAFETY: the host's arguments, under the standard's contract, passed on.
                unsafe { ffi::instantiate::<M>(&TABLE, instance_name, fmu_type, guid, resource_location, functions, logging_on) }
            }

            /// # Safety
            /// `c` is NULL or an instance from `fmi2Instantiate` not freed yet.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                // SAFETY: forwarded contract.
                unsafe { ffi::free_instance::<M>(c) }
            }

            /// # Safety
            /// `categories` holds `n` C strings when `n > 0`.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(c: fmi2Component, logging_on: fmi2Boolean, n: usize, categories: *const fmi2String) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::set_debug_logging::<M>(c, logging_on, n, categories) }
            }

            #[no_mangle]
            pub extern "C" fn fmi2SetupExperiment(c: fmi2Component, _tolerance_defined: fmi2Boolean, _tolerance: fmi2Real, start_time: fmi2Real, stop_time_defined: fmi2Boolean, stop_time: fmi2Real) -> fmi2Status {
                ffi::setup_experiment::<M>(c, start_time, stop_time_defined, stop_time)
            }

            #[no_mangle]
            pub extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                ffi::enter_initialization_mode::<M>(c)
            }

            #[no_mangle]
            pub extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                ffi::exit_initialization_mode::<M>(c)
            }

            #[no_mangle]
            pub extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                ffi::terminate::<M>(c)
            }

            #[no_mangle]
            pub extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                ffi::reset::<M>(c)
            }

            /// # Safety
            /// `vr` holds `n` value references, `value` room for `n` reals.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *mut fmi2Real) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::get_real::<M>(c, vr, n, value) }
            }

            /// # Safety
            /// As [`fmi2GetReal`].
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *mut fmi2Integer) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::get_values::<M, _>(c, "fmi2GetInteger", Type::Integer, vr, n, value, ffi::integer_out) }
            }

            /// # Safety
            /// As [`fmi2GetReal`].
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *mut fmi2Boolean) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::get_values::<M, _>(c, "fmi2GetBoolean", Type::Boolean, vr, n, value, ffi::boolean_out) }
            }

            /// # Safety
            /// `vr` holds `n` value references, `value` room for `n` strings.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *mut fmi2String) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::get_string::<M>(c, vr, n, value) }
            }

            /// # Safety
            /// `vr` and `value` hold `n` elements.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *const fmi2Real) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::set_real::<M>(c, vr, n, value) }
            }

            /// # Safety
            /// As [`fmi2SetReal`].
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *const fmi2Integer) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::set_values::<M, _>(c, "fmi2SetInteger", Type::Integer, vr, n, value, ffi::from_integer) }
            }

            /// # Safety
            /// As [`fmi2SetReal`].
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *const fmi2Boolean) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::set_values::<M, _>(c, "fmi2SetBoolean", Type::Boolean, vr, n, value, ffi::from_boolean) }
            }

            /// # Safety
            /// `vr` and `value` hold `n` elements, each string NUL-terminated.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *const fmi2String) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::set_string::<M>(c, vr, n, value) }
            }

            /// # Safety
            /// `state` points to an `fmi2FMUstate` that is NULL or one this FMU made.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::get_fmu_state::<M>(c, state) }
            }

            /// # Safety
            /// `state` is one this FMU made and has not freed.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::set_fmu_state::<M>(c, state) }
            }

            /// # Safety
            /// `state` points to NULL or to a state this FMU made.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::free_fmu_state::<M>(c, state) }
            }

            /// # Safety
            /// `state` is a state this FMU made; `size` is writable.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: fmi2Component, state: fmi2FMUstate, size: *mut usize) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::serialized_fmu_state_size::<M>(c, state, size) }
            }

            /// # Safety
            /// `state` is a state this FMU made; `bytes` has room for `size` bytes.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(c: fmi2Component, state: fmi2FMUstate, bytes: *mut fmi2Byte, size: usize) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::serialize_fmu_state::<M>(c, state, bytes, size) }
            }

            /// # Safety
            /// `bytes` holds `size` bytes; `state` points to a writable slot.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(c: fmi2Component, bytes: *const fmi2Byte, size: usize, state: *mut fmi2FMUstate) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::deserialize_fmu_state::<M>(c, bytes, size, state) }
            }

            /// # Safety
            /// `unknown`/`dv_unknown` hold `n_unknown` elements, `known`/`dv_known` `n_known`.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                unknown: *const fmi2ValueReference,
                n_unknown: usize,
                known: *const fmi2ValueReference,
                n_known: usize,
                dv_known: *const fmi2Real,
                dv_unknown: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::get_directional_derivative::<M>(c, unknown, n_unknown, known, n_known, dv_known, dv_unknown) }
            }

            #[no_mangle]
            pub extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
                ffi::enter_event_mode::<M>(c)
            }

            /// # Safety
            /// `info` is writable.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2NewDiscreteStates(c: fmi2Component, info: *mut fmi2EventInfo) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::new_discrete_states::<M>(c, info) }
            }

            #[no_mangle]
            pub extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
                ffi::enter_continuous_time_mode::<M>(c)
            }

            /// # Safety
            /// Both flags are writable.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CompletedIntegratorStep(c: fmi2Component, _no_set_prior: fmi2Boolean, enter_event_mode: *mut fmi2Boolean, terminate: *mut fmi2Boolean) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::completed_integrator_step::<M>(c, enter_event_mode, terminate) }
            }

            #[no_mangle]
            pub extern "C" fn fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status {
                ffi::set_time::<M>(c, time)
            }

            /// # Safety
            /// `x` holds `nx` values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetContinuousStates(c: fmi2Component, x: *const fmi2Real, nx: usize) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::set_continuous_states::<M>(c, x, nx) }
            }

            /// # Safety
            /// `dx` has room for `nx` values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDerivatives(c: fmi2Component, dx: *mut fmi2Real, nx: usize) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::get_derivatives::<M>(c, dx, nx) }
            }

            #[no_mangle]
            pub extern "C" fn fmi2GetEventIndicators(c: fmi2Component, _indicators: *mut fmi2Real, ni: usize) -> fmi2Status {
                ffi::get_event_indicators::<M>(c, ni)
            }

            /// # Safety
            /// `x` has room for `nx` values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetContinuousStates(c: fmi2Component, x: *mut fmi2Real, nx: usize) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::get_continuous_states::<M>(c, x, nx) }
            }

            /// # Safety
            /// `nominals` has room for `nx` values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(c: fmi2Component, nominals: *mut fmi2Real, nx: usize) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::get_nominals::<M>(c, nominals, nx) }
            }

            /// # Safety
            /// `vr`, `order` and `value` hold `n` elements.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, order: *const fmi2Integer, value: *const fmi2Real) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::set_real_input_derivatives::<M>(c, vr, n, order, value) }
            }

            /// # Safety
            /// `vr`, `order` and `value` hold `n` elements.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, order: *const fmi2Integer, value: *mut fmi2Real) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::get_real_output_derivatives::<M>(c, vr, n, order, value) }
            }

            #[no_mangle]
            pub extern "C" fn fmi2DoStep(c: fmi2Component, current: fmi2Real, h: fmi2Real, _no_set_prior: fmi2Boolean) -> fmi2Status {
                ffi::do_step::<M>(c, current, h)
            }

            #[no_mangle]
            pub extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                ffi::cancel_step::<M>(c)
            }

            #[no_mangle]
            pub extern "C" fn fmi2GetStatus(c: fmi2Component, _kind: fmi2StatusKind, _value: *mut fmi2Status) -> fmi2Status {
                ffi::get_status::<M>(c)
            }

            /// # Safety
            /// `value` is writable.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::get_real_status::<M>(c, kind, value) }
            }

            #[no_mangle]
            pub extern "C" fn fmi2GetIntegerStatus(c: fmi2Component, kind: fmi2StatusKind, _value: *mut fmi2Integer) -> fmi2Status {
                ffi::get_integer_status::<M>(c, kind)
            }

            /// # Safety
            /// `value` is writable.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::get_boolean_status::<M>(c, kind, value) }
            }

            #[no_mangle]
            pub extern "C" fn fmi2GetStringStatus(c: fmi2Component, kind: fmi2StatusKind, _value: *mut fmi2String) -> fmi2Status {
                ffi::get_string_status::<M>(c, kind)
            }
        }
        // The standard's names at the crate root too, for in-process hosts (tests).
        pub use fmi2_exported::*;
    };
}
