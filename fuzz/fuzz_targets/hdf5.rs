#![no_main]
use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let options = deformseg::io::hdf5::Hdf5Options::default();
    if let Ok(source) = deformseg::io::hdf5::read(data, &options) {
        common::read_frames(&source);
    }
});
