//! A small PNG of the mean F1 as a step function of θ1, for `deformseg fit-theta --plot`.

use crate::canvas::{Canvas, Rgb};

const WIDTH: usize = 720;
const HEIGHT: usize = 360;
const LEFT: usize = 80;
const TOP: usize = 50;
const PLOT_W: usize = 600;
const PLOT_H: usize = 240;
const INK: Rgb = [30, 30, 30];
const LINE: Rgb = [46, 134, 171];
const BEST: Rgb = [255, 214, 120];

/// The curve (low, high, F1) over θ1 in (0, 1], the best interval shaded.
pub fn render(curve: &[(f64, f64, f64)], best: (f64, f64), title: &str) -> Canvas {
    let mut canvas = Canvas::new(WIDTH, HEIGHT, [255, 255, 255]);
    canvas.text(LEFT, 14, title, 2, INK);
    let x = |theta: f64| LEFT + (theta.clamp(0.0, 1.0) * PLOT_W as f64).round() as usize;
    let y = |f1: f64| TOP + ((1.0 - f1.clamp(0.0, 1.0)) * PLOT_H as f64).round() as usize;
    canvas.fill_rect(x(best.0), TOP, (x(best.1) - x(best.0)).max(2), PLOT_H, BEST);
    for &(low, high, f1) in curve {
        canvas.fill_rect(
            x(low),
            y(f1).saturating_sub(1),
            (x(high) - x(low)).max(1),
            3,
            LINE,
        );
    }
    for pair in curve.windows(2) {
        let (a, b) = (y(pair[0].2), y(pair[1].2));
        canvas.fill_rect(x(pair[0].1), a.min(b), 2, a.abs_diff(b) + 1, LINE);
    }
    canvas.fill_rect(LEFT, TOP + PLOT_H, PLOT_W, 1, INK);
    canvas.fill_rect(LEFT, TOP, 1, PLOT_H, INK);
    for tick in 0..=5 {
        let theta = tick as f64 / 5.0;
        let label = format!("{theta:.1}");
        canvas.fill_rect(x(theta), TOP + PLOT_H, 1, 6, INK);
        canvas.text(
            x(theta).saturating_sub(12),
            TOP + PLOT_H + 10,
            &label,
            1,
            INK,
        );
        canvas.fill_rect(LEFT - 6, y(theta), 6, 1, INK);
        canvas.text(LEFT - 40, y(theta).saturating_sub(4), &label, 1, INK);
    }
    canvas.text(LEFT + PLOT_W / 2 - 24, TOP + PLOT_H + 30, "θ₁", 2, INK);
    canvas.text(8, TOP + PLOT_H / 2 - 8, "F1", 2, INK);
    canvas
}
