//! Helpers of the C-ABI tests: callbacks with a counting logger, instances, a standing pose.
#![allow(dead_code)]

use std::ffi::{CStr, c_char, c_int, c_void};
use std::sync::atomic::{AtomicUsize, Ordering};

use slipwalk_fmu::export::*;
use slipwalk_fmu::ffi_types::*;
use slipwalk_fmu::guid;

/// Messages the logger received; `component_environment` points at one.
pub struct LogCount(pub AtomicUsize);

extern "C" fn count_messages(
    env: *mut c_void,
    _name: *const c_char,
    _status: c_int,
    _category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: env is the LogCount of the callbacks; message a C string.
    let count = unsafe { &*(env as *const LogCount) };
    assert!(!unsafe { CStr::from_ptr(message) }.to_bytes().is_empty());
    count.0.fetch_add(1, Ordering::SeqCst);
}

/// Callbacks whose logger counts into `count`. The logger is declared without the variadic
/// tail (stable Rust cannot define C-variadic functions); on x86-64 System V the call is
/// compatible because the FMU passes no variadic arguments.
pub fn callbacks(count: &LogCount) -> Fmi2CallbackFunctions {
    type Plain = extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char);
    // SAFETY: see above.
    let logger = unsafe { std::mem::transmute::<Plain, Fmi2CallbackLogger>(count_messages) };
    Fmi2CallbackFunctions {
        logger,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: count as *const LogCount as *mut c_void,
    }
}

pub fn guid_c() -> std::ffi::CString {
    std::ffi::CString::new(guid()).unwrap()
}

pub fn instantiate(callbacks: &Fmi2CallbackFunctions, name: &CStr) -> Fmi2Component {
    let guid = guid_c();
    unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            std::ptr::null(),
            callbacks,
            0,
            0,
        )
    }
}

/// Value references of the 12 Real inputs and 2 Boolean inputs.
pub const REAL_INPUTS: [u32; 12] = [15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26];
pub const CONTACTS: [u32; 2] = [27, 28];
/// The 17 Real outputs: 29–41, then (after the Integer `status`, 42) the contact forces 43–46.
pub const REAL_OUTPUTS: [u32; 17] = [
    29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40, 41, 43, 44, 45, 46,
];

/// The walk_start keyframe of models/biped.xml, at rest on both feet, with a small offset.
pub fn standing_inputs(offset: f64) -> [f64; 12] {
    [
        -0.512045 + offset,
        0.764686,
        -0.25264,
        0.764686,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        9.81,
    ]
}

pub fn set_inputs(c: Fmi2Component, real: &[f64; 12], contact: [bool; 2]) {
    let flags = contact.map(|b| b as c_int);
    unsafe {
        assert_eq!(
            fmi2SetReal(c, REAL_INPUTS.as_ptr(), 12, real.as_ptr()),
            Fmi2Status::Ok
        );
        assert_eq!(
            fmi2SetBoolean(c, CONTACTS.as_ptr(), 2, flags.as_ptr()),
            Fmi2Status::Ok
        );
    }
}

/// setupExperiment(0), enter and exit initialization.
pub fn initialize(c: Fmi2Component) {
    assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Ok);
    assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::Ok);
    assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::Ok);
}

pub fn outputs(c: Fmi2Component) -> [f64; REAL_OUTPUTS.len()] {
    let mut out = [0.0; REAL_OUTPUTS.len()];
    let n = REAL_OUTPUTS.len();
    let status = unsafe { fmi2GetReal(c, REAL_OUTPUTS.as_ptr(), n, out.as_mut_ptr()) };
    assert_eq!(status, Fmi2Status::Ok);
    out
}
