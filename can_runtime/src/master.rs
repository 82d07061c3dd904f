//! The CANopen master: the link (bus, clock, candump log), the dispatch of every received
//! frame (TPDOs, sensor frames, heartbeat consumer, EMCY, SDO responses, bus-off), the
//! expedited SDO client, and start-up (NMT reset, boot-up, PDO mapping by SDO with read-back,
//! rated torque, mode, CiA 402 enable with fault reset, NMT start).

use crate::bus::Bus;
use crate::candump::{CandumpLog, Direction};
use crate::cia402::{DriveState, controlword, object};
use crate::clock::Clock;
use crate::cob;
use crate::config::RobotConfig;
use crate::emcy::Emergency;
use crate::nmt::{NmtCommand, NodeState};
use crate::pdo::{self, Command, Feedback};
use crate::scaling::JointScaling;
use crate::sdo::{Address, Request, Response};
use crate::sensor_frames::ImuReading;
use crate::stop::{StartupError, StopReason};
use socketcan::{CanFrame, EmbeddedFrame};

const MS: u64 = 1_000_000;
/// Poll interval while waiting for SDO responses and boot-up messages.
const POLL_NS: u64 = 100_000;

/// What the master knows of one drive.
#[derive(Debug, Clone, Copy)]
pub struct DriveLink {
    pub node: u8,
    pub scaling: JointScaling,
    pub feedback: Feedback,
    /// TPDO1 received since the last SYNC.
    pub fresh: bool,
    pub last_heartbeat_ns: u64,
    pub state: Option<NodeState>,
    pub booted: bool,
}

/// The master and its link.
pub struct Master<B: Bus, C: Clock> {
    pub(crate) bus: B,
    pub(crate) clock: C,
    log: Option<CandumpLog>,
    pub(crate) config: RobotConfig,
    pub drives: [DriveLink; 4],
    /// Index into `drives` + 1 per node id, 0 = not ours.
    by_node: [u8; 128],
    pub imu: ImuReading,
    pub imu_fresh: bool,
    pub contact: [bool; 2],
    pub switches_fresh: bool,
    /// The latest speed command (m/s) not yet taken by the loop.
    pub speed_command: Option<f64>,
    sdo: Option<(u8, Response)>,
    /// The first fault the dispatcher saw.
    pub fault: Option<StopReason>,
}

impl<B: Bus, C: Clock> Master<B, C> {
    /// A master for `config` (validated) over `bus`, logging every frame to `log`.
    pub fn new(config: RobotConfig, bus: B, clock: C, log: Option<CandumpLog>) -> Self {
        let drives = config.drives().map(|d| DriveLink {
            node: d.node,
            scaling: JointScaling::new(d, d.rated_torque.unwrap_or(1.0)),
            feedback: Feedback::default(),
            fresh: false,
            last_heartbeat_ns: 0,
            state: None,
            booted: false,
        });
        let mut by_node = [0; 128];
        for (i, d) in drives.iter().enumerate() {
            by_node[usize::from(d.node)] = i as u8 + 1;
        }
        Self {
            bus,
            clock,
            log,
            config,
            drives,
            by_node,
            imu: ImuReading::default(),
            imu_fresh: false,
            contact: [false; 2],
            switches_fresh: false,
            speed_command: None,
            sdo: None,
            fault: None,
        }
    }

    /// The clock (tests drive their emulator through it).
    pub fn clock_mut(&mut self) -> &mut C {
        &mut self.clock
    }

    pub fn config(&self) -> &RobotConfig {
        &self.config
    }

    fn note_fault(&mut self, reason: StopReason) {
        if self.fault.is_none() {
            self.fault = Some(reason);
        }
    }

    /// Send a frame and log it.
    pub fn send(&mut self, id: u16, data: &[u8]) {
        let Some(frame) = cob::frame(id, data) else {
            return;
        };
        let now = self.clock.now_ns();
        if let Some(log) = self.log.as_mut() {
            // A log that cannot be written must not stop the robot's safe state.
            let _ = log.record(now, &frame, Direction::Sent);
        }
        if let Err(e) = self.bus.send(&frame) {
            self.note_fault(StopReason::Bus(e.0.kind()));
        }
    }

    /// Receive and dispatch every waiting frame.
    pub fn drain(&mut self) {
        loop {
            match self.bus.poll() {
                Ok(Some(frame)) => {
                    let now = self.clock.now_ns();
                    if let Some(log) = self.log.as_mut() {
                        let _ = log.record(now, &frame, Direction::Received);
                    }
                    self.dispatch(&frame, now);
                }
                Ok(None) => break,
                Err(e) => {
                    self.note_fault(StopReason::Bus(e.0.kind()));
                    break;
                }
            }
        }
    }

    fn drive_index(&self, node: u8) -> Option<usize> {
        match self.by_node.get(usize::from(node)) {
            Some(&i) if i > 0 => Some(usize::from(i - 1)),
            _ => None,
        }
    }

    fn dispatch(&mut self, frame: &CanFrame, now: u64) {
        if let CanFrame::Error(e) = frame {
            // CAN_ERR_BUSOFF (linux/can/error.h).
            if e.error_bits() & 0x40 != 0 {
                self.note_fault(StopReason::BusOff);
            }
            return;
        }
        let Some(id) = cob::standard_id(frame) else {
            return;
        };
        let data = frame.data();
        if id == self.config.imu.id {
            if let Some(r) = self.config.imu.decode(data) {
                self.imu = r;
                self.imu_fresh = true;
            }
            return;
        }
        if id == self.config.switches.id {
            if let Some(c) = self.config.switches.decode(data) {
                self.contact = c;
                self.switches_fresh = true;
            }
            return;
        }
        if let Some(command) = self.config.speed_command.filter(|c| c.id == id) {
            if let Some(speed) = command.decode(data) {
                self.speed_command = Some(speed);
            }
            return;
        }
        let (function, node) = cob::split(id);
        let Some(i) = self.drive_index(node) else {
            return;
        };
        match function {
            cob::TPDO1 => {
                if let Some(f) = Feedback::decode(data) {
                    self.drives[i].feedback = f;
                    self.drives[i].fresh = true;
                }
            }
            cob::HEARTBEAT if !data.is_empty() => {
                let state = NodeState::from_heartbeat(data[0]);
                let d = &mut self.drives[i];
                d.last_heartbeat_ns = now;
                d.state = Some(state);
                if state == NodeState::BootUp {
                    d.booted = true;
                }
            }
            cob::EMCY => {
                if let Some(e) = Emergency::decode(node, data)
                    && !e.is_reset()
                {
                    self.note_fault(StopReason::Emergency(e));
                }
            }
            cob::SDO_TX => {
                if let Some(r) = Response::decode(data) {
                    self.sdo = Some((node, r));
                }
            }
            _ => {}
        }
    }

    fn transfer(&mut self, node: u8, request: Request) -> Result<Response, StartupError> {
        let at = request.address();
        let Some(bytes) = request.encode() else {
            return Err(StartupError::SdoAbort {
                node,
                at,
                code: crate::sdo::abort::LENGTH_MISMATCH,
            });
        };
        self.sdo = None;
        self.send(cob::SDO_RX + u16::from(node), &bytes);
        let deadline = self.clock.now_ns() + u64::from(self.config.bus.sdo_timeout_ms) * MS;
        loop {
            let now = self.clock.now_ns();
            self.clock.sleep_until((now + POLL_NS).min(deadline));
            self.drain();
            if let Some(reason) = self.fault {
                return Err(StartupError::Stopped(reason));
            }
            match self.sdo.take() {
                Some((n, Response::Abort { at: a, code })) if n == node && a == at => {
                    return Err(StartupError::SdoAbort { node, at, code });
                }
                Some((n, r)) if n == node && r.address() == at => return Ok(r),
                _ => {}
            }
            if self.clock.now_ns() >= deadline {
                // Tell the server the transfer is over (CiA 301: abort by the client).
                let abort = Response::Abort {
                    at,
                    code: crate::sdo::abort::TIMEOUT,
                };
                self.send(cob::SDO_RX + u16::from(node), &abort.encode());
                return Err(StartupError::SdoTimeout { node, at });
            }
        }
    }

    /// Expedited upload.
    pub fn sdo_read(&mut self, node: u8, at: Address) -> Result<u32, StartupError> {
        match self.transfer(node, Request::Read(at))? {
            Response::Read { value, .. } => Ok(value),
            _ => Err(StartupError::SdoTimeout { node, at }),
        }
    }

    /// Expedited download.
    pub fn sdo_write(&mut self, request: Request, node: u8) -> Result<(), StartupError> {
        match self.transfer(node, request)? {
            Response::Written(_) => Ok(()),
            _ => Err(StartupError::SdoTimeout {
                node,
                at: request.address(),
            }),
        }
    }

    fn wait_boot_up(&mut self) -> Result<(), StartupError> {
        let timeout = u64::from(self.config.bus.startup_timeout_ms) * MS;
        let deadline = self.clock.now_ns() + timeout;
        while self.clock.now_ns() < deadline {
            let now = self.clock.now_ns();
            self.clock.sleep_until(now + POLL_NS);
            self.drain();
            if self.drives.iter().all(|d| d.booted) {
                return Ok(());
            }
        }
        let node = self.drives.iter().find(|d| !d.booted).map_or(0, |d| d.node);
        Err(StartupError::NoBootUp { node })
    }

    fn configure(&mut self, i: usize) -> Result<(), StartupError> {
        let b = self.config.bus.clone();
        let node = self.drives[i].node;
        let mode = b.mode.code();
        for w in pdo::setup(node, b.rpdo_transmission, b.heartbeat_ms)
            .into_iter()
            .chain(pdo::mode_setup(mode))
        {
            self.sdo_write(w, node)?;
        }
        for (at, expected) in pdo::expected_readback(node, b.rpdo_transmission, mode) {
            let got = self.sdo_read(node, at)?;
            if got != expected {
                return Err(StartupError::Verify {
                    node,
                    at,
                    expected,
                    got,
                });
            }
        }
        let rated = Address {
            index: object::RATED_TORQUE,
            sub: 0,
        };
        let drive_nm = f64::from(self.sdo_read(node, rated)?) / 1000.0;
        let drive = self.config.drives()[i].clone();
        if let Some(config_nm) = drive.rated_torque
            && (config_nm - drive_nm).abs() > 1e-9 * config_nm.max(1.0)
        {
            return Err(StartupError::RatedTorque {
                node,
                drive_nm,
                config_nm,
            });
        }
        if drive_nm <= 0.0 {
            return Err(StartupError::Verify {
                node,
                at: rated,
                expected: 1,
                got: 0,
            });
        }
        self.drives[i].scaling = JointScaling::new(&drive, drive_nm);
        Ok(())
    }

    fn statusword(&mut self, node: u8) -> Result<u16, StartupError> {
        let at = Address {
            index: object::STATUSWORD,
            sub: 0,
        };
        Ok(self.sdo_read(node, at)? as u16)
    }

    fn controlword(&mut self, node: u8, cw: u16) -> Result<(), StartupError> {
        let at = Address {
            index: object::CONTROLWORD,
            sub: 0,
        };
        self.sdo_write(
            Request::Write {
                at,
                value: u32::from(cw),
                len: 2,
            },
            node,
        )
    }

    /// CiA 402 to operation enabled (fault reset first when in fault), by SDO.
    fn enable(&mut self, node: u8) -> Result<(), StartupError> {
        let deadline = self.clock.now_ns() + u64::from(self.config.bus.startup_timeout_ms) * MS;
        let mut previous = 0;
        loop {
            let sw = self.statusword(node)?;
            let state = DriveState::from_statusword(sw);
            if state == DriveState::OperationEnabled {
                return Ok(());
            }
            if self.clock.now_ns() >= deadline {
                return Err(StartupError::Enable {
                    node,
                    state,
                    statusword: sw,
                });
            }
            match state.toward_enabled() {
                // A fault reset needs a rising edge of bit 7.
                Some(controlword::FAULT_RESET) if previous & 0x80 != 0 => {
                    self.controlword(node, controlword::DISABLE_VOLTAGE)?;
                    previous = controlword::DISABLE_VOLTAGE;
                }
                Some(cw) => {
                    self.controlword(node, cw)?;
                    previous = cw;
                }
                None => {
                    let now = self.clock.now_ns();
                    self.clock.sleep_until(now + MS);
                }
            }
        }
    }

    /// Bring every node up: NMT reset communication, boot-up, configuration and read-back,
    /// NMT start, enable. On error every drive is sent to the safe state.
    pub fn start_up(&mut self) -> Result<(), StartupError> {
        let r = self.try_start_up();
        if r.is_err() {
            self.enter_safe_state(None);
        }
        r
    }

    fn try_start_up(&mut self) -> Result<(), StartupError> {
        self.drain();
        self.send(cob::NMT, &NmtCommand::ResetCommunication.payload(0));
        self.wait_boot_up()?;
        for i in 0..4 {
            self.configure(i)?;
        }
        self.send(cob::NMT, &NmtCommand::Start.payload(0));
        for i in 0..4 {
            let node = self.drives[i].node;
            self.enable(node)?;
        }
        let now = self.clock.now_ns();
        for d in &mut self.drives {
            // The consumer starts now; the state is known from the next heartbeat (NMT
            // start came after the last one).
            d.last_heartbeat_ns = d.last_heartbeat_ns.max(now);
            d.state = None;
        }
        match self.fault {
            Some(reason) => Err(StartupError::Stopped(reason)),
            None => Ok(()),
        }
    }

    /// Send RPDO1 to every drive with `controlword` and the targets.
    pub fn send_commands(&mut self, controlword: u16, permille: &[i16; 4]) {
        let ids = self.drives.map(|d| cob::RPDO1 + u16::from(d.node));
        for (id, &torque_permille) in ids.into_iter().zip(permille) {
            let c = Command {
                controlword,
                torque_permille,
            };
            self.send(id, &c.encode());
        }
    }

    /// SYNC; clears the freshness of everything sampled on SYNC.
    pub fn sync(&mut self) {
        for d in &mut self.drives {
            d.fresh = false;
        }
        self.imu_fresh = false;
        self.switches_fresh = false;
        self.send(cob::SYNC, &[]);
    }

    /// Safe state: zero torque + quick stop, then disable voltage (at `disable_at`, ns, when
    /// given: one cycle later in the loop; at once after a failed start-up), by PDO with SYNC
    /// for synchronous RPDOs, and NMT pre-operational. A read window lets the drives act and
    /// answer (EMCY), and what they send is logged.
    pub fn enter_safe_state(&mut self, disable_at: Option<u64>) {
        self.send_commands(controlword::QUICK_STOP, &[0; 4]);
        self.sync();
        if let Some(at) = disable_at {
            self.clock.sleep_until(at);
        }
        self.send_commands(controlword::DISABLE_VOLTAGE, &[0; 4]);
        self.sync();
        self.send(cob::NMT, &NmtCommand::PreOperational.payload(0));
        let now = self.clock.now_ns();
        self.clock
            .sleep_until(now + u64::from(self.config.bus.read_after_sync_us) * 1000);
        self.drain();
        self.flush_log();
    }

    pub fn flush_log(&mut self) {
        if let Some(log) = self.log.as_mut() {
            let _ = log.flush();
        }
    }

    /// Check every node's heartbeat age and NMT state at `now`.
    pub fn check_heartbeats(&mut self, now: u64) {
        let timeout = u64::from(self.config.bus.heartbeat_timeout_ms) * MS;
        for i in 0..4 {
            let d = self.drives[i];
            let silent = now.saturating_sub(d.last_heartbeat_ns);
            if silent > timeout {
                self.note_fault(StopReason::HeartbeatTimeout {
                    node: d.node,
                    silent_ms: silent as f64 / MS as f64,
                });
            }
            if let Some(state) = d.state
                && state != NodeState::Operational
            {
                self.note_fault(StopReason::NodeState {
                    node: d.node,
                    state,
                });
            }
        }
    }
}
