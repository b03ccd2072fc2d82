#![no_main]
use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    if let Ok(source) = deformseg::io::alembic::read(data, &Default::default()) {
        common::read_frames(&source);
    }
});
