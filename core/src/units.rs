//! Numbers as messages show them: counts that may have saturated, and
//! sizes in bytes.
//!
//! Size checks compute what a request would produce with saturating
//! arithmetic, so an absurd request (31 subdivision levels, a level-40
//! sphere) stops at `u64::MAX` instead of overflowing. That figure is a
//! floor, not the answer, and is written as one.

/// A count from saturating arithmetic: `u64::MAX` reads "more than
/// 1.8 × 10^19", anything else is the number itself.
#[must_use]
pub fn count(n: u64) -> String {
    if n == u64::MAX {
        "more than 1.8 \u{d7} 10^19".to_owned()
    } else {
        n.to_string()
    }
}

/// A size in bytes with a decimal unit (kB = 1000 bytes), e.g. "1.2 GB";
/// `u64::MAX` (saturated) reads "more than 18 EB".
#[must_use]
pub fn bytes(bytes: u64) -> String {
    const UNITS: [&str; 6] = ["kB", "MB", "GB", "TB", "PB", "EB"];
    if bytes == u64::MAX {
        return "more than 18 EB".to_owned();
    }
    if bytes < 1000 {
        return format!("{bytes} bytes");
    }
    let mut value = bytes as f64;
    let mut unit = "B";
    for u in UNITS {
        if value < 1000.0 {
            break;
        }
        value /= 1000.0;
        unit = u;
    }
    if value < 9.95 {
        format!("{value:.1} {unit}")
    } else {
        format!("{value:.0} {unit}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_and_sizes_read_as_written() {
        assert_eq!(count(0), "0");
        assert_eq!(count(20_000_000), "20000000");
        assert_eq!(count(u64::MAX - 1), "18446744073709551614");
        assert_eq!(count(u64::MAX), "more than 1.8 \u{d7} 10^19");
        assert_eq!(bytes(950), "950 bytes");
        assert_eq!(bytes(12_345), "12 kB");
        assert_eq!(bytes(1_200_000_000), "1.2 GB");
        assert_eq!(bytes(u64::MAX - 1), "18 EB");
        assert_eq!(bytes(u64::MAX), "more than 18 EB");
    }
}
