//! FNV-1a hashes: the GUID of a model description (128 bit) and the checksum of a
//! serialised FMU state (64 bit). Not cryptographic: they detect change and corruption, which is
//! all the GUID and the state blob need, without pulling in a hashing crate.

const FNV64_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const FNV64_PRIME: u64 = 0x0000_0100_0000_01b3;
const FNV128_OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
const FNV128_PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;

/// 64-bit FNV-1a of `bytes`.
pub fn fnv1a_64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(FNV64_OFFSET, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(FNV64_PRIME)
    })
}

/// 128-bit FNV-1a of `bytes`.
pub fn fnv1a_128(bytes: &[u8]) -> u128 {
    bytes.iter().fold(FNV128_OFFSET, |h, &b| {
        (h ^ u128::from(b)).wrapping_mul(FNV128_PRIME)
    })
}

/// Formats a 128-bit hash as a braced GUID, `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}`.
pub fn guid_string(h: u128) -> String {
    let s = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &s[0..8],
        &s[8..12],
        &s[12..16],
        &s[16..20],
        &s[20..32]
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    // Published FNV-1a test vectors (Fowler/Noll/Vo): the empty string hashes to the offset
    // basis, and "a" to 0xaf63dc4c8601ec8c (64 bit) and 0xd228cb696f1a8caf78912b704e4a8964
    // (128 bit).
    #[test]
    fn matches_the_published_vectors() {
        assert_eq!(fnv1a_64(b""), FNV64_OFFSET);
        assert_eq!(fnv1a_64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a_128(b"a"), 0xd228_cb69_6f1a_8caf_7891_2b70_4e4a_8964);
    }

    #[test]
    fn guid_has_the_braced_8_4_4_4_12_form() {
        let g = guid_string(0x0123_4567_89ab_cdef_0011_2233_4455_6677);
        assert_eq!(g, "{01234567-89ab-cdef-0011-223344556677}");
    }
}
