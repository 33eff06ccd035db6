//! Random tokens for cookies: 128 bits from the operating system, as 32 hex digits.

use std::fmt::Write;

/// A fresh random token. Should the operating system's generator fail (it does not on Linux), the time and
/// a process-wide random hasher are used instead.
pub fn new() -> String {
    let mut bytes = [0u8; 16];
    if getrandom::fill(&mut bytes).is_err() {
        use std::hash::{BuildHasher, Hasher};
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or_default();
        for (i, chunk) in bytes.chunks_mut(8).enumerate() {
            let mut hasher = std::collections::hash_map::RandomState::new().build_hasher();
            hasher.write_u128(nanos);
            hasher.write_usize(i);
            chunk.copy_from_slice(&hasher.finish().to_le_bytes());
        }
    }
    bytes.iter().fold(String::with_capacity(32), |mut text, byte| {
        let _ = write!(text, "{byte:02x}");
        text
    })
}

/// A token this server could have made: 32 lowercase hex digits.
pub fn is_well_formed(token: &str) -> bool {
    token.len() == 32 && token.bytes().all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))
}

#[cfg(test)]
mod tests {
    #[test]
    fn tokens_are_well_formed_and_differ() {
        let (a, b) = (super::new(), super::new());
        assert!(super::is_well_formed(&a), "{a}");
        assert_ne!(a, b);
        assert!(!super::is_well_formed("../../etc"));
    }
}
