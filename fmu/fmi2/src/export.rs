//! `export_fmi2!(Model)`: the 34 unprefixed C symbols of an FMI 2.0 co-simulation FMU,
//! each a one-line call into the generic layer, and the model's definition built once
//! per process. They are the library's only exports: the packer gets the model
//! description from the model crate's `<crate>-description` binary
//! ([`print_description`](crate::print_description)).

#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        #[deny(unsafe_op_in_unsafe_fn)]
        pub mod fmi2_exports {
            use super::*;
            use std::ffi::c_char;
            use $crate as api;
            use $crate::ffi::*;
            type M = $model;

            static DEFINITION: api::Slot<M> = api::Slot::new();

            pub fn definition() -> Result<std::sync::Arc<api::Definition<M>>, String> {
                DEFINITION.get()
            }

            /// Run by the dynamic loader when the library is unloaded (ELF platforms).
            #[cfg(any(target_os = "linux", target_os = "android", target_os = "freebsd"))]
            #[used]
            #[link_section = ".fini_array"]
            static TEARDOWN: extern "C" fn() = teardown;

            #[cfg(any(target_os = "linux", target_os = "android", target_os = "freebsd"))]
            extern "C" fn teardown() {
                DEFINITION.clear();
            }

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                api::types_platform()
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                api::version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: usize,
                cats: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::set_debug_logging::<M>(c, on, n, cats) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                kind: fmi2Type,
                guid: fmi2String,
                resources: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                logging_on: fmi2Boolean,
            ) -> fmi2Component {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe {
                    api::instantiate::<M>(definition, name, kind, guid, resources, functions, visible, logging_on)
                }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::free_instance::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                tol_defined: fmi2Boolean,
                tol: fmi2Real,
                start: fmi2Real,
                stop_defined: fmi2Boolean,
                stop: fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::setup_experiment::<M>(c, tol_defined, tol, start, stop_defined, stop) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::enter_initialization_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::exit_initialization_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::terminate::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::reset::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::get_real::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::get_integer::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::get_boolean::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::get_string::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::set_real::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::set_integer::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::set_boolean::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::set_string::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::get_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::set_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::free_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                s: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::serialized_fmu_state_size::<M>(c, s, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
                bytes: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::serialize_fmu_state::<M>(c, s, bytes, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                bytes: *const fmi2Byte,
                size: usize,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::deserialize_fmu_state::<M>(c, bytes, size, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                _unknowns: *const fmi2ValueReference,
                _n_unknown: usize,
                _knowns: *const fmi2ValueReference,
                _n_known: usize,
                _dv_known: *const fmi2Real,
                _dv_unknown: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::get_directional_derivative::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _v: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::set_real_input_derivatives::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _v: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::get_real_output_derivatives::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                t: fmi2Real,
                h: fmi2Real,
                no_prior: fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::do_step::<M>(c, t, h, no_prior) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::cancel_step::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                _v: *mut fmi2Status,
            ) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::get_status::<M>(c, api::states::Function::GetStatus, kind, |_| false) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::get_real_status::<M>(c, kind, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                _v: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::get_status::<M>(c, api::states::Function::GetIntegerStatus, kind, |_| false) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::get_boolean_status::<M>(c, kind, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                kind: fmi2StatusKind,
                _v: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: the importer calls under the FMI 2.0 contract, which is api's.
                unsafe { api::get_status::<M>(c, api::states::Function::GetStringStatus, kind, |_| false) }
            }
        }
    };
}
