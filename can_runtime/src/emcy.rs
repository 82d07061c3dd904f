//! EMCY messages (CiA 301 §7.2.7): error code, error register, manufacturer bytes, and a
//! description of the error code's class (CiA 301 Table 26, CiA 402 §8.2.1).

/// A decoded emergency message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Emergency {
    pub node: u8,
    /// Emergency error code (0x0000 = error reset / no error).
    pub code: u16,
    /// Object 0x1001 at the time of the error.
    pub register: u8,
    /// Manufacturer-specific bytes.
    pub vendor: [u8; 5],
}

impl Emergency {
    /// Decode the 8 data bytes of an EMCY frame from `node`; `None` if too short.
    pub fn decode(node: u8, data: &[u8]) -> Option<Self> {
        if data.len() < 8 {
            return None;
        }
        let mut vendor = [0; 5];
        vendor.copy_from_slice(&data[3..8]);
        Some(Self {
            node,
            code: u16::from_le_bytes([data[0], data[1]]),
            register: data[2],
            vendor,
        })
    }

    /// The 8 data bytes.
    pub fn encode(&self) -> [u8; 8] {
        let c = self.code.to_le_bytes();
        let v = self.vendor;
        [c[0], c[1], self.register, v[0], v[1], v[2], v[3], v[4]]
    }

    /// Error reset (code 0): the node reports that its errors are gone.
    pub fn is_reset(&self) -> bool {
        self.code == 0
    }

    /// The class of the error code.
    pub fn describe(&self) -> &'static str {
        describe(self.code)
    }
}

/// The class of an emergency error code.
pub fn describe(code: u16) -> &'static str {
    match code {
        0x0000 => "error reset or no error",
        0x2310 => "continuous over-current",
        0x2300..=0x23FF => "output current",
        0x2000..=0x2FFF => "current",
        0x3210 => "DC link over-voltage",
        0x3220 => "DC link under-voltage",
        0x3000..=0x3FFF => "voltage",
        0x4000..=0x4FFF => "temperature",
        0x5000..=0x5FFF => "device hardware",
        0x6000..=0x6FFF => "device software",
        0x7300..=0x73FF => "sensor (encoder)",
        0x7000..=0x7FFF => "additional modules",
        0x8110 => "CAN overrun (objects lost)",
        0x8120 => "CAN in error passive mode",
        0x8130 => "life guard or heartbeat error",
        0x8140 => "recovered from bus off",
        0x8210 => "PDO not processed due to length error",
        0x8611 => "following error",
        0x8000..=0x8FFF => "monitoring / communication",
        0x9000..=0x9FFF => "external error",
        0xFF00..=0xFFFF => "device specific",
        _ => "generic error",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decodes_code_register_and_vendor_bytes() {
        let e = Emergency::decode(3, &[0x10, 0x23, 0x02, 1, 2, 3, 4, 5]).unwrap();
        assert_eq!(e.code, 0x2310);
        assert_eq!(e.register, 0x02);
        assert_eq!(e.vendor, [1, 2, 3, 4, 5]);
        assert_eq!(e.describe(), "continuous over-current");
        assert_eq!(Emergency::decode(3, &e.encode()), Some(e));
        assert!(Emergency::decode(3, &[0; 7]).is_none());
        assert_eq!(describe(0x4210), "temperature");
    }
}
