//! The paper's Figure 2: D_f and D_s side by side as colour pictures, segments outlined on
//! the diagonal, one colour bar with ρ marked (for the paper's method; the automatic
//! method's segments are drawn on the same matrices, without ρ, which it does not use).
//!
//! A matrix larger than the panel is reduced by the maximum of each block of frames, so that
//! no peak disappears; a small one gets square cells of several pixels per frame pair.

use deformseg::dissimilarity::symmetric::SymmetricMatrix;
use deformseg::segmenter::paper::algorithm1::Segment;

use crate::canvas::{Canvas, Rgb, viridis};

/// Largest panel side, in pixels.
const PANEL: usize = 600;
const TEXT: usize = 2;
const INK: Rgb = [30, 30, 30];
const OUTLINE: Rgb = [255, 255, 255];
const LEFT: usize = 90;
const TOP: usize = 70;
const GAP: usize = 50;
const BAR: usize = 24;

/// What the picture shows.
pub struct Heatmap<'a> {
    pub title: String,
    pub frame_dissimilarity: &'a SymmetricMatrix,
    pub within_segment: &'a SymmetricMatrix,
    pub segments: &'a [Segment],
    /// ρ of the paper's method, marked on the colour bar; `None` for the automatic method.
    pub rho: Option<f64>,
}

/// How frames map to pixels: `block` frames per cell, `cell` pixels per cell side.
#[derive(Debug, Clone, Copy)]
pub struct Scale {
    pub block: usize,
    pub cell: usize,
    pub cells: usize,
}

impl Scale {
    pub fn for_frames(frames: usize) -> Self {
        let frames = frames.max(1);
        if frames <= PANEL {
            Self {
                block: 1,
                cell: (PANEL / frames).max(1),
                cells: frames,
            }
        } else {
            let block = frames.div_ceil(PANEL);
            Self {
                block,
                cell: 1,
                cells: frames.div_ceil(block),
            }
        }
    }

    pub fn side(&self) -> usize {
        self.cells * self.cell
    }

    /// Pixel offset of frame boundary `frame` (the left edge of frame `frame`).
    pub fn offset(&self, frame: usize) -> usize {
        frame.div_ceil(self.block).min(self.cells) * self.cell
    }
}

/// Where the two panels sit, for tests and the report.
pub struct Layout {
    pub scale: Scale,
    pub panels: [(usize, usize); 2],
}

pub fn layout(frames: usize) -> Layout {
    let scale = Scale::for_frames(frames);
    let second = LEFT + scale.side() + GAP;
    Layout {
        scale,
        panels: [(LEFT, TOP), (second, TOP)],
    }
}

pub fn render(heatmap: &Heatmap<'_>) -> Canvas {
    let frames = heatmap.frame_dissimilarity.size();
    let layout = layout(frames);
    let side = layout.scale.side();
    let bar_x = layout.panels[1].0 + side + GAP;
    let width = (bar_x + BAR + 200).max(LEFT + Canvas::text_width(&heatmap.title, TEXT) + 20);
    let height = TOP + side + 70;
    let mut canvas = Canvas::new(width, height, [255, 255, 255]);
    let max = heatmap.within_segment.max().max(f64::MIN_POSITIVE);
    canvas.text(LEFT, 12, &heatmap.title, TEXT, INK);
    let names = ["D_f (eq. 2)", "D_s (eq. 3)"];
    let matrices = [heatmap.frame_dissimilarity, heatmap.within_segment];
    for ((&(x, y), matrix), name) in layout.panels.iter().zip(matrices).zip(names) {
        canvas.text(x, y - 26, name, TEXT, INK);
        draw_matrix(&mut canvas, matrix, layout.scale, x, y, max);
        for s in heatmap.segments {
            let (a, b) = (layout.scale.offset(s.start), layout.scale.offset(s.end + 1));
            let thickness = if layout.scale.cell >= 4 { 2 } else { 1 };
            canvas.outline(x + a, y + a, b - a, b - a, thickness, OUTLINE);
        }
        draw_ticks(&mut canvas, frames, layout.scale, x, y, x == LEFT);
    }
    draw_colour_bar(&mut canvas, bar_x, TOP, side, max, heatmap.rho);
    let caption = "frame (0-based)";
    canvas.text(
        LEFT + side / 2 - Canvas::text_width(caption, TEXT) / 2,
        TOP + side + 44,
        caption,
        TEXT,
        INK,
    );
    canvas
}

/// Each cell coloured by the maximum of its block of frame pairs.
fn draw_matrix(
    canvas: &mut Canvas,
    matrix: &SymmetricMatrix,
    scale: Scale,
    x: usize,
    y: usize,
    max: f64,
) {
    let frames = matrix.size();
    for i in 0..scale.cells {
        let rows = i * scale.block..((i + 1) * scale.block).min(frames);
        for j in 0..scale.cells {
            let columns = j * scale.block..((j + 1) * scale.block).min(frames);
            let mut value = 0.0f64;
            for p in rows.clone() {
                for q in columns.clone() {
                    value = value.max(matrix.get(p, q));
                }
            }
            let colour = viridis(value / max);
            canvas.fill_rect(
                x + j * scale.cell,
                y + i * scale.cell,
                scale.cell,
                scale.cell,
                colour,
            );
        }
    }
}

/// Frame numbers every round step along the bottom (and the left, for the first panel).
fn draw_ticks(canvas: &mut Canvas, frames: usize, scale: Scale, x: usize, y: usize, left: bool) {
    let side = scale.side();
    let pixels_per_frame = side as f64 / frames.max(1) as f64;
    let step = [
        1, 2, 5, 10, 20, 25, 50, 100, 200, 250, 500, 1000, 2000, 5000, 10_000, 20_000, 50_000,
    ]
    .into_iter()
    .find(|&s| s as f64 * pixels_per_frame >= 70.0)
    .unwrap_or(100_000);
    for frame in (0..frames).step_by(step) {
        let at = (frame as f64 * pixels_per_frame + pixels_per_frame / 2.0) as usize;
        let label = frame.to_string();
        let w = Canvas::text_width(&label, TEXT);
        canvas.fill_rect(x + at, y + side, 1, 6, INK);
        canvas.text(
            (x + at).saturating_sub(w / 2),
            y + side + 10,
            &label,
            TEXT,
            INK,
        );
        if left {
            canvas.fill_rect(x - 6, y + at, 6, 1, INK);
            canvas.text(
                x.saturating_sub(10 + w),
                (y + at).saturating_sub(8),
                &label,
                TEXT,
                INK,
            );
        }
    }
}

/// The colour bar from 0 (bottom) to max D_s (top), with ρ marked when there is one. A
/// motionless input, whose D_s is all 0, has its top labelled "all 0"; ρ's label is kept
/// clear of the two ends' labels (its mark stays where ρ is).
fn draw_colour_bar(
    canvas: &mut Canvas,
    x: usize,
    y: usize,
    height: usize,
    max: f64,
    rho: Option<f64>,
) {
    for row in 0..height {
        let t = 1.0 - row as f64 / (height.max(2) - 1) as f64;
        canvas.fill_rect(x, y + row, BAR, 1, viridis(t));
    }
    let all_zero = max <= f64::MIN_POSITIVE;
    let top = if all_zero {
        "all 0".to_owned()
    } else {
        bar_value(max)
    };
    canvas.text(x + BAR + 8, y, &top, TEXT, INK);
    let bottom = y + height.saturating_sub(16);
    if !all_zero {
        canvas.text(x + BAR + 8, bottom, "0", TEXT, INK);
    }
    let Some(rho) = rho else {
        return;
    };
    let at = y + ((1.0 - (rho / max).clamp(0.0, 1.0)) * (height - 1) as f64) as usize;
    canvas.fill_rect(x - 6, at, BAR + 12, 2, [220, 30, 30]);
    canvas.text(
        x + BAR + 8,
        rho_label_top(at, y, bottom),
        &format!("ρ = {}", bar_value(rho)),
        TEXT,
        [200, 20, 20],
    );
}

/// Where ρ's label starts: centred on its mark at `at`, but at least one label's height
/// (16 px) and a gap below the top label at `top` and above the bottom one at `bottom`,
/// which it overlapped when ρ was 0 or max D_s.
fn rho_label_top(at: usize, top: usize, bottom: usize) -> usize {
    let (highest, lowest) = (top + 22, bottom.saturating_sub(22));
    at.saturating_sub(8).clamp(highest, lowest.max(highest))
}

/// A value on the colour bar: three decimals, or three significant digits for values too
/// small or large for them (a D_s of 1e-5 is not "0.000").
fn bar_value(value: f64) -> String {
    if value == 0.0 || (1e-3..1e4).contains(&value.abs()) {
        format!("{value:.3}")
    } else {
        format!("{value:.2e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Regression: a motionless input's colour bar wrote ρ = 0.000 over its bottom label.
    #[test]
    fn rho_s_label_keeps_clear_of_the_bar_s_end_labels() {
        let (top, bottom) = (70, 650);
        assert_eq!(rho_label_top(666, top, bottom), 628);
        assert_eq!(rho_label_top(70, top, bottom), 92);
        assert_eq!(rho_label_top(300, top, bottom), 292);
        assert_eq!(rho_label_top(80, 70, 90), 92);
    }

    #[test]
    fn bar_values_too_small_for_three_decimals_keep_their_digits() {
        assert_eq!(bar_value(22.1554), "22.155");
        assert_eq!(bar_value(0.0), "0.000");
        assert_eq!(bar_value(1.234e-5), "1.23e-5");
        assert_eq!(bar_value(5.0e6), "5.00e6");
    }
}
