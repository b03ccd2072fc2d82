//! A short, escaped excerpt of a file's bytes for an error message: at most
//! [`EXCERPT_CHARS`] characters, control characters and invalid UTF-8 escaped, so that an
//! error about a binary file given where text was expected never writes raw bytes to the
//! terminal.

/// The most characters of a file an error message quotes.
pub const EXCERPT_CHARS: usize = 40;

/// `bytes` quoted: `"v oops"`, `"\u{0}\u{7f}PC"…` (escaped as Rust's `{:?}` does, cut at
/// [`EXCERPT_CHARS`] characters with `…` after the closing quote).
///
/// ```
/// use deformseg::io::excerpt::quoted;
/// assert_eq!(quoted(b"vt"), "\"vt\"");
/// assert_eq!(quoted(b"\x1b[2J"), "\"\\u{1b}[2J\"");
/// assert!(quoted(&[b'x'; 100]).ends_with("\"…"));
/// ```
pub fn quoted(bytes: &[u8]) -> String {
    let text = String::from_utf8_lossy(bytes);
    let cut: String = text.chars().take(EXCERPT_CHARS).collect();
    let more = text.chars().nth(EXCERPT_CHARS).is_some();
    format!("{cut:?}{}", if more { "…" } else { "" })
}
