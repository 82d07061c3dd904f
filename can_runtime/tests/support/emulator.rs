//! The robot on the other end of the bus: 4 CiA 402 drives (object dictionary for PDO
//! mapping, SDO server, NMT, heartbeat producer, EMCY, state machine), the IMU and the foot
//! switches, with MuJoCo (models/scenes/flat.xml from the `walk_start` keyframe) as the
//! physics. The robot is held still (hoisted) until the first SYNC; from then on each SYNC
//! samples the sensors and sends TPDO1, IMU and switch frames, and the drives' torques act
//! on the joints. Faults can be injected.

use mujoco_rs::prelude::*;
use slipwalk_can::bus::{Bus, SocketBus};
use slipwalk_can::cia402::{self, DriveState, controlword, object};
use slipwalk_can::clock::Clock;
use slipwalk_can::cob;
use slipwalk_can::config::RobotConfig;
use slipwalk_can::emcy::Emergency;
use slipwalk_can::nmt::NodeState;
use slipwalk_can::pdo::{Command, Feedback, RPDO1_MAP, TPDO1_MAP};
use slipwalk_can::scaling::JointScaling;
use slipwalk_can::sdo::{Request, Response, abort};
use slipwalk_can::sensor_frames::ImuReading;
use slipwalk_sim::actuator_map::ActuatorMap;
use slipwalk_sim::name_binding;
use slipwalk_sim::sensor_map::{self, SensorMap};
use slipwalk_sim::walk;
use socketcan::{CanError, CanErrorFrame, CanFrame, EmbeddedFrame, ErrorCause};

const PHYSICS_DT_NS: u64 = 500_000;
/// Rated torque the drives report (0x6076), mN·m.
pub const RATED_MNM: u32 = 5000;

/// Faults to inject.
#[derive(Debug, Clone, Copy, Default)]
pub struct Faults {
    /// Drop every n-th frame (both directions), counted from the first SYNC.
    pub drop_every: Option<u32>,
    /// (SYNC count, node): the node stops its heartbeat.
    pub heartbeat_stops: Option<(u64, u8)>,
    /// (SYNC count, node): the node sends EMCY 0x2310 and goes to fault.
    pub emcy: Option<(u64, u8)>,
    /// This node never leaves switched on.
    pub refuse_enable: Option<u8>,
    /// At this SYNC count the CAN controller reports bus-off (a CAN_ERR_BUSOFF error frame).
    pub bus_off: Option<u64>,
}

/// One emulated drive.
#[derive(Debug, Clone, Copy)]
pub struct Drive {
    pub node: u8,
    scaling: JointScaling,
    pub state: DriveState,
    pub nmt: NodeState,
    controlword: u16,
    rpdo_cob: u32,
    rpdo_tt: u8,
    rpdo_map: [u32; 3],
    tpdo_cob: u32,
    tpdo_tt: u8,
    tpdo_map: [u32; 3],
    heartbeat_ms: u16,
    mode: i8,
    target: i16,
    pending: i16,
    last_heartbeat_ns: u64,
    /// Whether a quick stop was seen before the drive was disabled.
    pub saw_quick_stop: bool,
}

impl Drive {
    /// The joint torque the drive produces now.
    pub fn torque(&self) -> f64 {
        if self.state == DriveState::OperationEnabled {
            self.scaling.torque(self.target)
        } else {
            0.0
        }
    }
}

/// The emulated robot.
pub struct Emulator {
    bus: SocketBus,
    pub drives: [Drive; 4],
    imu: slipwalk_can::config::ImuConfig,
    switches: slipwalk_can::config::SwitchConfig,
    speed_command: Option<slipwalk_can::config::SpeedCommandConfig>,
    /// An operator's speed commands: (SYNC count, m/s), in order; each is sent with that SYNC's
    /// sensor frames.
    pub operator: Vec<(u64, f64)>,
    data: MjData<&'static MjModel>,
    sensors: SensorMap,
    actuators: ActuatorMap,
    threshold: f64,
    start_x: f64,
    pub faults: Faults,
    /// SYNCs seen; SYNCs seen since the first drive left operation enabled.
    pub syncs: u64,
    pub syncs_after_disable: Option<u64>,
    frames_after_sync: u32,
    pub dropped: u32,
    /// Physics time origin (the first SYNC), ns of the clock.
    origin: Option<u64>,
}

impl Emulator {
    /// The robot for `config` on `bus`.
    pub fn new(config: &RobotConfig, bus: SocketBus) -> Self {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/scenes/flat.xml");
        let model = walk::load_model(std::path::Path::new(path), walk::Driver::InProcess).unwrap();
        let model: &'static MjModel = Box::leak(Box::new(model));
        let key = name_binding::id(model, MjtObjBase::mjOBJ_KEY, "walk_start").unwrap();
        let mut data = model.make_data();
        data.reset_keyframe(key).unwrap();
        data.forward();
        let start_x = data.qpos()[0];
        let drives = config.drives().map(|d| Drive {
            node: d.node,
            scaling: JointScaling::new(d, f64::from(RATED_MNM) / 1000.0),
            state: DriveState::SwitchOnDisabled,
            nmt: NodeState::PreOperational,
            controlword: 0,
            rpdo_cob: 0x8000_0200 + u32::from(d.node),
            rpdo_tt: 255,
            rpdo_map: [0; 3],
            tpdo_cob: 0x8000_0180 + u32::from(d.node),
            tpdo_tt: 255,
            tpdo_map: [0; 3],
            heartbeat_ms: 0,
            mode: 0,
            target: 0,
            pending: 0,
            last_heartbeat_ns: 0,
            saw_quick_stop: false,
        });
        Self {
            bus,
            drives,
            imu: config.imu.clone(),
            switches: config.switches.clone(),
            speed_command: config.speed_command,
            operator: Vec::new(),
            sensors: SensorMap::new(model).unwrap(),
            actuators: ActuatorMap::new(model).unwrap(),
            threshold: sensor_map::contact_threshold(model),
            start_x,
            data,
            faults: Faults::default(),
            syncs: 0,
            syncs_after_disable: None,
            frames_after_sync: 0,
            dropped: 0,
            origin: None,
        }
    }

    /// Torso height (m) and distance walked (m).
    pub fn pose(&self) -> (f64, f64) {
        let q = self.data.qpos();
        (q[1], q[0] - self.start_x)
    }

    fn dropping(&mut self) -> bool {
        if self.syncs == 0 {
            return false;
        }
        self.frames_after_sync += 1;
        let drop = self
            .faults
            .drop_every
            .is_some_and(|n| self.frames_after_sync.is_multiple_of(n));
        self.dropped += u32::from(drop);
        drop
    }

    fn send(&mut self, id: u16, data: &[u8]) {
        if self.dropping() {
            return;
        }
        if let Some(f) = cob::frame(id, data) {
            self.bus.send(&f).unwrap();
        }
    }

    /// Handle the frames waiting at `now`, then run the physics to `until`.
    pub fn advance(&mut self, now: u64, until: u64) {
        while let Some(frame) = self.bus.poll().unwrap() {
            if !self.dropping() {
                self.handle(&frame, now);
            }
        }
        self.heartbeats(now);
        let Some(origin) = self.origin else {
            return;
        };
        let torque = self.drives.map(|d| d.torque());
        self.actuators.write(&mut self.data, &torque);
        while origin + (self.data.time() * 1e9).round() as u64 + PHYSICS_DT_NS <= until {
            self.data.step();
        }
    }

    fn heartbeats(&mut self, now: u64) {
        for i in 0..4 {
            let d = self.drives[i];
            let stopped = self
                .faults
                .heartbeat_stops
                .is_some_and(|(at, node)| node == d.node && self.syncs >= at);
            let period = u64::from(d.heartbeat_ms) * 1_000_000;
            if period > 0 && !stopped && now >= d.last_heartbeat_ns + period {
                self.drives[i].last_heartbeat_ns = now;
                self.send(
                    cob::HEARTBEAT + u16::from(d.node),
                    &[d.nmt.heartbeat_byte()],
                );
            }
        }
    }

    fn handle(&mut self, frame: &CanFrame, now: u64) {
        let Some(id) = cob::standard_id(frame) else {
            return;
        };
        let data = frame.data();
        match cob::split(id) {
            (cob::NMT, _) if data.len() == 2 => self.nmt(data[0], data[1], now),
            (cob::SYNC, 0) => self.sync(now),
            (function, node) => {
                let Some(i) = self.drives.iter().position(|d| d.node == node) else {
                    return;
                };
                match function {
                    cob::SDO_RX => {
                        if let Some(r) = Request::decode(data) {
                            let resp = self.sdo(i, r);
                            self.send(cob::SDO_TX + u16::from(node), &resp.encode());
                        }
                    }
                    cob::RPDO1 => {
                        let d = &self.drives[i];
                        if d.nmt == NodeState::Operational
                            && d.rpdo_cob == u32::from(id)
                            && let Some(c) = Command::decode(data)
                        {
                            self.command(i, c);
                        }
                    }
                    _ => {}
                }
            }
        }
    }

    fn nmt(&mut self, cs: u8, node: u8, now: u64) {
        for i in 0..4 {
            let d = &mut self.drives[i];
            if node != 0 && node != d.node {
                continue;
            }
            match cs {
                0x01 => d.nmt = NodeState::Operational,
                0x02 => d.nmt = NodeState::Stopped,
                0x80 => d.nmt = NodeState::PreOperational,
                0x81 | 0x82 => {
                    d.nmt = NodeState::PreOperational;
                    d.last_heartbeat_ns = now;
                    let n = d.node;
                    self.send(cob::HEARTBEAT + u16::from(n), &[0]);
                }
                _ => {}
            }
        }
    }

    fn set_controlword(&mut self, i: usize, cw: u16) {
        let d = &mut self.drives[i];
        let mut next = cia402::transition(d.state, cw, d.controlword);
        if self.faults.refuse_enable == Some(d.node) && next == DriveState::OperationEnabled {
            next = DriveState::SwitchedOn;
        }
        if next == DriveState::QuickStopActive {
            d.saw_quick_stop = true;
        }
        let was_enabled = d.state.produces_torque();
        d.state = next;
        d.controlword = cw;
        if was_enabled && !next.produces_torque() && self.syncs_after_disable.is_none() {
            self.syncs_after_disable = Some(0);
        }
        if !next.produces_torque() {
            d.target = 0;
            d.pending = 0;
        }
    }

    fn command(&mut self, i: usize, c: Command) {
        self.set_controlword(i, c.controlword);
        let d = &mut self.drives[i];
        if d.state == DriveState::QuickStopActive {
            // Quick stop in torque mode: torque ramps to zero (here: at once).
            d.target = 0;
            d.pending = 0;
            if c.controlword == controlword::QUICK_STOP && self.syncs_after_disable.is_none() {
                self.syncs_after_disable = Some(0);
            }
        } else if d.rpdo_tt == 255 || d.rpdo_tt == 254 {
            d.target = c.torque_permille;
        } else {
            d.pending = c.torque_permille;
        }
    }

    fn sync(&mut self, now: u64) {
        if self.origin.is_none() {
            self.origin = Some(now);
        }
        self.syncs += 1;
        if let Some(n) = self.syncs_after_disable.as_mut() {
            *n += 1;
        }
        if let Some((at, node)) = self.faults.emcy
            && at == self.syncs
            && let Some(i) = self.drives.iter().position(|d| d.node == node)
        {
            self.drives[i].state = DriveState::Fault;
            let e = Emergency {
                node,
                code: 0x2310,
                register: 0x03,
                vendor: [0, 0, 0, 0, 0x42],
            };
            self.send(cob::EMCY + u16::from(node), &e.encode());
        }
        if self.faults.bus_off == Some(self.syncs) {
            let frame = CanFrame::Error(CanErrorFrame::from(CanError::new(ErrorCause::BusOff)));
            self.bus.send(&frame).unwrap();
        }
        for d in &mut self.drives {
            if (1..=240).contains(&d.rpdo_tt) {
                d.target = d.pending;
            }
        }
        self.data.forward();
        let m = self.sensors.read(&self.data);
        for i in 0..4 {
            let d = self.drives[i];
            if d.nmt == NodeState::Operational && d.tpdo_cob & 0x8000_0000 == 0 && d.tpdo_tt == 1 {
                let f = Feedback {
                    position: d.scaling.counts(m.joint_pos[i]),
                    velocity: d.scaling.counts_per_s(m.joint_vel[i]),
                };
                self.send(d.tpdo_cob as u16, &f.encode());
            }
        }
        let imu = ImuReading {
            pitch: m.pitch,
            pitch_rate: m.pitch_rate,
            accel: m.accel,
        };
        let bytes = self.imu.encode(&imu);
        let n = self.imu.frame_len();
        self.send(self.imu.id, &bytes[..n]);
        let s = self.switches.encode(m.touch.map(|f| f > self.threshold));
        let n = self.switches.frame_len();
        self.send(self.switches.id, &s[..n]);
        if let Some(c) = self.speed_command {
            while let Some(&(_, speed)) = self.operator.first().filter(|(at, _)| *at <= self.syncs)
            {
                self.operator.remove(0);
                let bytes = c.encode(speed);
                self.send(c.id, &bytes[..c.frame_len()]);
            }
        }
    }

    fn sdo(&mut self, i: usize, r: Request) -> Response {
        let at = r.address();
        let abort = |code| Response::Abort { at, code };
        let operational = self.drives[i].nmt == NodeState::Operational;
        match r {
            Request::Read(at) => {
                let d = &self.drives[i];
                let value = match (at.index, at.sub) {
                    (0x1400, 1) => d.rpdo_cob,
                    (0x1400, 2) => u32::from(d.rpdo_tt),
                    (0x1600, s) if s <= 2 => d.rpdo_map[usize::from(s)],
                    (0x1800, 1) => d.tpdo_cob,
                    (0x1800, 2) => u32::from(d.tpdo_tt),
                    (0x1A00, s) if s <= 2 => d.tpdo_map[usize::from(s)],
                    (0x1017, 0) => u32::from(d.heartbeat_ms),
                    (object::CONTROLWORD, 0) => u32::from(d.controlword),
                    (object::STATUSWORD, 0) => u32::from(d.state.statusword()),
                    (object::MODES_OF_OPERATION, 0) | (object::MODES_DISPLAY, 0) => {
                        u32::from(d.mode as u8)
                    }
                    (object::RATED_TORQUE, 0) => RATED_MNM,
                    (object::TARGET_TORQUE, 0) => u32::from(d.target as u16),
                    _ => return abort(abort::NO_OBJECT),
                };
                Response::Read { at, value, len: 4 }
            }
            Request::Write { at, value, .. } => {
                let d = &mut self.drives[i];
                let pdo_off = |cob: u32| cob & 0x8000_0000 != 0;
                match (at.index, at.sub) {
                    (0x1400, 1) => d.rpdo_cob = value,
                    (0x1400, 2) => d.rpdo_tt = value as u8,
                    (0x1600, s) if s <= 2 => {
                        if !pdo_off(d.rpdo_cob) || operational {
                            return abort(abort::DEVICE_STATE);
                        }
                        if s > 0 && !RPDO1_MAP.contains(&value) {
                            return abort(abort::CANNOT_MAP);
                        }
                        d.rpdo_map[usize::from(s)] = value;
                    }
                    (0x1800, 1) => d.tpdo_cob = value,
                    (0x1800, 2) => d.tpdo_tt = value as u8,
                    (0x1A00, s) if s <= 2 => {
                        if !pdo_off(d.tpdo_cob) || operational {
                            return abort(abort::DEVICE_STATE);
                        }
                        if s > 0 && !TPDO1_MAP.contains(&value) {
                            return abort(abort::CANNOT_MAP);
                        }
                        d.tpdo_map[usize::from(s)] = value;
                    }
                    (0x1017, 0) => d.heartbeat_ms = value as u16,
                    (object::MODES_OF_OPERATION, 0) => d.mode = value as u8 as i8,
                    (object::TARGET_TORQUE, 0) => d.target = value as u16 as i16,
                    (object::CONTROLWORD, 0) => self.set_controlword(i, value as u16),
                    (object::STATUSWORD, 0) | (object::RATED_TORQUE, 0) => {
                        return abort(abort::READ_ONLY);
                    }
                    _ => return abort(abort::NO_OBJECT),
                }
                Response::Written(at)
            }
        }
    }
}

/// A simulated clock that runs the emulator while the runtime sleeps; `late` makes one
/// sleep return `extra` ns late once the clock has passed `at`.
pub struct EmulatorClock {
    pub t: u64,
    pub emulator: Emulator,
    pub late: Option<(u64, u64)>,
}

impl Clock for EmulatorClock {
    fn now_ns(&mut self) -> u64 {
        self.t
    }

    fn sleep_until(&mut self, t: u64) {
        let target = t.max(self.t);
        self.emulator.advance(self.t, target);
        self.t = target;
        if let Some((at, extra)) = self.late
            && target >= at
        {
            self.late = None;
            self.emulator.advance(self.t, self.t + extra);
            self.t += extra;
        }
    }
}
