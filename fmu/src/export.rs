//! The 34 fmi2 common and co-simulation functions (fmi2Functions.h). Each one checks its
//! arguments and the state machine ([`Call::allowed_in`]), runs inside `catch_unwind` so no
//! panic crosses the ABI (a panic makes the instance fatal), and logs every refusal through
//! the master's logger.

#![allow(non_snake_case, clippy::missing_safety_doc)]

use std::ffi::{CStr, c_char, c_int};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::slice;

use crate::ffi_types::*;
use crate::instance::{FmuState, Instance, log_with};
use crate::model_description::guid;
use crate::slave::FmuError;
use crate::snapshot;
use crate::state_machine::{Call, State};

/// Why a call was refused before reaching the slave.
enum Refusal {
    Fmu(FmuError),
    Message(String),
}

impl From<FmuError> for Refusal {
    fn from(e: FmuError) -> Self {
        Self::Fmu(e)
    }
}

type Outcome = Result<(), Refusal>;

fn refuse(message: impl Into<String>) -> Outcome {
    Err(Refusal::Message(message.into()))
}

/// Runs `body` on the instance `c` if `call` is legal in its state.
fn guarded(
    c: Fmi2Component,
    function: &str,
    call: Call,
    body: impl FnOnce(&mut Instance) -> Outcome,
) -> Fmi2Status {
    if c.is_null() {
        return Fmi2Status::Error;
    }
    // SAFETY: a non-null component is one fmi2Instantiate returned (FMI 2.0 §2.1.5).
    let instance = unsafe { &mut *(c as *mut Instance) };
    if instance.fatal {
        return Fmi2Status::Fatal;
    }
    let state = instance.slave.state();
    if !call.allowed_in(state) {
        instance.log(
            Fmi2Status::Error,
            "logStatusError",
            &format!("{function}: illegal call in state {state:?}"),
        );
        return Fmi2Status::Error;
    }
    match catch_unwind(AssertUnwindSafe(|| body(&mut *instance))) {
        Ok(Ok(())) => Fmi2Status::Ok,
        Ok(Err(refusal)) => {
            let message = match refusal {
                Refusal::Fmu(e) => e.to_string(),
                Refusal::Message(m) => m,
            };
            instance.log(
                Fmi2Status::Error,
                "logStatusError",
                &format!("{function}: {message}"),
            );
            Fmi2Status::Error
        }
        Err(_) => {
            instance.fatal = true;
            instance.log(
                Fmi2Status::Fatal,
                "logStatusError",
                &format!("{function}: internal error (panic); the instance is unusable"),
            );
            Fmi2Status::Fatal
        }
    }
}

/// `(vr, n)` and `(values, n)` as slices; `n == 0` with null pointers is legal.
unsafe fn arrays<'a, A>(
    vr: *const Fmi2ValueReference,
    n: usize,
    values: *const A,
) -> Result<(&'a [Fmi2ValueReference], &'a [A]), Refusal> {
    if n == 0 {
        return Ok((&[], &[]));
    }
    if vr.is_null() || values.is_null() {
        return Err(Refusal::Message(
            "null value reference or value array".into(),
        ));
    }
    // SAFETY: n references and n values from the master.
    Ok(unsafe {
        (
            slice::from_raw_parts(vr, n),
            slice::from_raw_parts(values, n),
        )
    })
}

unsafe fn refs<'a>(vr: *const Fmi2ValueReference, n: usize) -> &'a [Fmi2ValueReference] {
    if n == 0 {
        &[]
    } else {
        unsafe { slice::from_raw_parts(vr, n) }
    }
}

fn null_arrays() -> Outcome {
    refuse("null value reference or value array")
}

// ---------------------------------------------------------------- inquiry and instances

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: Fmi2String,
    fmu_type: c_int,
    fmu_guid: Fmi2String,
    _resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    catch_unwind(|| {
        // SAFETY: the master passes a valid fmi2CallbackFunctions or NULL.
        let Some(callbacks) = (unsafe { functions.as_ref() }).copied() else {
            return std::ptr::null_mut();
        };
        callbacks.logger.map_or(std::ptr::null_mut(), |_| {
            let fail = |message: &str| {
                // SAFETY: the master's instance name, NULL or a C string.
                unsafe {
                    log_with(
                        &callbacks,
                        instance_name,
                        Fmi2Status::Error,
                        "logStatusError",
                        &format!("fmi2Instantiate: {message}"),
                    )
                };
                std::ptr::null_mut()
            };
            // SAFETY: NUL-terminated strings from the master, or NULL.
            let name = (!instance_name.is_null()).then(|| unsafe { CStr::from_ptr(instance_name) });
            let Some(name) = name.filter(|n| !n.is_empty()) else {
                return fail("instanceName is missing or empty");
            };
            if fmu_type != FMI2_CO_SIMULATION {
                return fail("this FMU supports co-simulation only");
            }
            let given = (!fmu_guid.is_null()).then(|| unsafe { CStr::from_ptr(fmu_guid) });
            if given.and_then(|g| g.to_str().ok()) != Some(guid().as_str()) {
                return fail(&format!(
                    "GUID {:?} does not match this FMU's {}",
                    given.map(|g| g.to_string_lossy()),
                    guid()
                ));
            }
            let instance = Instance::new(name, callbacks, logging_on != 0);
            instance.event("instantiated");
            Box::into_raw(Box::new(instance)) as Fmi2Component
        })
    })
    .unwrap_or(std::ptr::null_mut())
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(|| {
        // SAFETY: a component fmi2Instantiate returned, freed once (FMI 2.0 §2.1.6).
        let instance = unsafe { &*(c as *const Instance) };
        if !instance.fatal && !Call::FreeInstance.allowed_in(instance.slave.state()) {
            return;
        }
        drop(unsafe { Box::from_raw(c as *mut Instance) });
    });
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n_categories: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    catch_unwind(AssertUnwindSafe(|| {
        guarded(c, "fmi2SetDebugLogging", Call::SetDebugLogging, |i| {
            if n_categories > 0 && categories.is_null() {
                return refuse("categories is NULL");
            }
            let known = ["logStatusError", "logEvents"];
            for k in 0..n_categories {
                // SAFETY: n_categories strings from the master.
                let cat = unsafe { *categories.add(k) };
                if cat.is_null() {
                    return refuse("a category is NULL");
                }
                let cat = unsafe { CStr::from_ptr(cat) }.to_string_lossy();
                if !known.contains(&cat.as_ref()) {
                    return refuse(format!("unknown log category {cat:?}"));
                }
            }
            i.logging_on = logging_on != 0;
            Ok(())
        })
    }))
    .unwrap_or(Fmi2Status::Fatal)
}

// ---------------------------------------------------------------- initialization

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetupExperiment(
    c: Fmi2Component,
    _tolerance_defined: Fmi2Boolean,
    _tolerance: Fmi2Real,
    start_time: Fmi2Real,
    stop_time_defined: Fmi2Boolean,
    stop_time: Fmi2Real,
) -> Fmi2Status {
    catch_unwind(AssertUnwindSafe(|| {
        guarded(c, "fmi2SetupExperiment", Call::SetupExperiment, |i| {
            let stop = (stop_time_defined != 0).then_some(stop_time);
            Ok(i.slave.setup_experiment(start_time, stop)?)
        })
    }))
    .unwrap_or(Fmi2Status::Fatal)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
    catch_unwind(AssertUnwindSafe(|| {
        guarded(
            c,
            "fmi2EnterInitializationMode",
            Call::EnterInitializationMode,
            |i| {
                i.slave.enter_initialization_mode();
                i.event("initialization mode");
                Ok(())
            },
        )
    }))
    .unwrap_or(Fmi2Status::Fatal)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
    catch_unwind(AssertUnwindSafe(|| {
        guarded(
            c,
            "fmi2ExitInitializationMode",
            Call::ExitInitializationMode,
            |i| {
                i.slave.exit_initialization_mode()?;
                i.event("step complete: controller built");
                Ok(())
            },
        )
    }))
    .unwrap_or(Fmi2Status::Fatal)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
    catch_unwind(AssertUnwindSafe(|| {
        guarded(c, "fmi2Terminate", Call::Terminate, |i| {
            i.slave.terminate();
            i.event("terminated");
            Ok(())
        })
    }))
    .unwrap_or(Fmi2Status::Fatal)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
    catch_unwind(AssertUnwindSafe(|| {
        guarded(c, "fmi2Reset", Call::Reset, |i| {
            i.slave.reset();
            i.event("reset");
            Ok(())
        })
    }))
    .unwrap_or(Fmi2Status::Fatal)
}

// ---------------------------------------------------------------- get and set

macro_rules! getter {
    ($name:ident, $t:ty, $get:ident, $convert:expr) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            n: usize,
            value: *mut $t,
        ) -> Fmi2Status {
            catch_unwind(AssertUnwindSafe(|| {
                guarded(c, stringify!($name), Call::Get, |i| {
                    if n > 0 && (vr.is_null() || value.is_null()) {
                        return null_arrays();
                    }
                    // SAFETY: n references and n values from the master.
                    let refs = unsafe { refs(vr, n) };
                    for (k, &r) in refs.iter().enumerate() {
                        let v = i.slave.$get(r)?;
                        unsafe { *value.add(k) = $convert(v) };
                    }
                    Ok(())
                })
            }))
            .unwrap_or(Fmi2Status::Fatal)
        }
    };
}

getter!(fmi2GetReal, Fmi2Real, get_real, |v: f64| v);
getter!(fmi2GetInteger, Fmi2Integer, get_integer, |v: i32| v);
getter!(fmi2GetBoolean, Fmi2Boolean, get_boolean, |v: bool| v
    as Fmi2Boolean);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    _value: *mut Fmi2String,
) -> Fmi2Status {
    catch_unwind(AssertUnwindSafe(|| {
        guarded(c, "fmi2GetString", Call::Get, |_| {
            if n > 0 {
                refuse(format!(
                    "this FMU has no String variables (value reference {})",
                    unsafe { vr.as_ref() }.map_or(-1, |&r| r as i64)
                ))
            } else {
                Ok(())
            }
        })
    }))
    .unwrap_or(Fmi2Status::Fatal)
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    value: *const Fmi2Real,
) -> Fmi2Status {
    catch_unwind(AssertUnwindSafe(|| {
        guarded(c, "fmi2SetReal", Call::Set, |i| {
            let (refs, values) = unsafe { arrays(vr, n, value)? };
            Ok(i.slave.set_reals(refs, values)?)
        })
    }))
    .unwrap_or(Fmi2Status::Fatal)
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    value: *const Fmi2Integer,
) -> Fmi2Status {
    catch_unwind(AssertUnwindSafe(|| {
        guarded(c, "fmi2SetInteger", Call::Set, |i| {
            let (refs, _) = unsafe { arrays(vr, n, value)? };
            Ok(i.slave.set_integers(refs)?)
        })
    }))
    .unwrap_or(Fmi2Status::Fatal)
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    value: *const Fmi2Boolean,
) -> Fmi2Status {
    catch_unwind(AssertUnwindSafe(|| {
        guarded(c, "fmi2SetBoolean", Call::Set, |i| {
            let (refs, values) = unsafe { arrays(vr, n, value)? };
            Ok(i.slave.set_booleans(refs, values)?)
        })
    }))
    .unwrap_or(Fmi2Status::Fatal)
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    _value: *const Fmi2String,
) -> Fmi2Status {
    catch_unwind(AssertUnwindSafe(|| {
        guarded(c, "fmi2SetString", Call::Set, |_| {
            if n > 0 {
                refuse(format!(
                    "this FMU has no String variables (value reference {})",
                    unsafe { vr.as_ref() }.map_or(-1, |&r| r as i64)
                ))
            } else {
                Ok(())
            }
        })
    }))
    .unwrap_or(Fmi2Status::Fatal)
}

// ---------------------------------------------------------------- FMU state

/// Stores `saved` in `*state`, reusing an FMUstate the master passes back.
unsafe fn store(state: *mut Fmi2FmuState, saved: crate::slave::SavedState) {
    // SAFETY: `state` is non-null (checked by the callers); `*state` is NULL or ours.
    unsafe {
        if (*state).is_null() {
            *state = Box::into_raw(Box::new(FmuState::new(saved))) as Fmi2FmuState;
        } else {
            (*(*state as *mut FmuState)).0 = saved;
        }
    }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    catch_unwind(AssertUnwindSafe(|| {
        guarded(c, "fmi2GetFMUstate", Call::FmuState, |i| {
            if state.is_null() {
                return refuse("FMUstate is NULL");
            }
            // SAFETY: `state` is non-null; `*state` is NULL or an FMUstate of this FMU.
            match unsafe { (*state as *mut FmuState).as_mut() } {
                Some(saved) => i.slave.snapshot_into(&mut saved.0),
                None => unsafe { store(state, i.slave.snapshot()) },
            }
            Ok(())
        })
    }))
    .unwrap_or(Fmi2Status::Fatal)
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    catch_unwind(AssertUnwindSafe(|| {
        guarded(c, "fmi2SetFMUstate", Call::FmuState, |i| {
            // SAFETY: NULL or an FMUstate of this FMU.
            let Some(s) = (unsafe { (state as *const FmuState).as_ref() }) else {
                return refuse("FMUstate is NULL");
            };
            i.slave.restore(&s.0);
            Ok(())
        })
    }))
    .unwrap_or(Fmi2Status::Fatal)
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: Fmi2Component,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    catch_unwind(AssertUnwindSafe(|| {
        guarded(c, "fmi2FreeFMUstate", Call::FmuState, |_| {
            if state.is_null() {
                return refuse("FMUstate is NULL");
            }
            // SAFETY: `*state` is NULL or an FMUstate of this FMU, freed once.
            unsafe {
                if !(*state).is_null() {
                    drop(Box::from_raw(*state as *mut FmuState));
                    *state = std::ptr::null_mut();
                }
            }
            Ok(())
        })
    }))
    .unwrap_or(Fmi2Status::Fatal)
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    catch_unwind(AssertUnwindSafe(|| {
        guarded(c, "fmi2SerializedFMUstateSize", Call::FmuState, |_| {
            let s = unsafe { (state as *const FmuState).as_ref() };
            match (s, unsafe { size.as_mut() }) {
                (Some(s), Some(size)) => {
                    *size = snapshot::to_bytes(&s.0).len();
                    Ok(())
                }
                _ => refuse("FMUstate or size is NULL"),
            }
        })
    }))
    .unwrap_or(Fmi2Status::Fatal)
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    catch_unwind(AssertUnwindSafe(|| {
        guarded(c, "fmi2SerializeFMUstate", Call::FmuState, |_| {
            let Some(s) = (unsafe { (state as *const FmuState).as_ref() }) else {
                return refuse("FMUstate is NULL");
            };
            let data = snapshot::to_bytes(&s.0);
            if bytes.is_null() || size < data.len() {
                return refuse(format!(
                    "the buffer of {size} bytes is smaller than the state's {}",
                    data.len()
                ));
            }
            // SAFETY: the master's buffer of `size` bytes.
            unsafe { std::ptr::copy_nonoverlapping(data.as_ptr(), bytes as *mut u8, data.len()) };
            Ok(())
        })
    }))
    .unwrap_or(Fmi2Status::Fatal)
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    catch_unwind(AssertUnwindSafe(|| {
        guarded(c, "fmi2DeSerializeFMUstate", Call::FmuState, |_| {
            if bytes.is_null() || state.is_null() {
                return refuse("serializedState or FMUstate is NULL");
            }
            // SAFETY: the master's buffer of `size` bytes.
            let data = unsafe { slice::from_raw_parts(bytes as *const u8, size) };
            let record = snapshot::from_bytes(data)?;
            unsafe { store(state, record) };
            Ok(())
        })
    }))
    .unwrap_or(Fmi2Status::Fatal)
}

// ---------------------------------------------------------------- unsupported

/// A function of a capability the model description declares absent.
fn unsupported(c: Fmi2Component, function: &str, call: Call, capability: &str) -> Fmi2Status {
    catch_unwind(AssertUnwindSafe(|| {
        guarded(c, function, call, |_| {
            refuse(format!("not supported ({capability} is false)"))
        })
    }))
    .unwrap_or(Fmi2Status::Fatal)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetDirectionalDerivative(
    c: Fmi2Component,
    _unknown: *const Fmi2ValueReference,
    _n_unknown: usize,
    _known: *const Fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const Fmi2Real,
    _dv_unknown: *mut Fmi2Real,
) -> Fmi2Status {
    unsupported(
        c,
        "fmi2GetDirectionalDerivative",
        Call::GetDirectionalDerivative,
        "providesDirectionalDerivative",
    )
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetRealInputDerivatives(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _n: usize,
    _order: *const Fmi2Integer,
    _value: *const Fmi2Real,
) -> Fmi2Status {
    unsupported(
        c,
        "fmi2SetRealInputDerivatives",
        Call::SetRealInputDerivatives,
        "canInterpolateInputs",
    )
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetRealOutputDerivatives(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _n: usize,
    _order: *const Fmi2Integer,
    _value: *mut Fmi2Real,
) -> Fmi2Status {
    unsupported(
        c,
        "fmi2GetRealOutputDerivatives",
        Call::GetRealOutputDerivatives,
        "maxOutputDerivativeOrder > 0",
    )
}

// ---------------------------------------------------------------- stepping

#[unsafe(no_mangle)]
pub extern "C" fn fmi2DoStep(
    c: Fmi2Component,
    current_communication_point: Fmi2Real,
    communication_step_size: Fmi2Real,
    _no_set_prior_state: Fmi2Boolean,
) -> Fmi2Status {
    catch_unwind(AssertUnwindSafe(|| {
        guarded(c, "fmi2DoStep", Call::DoStep, |i| {
            Ok(i.slave
                .do_step(current_communication_point, communication_step_size)?)
        })
    }))
    .unwrap_or(Fmi2Status::Fatal)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
    unsupported(
        c,
        "fmi2CancelStep",
        Call::CancelStep,
        "canRunAsynchronuously",
    )
}

/// The status queries of a synchronous slave: `fmi2LastSuccessfulTime` (the slave's time) and
/// `fmi2Terminated` (never: the controller does not end a run) are answered; the rest concern
/// a pending asynchronous step, which never exists.
fn status_query(
    c: Fmi2Component,
    function: &str,
    answer: impl FnOnce(&Instance) -> Outcome,
) -> Fmi2Status {
    catch_unwind(AssertUnwindSafe(|| {
        guarded(c, function, Call::GetStatus, |i| answer(i))
    }))
    .unwrap_or(Fmi2Status::Fatal)
}

fn no_pending(kind: c_int) -> Outcome {
    refuse(format!(
        "status kind {kind} is not available: doStep is never pending"
    ))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetStatus(c: Fmi2Component, kind: c_int, _value: *mut c_int) -> Fmi2Status {
    status_query(c, "fmi2GetStatus", |_| no_pending(kind))
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    status_query(c, "fmi2GetRealStatus", |i| {
        match (kind, unsafe { value.as_mut() }) {
            (FMI2_LAST_SUCCESSFUL_TIME, Some(v)) => {
                *v = i.slave.time();
                Ok(())
            }
            (FMI2_LAST_SUCCESSFUL_TIME, None) => refuse("value is NULL"),
            _ => no_pending(kind),
        }
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetIntegerStatus(
    c: Fmi2Component,
    kind: c_int,
    _value: *mut Fmi2Integer,
) -> Fmi2Status {
    status_query(c, "fmi2GetIntegerStatus", |_| no_pending(kind))
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    status_query(c, "fmi2GetBooleanStatus", |i| {
        match (kind, unsafe { value.as_mut() }) {
            (FMI2_TERMINATED, Some(v)) => {
                *v = (i.slave.state() == State::Terminated) as Fmi2Boolean;
                Ok(())
            }
            (FMI2_TERMINATED, None) => refuse("value is NULL"),
            _ => no_pending(kind),
        }
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetStringStatus(
    c: Fmi2Component,
    kind: c_int,
    _value: *mut Fmi2String,
) -> Fmi2Status {
    status_query(c, "fmi2GetStringStatus", |_| {
        if kind == FMI2_PENDING_STATUS || kind == FMI2_DO_STEP_STATUS {
            no_pending(kind)
        } else {
            refuse(format!("status kind {kind} has no String value"))
        }
    })
}
