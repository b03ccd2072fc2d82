//! Natural ("human") order of file names: `f2` before `f10`.
//!
//! Written here because it is twenty lines and the crates that offer it are unmaintained.

use std::cmp::Ordering;

/// Compares two names, runs of ASCII digits by their numeric value and everything else byte
/// by byte; names equal in value (`f01`, `f1`) fall back to plain byte order.
///
/// ```
/// use deformseg::io::natural_order::natural_cmp;
/// assert!(natural_cmp("f2.obj", "f10.obj").is_lt());
/// assert!(natural_cmp("a-0009", "a-0010").is_lt());
/// ```
pub fn natural_cmp(a: &str, b: &str) -> Ordering {
    let (mut x, mut y) = (a.as_bytes(), b.as_bytes());
    while !x.is_empty() && !y.is_empty() {
        if x[0].is_ascii_digit() && y[0].is_ascii_digit() {
            let (dx, rx) = split_digits(x);
            let (dy, ry) = split_digits(y);
            let (vx, vy) = (trim_zeros(dx), trim_zeros(dy));
            let order = vx.len().cmp(&vy.len()).then_with(|| vx.cmp(vy));
            if order.is_ne() {
                return order;
            }
            (x, y) = (rx, ry);
        } else {
            if x[0] != y[0] {
                return x[0].cmp(&y[0]);
            }
            (x, y) = (&x[1..], &y[1..]);
        }
    }
    x.len().cmp(&y.len()).then_with(|| a.cmp(b))
}

fn split_digits(s: &[u8]) -> (&[u8], &[u8]) {
    let end = s
        .iter()
        .position(|c| !c.is_ascii_digit())
        .unwrap_or(s.len());
    s.split_at(end)
}

fn trim_zeros(digits: &[u8]) -> &[u8] {
    let start = digits
        .iter()
        .position(|&c| c != b'0')
        .unwrap_or(digits.len());
    &digits[start..]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_sort_by_value() {
        let mut names = vec![
            "f10.obj", "f2.obj", "f1.obj", "g.obj", "f02b.obj", "f2a.obj",
        ];
        names.sort_by(|a, b| natural_cmp(a, b));
        assert_eq!(
            names,
            vec![
                "f1.obj", "f2.obj", "f2a.obj", "f02b.obj", "f10.obj", "g.obj"
            ]
        );
    }
}
