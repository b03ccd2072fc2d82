//! Sizes as people write them: `4096`, `512K`, `6g`, `1MB`, `1 GB`, `512MiB`.
//!
//! A bare letter (K, M, G, T, any case) is a power of 1024, as in `sort -S` and most
//! memory flags, and as this tool has always read it; `KB`, `MB`, `GB`, `TB` are decimal
//! (10³, 10⁶, 10⁹, 10¹²), and `KiB`, `MiB`, `GiB`, `TiB` binary (2¹⁰ … 2⁴⁰), as in
//! IEC 80000-13. `B` (or no unit) is bytes. Fractions are allowed (`1.5G`); space between the
//! number and the unit is allowed.

/// Parses a size in bytes; the error says what was wrong and what is accepted.
///
/// ```
/// use deformseg::params::byte_size::parse;
/// assert_eq!(parse("1MB"), Ok(1_000_000));
/// assert_eq!(parse("1 GB"), Ok(1_000_000_000));
/// assert_eq!(parse("512MiB"), Ok(512 << 20));
/// assert_eq!(parse("6g"), Ok(6 << 30));
/// assert_eq!(parse("4096"), Ok(4096));
/// assert!(parse("6 parsecs").is_err());
/// ```
pub fn parse(text: &str) -> Result<u64, String> {
    let trimmed = text.trim();
    let split = trimmed
        .find(|c: char| c.is_ascii_alphabetic())
        .unwrap_or(trimmed.len());
    let (number, unit) = (trimmed[..split].trim(), trimmed[split..].trim());
    let multiplier = multiplier(unit).ok_or_else(|| {
        format!(
            "'{text}': unknown unit '{unit}' (use B, K/M/G/T or KiB/MiB/GiB/TiB for powers of \
             1024, KB/MB/GB/TB for powers of 1000)"
        )
    })?;
    let value: f64 = number
        .parse()
        .map_err(|_| format!("'{text}' is not a size such as 512M, 1GB or 6GiB"))?;
    if !(value.is_finite() && value > 0.0) {
        return Err(format!("'{text}' must be a positive size"));
    }
    let bytes = value * multiplier;
    if bytes >= u64::MAX as f64 {
        return Err(format!("'{text}' is too large"));
    }
    Ok(bytes as u64)
}

/// Bytes per unit, or `None` for a unit not known.
fn multiplier(unit: &str) -> Option<f64> {
    let unit = unit.to_ascii_lowercase();
    let power = |base: f64, exponent: i32| Some(base.powi(exponent));
    match unit.as_str() {
        "" | "b" => Some(1.0),
        "k" | "kib" => power(1024.0, 1),
        "m" | "mib" => power(1024.0, 2),
        "g" | "gib" => power(1024.0, 3),
        "t" | "tib" => power(1024.0, 4),
        "kb" => power(1000.0, 1),
        "mb" => power(1000.0, 2),
        "gb" => power(1000.0, 3),
        "tb" => power(1000.0, 4),
        _ => None,
    }
}

/// A size for people: `1.50 GiB`, `512 MiB`, `900 B`.
///
/// ```
/// assert_eq!(deformseg::params::byte_size::format(3 << 30), "3.00 GiB");
/// ```
pub fn format(bytes: u64) -> String {
    const UNITS: [&str; 5] = ["B", "KiB", "MiB", "GiB", "TiB"];
    let mut value = bytes as f64;
    let mut unit = 0;
    while value >= 1024.0 && unit + 1 < UNITS.len() {
        value /= 1024.0;
        unit += 1;
    }
    if unit == 0 {
        format!("{bytes} B")
    } else {
        format!("{value:.2} {}", UNITS[unit])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_people_write_are_read_with_their_meanings() {
        for (text, bytes) in [
            ("1MB", 1_000_000),
            ("1 GB", 1_000_000_000),
            ("512MiB", 512 << 20),
            ("6g", 6 << 30),
            ("6G", 6 << 30),
            ("512M", 512 << 20),
            ("300 kb", 300_000),
            ("1.5G", 3 << 29),
            ("2 TiB", 2 << 40),
            ("100B", 100),
            (" 7 ", 7),
        ] {
            assert_eq!(parse(text), Ok(bytes), "{text}");
        }
        for bad in ["", "MB", "-1G", "0", "1 XB", "nanG", "1e30T"] {
            assert!(parse(bad).is_err(), "{bad}");
        }
    }
}
