//! The GUID of a model (FMI 2.0's `guid`, FMI 3.0's `instantiationToken`), computed at compile
//! time from the model's interface.

use super::hash::Fnv1a;
use super::model::FmuModel;
use super::variables::Variable;

/// The model's GUID: [`FmuModel::GUID`], computed when the crate is compiled.
pub fn guid<M: FmuModel>() -> &'static str {
    // A constant's address is 'static: no cache, no allocation, nothing to free at unload.
    let guid: &'static Guid = &M::GUID;
    guid.as_str()
}

/// A GUID derived from the generating product's name ([`ModelInfo::generation_tool`](crate::model::ModelInfo::generation_tool)) and a
/// model's interface: the model identifier and every variable's name, type, causality,
/// variability, initial and unit, in value-reference order. Changing any of them changes the
/// GUID, so an importer holding an old modelDescription.xml is refused at
/// fmi2Instantiate instead of exchanging values with the wrong variables; start values,
/// ranges and descriptions do not count, so they may change freely.
///
/// Formatted as an RFC 9562 version-8 (custom) UUID in braces, 38 ASCII characters.
pub struct Guid([u8; 38]);

impl Guid {
    /// Computed at compile time (`FmuModel::GUID` is a constant).
    pub const fn of<M>(
        generation_tool: &str,
        model_identifier: &str,
        variables: &[Variable<M>],
    ) -> Guid {
        // FNV-1a takes its bytes one at a time, so the tool's name followed by the suffix
        // hashes exactly like the one tag "{generation_tool} GUID, high half" would.
        let mut halves = [
            Fnv1a::with_tag(generation_tool.as_bytes()),
            Fnv1a::with_tag(generation_tool.as_bytes()),
        ];
        halves[0].write(b" GUID, high half");
        halves[1].write(b" GUID, low half");
        let mut k = 0;
        while k < 2 {
            let h = &mut halves[k];
            h.field(model_identifier.as_bytes());
            let mut i = 0;
            while i < variables.len() {
                let var = &variables[i];
                h.field(var.name.as_bytes());
                h.field(var.var_type().xml_name().as_bytes());
                h.field(var.causality.xml_name().as_bytes());
                h.field(var.variability.xml_name().as_bytes());
                h.field(match var.initial {
                    Some(initial) => initial.xml_name().as_bytes(),
                    None => b"",
                });
                h.field(match var.unit {
                    Some(unit) => unit.as_bytes(),
                    None => b"",
                });
                i += 1;
            }
            k += 1;
        }
        let hi = halves[0].finish().to_be_bytes();
        let lo = halves[1].finish().to_be_bytes();
        let mut b = [0u8; 16];
        let mut i = 0;
        while i < 8 {
            b[i] = hi[i];
            b[8 + i] = lo[i];
            i += 1;
        }
        b[6] = (b[6] & 0x0f) | 0x80;
        b[8] = (b[8] & 0x3f) | 0x80;
        const HEX: &[u8; 16] = b"0123456789abcdef";
        let mut text = [0u8; 38];
        text[0] = b'{';
        text[37] = b'}';
        let mut at = 1;
        let mut i = 0;
        while i < 16 {
            if matches!(i, 4 | 6 | 8 | 10) {
                text[at] = b'-';
                at += 1;
            }
            text[at] = HEX[(b[i] >> 4) as usize];
            text[at + 1] = HEX[(b[i] & 0x0f) as usize];
            at += 2;
            i += 1;
        }
        Guid(text)
    }

    pub fn as_str(&self) -> &str {
        // Only ASCII is ever written into it.
        std::str::from_utf8(&self.0).unwrap_or("{}")
    }
}
