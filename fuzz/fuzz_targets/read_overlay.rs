//! Any bytes given to an overlay reader give values or an error, never a panic. The first byte
//! chooses the format.
#![no_main]

use koebe_mesh::io::{read_overlay_from_bytes, OverlayFormat};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&choice, rest)) = data.split_first() else {
        return;
    };
    let format = match choice % 3 {
        0 => OverlayFormat::Text,
        1 => OverlayFormat::FreeSurferCurv,
        _ => OverlayFormat::Gifti,
    };
    let _ = read_overlay_from_bytes(rest, format);
});
