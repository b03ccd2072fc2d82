//! Plain-text tables and summaries for the terminal.

use deformseg::pipeline::Timings;

/// Formats rows under a header, each column as wide as its widest cell, separated by two
/// spaces.
pub fn format_table(header: &[&str], rows: &[Vec<String>]) -> String {
    let mut widths: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for row in rows {
        for (width, cell) in widths.iter_mut().zip(row) {
            *width = (*width).max(cell.chars().count());
        }
    }
    let line = |cells: Vec<&str>| {
        let padded: Vec<String> = cells
            .iter()
            .zip(&widths)
            .map(|(cell, &w)| format!("{cell:<w$}"))
            .collect();
        padded.join("  ").trim_end().to_owned() + "\n"
    };
    let mut out = line(header.to_vec());
    for row in rows {
        out += &line(row.iter().map(String::as_str).collect());
    }
    out
}

/// One line with the time of every stage.
pub fn describe_timings(timings: &Timings) -> String {
    let ms = |d: std::time::Duration| format!("{:.1} ms", d.as_secs_f64() * 1e3);
    format!(
        "time: reading and strain {}, eq. (1) {}, D_f {}, D_s {}, Algorithm 1 and merge {}",
        ms(timings.strain),
        ms(timings.normalise),
        ms(timings.frame_dissimilarity),
        ms(timings.within_segment),
        ms(timings.segmentation)
    )
}
