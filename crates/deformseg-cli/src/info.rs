//! `deformseg info`.

use anyhow::Result;
use deformseg::io::input_info::{InputInfo, describe};

use crate::args::InfoArgs;
use crate::progress::{Bars, Observed};
use crate::segment::open_input;

pub fn run(args: &InfoArgs) -> Result<()> {
    let mut input = open_input(&args.input.inputs, &args.input.reading)?;
    input = Observed::wrap_input(input, "reading", &Bars::new(!args.json));
    let info = describe(&input)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&info)?);
    } else {
        print!("{}", text(&info));
    }
    Ok(())
}

fn text(info: &InputInfo) -> String {
    let mut out = format!("format: {}\n", info.format.name());
    out += &format!("frames: {}\n", info.frames);
    out += &format!("vertices: {}\n", info.vertices);
    out += &format!(
        "triangles: {}{}\n",
        info.triangles,
        if info.triangles == 0 {
            " (give --topology MESH for the triangles)"
        } else {
            ""
        }
    );
    out += &format!("degenerate triangles: {}\n", info.degenerate_triangles);
    if let (Some(rate), Some(duration)) = (info.frame_rate, info.duration) {
        out += &format!("frame rate: {rate} fps\nduration: {duration:.4} s\n");
    }
    let [low, high] = info.bounding_box;
    out += &format!(
        "bounding box: ({:.6}, {:.6}, {:.6}) to ({:.6}, {:.6}, {:.6})\n",
        low[0], low[1], low[2], high[0], high[1], high[2]
    );
    if !info.clips.is_empty() {
        out += &format!("clips: {}\n", info.clips.len());
        for clip in &info.clips {
            out += &format!("  {}: frames {}..={}\n", clip.name, clip.first, clip.last);
        }
    }
    for notice in &info.notices {
        out += &format!("note: {notice}\n");
    }
    out
}
