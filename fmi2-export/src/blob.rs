//! The serialised FMU state: a versioned, self-checking byte blob.
//!
//! Layout (all integers little-endian):
//!
//! | bytes | field |
//! |---|---|
//! | 4 | magic `AFMU` |
//! | 2 | format version ([`FORMAT_VERSION`]) |
//! | 2 | GUID length g |
//! | g | model GUID (UTF-8) |
//! | 8 | payload length p |
//! | p | payload |
//! | 8 | FNV-1a 64 checksum of everything before it |
//!
//! Payload: time (f64), stop-time flag (u8) and stop time (f64), machine state (u8), outputs-stale
//! flag (u8), number of variables n (u32), n tagged values (tag u8: 0 Real, 1 Integer,
//! 2 Boolean; then 8 bytes), model-internal length (u32) and bytes.
//!
//! A blob is refused, with a sentence saying why, when it is shorter than its header says, its
//! magic, version or checksum is wrong, or it belongs to another model (GUID); nothing of it is
//! used before all checks pass.

use crate::description::Value;
use crate::hash::fnv1a_64;
use crate::instance::MachineState;

/// Magic bytes at the start of every blob.
pub const MAGIC: &[u8; 4] = b"AFMU";
/// Version of the layout above; bumped on any change.
pub const FORMAT_VERSION: u16 = 1;

/// What a blob holds.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// Simulation time, s.
    pub time: f64,
    /// Stop time from `fmi2SetupExperiment`, if any.
    pub stop_time: Option<f64>,
    /// State-machine state.
    pub state: MachineState,
    /// Whether the outputs were stale.
    pub dirty: bool,
    /// Every variable's value, in value-reference order.
    pub values: Vec<Value>,
    /// The model's internal bytes.
    pub internal: Vec<u8>,
}

/// Why a blob was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum BlobError {
    /// Fewer bytes than the layout needs.
    #[error("the serialised state is truncated ({0} bytes)")]
    Truncated(usize),
    /// Not a blob of this layer.
    #[error("the serialised state does not start with the magic bytes `AFMU`")]
    BadMagic,
    /// A layout this build does not read.
    #[error(
        "the serialised state has format version {found}, this FMU reads version {FORMAT_VERSION}"
    )]
    WrongVersion {
        /// Version in the blob.
        found: u16,
    },
    /// Checksum mismatch: the bytes were altered.
    #[error("the serialised state is corrupted (checksum mismatch)")]
    Corrupted,
    /// Saved by another model (or another interface version).
    #[error("the serialised state belongs to model {found}, not to this model {expected}")]
    OtherModel {
        /// GUID in the blob.
        found: String,
        /// This instance's GUID.
        expected: String,
    },
    /// Inner structure inconsistent although the checksum matched.
    #[error("the serialised state is malformed: {0}")]
    Malformed(&'static str),
}

/// Encodes a snapshot of a model with GUID `guid`.
pub fn encode(guid: &str, s: &Snapshot) -> Vec<u8> {
    let mut payload = Vec::new();
    payload.extend_from_slice(&s.time.to_le_bytes());
    payload.push(u8::from(s.stop_time.is_some()));
    payload.extend_from_slice(&s.stop_time.unwrap_or(0.0).to_le_bytes());
    payload.push(s.state.code());
    payload.push(u8::from(s.dirty));
    payload.extend_from_slice(&(s.values.len() as u32).to_le_bytes());
    for v in &s.values {
        let (tag, bits) = match *v {
            Value::Real(x) => (0u8, x.to_bits()),
            Value::Integer(k) => (1, k as u32 as u64),
            Value::Boolean(b) => (2, u64::from(b)),
        };
        payload.push(tag);
        payload.extend_from_slice(&bits.to_le_bytes());
    }
    payload.extend_from_slice(&(s.internal.len() as u32).to_le_bytes());
    payload.extend_from_slice(&s.internal);

    let mut out = Vec::with_capacity(payload.len() + guid.len() + 24);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u16).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload);
    let sum = fnv1a_64(&out);
    out.extend_from_slice(&sum.to_le_bytes());
    out
}

/// A cursor that refuses to read past the end.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], BlobError> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let end = end.ok_or(BlobError::Malformed("a field runs past the end"))?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }
    fn array<const N: usize>(&mut self) -> Result<[u8; N], BlobError> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }
    fn u8(&mut self) -> Result<u8, BlobError> {
        Ok(self.array::<1>()?[0])
    }
    fn u32(&mut self) -> Result<u32, BlobError> {
        Ok(u32::from_le_bytes(self.array()?))
    }
    fn u64(&mut self) -> Result<u64, BlobError> {
        Ok(u64::from_le_bytes(self.array()?))
    }
    fn f64(&mut self) -> Result<f64, BlobError> {
        Ok(f64::from_le_bytes(self.array()?))
    }
}

/// Decodes a blob, checking it belongs to the model with GUID `guid`.
pub fn decode(bytes: &[u8], guid: &str) -> Result<Snapshot, BlobError> {
    // Fixed part: magic, version, GUID length, payload length, checksum.
    const FIXED: usize = 4 + 2 + 2 + 8 + 8;
    if bytes.len() < 8 {
        return Err(BlobError::Truncated(bytes.len()));
    }
    if &bytes[0..4] != MAGIC {
        return Err(BlobError::BadMagic);
    }
    let version = u16::from_le_bytes([bytes[4], bytes[5]]);
    if version != FORMAT_VERSION {
        return Err(BlobError::WrongVersion { found: version });
    }
    let guid_len = usize::from(u16::from_le_bytes([bytes[6], bytes[7]]));
    if bytes.len() < FIXED + guid_len {
        return Err(BlobError::Truncated(bytes.len()));
    }
    let payload_len = u64::from_le_bytes(
        bytes[8 + guid_len..16 + guid_len]
            .try_into()
            .map_err(|_| BlobError::Truncated(bytes.len()))?,
    );
    let total = usize::try_from(payload_len)
        .ok()
        .and_then(|p| p.checked_add(FIXED + guid_len));
    match total {
        Some(t) if t == bytes.len() => {}
        Some(t) if t > bytes.len() => return Err(BlobError::Truncated(bytes.len())),
        _ => {
            return Err(BlobError::Malformed(
                "the length fields disagree with the size",
            ))
        }
    }
    let (body, sum) = bytes.split_at(bytes.len() - 8);
    let sum = u64::from_le_bytes(sum.try_into().map_err(|_| BlobError::Corrupted)?);
    if fnv1a_64(body) != sum {
        return Err(BlobError::Corrupted);
    }
    let found = String::from_utf8_lossy(&bytes[8..8 + guid_len]).into_owned();
    if found != guid {
        return Err(BlobError::OtherModel {
            found,
            expected: guid.to_owned(),
        });
    }

    let mut r = Reader {
        bytes: &body[16 + guid_len..],
        at: 0,
    };
    let time = r.f64()?;
    let has_stop = r.u8()?;
    let stop = r.f64()?;
    let state = MachineState::from_code(r.u8()?).ok_or(BlobError::Malformed("unknown state"))?;
    let dirty = r.u8()? != 0;
    let n = r.u32()? as usize;
    let mut slots = Vec::with_capacity(n.min(r.bytes.len() / 9));
    for _ in 0..n {
        let tag = r.u8()?;
        let bits = r.u64()?;
        slots.push(match tag {
            0 => Value::Real(f64::from_bits(bits)),
            1 => Value::Integer(bits as u32 as i32),
            2 => Value::Boolean(bits != 0),
            _ => return Err(BlobError::Malformed("unknown value tag")),
        });
    }
    let internal_len = r.u32()? as usize;
    let internal = r.take(internal_len)?.to_vec();
    if r.at != r.bytes.len() {
        return Err(BlobError::Malformed("trailing bytes after the model state"));
    }
    Ok(Snapshot {
        time,
        stop_time: (has_stop != 0).then_some(stop),
        state,
        dirty,
        values: slots,
        internal,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Snapshot {
        Snapshot {
            time: 1.25,
            stop_time: Some(200.0),
            state: MachineState::StepComplete,
            dirty: false,
            values: vec![Value::Real(-0.1), Value::Integer(-7), Value::Boolean(true)],
            internal: vec![1, 2, 3],
        }
    }

    #[test]
    fn round_trips_bit_exactly() {
        let b = encode("{g}", &sample());
        assert_eq!(decode(&b, "{g}"), Ok(sample()));
    }

    #[test]
    fn every_truncation_is_refused() {
        let b = encode("{g}", &sample());
        for n in 0..b.len() {
            assert!(
                decode(&b[..n], "{g}").is_err(),
                "prefix of {n} bytes accepted"
            );
        }
    }

    #[test]
    fn every_single_bit_flip_is_refused() {
        let b = encode("{g}", &sample());
        for i in 0..b.len() {
            for bit in 0..8 {
                let mut c = b.clone();
                c[i] ^= 1 << bit;
                assert!(
                    decode(&c, "{g}").is_err(),
                    "flip of bit {bit} of byte {i} accepted"
                );
            }
        }
    }

    #[test]
    fn other_model_and_version_are_named() {
        let b = encode("{a}", &sample());
        assert!(matches!(
            decode(&b, "{b}"),
            Err(BlobError::OtherModel { .. })
        ));
        let mut c = b.clone();
        c[4] = 9;
        assert_eq!(decode(&c, "{a}"), Err(BlobError::WrongVersion { found: 9 }));
    }
}
