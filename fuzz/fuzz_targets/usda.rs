#![no_main]
//! USD's text layers (`.usda`), read through openusd and deformseg's USD reader. A stage is
//! opened from a path (its layers name each other by relative paths), so each input is
//! written to a file first. Binary `.usdc` is left out: openusd 0.6 trusts a corrupt file's
//! element counts and aborts on the allocation (docs/method.md, "USD").
use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let directory =
        std::env::temp_dir().join(format!("deformseg-fuzz-usda-{}", std::process::id()));
    std::fs::create_dir_all(&directory).unwrap();
    let path = directory.join("input.usda");
    std::fs::write(&path, data).unwrap();
    if let Ok(source) = deformseg::io::usd::open(&path, &Default::default()) {
        common::read_frames(&source);
    }
});
