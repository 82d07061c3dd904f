//! The exported functions driven directly: FMUstate round trips (in memory and serialized),
//! independent instances, refusals of bad arguments with logged messages.

mod common;

use common::*;
use slipwalk_fmu::export::*;
use slipwalk_fmu::ffi_types::*;
use std::sync::atomic::Ordering;

/// `n` doSteps of 2 ms from `t`, with the input pose swaying; the outputs after each.
fn run(c: Fmi2Component, t: &mut f64, n: usize) -> Vec<[f64; REAL_OUTPUTS.len()]> {
    (0..n)
        .map(|k| {
            let sway = 0.02 * ((*t + k as f64 * 1e-4) * 7.0).sin();
            set_inputs(c, &standing_inputs(sway), [true, true]);
            assert_eq!(fmi2DoStep(c, *t, 0.002, 1), Fmi2Status::Ok);
            *t += 0.002;
            outputs(c)
        })
        .collect()
}

#[test]
fn fmu_state_round_trips_in_memory_and_serialized() {
    let log = LogCount(Default::default());
    let cb = callbacks(&log);
    let c = instantiate(&cb, c"a");
    initialize(c);
    let mut t = 0.0;
    run(c, &mut t, 100);
    let mut state: Fmi2FmuState = std::ptr::null_mut();
    unsafe {
        assert_eq!(fmi2GetFMUstate(c, &mut state), Fmi2Status::Ok);
        let mut size = 0;
        assert_eq!(
            fmi2SerializedFMUstateSize(c, state, &mut size),
            Fmi2Status::Ok
        );
        let mut bytes = vec![0 as Fmi2Byte; size];
        assert_eq!(
            fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size),
            Fmi2Status::Ok
        );
        let t_saved = t;
        let ahead = run(c, &mut t, 100);
        assert!(
            ahead.iter().any(|o| o[0] != 0.0),
            "the controller produced torques"
        );

        // Step back (Simulink's rejected step) and repeat: the same outputs, bit for bit.
        assert_eq!(fmi2SetFMUstate(c, state), Fmi2Status::Ok);
        t = t_saved;
        assert_eq!(run(c, &mut t, 100), ahead);

        // Serialized into another instance.
        let d = instantiate(&cb, c"b");
        let mut restored: Fmi2FmuState = std::ptr::null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(d, bytes.as_ptr(), size, &mut restored),
            Fmi2Status::Ok
        );
        assert_eq!(fmi2SetFMUstate(d, restored), Fmi2Status::Ok);
        t = t_saved;
        assert_eq!(run(d, &mut t, 100), ahead);

        // A truncated buffer is refused with a message.
        let before = log.0.load(Ordering::SeqCst);
        let mut bad: Fmi2FmuState = std::ptr::null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(d, bytes.as_ptr(), size - 3, &mut bad),
            Fmi2Status::Error
        );
        assert!(bad.is_null());
        assert!(log.0.load(Ordering::SeqCst) > before);

        for s in [&mut state, &mut restored] {
            assert_eq!(fmi2FreeFMUstate(c, s), Fmi2Status::Ok);
            assert!(s.is_null());
        }
        fmi2FreeInstance(c);
        fmi2FreeInstance(d);
    }
    assert_eq!(slipwalk_fmu::live_states(), 0);
}

#[test]
fn instances_in_one_process_are_independent() {
    let log = LogCount(Default::default());
    let cb = callbacks(&log);
    let solo = |offset: f64| {
        let c = instantiate(&cb, c"solo");
        initialize(c);
        let mut out = Vec::new();
        for k in 0..200 {
            set_inputs(c, &standing_inputs(offset), [true, k % 50 < 40]);
            assert_eq!(fmi2DoStep(c, k as f64 * 0.002, 0.002, 1), Fmi2Status::Ok);
            out.push(outputs(c));
        }
        unsafe { fmi2FreeInstance(c) };
        out
    };
    let (a_alone, b_alone) = (solo(0.0), solo(0.05));
    assert_ne!(a_alone, b_alone);
    let (a, b) = (instantiate(&cb, c"a"), instantiate(&cb, c"b"));
    initialize(a);
    initialize(b);
    for k in 0..200 {
        for (c, offset, expected) in [(a, 0.0, &a_alone), (b, 0.05, &b_alone)] {
            set_inputs(c, &standing_inputs(offset), [true, k % 50 < 40]);
            assert_eq!(fmi2DoStep(c, k as f64 * 0.002, 0.002, 1), Fmi2Status::Ok);
            assert_eq!(outputs(c), expected[k], "tick {k}");
        }
    }
    unsafe {
        fmi2FreeInstance(a);
        fmi2FreeInstance(b);
    }
}

#[test]
fn bad_instantiations_return_null() {
    let log = LogCount(Default::default());
    let cb = callbacks(&log);
    let guid = guid_c();
    let make = |name: &std::ffi::CStr,
                kind,
                guid: &std::ffi::CStr,
                cb: *const Fmi2CallbackFunctions| unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            kind,
            guid.as_ptr(),
            std::ptr::null(),
            cb,
            0,
            0,
        )
    };
    assert!(make(c"", FMI2_CO_SIMULATION, &guid, &cb).is_null());
    assert!(make(c"x", FMI2_MODEL_EXCHANGE, &guid, &cb).is_null());
    assert!(
        make(
            c"x",
            FMI2_CO_SIMULATION,
            c"{00000000-0000-0000-0000-000000000000}",
            &cb
        )
        .is_null()
    );
    assert!(make(c"x", FMI2_CO_SIMULATION, &guid, std::ptr::null()).is_null());
    let no_logger = Fmi2CallbackFunctions { logger: None, ..cb };
    assert!(make(c"x", FMI2_CO_SIMULATION, &guid, &no_logger).is_null());
    assert_eq!(
        log.0.load(Ordering::SeqCst),
        3,
        "one message per refusal that has a logger"
    );
}

#[test]
fn non_finite_inputs_are_refused_and_the_last_value_kept() {
    let log = LogCount(Default::default());
    let cb = callbacks(&log);
    let c = instantiate(&cb, c"nan");
    initialize(c);
    set_inputs(c, &standing_inputs(0.0), [true, true]);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let vr = [16u32];
        assert_eq!(
            unsafe { fmi2SetReal(c, vr.as_ptr(), 1, &bad) },
            Fmi2Status::Error
        );
        let mut v = 0.0;
        assert_eq!(
            unsafe { fmi2GetReal(c, vr.as_ptr(), 1, &mut v) },
            Fmi2Status::Ok
        );
        assert_eq!(v, 0.764686);
    }
    assert_eq!(log.0.load(Ordering::SeqCst), 3);
    assert_eq!(fmi2DoStep(c, 0.0, 0.002, 1), Fmi2Status::Ok);
    assert!(outputs(c).iter().all(|v| v.is_finite()));
    unsafe { fmi2FreeInstance(c) };
}
