//! One FMU instance without the C ABI: the variables, the state machine's transitions and the
//! 2 ms ticks of [`slipwalk::Controller`] inside a communication step of any length.
//!
//! Ticks fall at `start + n · 2 ms`; `doStep(t, h)` runs every tick in `[t, t + h)` with the
//! inputs set before it (sample and hold, as the robot's 500 Hz loop) and carries the rest of
//! the step to the next call. The outputs are those of the last tick run.
//!
//! Non-finite inputs and parameters are refused by `fmi2SetReal` (`fmi2Error`, the previous
//! values stay), so the core never sees them.
//!
//! An FMUstate ([`SavedState`]) holds a clone of the controller: `fmi2SetFMUstate` restores it
//! without re-running anything. Only its byte form needs more: the core has no byte form of
//! its own (its QP solver state is not data), so a serialized state carries the inputs of every
//! tick since initialization ([`Slave::log`]) and deserializing replays them into a fresh
//! controller (deterministic: bit-identical to the original). That input log is why `doStep`
//! still appends 105 bytes per tick; with a stopTime it is reserved at initialization and
//! `doStep` does not allocate, without one it grows by doubling. A change of the tunable speed
//! in step mode is logged with the tick it precedes ([`Slave::tuned`]) and replayed there.

use slipwalk::{Config, ConfigError, Controller, Sensors};
use std::fmt;

use crate::state_machine::State;
use crate::variables::{Inputs, Kind, Outputs, Parameters, SPEED, Slot, VARIABLES, Variable};

/// The controller period (paper §1) and DefaultExperiment stepSize.
pub use slipwalk::io::CONTROL_PERIOD;
/// A communication point may differ from the slave's time by this much (s).
const TIME_TOLERANCE: f64 = 1e-9;

/// Makes room for `ticks` more entries of the input log, or says why there is none.
fn reserve_log(log: &mut Vec<Sensors>, ticks: usize) -> Result<(), FmuError> {
    log.try_reserve(ticks).map_err(|e| {
        FmuError::Experiment(format!(
            "no memory for the input log of {ticks} more ticks ({} bytes each): {e}",
            std::mem::size_of::<Sensors>()
        ))
    })
}

/// Why a call failed; its `Display` is the logged message.
#[derive(Debug, Clone, PartialEq)]
pub enum FmuError {
    UnknownReference {
        vr: u32,
        kind: Kind,
    },
    /// The variable cannot be set in this state (fixed parameters after initialization,
    /// outputs ever).
    NotSettable {
        name: &'static str,
        state: State,
    },
    NonFinite {
        name: &'static str,
        value: f64,
    },
    Config(ConfigError),
    Experiment(String),
    CommunicationPoint {
        expected: f64,
        got: f64,
    },
    StepSize(f64),
    /// A (deserialized) FMUstate that cannot be restored.
    BadState(String),
}

impl fmt::Display for FmuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::UnknownReference { vr, kind } => {
                write!(f, "no {kind:?} variable has value reference {vr}")
            }
            Self::NotSettable { name, state } => {
                write!(f, "variable {name} cannot be set in state {state:?}")
            }
            Self::NonFinite { name, value } => {
                write!(f, "{name} = {value} refused: values must be finite")
            }
            Self::Config(e) => write!(f, "parameters rejected: {e}"),
            Self::Experiment(m) => f.write_str(m),
            Self::CommunicationPoint { expected, got } => write!(
                f,
                "currentCommunicationPoint {got} s differs from the slave's time {expected} s"
            ),
            Self::StepSize(h) => write!(f, "communicationStepSize {h} must be > 0 and finite"),
            Self::BadState(m) => write!(f, "invalid FMU state: {m}"),
        }
    }
}

impl std::error::Error for FmuError {}

/// Everything of an instance but the controller and the input log.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Record {
    pub state: State,
    pub parameters: Parameters,
    pub inputs: Inputs,
    pub outputs: Outputs,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub time: f64,
    /// Whether `fmi2ExitInitializationMode` built the controller.
    pub initialized: bool,
    /// Ticks run since initialization.
    pub ticks: u64,
}

impl Default for Record {
    fn default() -> Self {
        Self {
            state: State::Instantiated,
            parameters: Parameters::default(),
            inputs: Inputs::default(),
            outputs: Outputs::default(),
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            initialized: false,
            ticks: 0,
        }
    }
}

/// A change of the tunable speed in step mode: before tick `tick` (counted from
/// initialization) the speed went from `previous` to `speed`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tuning {
    pub tick: u64,
    pub previous: f64,
    pub speed: f64,
}

/// What an FMUstate holds: the record, a clone of the controller, the input log and the
/// tunings.
#[derive(Debug, Clone)]
pub struct SavedState {
    pub record: Record,
    controller: Option<Controller>,
    pub log: Vec<Sensors>,
    pub tuned: Vec<Tuning>,
}

impl SavedState {
    /// The state of a slave that ran the ticks of `log` (and the speed changes of `tuned`)
    /// with `record`'s parameters: a fresh controller replays them (a deserialized FMUstate).
    /// The controller starts at the speed in effect at initialization: the first tuning's
    /// `previous`, `record`'s speed if nothing was tuned.
    pub fn replay(record: Record, log: Vec<Sensors>, tuned: Vec<Tuning>) -> Result<Self, FmuError> {
        if log.len() as u64 != record.ticks || (!record.initialized && record.ticks > 0) {
            return Err(FmuError::BadState(format!(
                "{} logged ticks for {} ticks run",
                log.len(),
                record.ticks
            )));
        }
        let ordered = tuned.windows(2).all(|w| w[0].tick <= w[1].tick);
        if !ordered
            || tuned.last().is_some_and(|t| t.tick > record.ticks)
            || (!record.initialized && !tuned.is_empty())
        {
            return Err(FmuError::BadState("speed changes out of order".into()));
        }
        let controller = if record.initialized {
            let mut start = record.parameters;
            if let Some(first) = tuned.first() {
                start.values[SPEED] = first.previous;
            }
            let mut c = Controller::new(start.apply(Config::paper()))
                .map_err(|e| FmuError::BadState(e.to_string()))?;
            let mut pending = tuned.iter().peekable();
            for (k, s) in log.iter().enumerate() {
                while let Some(t) = pending.next_if(|t| t.tick == k as u64) {
                    c.set_speed(t.speed)
                        .map_err(|e| FmuError::BadState(e.to_string()))?;
                }
                c.step(s);
            }
            for t in pending {
                c.set_speed(t.speed)
                    .map_err(|e| FmuError::BadState(e.to_string()))?;
            }
            Some(c)
        } else {
            None
        };
        Ok(Self {
            record,
            controller,
            log,
            tuned,
        })
    }
}

/// An instance.
#[derive(Default)]
pub struct Slave {
    record: Record,
    controller: Option<Controller>,
    /// The sensors of every tick run since initialization (for the byte form only).
    log: Vec<Sensors>,
    /// The speed changes since initialization (for the byte form only).
    tuned: Vec<Tuning>,
}

fn variable(vr: u32, kind: Kind) -> Result<&'static Variable, FmuError> {
    VARIABLES
        .get(vr as usize)
        .filter(|v| v.slot.kind() == kind)
        .ok_or(FmuError::UnknownReference { vr, kind })
}

impl Slave {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn state(&self) -> State {
        self.record.state
    }

    /// The slave's time (s): the end of the last communication step.
    pub fn time(&self) -> f64 {
        self.record.time
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), FmuError> {
        if !start.is_finite() {
            return Err(FmuError::Experiment(format!(
                "startTime {start} is not finite"
            )));
        }
        if let Some(stop) = stop.filter(|&s| !s.is_finite() || s < start) {
            return Err(FmuError::Experiment(format!(
                "stopTime {stop} must be finite and >= startTime {start}"
            )));
        }
        self.record.start_time = start;
        self.record.stop_time = stop;
        self.record.time = start;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) {
        self.record.state = State::InitializationMode;
    }

    /// The controller is built here from the parameters; on an invalid value the slave stays
    /// in initialization mode so the master can correct it.
    pub fn exit_initialization_mode(&mut self) -> Result<(), FmuError> {
        let r = &self.record;
        let controller =
            Controller::new(r.parameters.apply(Config::paper())).map_err(FmuError::Config)?;
        // A run of known length does not allocate while it steps.
        let ticks = r.stop_time.map_or(0, |stop| {
            // `as` saturates; a stopTime past usize's ticks reserves the cap.
            (((stop - r.start_time) / CONTROL_PERIOD).ceil() as usize)
                .saturating_add(1)
                .min(1 << 24)
        });
        self.log.clear();
        reserve_log(&mut self.log, ticks)?;
        self.controller = Some(controller);
        let r = &mut self.record;
        r.initialized = true;
        r.time = r.start_time;
        r.ticks = 0;
        self.tuned.clear();
        r.state = State::StepComplete;
        Ok(())
    }

    pub fn terminate(&mut self) {
        self.record.state = State::Terminated;
    }

    /// The state after `fmi2Instantiate`: default values, no controller.
    pub fn reset(&mut self) {
        *self = Self::new();
    }

    pub fn get_real(&self, vr: u32) -> Result<f64, FmuError> {
        let r = &self.record;
        Ok(match variable(vr, Kind::Real)?.slot {
            Slot::Parameter(i) => r.parameters.values[i],
            Slot::RealInput(i) => r.inputs.real[i],
            Slot::RealOutput(i) => r.outputs.real[i],
            _ => unreachable!("variable() checked the kind"),
        })
    }

    pub fn get_integer(&self, vr: u32) -> Result<i32, FmuError> {
        match variable(vr, Kind::Integer)?.slot {
            Slot::IntegerOutput(i) => Ok(self.record.outputs.integer[i]),
            _ => unreachable!("variable() checked the kind"),
        }
    }

    pub fn get_boolean(&self, vr: u32) -> Result<bool, FmuError> {
        match variable(vr, Kind::Boolean)?.slot {
            Slot::BooleanInput(i) => Ok(self.record.inputs.contact[i]),
            _ => unreachable!("variable() checked the kind"),
        }
    }

    /// Whether `v` may be set now: parameters before initialization ends (the speed also
    /// between steps), inputs until termination.
    fn settable(&self, v: &'static Variable) -> Result<(), FmuError> {
        let state = self.record.state;
        let ok = match v.slot {
            Slot::Parameter(i) => {
                matches!(state, State::Instantiated | State::InitializationMode)
                    || (i == SPEED && state == State::StepComplete)
            }
            Slot::RealInput(_) | Slot::BooleanInput(_) => true,
            Slot::RealOutput(_) | Slot::IntegerOutput(_) => false,
        };
        if ok {
            Ok(())
        } else {
            Err(FmuError::NotSettable {
                name: v.name,
                state,
            })
        }
    }

    /// Sets all or, on the first refused value, none. The speed set between steps goes to the
    /// running controller (validated there first).
    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), FmuError> {
        for (&vr, &value) in vrs.iter().zip(values) {
            let v = variable(vr, Kind::Real)?;
            self.settable(v)?;
            if !value.is_finite() {
                return Err(FmuError::NonFinite {
                    name: v.name,
                    value,
                });
            }
            if let (Slot::Parameter(SPEED), Some(c)) = (v.slot, &self.controller) {
                let mut config = *c.config();
                config.speed = value;
                config.validate().map_err(FmuError::Config)?;
            }
        }
        for (&vr, &value) in vrs.iter().zip(values) {
            match VARIABLES[vr as usize].slot {
                Slot::Parameter(SPEED) if self.record.state == State::StepComplete => {
                    self.tune_speed(value)
                }
                Slot::Parameter(i) => self.record.parameters.values[i] = value,
                Slot::RealInput(i) => self.record.inputs.real[i] = value,
                _ => unreachable!("settable() admits only parameters and inputs"),
            }
        }
        Ok(())
    }

    /// The speed between steps: to the controller (already validated) and the tuning log.
    fn tune_speed(&mut self, speed: f64) {
        let previous = self.record.parameters.values[SPEED];
        if let Some(c) = self.controller.as_mut() {
            let _ = c.set_speed(speed);
        }
        self.tuned.push(Tuning {
            tick: self.record.ticks,
            previous,
            speed,
        });
        self.record.parameters.values[SPEED] = speed;
    }

    /// No Integer variable can be set: validates the references and refuses.
    pub fn set_integers(&mut self, vrs: &[u32]) -> Result<(), FmuError> {
        for &vr in vrs {
            self.settable(variable(vr, Kind::Integer)?)?;
        }
        Ok(())
    }

    /// Sets all or none; a value is true when non-zero (fmi2Boolean).
    pub fn set_booleans(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), FmuError> {
        for &vr in vrs {
            self.settable(variable(vr, Kind::Boolean)?)?;
        }
        for (&vr, &value) in vrs.iter().zip(values) {
            if let Slot::BooleanInput(i) = VARIABLES[vr as usize].slot {
                self.record.inputs.contact[i] = value != 0;
            }
        }
        Ok(())
    }

    /// Runs the ticks in `[t, t + h)`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), FmuError> {
        let r = &self.record;
        if !(t.is_finite() && (t - r.time).abs() <= TIME_TOLERANCE) {
            return Err(FmuError::CommunicationPoint {
                expected: r.time,
                got: t,
            });
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(FmuError::StepSize(h));
        }
        let end = t + h;
        // Room for the step's ticks (none needed after a reservation at initialization): a
        // step too long for memory is an error, not an abort of the master.
        let ticks = ((end - TIME_TOLERANCE - self.next_tick_time()) / CONTROL_PERIOD).ceil();
        reserve_log(&mut self.log, ticks.max(0.0) as usize)?;
        while self.next_tick_time() < end - TIME_TOLERANCE {
            self.tick();
        }
        self.record.time = end;
        Ok(())
    }

    fn next_tick_time(&self) -> f64 {
        self.record.start_time + self.record.ticks as f64 * CONTROL_PERIOD
    }

    fn tick(&mut self) {
        let sensors = self.record.inputs.sensors(self.next_tick_time());
        self.log.push(sensors);
        self.record.ticks += 1;
        if let Some(c) = self.controller.as_mut() {
            self.record.outputs = Outputs::from_actuation(&c.step(&sensors));
        }
    }

    /// A copy of the instance's state (fmi2GetFMUstate).
    pub fn snapshot(&self) -> SavedState {
        SavedState {
            record: self.record,
            controller: self.controller.clone(),
            log: self.log.clone(),
            tuned: self.tuned.clone(),
        }
    }

    /// [`Slave::snapshot`] into `saved`, reusing its allocations (an FMUstate passed back).
    pub fn snapshot_into(&self, saved: &mut SavedState) {
        saved.record = self.record;
        saved.controller.clone_from(&self.controller);
        saved.log.clone_from(&self.log);
        saved.tuned.clone_from(&self.tuned);
    }

    /// Back to `saved` (fmi2SetFMUstate): its controller is cloned, nothing is re-run.
    pub fn restore(&mut self, saved: &SavedState) {
        self.record = saved.record;
        self.controller.clone_from(&saved.controller);
        self.log.clone_from(&saved.log);
        self.tuned.clone_from(&saved.tuned);
    }

    /// The last tick's outputs.
    pub fn outputs(&self) -> &Outputs {
        &self.record.outputs
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn running() -> Slave {
        let mut s = Slave::new();
        s.setup_experiment(0.0, None).unwrap();
        s.enter_initialization_mode();
        s.exit_initialization_mode().unwrap();
        s
    }

    #[test]
    fn a_step_runs_the_ticks_that_fall_in_it_and_carries_the_rest() {
        let mut s = running();
        s.do_step(0.0, 0.003).unwrap(); // ticks at 0 and 2 ms
        assert_eq!(s.log.len(), 2);
        s.do_step(0.003, 0.003).unwrap(); // tick at 4 ms
        assert_eq!(s.log.len(), 3);
        s.do_step(0.006, 0.0005).unwrap(); // 6 ms
        s.do_step(0.0065, 0.0005).unwrap(); // none
        assert_eq!(s.log.len(), 4);
        let times: Vec<f64> = s.log.iter().map(|x| x.time).collect();
        assert_eq!(times, [0.0, 0.002, 0.004, 0.006]);
        for _ in 0..1000 {
            let t = s.time();
            s.do_step(t, CONTROL_PERIOD).unwrap();
        }
        assert_eq!(s.log.len(), 1004);
    }

    /// `n` steps of 2 ms with swaying joint inputs; the hip torques after each.
    fn sway(s: &mut Slave, n: usize) -> Vec<f64> {
        (0..n)
            .map(|_| {
                let t = s.time();
                s.set_reals(&[15], &[-0.5 + 0.02 * (7.0 * t).sin()])
                    .unwrap();
                s.do_step(t, CONTROL_PERIOD).unwrap();
                s.outputs().real[0]
            })
            .collect()
    }

    #[test]
    fn a_saved_state_restores_any_number_of_times_and_replays_to_the_same_controller() {
        let mut s = running();
        sway(&mut s, 150);
        let saved = s.snapshot();
        let ahead = sway(&mut s, 100);
        for _ in 0..2 {
            s.restore(&saved);
            assert_eq!(s.time(), saved.record.time);
            assert_eq!(sway(&mut s, 100), ahead);
        }
        let replayed = SavedState::replay(saved.record, saved.log.clone(), vec![]).unwrap();
        s.restore(&replayed);
        assert_eq!(sway(&mut s, 100), ahead);
        let mut short = saved.log.clone();
        short.pop();
        assert!(matches!(
            SavedState::replay(saved.record, short, vec![]),
            Err(FmuError::BadState(_))
        ));
    }

    #[test]
    fn the_speed_is_tunable_between_steps_and_replays_where_it_was_set() {
        let mut s = running();
        sway(&mut s, 100);
        // Out of range or non-finite: refused, nothing changes.
        assert!(matches!(
            s.set_reals(&[0], &[5.0]),
            Err(FmuError::Config(_))
        ));
        assert!(s.set_reals(&[0], &[f64::NAN]).is_err());
        assert_eq!(s.get_real(0).unwrap(), 0.3);
        // Other parameters stay fixed in step mode.
        assert!(matches!(
            s.set_reals(&[1], &[0.41]),
            Err(FmuError::NotSettable { .. })
        ));
        // Speed 0 keeps the robot standing past the 0.5 s start; 0.3 again starts the walk.
        s.set_reals(&[0], &[0.0]).unwrap();
        assert_eq!(s.get_real(0).unwrap(), 0.0);
        sway(&mut s, 300);
        let standing = s.snapshot();
        s.set_reals(&[0], &[0.3]).unwrap();
        sway(&mut s, 50);
        let saved = s.snapshot();
        assert_eq!(saved.tuned.len(), 2);
        let ahead = sway(&mut s, 200);
        // Replayed from the log, the tunings land on their ticks: the same future.
        let replayed = SavedState::replay(saved.record, saved.log.clone(), saved.tuned.clone());
        s.restore(&replayed.unwrap());
        assert_eq!(sway(&mut s, 200), ahead);
        // The controller a replay builds has the speed of its last tuning.
        let speed = |saved: &SavedState| saved.controller.as_ref().unwrap().config().speed;
        let back = SavedState::replay(
            standing.record,
            standing.log.clone(),
            standing.tuned.clone(),
        );
        assert_eq!(speed(&back.unwrap()), 0.0);
        assert_eq!(speed(&saved), 0.3);
        let mut late = saved.tuned.clone();
        late[0].tick = saved.record.ticks + 1;
        assert!(SavedState::replay(saved.record, saved.log.clone(), late).is_err());
    }

    #[test]
    fn bad_communication_points_and_steps_are_refused() {
        let mut s = running();
        assert!(matches!(
            s.do_step(0.1, 0.002),
            Err(FmuError::CommunicationPoint { .. })
        ));
        for h in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert_eq!(
                s.do_step(0.0, h)
                    .map_err(|e| matches!(e, FmuError::StepSize(_))),
                Err(true)
            );
        }
        assert!(s.log.is_empty() && s.record.ticks == 0);
        // A step whose input log no memory holds (5·10¹⁴ ticks) is an error, not an abort;
        // the instance goes on from where it was.
        let e = s.do_step(0.0, 1e12).unwrap_err().to_string();
        assert!(e.contains("no memory for the input log"), "{e}");
        assert!(s.log.is_empty() && s.record.ticks == 0);
        s.do_step(0.0, 0.002).unwrap();
        assert_eq!(s.record.ticks, 1);
    }

    #[test]
    fn non_finite_values_are_refused_atomically() {
        let mut s = running();
        let err = s.set_reals(&[15, 16], &[0.1, f64::NAN]).unwrap_err();
        assert!(matches!(
            err,
            FmuError::NonFinite {
                name: "knee_r_angle",
                ..
            }
        ));
        assert_eq!(s.get_real(15).unwrap(), 0.0);
        assert!(s.set_reals(&[15], &[f64::NEG_INFINITY]).is_err());
    }

    #[test]
    fn fixed_parameters_are_refused_after_initialization() {
        let mut s = Slave::new();
        s.set_reals(&[0], &[0.2]).unwrap();
        s.enter_initialization_mode();
        s.set_reals(&[0], &[0.25]).unwrap();
        s.exit_initialization_mode().unwrap();
        assert!(matches!(
            s.set_reals(&[1], &[0.41]),
            Err(FmuError::NotSettable { .. })
        ));
        assert_eq!(s.get_real(0).unwrap(), 0.25);
        assert!(matches!(
            s.set_reals(&[29], &[1.0]),
            Err(FmuError::NotSettable { .. })
        ));
        assert!(matches!(
            s.get_real(27),
            Err(FmuError::UnknownReference { .. })
        ));
    }

    #[test]
    fn an_invalid_parameter_keeps_the_slave_in_initialization_mode() {
        let mut s = Slave::new();
        s.set_reals(&[1], &[5.0]).unwrap(); // CoM height 5 m
        s.enter_initialization_mode();
        assert!(matches!(
            s.exit_initialization_mode(),
            Err(FmuError::Config(_))
        ));
        assert_eq!(s.state(), State::InitializationMode);
    }
}
