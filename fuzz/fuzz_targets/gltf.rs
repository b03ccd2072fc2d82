#![no_main]
use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let options = deformseg::io::gltf::GltfOptions::default();
    if let Ok(source) = deformseg::io::gltf::read(data, &options) {
        common::read_frames(&source);
    }
});
