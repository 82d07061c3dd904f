//! 1000 random sequences of legal and illegal calls checked against the FMI 2.0 state table,
//! and 1000 instantiate/free cycles, with a counting allocator proving nothing leaks (bytes
//! live on the test's own thread: libtest's other threads allocate meanwhile).

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::Ordering;

use common::*;
use slipwalk_fmu::export::*;
use slipwalk_fmu::ffi_types::*;

struct Counting;

thread_local! {
    static LIVE_BYTES: Cell<isize> = const { Cell::new(0) };
}

fn live_bytes() -> isize {
    LIVE_BYTES.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        LIVE_BYTES.with(|b| b.set(b.get() + l.size() as isize));
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        LIVE_BYTES.with(|b| b.set(b.get() - l.size() as isize));
        unsafe { System.dealloc(p, l) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// xorshift64*: deterministic sequences without a dependency.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545F4914F6CDD1D)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
}

/// The test's own model of the FMI 2.0 co-simulation states (spec §4.2.4), written from the
/// table rather than from the FMU's code.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Mode {
    Instantiated,
    Init,
    Stepping,
    Terminated,
}

#[derive(Debug, Clone, Copy)]
struct Model {
    mode: Mode,
    time: f64,
}

const OK: Fmi2Status = Fmi2Status::Ok;
const ERR: Fmi2Status = Fmi2Status::Error;

fn expect(ok: bool) -> Fmi2Status {
    if ok { OK } else { ERR }
}

/// One random call; returns (what the FMU said, what the table says).
fn random_call(
    rng: &mut Rng,
    c: Fmi2Component,
    m: &mut Model,
    saved: &mut Vec<(Fmi2FmuState, Model)>,
) -> (Fmi2Status, Fmi2Status, &'static str) {
    use Mode::*;
    match rng.below(16) {
        0 => {
            let want = expect(m.mode == Instantiated);
            (fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), want, "setup")
        }
        1 => {
            let want = expect(m.mode == Instantiated);
            if want == OK {
                m.mode = Init;
            }
            (fmi2EnterInitializationMode(c), want, "enter")
        }
        2 => {
            let want = expect(m.mode == Init);
            if want == OK {
                m.mode = Stepping;
            }
            (fmi2ExitInitializationMode(c), want, "exit")
        }
        3..=5 => {
            let h = [0.002, 0.0007, 0.005][rng.below(3) as usize];
            let want = expect(m.mode == Stepping);
            let got = fmi2DoStep(c, m.time, h, 1);
            if want == OK {
                m.time += h;
            }
            (got, want, "doStep")
        }
        6 => (
            fmi2DoStep(c, m.time + 1.0, 0.002, 1),
            ERR,
            "doStep at a wrong time",
        ),
        7 => (fmi2DoStep(c, m.time, -0.002, 1), ERR, "doStep with h < 0"),
        8 => {
            let want = expect(m.mode == Stepping);
            if want == OK {
                m.mode = Terminated;
            }
            (fmi2Terminate(c), want, "terminate")
        }
        9 => {
            if rng.below(4) == 0 {
                *m = Model {
                    mode: Instantiated,
                    time: 0.0,
                };
                (fmi2Reset(c), OK, "reset")
            } else {
                let mut v = [0.0; 13];
                let got = unsafe { fmi2GetReal(c, REAL_OUTPUTS.as_ptr(), 13, v.as_mut_ptr()) };
                (got, expect(m.mode != Instantiated), "getReal")
            }
        }
        10 => {
            let (vr, value) = match rng.below(4) {
                0 => (15u32, 0.1),      // an input
                1 => (0u32, 0.2),       // the speed parameter (tunable)
                2 => (1u32, 0.4),       // the CoM height parameter (fixed)
                _ => (16u32, f64::NAN), // a non-finite input
            };
            let want = match vr {
                _ if value.is_nan() => ERR,
                0 => expect(matches!(m.mode, Instantiated | Init | Stepping)),
                1 => expect(matches!(m.mode, Instantiated | Init)),
                _ => expect(m.mode != Terminated),
            };
            (unsafe { fmi2SetReal(c, &vr, 1, &value) }, want, "setReal")
        }
        11 => {
            let mut s: Fmi2FmuState = std::ptr::null_mut();
            let got = unsafe { fmi2GetFMUstate(c, &mut s) };
            saved.push((s, *m));
            (got, OK, "getFMUstate")
        }
        12 if !saved.is_empty() => {
            let (s, model) = saved[rng.below(saved.len() as u64) as usize];
            *m = model;
            (unsafe { fmi2SetFMUstate(c, s) }, OK, "setFMUstate")
        }
        13 => (fmi2CancelStep(c), ERR, "cancelStep"),
        14 => {
            let mut t = 0.0;
            let got = unsafe { fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) };
            let want = expect(matches!(m.mode, Stepping | Terminated));
            if want == OK {
                assert!((t - m.time).abs() < 1e-12, "{t} vs {}", m.time);
            }
            (got, want, "getRealStatus")
        }
        _ => {
            let unknown = 9999u32;
            let mut v = 0.0;
            let got = unsafe { fmi2GetReal(c, &unknown, 1, &mut v) };
            (got, ERR, "getReal of an unknown reference")
        }
    }
}

fn random_sequences(n: usize, seed: u64) -> (usize, usize) {
    let log = LogCount(Default::default());
    let cb = callbacks(&log);
    let mut rng = Rng(seed);
    let (mut legal, mut illegal) = (0, 0);
    for _ in 0..n {
        let c = instantiate(&cb, c"seq");
        assert!(!c.is_null());
        set_inputs(c, &standing_inputs(0.0), [true, true]);
        let mut model = Model {
            mode: Mode::Instantiated,
            time: 0.0,
        };
        let mut saved = Vec::new();
        for _ in 0..(4 + rng.below(40)) {
            let before = log.0.load(Ordering::SeqCst);
            let (got, want, what) = random_call(&mut rng, c, &mut model, &mut saved);
            assert_eq!(got, want, "{what} in {model:?}");
            if got == OK {
                legal += 1;
            } else {
                illegal += 1;
                assert!(
                    log.0.load(Ordering::SeqCst) > before,
                    "{what}: no message logged"
                );
            }
        }
        for (mut s, _) in saved {
            assert_eq!(unsafe { fmi2FreeFMUstate(c, &mut s) }, OK);
        }
        unsafe { fmi2FreeInstance(c) };
    }
    (legal, illegal)
}

#[test]
fn random_call_sequences_follow_the_state_table_and_leak_nothing() {
    random_sequences(5, 1); // warm up lazily allocated runtime state
    let baseline = live_bytes();
    let (legal, illegal) = random_sequences(1000, 0x5eed);
    assert!(
        legal > 5000 && illegal > 5000,
        "legal {legal}, illegal {illegal}"
    );
    assert_eq!(slipwalk_fmu::live_instances(), 0);
    assert_eq!(slipwalk_fmu::live_states(), 0);

    let log = LogCount(Default::default());
    let cb = callbacks(&log);
    for k in 0..1000 {
        let c = instantiate(&cb, c"cycle");
        assert!(!c.is_null());
        if k % 2 == 0 {
            initialize(c);
            assert_eq!(fmi2DoStep(c, 0.0, 0.002, 1), OK);
        }
        unsafe { fmi2FreeInstance(c) };
    }
    assert_eq!(slipwalk_fmu::live_instances(), 0);
    assert_eq!(live_bytes(), baseline, "bytes still allocated");
}
