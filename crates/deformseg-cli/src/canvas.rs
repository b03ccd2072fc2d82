//! A small RGB raster with rectangles, lines and text, written as PNG.
//!
//! Text is DejaVu Sans (Bitstream Vera licence, `assets/DejaVuSans-LICENSE.txt`), compiled
//! into the binary with `include_bytes!` and drawn anti-aliased by `ab_glyph`: nothing
//! depends on fontconfig or a system font, and the paper's symbols (θ₁, ρ, D_f, D_s) are
//! real glyphs. (The 8 × 8 bitmap font before it read as a 1980s terminal.)

use std::sync::OnceLock;

use ab_glyph::{Font, FontRef, ScaleFont, point};
use anyhow::{Context, Result};

/// The embedded font, parsed once.
fn font() -> &'static FontRef<'static> {
    static FONT: OnceLock<FontRef<'static>> = OnceLock::new();
    FONT.get_or_init(|| {
        FontRef::try_from_slice(include_bytes!("../assets/DejaVuSans.ttf"))
            .expect("the embedded font parses")
    })
}

/// The font size for a text `scale` (the old bitmap font's multiple of 8 pixels): its
/// capitals come out about as tall as the bitmap glyphs were.
fn text_size(scale: usize) -> f32 {
    9.5 * scale as f32 + 2.0
}

/// The characters of `text` with whether each is a subscript (`_` before it).
fn runs(text: &str) -> impl Iterator<Item = (char, bool)> + '_ {
    let mut chars = text.chars();
    std::iter::from_fn(move || match chars.next()? {
        '_' => chars.next().map(|c| (c, true)),
        c => Some((c, false)),
    })
}

/// An RGB colour.
pub type Rgb = [u8; 3];

/// Width × height pixels, row-major RGB.
pub struct Canvas {
    pub width: usize,
    pub height: usize,
    pixels: Vec<u8>,
}

impl Canvas {
    pub fn new(width: usize, height: usize, background: Rgb) -> Self {
        let mut pixels = Vec::with_capacity(width * height * 3);
        for _ in 0..width * height {
            pixels.extend_from_slice(&background);
        }
        Self {
            width,
            height,
            pixels,
        }
    }

    pub fn set(&mut self, x: usize, y: usize, colour: Rgb) {
        if x < self.width && y < self.height {
            let i = (y * self.width + x) * 3;
            self.pixels[i..i + 3].copy_from_slice(&colour);
        }
    }

    pub fn fill_rect(&mut self, x: usize, y: usize, w: usize, h: usize, colour: Rgb) {
        for yy in y..(y + h).min(self.height) {
            for xx in x..(x + w).min(self.width) {
                self.set(xx, yy, colour);
            }
        }
    }

    /// The outline of a rectangle, `thickness` pixels wide, inside its bounds.
    pub fn outline(
        &mut self,
        x: usize,
        y: usize,
        w: usize,
        h: usize,
        thickness: usize,
        colour: Rgb,
    ) {
        let t = thickness.min(w.div_ceil(2)).min(h.div_ceil(2)).max(1);
        self.fill_rect(x, y, w, t, colour);
        self.fill_rect(x, (y + h).saturating_sub(t), w, t, colour);
        self.fill_rect(x, y, t, h, colour);
        self.fill_rect((x + w).saturating_sub(t), y, t, h, colour);
    }

    /// Text with its top-left corner at (x, y), `scale` × 8 pixels high (as the bitmap font
    /// it replaced was), anti-aliased. `_` before a character sets that character as a
    /// subscript (`D_f`, `D_s`), so the paper's symbols read as in the paper.
    pub fn text(&mut self, x: usize, y: usize, text: &str, scale: usize, colour: Rgb) {
        let font = font();
        let size = text_size(scale);
        let scaled = font.as_scaled(size);
        let mut caret = x as f32;
        let baseline = y as f32 + scaled.ascent();
        for (c, subscript) in runs(text) {
            let (run_size, drop) = if subscript {
                (size * 0.7, size * 0.22)
            } else {
                (size, 0.0)
            };
            let run = font.as_scaled(run_size);
            let mut glyph = run.scaled_glyph(c);
            let advance = run.h_advance(glyph.id);
            glyph.position = point(caret, baseline + drop);
            if let Some(outline) = font.outline_glyph(glyph) {
                let bounds = outline.px_bounds();
                outline.draw(|gx, gy, coverage| {
                    let px = bounds.min.x as i64 + i64::from(gx);
                    let py = bounds.min.y as i64 + i64::from(gy);
                    if px >= 0 && py >= 0 {
                        self.blend(px as usize, py as usize, colour, coverage);
                    }
                });
            }
            caret += advance;
        }
    }

    /// Mixes `colour` into the pixel at (x, y) by `coverage` in [0, 1].
    fn blend(&mut self, x: usize, y: usize, colour: Rgb, coverage: f32) {
        if x >= self.width || y >= self.height {
            return;
        }
        let i = (y * self.width + x) * 3;
        let alpha = coverage.clamp(0.0, 1.0);
        for (pixel, &ink) in self.pixels[i..i + 3].iter_mut().zip(&colour) {
            let mixed = f32::from(*pixel) * (1.0 - alpha) + f32::from(ink) * alpha;
            *pixel = mixed.round() as u8;
        }
    }

    /// Width in pixels of `text` at `scale`.
    pub fn text_width(text: &str, scale: usize) -> usize {
        let font = font();
        let size = text_size(scale);
        let width: f32 = runs(text)
            .map(|(c, subscript)| {
                let run = font.as_scaled(if subscript { size * 0.7 } else { size });
                run.h_advance(run.glyph_id(c))
            })
            .sum();
        width.ceil() as usize
    }

    /// The image as PNG bytes.
    pub fn png(&self) -> Result<Vec<u8>> {
        let mut bytes = Vec::new();
        {
            let mut encoder = png::Encoder::new(&mut bytes, self.width as u32, self.height as u32);
            encoder.set_color(png::ColorType::Rgb);
            encoder.set_depth(png::BitDepth::Eight);
            let mut writer = encoder.write_header().context("cannot encode PNG")?;
            writer
                .write_image_data(&self.pixels)
                .context("cannot encode PNG")?;
        }
        Ok(bytes)
    }
}

/// Viridis, from dark blue (0) through green to yellow (1): perceptually uniform and
/// readable in grey. A degree-6 polynomial fit of the matplotlib table.
pub fn viridis(t: f64) -> Rgb {
    const C: [[f64; 3]; 7] = [
        [
            0.277_727_327_223_417_7,
            0.005_407_344_544_966_578,
            0.334_099_805_335_306_1,
        ],
        [
            0.105_093_043_108_577_4,
            1.404_613_529_898_575,
            1.384_590_162_594_685,
        ],
        [
            -0.330_861_828_725_556_3,
            0.214_847_559_468_213,
            0.095_095_163_028_236_59,
        ],
        [
            -4.634_230_498_983_486,
            -5.799_100_973_351_585,
            -19.332_440_956_279_87,
        ],
        [
            6.228_269_936_347_081,
            14.179_933_366_805_09,
            56.690_552_600_681_05,
        ],
        [
            4.776_384_997_670_288,
            -13.745_145_377_746_01,
            -65.353_032_633_372_34,
        ],
        [
            -5.435_455_855_934_631,
            4.645_852_612_178_535,
            26.312_435_249_583_2,
        ],
    ];
    let t = t.clamp(0.0, 1.0);
    std::array::from_fn(|k| {
        let v = C.iter().rev().fold(0.0, |acc, c| acc * t + c[k]);
        (v.clamp(0.0, 1.0) * 255.0).round() as u8
    })
}
