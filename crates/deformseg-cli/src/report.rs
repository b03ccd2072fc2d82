//! The self-contained HTML report: input, parameters and timings, the Figure-2 heatmaps, a
//! timeline of the segments beside the curves of each frame's D_f to the previous frame and
//! to the reference, the table of segments, and a WebGL viewer (written here, no library)
//! that plays the animation coloured by segment or by strain.
//!
//! Everything is inline (no network): the data as JSON with base64 arrays, the heatmap as a
//! PNG data URI. Positions are quantised to 16 bits per coordinate over the bounding box, and
//! frames are subsampled evenly when the report would exceed its size limit; the report says
//! so.

use std::borrow::Cow;

use anyhow::Result;
use base64::Engine;
use base64::engine::general_purpose::STANDARD;
use deformseg::descriptor::Kind;
use deformseg::io::summary::Summary;
use deformseg::pipeline::{Analysis, Timings};
use deformseg::sequence::FrameSource;
use rayon::prelude::*;
use serde_json::json;

use crate::heatmap;

const TEMPLATE: &str = include_str!("report.html");

/// What the report shows.
pub struct ReportInput<'a> {
    pub name: &'a str,
    pub sequence: &'a dyn FrameSource,
    pub analysis: &'a Analysis,
    pub summary: &'a Summary,
    pub heatmap_title: String,
    pub max_bytes: usize,
    /// The whole method's time, for a method whose stages `analysis` does not time (the
    /// automatic one: `analysis` holds the pictures' matrices, computed after it).
    pub method_time: Option<std::time::Duration>,
}

/// The HTML text.
pub fn render(input: &ReportInput<'_>) -> Result<String> {
    let analysis = input.analysis;
    let (frame, within) = (
        analysis.frame_dissimilarity.as_ref().expect("dense path"),
        analysis.within_segment.as_ref().expect("dense path"),
    );
    let picture = heatmap::render(&heatmap::Heatmap {
        title: input.heatmap_title.clone(),
        frame_dissimilarity: frame,
        within_segment: within,
        segments: &analysis.segments,
        rho: input.summary.parameters.as_ref().map(|p| p.rho),
    });
    let layout = heatmap::layout(analysis.frames());
    let png = STANDARD.encode(picture.png()?);
    let fixed = png.len() + analysis.frames() * 64 + analysis.triangles() * 16 + 200_000;
    let (kept, notice) = kept_frames(input, fixed);
    let geometry = geometry(input.sequence, &kept)?;
    let strains = quantised_strains(analysis, &kept);
    let reference = match &input.summary.parameters {
        Some(p) => p.reference.clone(),
        None => deformseg::io::summary::ReferenceLabel::Frame(0),
    };
    let reference_frame = match reference {
        deformseg::io::summary::ReferenceLabel::Frame(i) => Some(i),
        deformseg::io::summary::ReferenceLabel::File(_) => None,
    };
    let frames = analysis.frames();
    let previous: Vec<f64> = (0..frames)
        .map(|p| if p == 0 { 0.0 } else { frame.get(p, p - 1) })
        .collect();
    let to_reference: Vec<f64> = (0..frames)
        .map(|p| reference_frame.map_or(0.0, |r| frame.get(p, r)))
        .collect();
    let t = &analysis.timings;
    let data = json!({
        "name": input.name,
        "frames": frames,
        "vertices": input.sequence.topology().vertex_count,
        "triangles": analysis.triangles(),
        "degenerate": analysis.degenerate_triangles,
        "parameters": input.summary.parameters,
        "auto": input.summary.auto,
        "strengths": input.summary.strengths,
        "timings": timings(t, input.method_time),
        "segments": input.summary.segments,
        "clips": input.summary.clips,
        "kept": kept,
        "notice": notice,
        "indices": STANDARD.encode(index_bytes(input.sequence)),
        "bounds": geometry.bounds,
        "positions": STANDARD.encode(&geometry.quantised),
        "strains": STANDARD.encode(&strains.values),
        "strainMax": strains.max,
        "previous": previous,
        "toReference": to_reference,
        "referenceFrame": reference_frame,
        "heatmap": {
            "width": picture.width,
            "height": picture.height,
            "panels": layout.panels,
            "block": layout.scale.block,
            "cell": layout.scale.cell,
        },
    });
    let data = data.to_string().replace("</", "<\\/");
    Ok(TEMPLATE
        .replace("/*DATA*/", &data)
        .replace("HEATMAP_PNG", &png)
        .replace("REPORT_TITLE", &html_escape(input.name)))
}

/// The stages' times in seconds, by name. For the automatic method they are those of the
/// matrices computed for its pictures (it has no Algorithm 1).
fn timings(t: &Timings, method_time: Option<std::time::Duration>) -> Vec<(String, f64)> {
    let stages = [
        ("reading and strain", t.strain),
        ("normalisation (eq. 1)", t.normalise),
        ("D_f (eq. 2)", t.frame_dissimilarity),
        ("D_s (eq. 3)", t.within_segment),
        ("Algorithm 1 and merge", t.segmentation),
    ];
    let (shown, prefix) = match method_time {
        Some(_) => (&stages[..4], "pictures: "),
        None => (&stages[..], ""),
    };
    let whole = method_time.map(|time| ("the method, whole".to_owned(), time.as_secs_f64()));
    whole
        .into_iter()
        .chain(
            shown
                .iter()
                .map(|(name, time)| (format!("{prefix}{name}"), time.as_secs_f64())),
        )
        .collect()
}

/// The frames to embed: all if they fit `max_bytes`, else every k-th (always the first).
fn kept_frames(input: &ReportInput<'_>, fixed: usize) -> (Vec<usize>, Option<String>) {
    let frames = input.analysis.frames();
    let vertices = input.sequence.topology().vertex_count;
    // Base64 of 16-bit positions and 8-bit strains.
    let per_frame = (vertices * 6 + input.analysis.triangles()) * 4 / 3 + 1;
    let room = input.max_bytes.saturating_sub(fixed) / per_frame;
    let quantised = "positions are quantised to 16 bits per coordinate over the bounding box";
    if room >= frames {
        return (
            (0..frames).collect(),
            Some(format!("All {frames} frames embedded; {quantised}.")),
        );
    }
    let step = frames.div_ceil(room.max(1));
    let kept: Vec<usize> = (0..frames).step_by(step).collect();
    let notice = format!(
        "The mesh is too big to embed whole under {:.0} MB: {} of {frames} frames are embedded \
         (every {step}th), and {quantised}. The viewer shows the nearest embedded frame.",
        input.max_bytes as f64 / 1e6,
        kept.len()
    );
    (kept, Some(notice))
}

struct Geometry {
    bounds: [[f64; 3]; 2],
    quantised: Vec<u8>,
}

/// The kept frames' positions as little-endian u16 per coordinate over the bounding box.
fn geometry(sequence: &dyn FrameSource, kept: &[usize]) -> Result<Geometry> {
    let frames: Vec<Cow<'_, [[f64; 3]]>> = kept
        .par_iter()
        .map(|&i| sequence.frame(i))
        .collect::<deformseg::Result<_>>()?;
    let mut low = [f64::INFINITY; 3];
    let mut high = [f64::NEG_INFINITY; 3];
    for frame in &frames {
        for p in frame.iter() {
            for k in 0..3 {
                low[k] = low[k].min(p[k]);
                high[k] = high[k].max(p[k]);
            }
        }
    }
    let span: Vec<f64> = (0..3).map(|k| (high[k] - low[k]).max(1e-12)).collect();
    let mut quantised = Vec::with_capacity(frames.len() * sequence.topology().vertex_count * 6);
    for frame in &frames {
        for p in frame.iter() {
            for k in 0..3 {
                let q = ((p[k] - low[k]) / span[k] * 65535.0).round() as u16;
                quantised.extend_from_slice(&q.to_le_bytes());
            }
        }
    }
    Ok(Geometry {
        bounds: [low, high],
        quantised,
    })
}

fn index_bytes(sequence: &dyn FrameSource) -> Vec<u8> {
    sequence
        .topology()
        .triangles
        .iter()
        .flat_map(|t| t.iter().flat_map(|i| i.to_le_bytes()))
        .collect()
}

struct Strains {
    values: Vec<u8>,
    max: f64,
}

/// The descriptor's first kind on the kept frames, one size per triangle (the strain, or
/// the rotation's angle: [`deformseg::descriptor::Kind::magnitudes`]), scaled to 0–255 by
/// the largest (99th percentile).
fn quantised_strains(analysis: &Analysis, kept: &[usize]) -> Strains {
    let strains = analysis
        .strains
        .as_ref()
        .expect("the report asks the analysis to keep its strains");
    let kind = analysis
        .sigmas
        .first()
        .map_or(Kind::Strain, |&(kind, _)| kind);
    let run = analysis.triangles() * kind.values_per_triangle();
    let sizes = |f: usize| kind.magnitudes(&strains.frame(f)[..run]);
    let mut sample: Vec<f64> = (0..strains.frames())
        .flat_map(sizes)
        .step_by(7)
        .map(f64::from)
        .collect();
    sample.sort_by(f64::total_cmp);
    let max = sample
        .get(sample.len() * 99 / 100)
        .copied()
        .unwrap_or(1.0)
        .max(1e-9);
    let values = kept
        .iter()
        .flat_map(|&f| sizes(f))
        .map(|s| ((f64::from(s) / max).clamp(0.0, 1.0) * 255.0).round() as u8)
        .collect();
    Strains { values, max }
}

fn html_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
