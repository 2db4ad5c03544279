//! [`export_fmu3!`]: the FMI 3.0 functions under their C names, each
//! forwarding to the generic body in [`crate::ffi`]. The symbols must be
//! defined in the FMU's own cdylib, hence a macro. Every function of
//! `fmi3Functions.h` is there (a host may look up any); those this event-free
//! FMU does not offer refuse with their reason.

/// A getter and a setter of a type this FMU has no variable of.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_refused_type {
    ($model:ty, $get:ident, $set:ident, $t:ty, $name:literal) => {
        /// # Safety
        /// `vr` holds `n` value references.
        #[no_mangle]
        pub unsafe extern "C" fn $get(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, _values: *mut $t, _n_values: usize) -> fmi3Status {
            // SAFETY: forwarded contract.
            unsafe { ffi::refuse_type::<$model>(c, stringify!($get), false, $name, vr, n) }
        }

        /// # Safety
        /// `vr` holds `n` value references.
        #[no_mangle]
        pub unsafe extern "C" fn $set(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, _values: *const $t, _n_values: usize) -> fmi3Status {
            // SAFETY: forwarded contract.
            unsafe { ffi::refuse_type::<$model>(c, stringify!($set), true, $name, vr, n) }
        }
    };
}

/// Exports `$model` (a type implementing [`crate::Model`]) as the FMI 3.0 API
/// of the crate it is invoked in (once per cdylib).
#[macro_export]
macro_rules! export_fmu3 {
    ($model:ty) => {
        #[doc(hidden)]
        pub mod fmi3_exported {
            use super::*;
            use ::std::ffi::{c_char, c_void};
            use $crate::ffi;
            use $crate::fmi_sys::fmi3::*;
            use $crate::fmi2_export::Type;
            use $crate::Interface;

            type M = $model;

            /// The variable table while any instance of this FMU lives.
            static TABLE: $crate::fmi2_export::TableCache<<$model as $crate::Model>::Binding> = $crate::fmi2_export::TableCache::new();

            const NO_CLOCKS: &str = "this FMU has no clocks (no Clock variables, no Scheduled Execution)";
            const NO_CONFIGURATION: &str = "this FMU has no structural parameters: there is no Configuration Mode";

            #[no_mangle]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                c"3.0".as_ptr()
            }

            /// # Safety
            /// `categories` holds `n` C strings when `n > 0`.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetDebugLogging(c: fmi3Instance, logging_on: bool, n: usize, categories: *const fmi3String) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::set_debug_logging::<M>(c, logging_on, n, categories) }
            }

            /// # Safety
            /// Pointers as the FMI 3.0 standard defines them.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                instance_name: fmi3String,
                token: fmi3String,
                resource_path: fmi3String,
                _visible: bool,
                logging_on: bool,
                environment: fmi3InstanceEnvironment,
                log_message: fmi3LogMessageCallback,
            ) -> fmi3Instance {
                // SAFETY: the host's arguments, under the standard's contract, passed on.
                unsafe { ffi::instantiate::<M>(&TABLE, Interface::ModelExchange, instance_name, token, resource_path, logging_on, false, environment, log_message) }
            }

            /// # Safety
            /// Pointers as the FMI 3.0 standard defines them.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                instance_name: fmi3String,
                token: fmi3String,
                resource_path: fmi3String,
                _visible: bool,
                logging_on: bool,
                event_mode_used: bool,
                // Never returns early: nothing to allow.
                _early_return_allowed: bool,
                _required_intermediate_variables: *const fmi3ValueReference,
                _n_required_intermediate_variables: usize,
                environment: fmi3InstanceEnvironment,
                log_message: fmi3LogMessageCallback,
                _intermediate_update: fmi3IntermediateUpdateCallback,
            ) -> fmi3Instance {
                // SAFETY: the host's arguments, under the standard's contract, passed on.
                unsafe { ffi::instantiate::<M>(&TABLE, Interface::CoSimulation, instance_name, token, resource_path, logging_on, event_mode_used, environment, log_message) }
            }

            /// # Safety
            /// `log_message` is NULL or a valid callback.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                _instance_name: fmi3String,
                _token: fmi3String,
                _resource_path: fmi3String,
                _visible: bool,
                _logging_on: bool,
                environment: fmi3InstanceEnvironment,
                log_message: fmi3LogMessageCallback,
                _clock_update: *const c_void,
                _lock_preemption: *const c_void,
                _unlock_preemption: *const c_void,
            ) -> fmi3Instance {
                // SAFETY: forwarded contract.
                unsafe { ffi::refuse_scheduled_execution(environment, log_message) }
            }

            /// # Safety
            /// `c` is NULL or an instance of this library not freed yet.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeInstance(c: fmi3Instance) {
                // SAFETY: forwarded contract.
                unsafe { ffi::free_instance::<M>(c) }
            }

            #[no_mangle]
            pub extern "C" fn fmi3EnterInitializationMode(c: fmi3Instance, _tolerance_defined: bool, _tolerance: f64, start_time: f64, stop_time_defined: bool, stop_time: f64) -> fmi3Status {
                ffi::enter_initialization_mode::<M>(c, start_time, stop_time_defined, stop_time)
            }

            #[no_mangle]
            pub extern "C" fn fmi3ExitInitializationMode(c: fmi3Instance) -> fmi3Status {
                ffi::exit_initialization_mode::<M>(c)
            }

            #[no_mangle]
            pub extern "C" fn fmi3EnterEventMode(c: fmi3Instance) -> fmi3Status {
                ffi::enter_event_mode::<M>(c)
            }

            #[no_mangle]
            pub extern "C" fn fmi3Terminate(c: fmi3Instance) -> fmi3Status {
                ffi::terminate::<M>(c)
            }

            #[no_mangle]
            pub extern "C" fn fmi3Reset(c: fmi3Instance) -> fmi3Status {
                ffi::reset::<M>(c)
            }

            /// # Safety
            /// `vr` holds `n` value references, `values` room for `n_values` numbers.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat64(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, values: *mut f64, n_values: usize) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::get_float64::<M>(c, vr, n, values, n_values) }
            }

            /// # Safety
            /// `vr` holds `n` value references, `values` `n_values` numbers.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat64(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, values: *const f64, n_values: usize) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::set_float64::<M>(c, vr, n, values, n_values) }
            }

            /// # Safety
            /// As [`fmi3GetFloat64`].
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt32(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, values: *mut i32, n_values: usize) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::get_values::<M, _>(c, "fmi3GetInt32", Type::Integer, vr, n, values, n_values, ffi::int32_out) }
            }

            /// # Safety
            /// As [`fmi3SetFloat64`].
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt32(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, values: *const i32, n_values: usize) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::set_values::<M, _>(c, "fmi3SetInt32", Type::Integer, vr, n, values, n_values, ffi::from_int32) }
            }

            /// # Safety
            /// As [`fmi3GetFloat64`].
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBoolean(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, values: *mut bool, n_values: usize) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::get_values::<M, _>(c, "fmi3GetBoolean", Type::Boolean, vr, n, values, n_values, ffi::boolean_out) }
            }

            /// # Safety
            /// As [`fmi3SetFloat64`].
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBoolean(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, values: *const bool, n_values: usize) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::set_values::<M, _>(c, "fmi3SetBoolean", Type::Boolean, vr, n, values, n_values, ffi::from_boolean) }
            }

            /// # Safety
            /// `vr` holds `n` value references, `values` room for `n_values` strings.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetString(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, values: *mut fmi3String, n_values: usize) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::get_string::<M>(c, vr, n, values, n_values) }
            }

            /// # Safety
            /// `vr` holds `n` value references, `values` `n_values` NUL-terminated strings.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetString(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, values: *const fmi3String, n_values: usize) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::set_string::<M>(c, vr, n, values, n_values) }
            }

            $crate::__fmi3_refused_type!(M, fmi3GetFloat32, fmi3SetFloat32, f32, "Float32");
            $crate::__fmi3_refused_type!(M, fmi3GetInt8, fmi3SetInt8, i8, "Int8");
            $crate::__fmi3_refused_type!(M, fmi3GetUInt8, fmi3SetUInt8, u8, "UInt8");
            $crate::__fmi3_refused_type!(M, fmi3GetInt16, fmi3SetInt16, i16, "Int16");
            $crate::__fmi3_refused_type!(M, fmi3GetUInt16, fmi3SetUInt16, u16, "UInt16");
            $crate::__fmi3_refused_type!(M, fmi3GetUInt32, fmi3SetUInt32, u32, "UInt32");
            $crate::__fmi3_refused_type!(M, fmi3GetInt64, fmi3SetInt64, i64, "Int64");
            $crate::__fmi3_refused_type!(M, fmi3GetUInt64, fmi3SetUInt64, u64, "UInt64");

            /// # Safety
            /// `vr` holds `n` value references.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBinary(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, _sizes: *mut usize, _values: *mut *const u8, _n_values: usize) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::refuse_type::<M>(c, "fmi3GetBinary", false, "Binary", vr, n) }
            }

            /// # Safety
            /// `vr` holds `n` value references.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBinary(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, _sizes: *const usize, _values: *const *const u8, _n_values: usize) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::refuse_type::<M>(c, "fmi3SetBinary", true, "Binary", vr, n) }
            }

            /// # Safety
            /// `vr` holds `n` value references.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetClock(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, _values: *mut bool) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::refuse_type::<M>(c, "fmi3GetClock", false, "Clock", vr, n) }
            }

            /// # Safety
            /// `vr` holds `n` value references.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetClock(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, _values: *const bool) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::refuse_type::<M>(c, "fmi3SetClock", true, "Clock", vr, n) }
            }

            #[no_mangle]
            pub extern "C" fn fmi3GetNumberOfVariableDependencies(c: fmi3Instance, _vr: fmi3ValueReference, _n: *mut usize) -> fmi3Status {
                ffi::unsupported::<M>(c, "fmi3GetNumberOfVariableDependencies", "not provided: the dependencies are in modelDescription.xml (ModelStructure)")
            }

            #[no_mangle]
            pub extern "C" fn fmi3GetVariableDependencies(
                c: fmi3Instance,
                _dependent: fmi3ValueReference,
                _element_indices_of_dependent: *mut usize,
                _independents: *mut fmi3ValueReference,
                _element_indices_of_independents: *mut usize,
                _kinds: *mut c_void,
                _n: usize,
            ) -> fmi3Status {
                ffi::unsupported::<M>(c, "fmi3GetVariableDependencies", "not provided: the dependencies are in modelDescription.xml (ModelStructure)")
            }

            /// # Safety
            /// `state` points to an `fmi3FMUState` that is NULL or one this FMU made.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFMUState(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::get_fmu_state::<M>(c, state) }
            }

            /// # Safety
            /// `state` is one this FMU made and has not freed.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFMUState(c: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::set_fmu_state::<M>(c, state) }
            }

            /// # Safety
            /// `state` points to NULL or to a state this FMU made.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeFMUState(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::free_fmu_state::<M>(c, state) }
            }

            /// # Safety
            /// `state` is a state this FMU made; `size` is writable.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(c: fmi3Instance, state: fmi3FMUState, size: *mut usize) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::serialized_fmu_state_size::<M>(c, state, size) }
            }

            /// # Safety
            /// `state` is a state this FMU made; `bytes` has room for `size` bytes.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializeFMUState(c: fmi3Instance, state: fmi3FMUState, bytes: *mut fmi3Byte, size: usize) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::serialize_fmu_state::<M>(c, state, bytes, size) }
            }

            /// # Safety
            /// `bytes` holds `size` bytes; `state` points to a writable slot.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(c: fmi3Instance, bytes: *const fmi3Byte, size: usize, state: *mut fmi3FMUState) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::deserialize_fmu_state::<M>(c, bytes, size, state) }
            }

            /// # Safety
            /// Each array holds (or has room for) the count after it.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
                c: fmi3Instance,
                unknowns: *const fmi3ValueReference,
                n_unknowns: usize,
                knowns: *const fmi3ValueReference,
                n_knowns: usize,
                seed: *const f64,
                n_seed: usize,
                sensitivity: *mut f64,
                n_sensitivity: usize,
            ) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::get_directional_derivative::<M>(c, unknowns, n_unknowns, knowns, n_knowns, seed, n_seed, sensitivity, n_sensitivity) }
            }

            /// # Safety
            /// Each array holds (or has room for) the count after it.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetAdjointDerivative(
                c: fmi3Instance,
                unknowns: *const fmi3ValueReference,
                n_unknowns: usize,
                knowns: *const fmi3ValueReference,
                n_knowns: usize,
                seed: *const f64,
                n_seed: usize,
                sensitivity: *mut f64,
                n_sensitivity: usize,
            ) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::get_adjoint_derivative::<M>(c, unknowns, n_unknowns, knowns, n_knowns, seed, n_seed, sensitivity, n_sensitivity) }
            }

            #[no_mangle]
            pub extern "C" fn fmi3EnterConfigurationMode(c: fmi3Instance) -> fmi3Status {
                ffi::unsupported::<M>(c, "fmi3EnterConfigurationMode", NO_CONFIGURATION)
            }

            #[no_mangle]
            pub extern "C" fn fmi3ExitConfigurationMode(c: fmi3Instance) -> fmi3Status {
                ffi::unsupported::<M>(c, "fmi3ExitConfigurationMode", NO_CONFIGURATION)
            }

            #[no_mangle]
            pub extern "C" fn fmi3GetIntervalDecimal(c: fmi3Instance, _vr: *const fmi3ValueReference, _n: usize, _intervals: *mut f64, _qualifiers: *mut c_void) -> fmi3Status {
                ffi::unsupported::<M>(c, "fmi3GetIntervalDecimal", NO_CLOCKS)
            }

            #[no_mangle]
            pub extern "C" fn fmi3GetIntervalFraction(c: fmi3Instance, _vr: *const fmi3ValueReference, _n: usize, _counters: *mut u64, _resolutions: *mut u64, _qualifiers: *mut c_void) -> fmi3Status {
                ffi::unsupported::<M>(c, "fmi3GetIntervalFraction", NO_CLOCKS)
            }

            #[no_mangle]
            pub extern "C" fn fmi3GetShiftDecimal(c: fmi3Instance, _vr: *const fmi3ValueReference, _n: usize, _shifts: *mut f64) -> fmi3Status {
                ffi::unsupported::<M>(c, "fmi3GetShiftDecimal", NO_CLOCKS)
            }

            #[no_mangle]
            pub extern "C" fn fmi3GetShiftFraction(c: fmi3Instance, _vr: *const fmi3ValueReference, _n: usize, _counters: *mut u64, _resolutions: *mut u64) -> fmi3Status {
                ffi::unsupported::<M>(c, "fmi3GetShiftFraction", NO_CLOCKS)
            }

            #[no_mangle]
            pub extern "C" fn fmi3SetIntervalDecimal(c: fmi3Instance, _vr: *const fmi3ValueReference, _n: usize, _intervals: *const f64) -> fmi3Status {
                ffi::unsupported::<M>(c, "fmi3SetIntervalDecimal", NO_CLOCKS)
            }

            #[no_mangle]
            pub extern "C" fn fmi3SetIntervalFraction(c: fmi3Instance, _vr: *const fmi3ValueReference, _n: usize, _counters: *const u64, _resolutions: *const u64) -> fmi3Status {
                ffi::unsupported::<M>(c, "fmi3SetIntervalFraction", NO_CLOCKS)
            }

            #[no_mangle]
            pub extern "C" fn fmi3SetShiftDecimal(c: fmi3Instance, _vr: *const fmi3ValueReference, _n: usize, _shifts: *const f64) -> fmi3Status {
                ffi::unsupported::<M>(c, "fmi3SetShiftDecimal", NO_CLOCKS)
            }

            #[no_mangle]
            pub extern "C" fn fmi3SetShiftFraction(c: fmi3Instance, _vr: *const fmi3ValueReference, _n: usize, _counters: *const u64, _resolutions: *const u64) -> fmi3Status {
                ffi::unsupported::<M>(c, "fmi3SetShiftFraction", NO_CLOCKS)
            }

            #[no_mangle]
            pub extern "C" fn fmi3EvaluateDiscreteStates(c: fmi3Instance) -> fmi3Status {
                ffi::unsupported::<M>(c, "fmi3EvaluateDiscreteStates", "not provided (providesEvaluateDiscreteStates = false): this FMU has no discrete states")
            }

            /// # Safety
            /// Each flag and `next_event_time` is NULL or writable.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
                c: fmi3Instance,
                discrete_states_need_update: *mut bool,
                terminate_simulation: *mut bool,
                nominals_changed: *mut bool,
                values_changed: *mut bool,
                next_event_time_defined: *mut bool,
                next_event_time: *mut f64,
            ) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe {
                    ffi::update_discrete_states::<M>(c, [discrete_states_need_update, terminate_simulation, nominals_changed, values_changed, next_event_time_defined], next_event_time)
                }
            }

            #[no_mangle]
            pub extern "C" fn fmi3EnterContinuousTimeMode(c: fmi3Instance) -> fmi3Status {
                ffi::enter_continuous_time_mode::<M>(c)
            }

            /// # Safety
            /// Both flags are NULL or writable.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3CompletedIntegratorStep(c: fmi3Instance, _no_set_prior: bool, enter_event_mode: *mut bool, terminate_simulation: *mut bool) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::completed_integrator_step::<M>(c, enter_event_mode, terminate_simulation) }
            }

            #[no_mangle]
            pub extern "C" fn fmi3SetTime(c: fmi3Instance, time: f64) -> fmi3Status {
                ffi::set_time::<M>(c, time)
            }

            /// # Safety
            /// `x` holds `nx` values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetContinuousStates(c: fmi3Instance, x: *const f64, nx: usize) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::set_continuous_states::<M>(c, x, nx) }
            }

            /// # Safety
            /// `dx` has room for `nx` values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(c: fmi3Instance, dx: *mut f64, nx: usize) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::get_derivatives::<M>(c, dx, nx) }
            }

            #[no_mangle]
            pub extern "C" fn fmi3GetEventIndicators(c: fmi3Instance, _indicators: *mut f64, ni: usize) -> fmi3Status {
                ffi::get_event_indicators::<M>(c, ni)
            }

            /// # Safety
            /// `x` has room for `nx` values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStates(c: fmi3Instance, x: *mut f64, nx: usize) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::get_continuous_states::<M>(c, x, nx) }
            }

            /// # Safety
            /// `nominals` has room for `nx` values.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(c: fmi3Instance, nominals: *mut f64, nx: usize) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::get_nominals::<M>(c, nominals, nx) }
            }

            /// # Safety
            /// `n` is writable.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(c: fmi3Instance, n: *mut usize) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::get_number_of_event_indicators::<M>(c, n) }
            }

            /// # Safety
            /// `n` is writable.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(c: fmi3Instance, n: *mut usize) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::get_number_of_continuous_states::<M>(c, n) }
            }

            #[no_mangle]
            pub extern "C" fn fmi3EnterStepMode(c: fmi3Instance) -> fmi3Status {
                ffi::unsupported::<M>(
                    c,
                    "fmi3EnterStepMode",
                    "not needed: this FMU has no Event Mode in Co-Simulation (hasEventMode = false), so fmi3ExitInitializationMode enters Step Mode directly",
                )
            }

            /// # Safety
            /// `vr` and `orders` hold `n` elements, `values` room for `n_values`.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, orders: *const i32, values: *mut f64, n_values: usize) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::get_output_derivatives::<M>(c, vr, n, orders, values, n_values) }
            }

            /// # Safety
            /// The four outputs are NULL or writable.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DoStep(
                c: fmi3Instance,
                current: f64,
                h: f64,
                _no_set_prior: bool,
                event_handling_needed: *mut bool,
                terminate_simulation: *mut bool,
                early_return: *mut bool,
                last_successful_time: *mut f64,
            ) -> fmi3Status {
                // SAFETY: forwarded contract.
                unsafe { ffi::do_step::<M>(c, current, h, event_handling_needed, terminate_simulation, early_return, last_successful_time) }
            }

            #[no_mangle]
            pub extern "C" fn fmi3ActivateModelPartition(c: fmi3Instance, _clock: fmi3ValueReference, _activation_time: f64) -> fmi3Status {
                ffi::unsupported::<M>(c, "fmi3ActivateModelPartition", NO_CLOCKS)
            }
        }
        // The standard's names at the crate root too, for in-process hosts (tests).
        pub use fmi3_exported::*;
    };
}
