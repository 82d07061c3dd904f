//! A candump-format (`candump -L -x`) log of every frame, written without allocating:
//! `(seconds.micros) iface ID#DATA T|R`, readable by `socketcan::dump::Reader`.

use socketcan::{CanFrame, EmbeddedFrame, Frame, Id};
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

/// Which way a frame went, from the master's side.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    Sent,
    Received,
}

/// The log file.
pub struct CandumpLog {
    out: BufWriter<File>,
    iface: [u8; 16],
    iface_len: usize,
}

impl CandumpLog {
    /// Create `path`; lines name the interface `iface` (at most 16 bytes are kept).
    pub fn create(path: &Path, iface: &str) -> io::Result<Self> {
        let mut name = [0; 16];
        let n = iface.len().min(16);
        name[..n].copy_from_slice(&iface.as_bytes()[..n]);
        Ok(Self {
            out: BufWriter::with_capacity(1 << 16, File::create(path)?),
            iface: name,
            iface_len: n,
        })
    }

    /// Append one frame at `t_ns` (clock time).
    pub fn record(&mut self, t_ns: u64, frame: &CanFrame, dir: Direction) -> io::Result<()> {
        let us = t_ns / 1000;
        write!(self.out, "({}.{:06}) ", us / 1_000_000, us % 1_000_000)?;
        self.out.write_all(&self.iface[..self.iface_len])?;
        match frame {
            CanFrame::Error(e) => write!(self.out, " {:08X}#", e.id_word())?,
            f => match f.id() {
                Id::Standard(id) => write!(self.out, " {:03X}#", id.as_raw())?,
                Id::Extended(id) => write!(self.out, " {:08X}#", id.as_raw())?,
            },
        }
        if let CanFrame::Remote(_) = frame {
            write!(self.out, "R")?;
        } else {
            for b in frame.data() {
                write!(self.out, "{b:02X}")?;
            }
        }
        let d = match dir {
            Direction::Sent => " T\n",
            Direction::Received => " R\n",
        };
        self.out.write_all(d.as_bytes())
    }

    /// Write buffered lines out.
    pub fn flush(&mut self) -> io::Result<()> {
        self.out.flush()
    }
}
