//! The OBJ reader on arbitrary bytes.
#![no_main]

mod common;

use lampyr::io::Format;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| common::check_mesh("fuzz.obj", Format::Obj, data));
