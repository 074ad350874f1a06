//! The bytes of a saved FMU state; its calls: `fmu_state_api.rs`; life cycle: `state_machine.rs`.
//!
//! The byte format of a saved FMU state, for both faces. The same bytes serve GetFMUstate (kept
//! in memory) and SerializeFMUstate (handed to the master, maybe written to disk and read back
//! by a later build), so they carry everything needed to refuse foreign or damaged input:
//!
//! ```text
//! magic        8 bytes  "RHBFMUST"
//! version      u32      FORMAT_VERSION
//! guid         u32 length + UTF-8 bytes   (the model the state belongs to)
//! fmi state    u8       State::code, one table for both faces
//! start time   f64
//! time         f64      where the next DoStep must start
//! stop time    u8 flag + f64
//! step size    u8 flag + f64   (first step size, for FMUs that cannot vary it)
//! model        u64 length + the model's own snapshot bytes
//! checksum     u64      FNV-1a of every byte before it
//! ```
//!
//! All numbers little-endian, so a state written on one machine reads on another.
//!
//! A model that keeps in-memory copies (`FmuModel::save_copy`) has its GetFMUstate states
//! encoded in this format only when the master serializes them ([`Saved`]); the bytes are the
//! same as if they had been encoded at GetFMUstate.

use super::hash::Fnv1a;
use super::machine::State;
use super::model::FmuModel;

const MAGIC: &[u8; 8] = b"RHBFMUST";

fn checksum(bytes: &[u8]) -> u64 {
    let mut h = Fnv1a::new();
    h.write(bytes);
    h.finish()
}
/// 2: the controller's estimated model, hold and observer, the leg's joints and sensors.
/// 3: the controller's stop, brake, hold, fault and homing as one state (controller/stop.rs).
/// 4: the controller's watch of the loop's delay, the last sample's inputs (whether a fault's
/// readings agree) and the damping stop.
/// 5: the controller's desired trajectory when it comes from a table (its spline, the file's
/// name and rows' lines), the `trajectory` parameter and `trajectory_period`.
pub(crate) const FORMAT_VERSION: u32 = 5;

/// What the layer itself must restore, besides the model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LayerState {
    /// stored as its code (`State::code`), one table for both versions
    pub(crate) fmi_state: State,
    pub(crate) start_time: f64,
    pub(crate) time: f64,
    pub(crate) stop_time: Option<f64>,
    pub(crate) step_size: Option<f64>,
}

pub(crate) fn encode(guid: &str, layer: &LayerState, model: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(80 + guid.len() + model.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.push(layer.fmi_state.code());
    out.extend_from_slice(&layer.start_time.to_le_bytes());
    out.extend_from_slice(&layer.time.to_le_bytes());
    for optional in [layer.stop_time, layer.step_size] {
        out.push(u8::from(optional.is_some()));
        out.extend_from_slice(&optional.unwrap_or(0.0).to_le_bytes());
    }
    out.extend_from_slice(&(model.len() as u64).to_le_bytes());
    out.extend_from_slice(model);
    let sum = checksum(&out);
    out.extend_from_slice(&sum.to_le_bytes());
    out
}

/// A saved FMU state as an instance keeps it, at the address handed to the master. For a model
/// that keeps copies ([`FmuModel::save_copy`]) GetFMUstate saves the model's copy and the
/// layer's fields, and the bytes of the format are encoded from them only when the master
/// first asks for them (SerializedFMUstateSize), then kept: a state that never leaves the
/// instance is never encoded, checksummed or decoded. Otherwise, and for the states
/// DeSerializeFMUstate makes, the state is its bytes.
pub(crate) struct Saved<M> {
    /// the model's copy and the layer's fields at GetFMUstate
    copy: Option<(LayerState, M)>,
    /// the state's bytes; empty while a copy's are not encoded yet (a state's never are)
    bytes: Vec<u8>,
}

impl<M: FmuModel> Saved<M> {
    /// A state of the bytes `bytes`, which `decode` accepted; of none, a state with nothing
    /// saved in it yet, for [`Saved::save`].
    pub(crate) fn of_bytes(bytes: Vec<u8>) -> Self {
        Saved { copy: None, bytes }
    }

    /// Saves `model` and `layer` (GetFMUstate) into `self`, reusing the memory of the model's
    /// copy that `self` holds.
    /// `identity` names the owner the format stores, asked for only if the bytes are written.
    pub(crate) fn save<I: AsRef<str>>(
        &mut self,
        identity: impl FnOnce() -> I,
        layer: LayerState,
        model: &mut M,
    ) {
        let mut copy = self.copy.take().map(|(_, m)| m);
        // the bytes of what was saved before are stale either way
        self.bytes = Vec::new();
        match (model.save_copy(&mut copy), copy) {
            (true, Some(m)) => self.copy = Some((layer, m)),
            _ => self.bytes = encode(identity().as_ref(), &layer, &model.snapshot()),
        }
    }

    /// The model's copy and the layer's fields, if the state holds a copy.
    pub(crate) fn copy_mut(&mut self) -> Option<(LayerState, &mut M)> {
        self.copy.as_mut().map(|(layer, m)| (*layer, m))
    }

    /// The state's bytes: those it was made of, or a copy's, encoded now if they are not yet.
    pub(crate) fn bytes<I: AsRef<str>>(&mut self, identity: impl FnOnce() -> I) -> &[u8] {
        if self.bytes.is_empty() {
            if let Some((layer, m)) = &self.copy {
                self.bytes = encode(identity().as_ref(), layer, &m.snapshot());
            }
        }
        &self.bytes
    }
}

/// Why a saved or serialized FMU state is refused: the text the layer logs.
type Refusal = String;

struct Cursor<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Cursor<'a> {
    fn take(&mut self, n: usize, what: &'static str) -> Result<&'a [u8], Refusal> {
        let end = self
            .at
            .checked_add(n)
            .filter(|end| *end <= self.bytes.len());
        match end {
            Some(end) => {
                let slice = &self.bytes[self.at..end];
                self.at = end;
                Ok(slice)
            }
            None => Err(format!(
                "truncated FMU state: {} bytes end before the {what}",
                self.bytes.len()
            )),
        }
    }

    fn array<const N: usize>(&mut self, what: &'static str) -> Result<[u8; N], Refusal> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N, what)?);
        Ok(a)
    }

    fn f64(&mut self, what: &'static str) -> Result<f64, Refusal> {
        let v = f64::from_le_bytes(self.array(what)?);
        if v.is_finite() {
            Ok(v)
        } else {
            Err(format!("corrupted FMU state: the {what} is not finite"))
        }
    }

    fn optional_f64(&mut self, what: &'static str) -> Result<Option<f64>, Refusal> {
        let [flag] = self.array(what)?;
        let v = self.f64(what)?;
        match flag {
            0 => Ok(None),
            1 => Ok(Some(v)),
            _ => Err(format!("corrupted FMU state: bad flag for the {what}")),
        }
    }
}

/// Checks `bytes` against the format and this model's GUID; returns the layer's fields and
/// the model's part; a life-cycle state `savable` refuses (one no state is saved in) is
/// corrupted. Header problems are reported before the checksum so that a state from another
/// model or version says so rather than "corrupted".
pub(crate) fn decode<'a>(
    guid: &str,
    bytes: &'a [u8],
    savable: impl Fn(State) -> bool,
) -> Result<(LayerState, &'a [u8]), Refusal> {
    let mut c = Cursor { bytes, at: 0 };
    if c.take(MAGIC.len(), "format tag")? != MAGIC {
        return Err("not an FMU state of this FMU (unknown format tag)".into());
    }
    let version = u32::from_le_bytes(c.array("format version")?);
    if version != FORMAT_VERSION {
        return Err(format!(
            "FMU state format version {version} is not supported (this build reads version \
             {FORMAT_VERSION})"
        ));
    }
    let guid_len = u32::from_le_bytes(c.array("model GUID")?) as usize;
    let stored_guid = c.take(guid_len, "model GUID")?;
    if stored_guid != guid.as_bytes() {
        return Err(format!(
            "the FMU state belongs to the model with GUID {}, not to this model ({guid})",
            String::from_utf8_lossy(stored_guid)
        ));
    }
    let body_end = (bytes.len().checked_sub(8)).ok_or("truncated FMU state: no checksum")?;
    let [code] = c.array("FMI state")?;
    let start_time = c.f64("start time")?;
    let time = c.f64("current time")?;
    let stop_time = c.optional_f64("stop time")?;
    let step_size = c.optional_f64("step size")?;
    let model_len = usize::try_from(u64::from_le_bytes(c.array("model data length")?))
        .map_err(|_| "corrupted FMU state: model data length too large")?;
    let model = c.take(model_len, "end of the model data")?;
    let stored_sum = u64::from_le_bytes(c.array("checksum")?);
    if c.at != bytes.len() {
        return Err(format!(
            "corrupted FMU state: {} bytes after the end of the state",
            bytes.len() - c.at
        ));
    }
    if checksum(&bytes[..body_end]) != stored_sum {
        return Err("corrupted FMU state: checksum mismatch".into());
    }
    let fmi_state = State::from_code(code)
        .filter(|s| savable(*s))
        .ok_or_else(|| format!("corrupted FMU state: invalid FMI state code {code}"))?;
    let layer = LayerState {
        fmi_state,
        start_time,
        time,
        stop_time,
        step_size,
    };
    Ok((layer, model))
}

#[cfg(test)]
#[path = "tests/unit/fmu_state_bytes.rs"]
mod tests;
