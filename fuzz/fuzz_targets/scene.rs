//! The TOML scene file on arbitrary text: parsing and checking return, and so does building what
//! they accept (the scene lies in a folder that does not exist, so no other file is ever read);
//! every error names the scene file.
#![no_main]

use lampyr_study::scene_file::SceneFile;
use libfuzzer_sys::fuzz_target;

const PATH: &str = "/nonexistent-fuzz-folder/scene.toml";

fn named(e: lampyr::Error) {
    let message = e.to_string();
    assert!(message.starts_with(PATH), "the error does not name the scene file: {message}");
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    match SceneFile::parse(text, PATH) {
        Ok(scene) => {
            if let Err(e) = scene.build() {
                named(e);
            }
        }
        Err(e) => named(e),
    }
});
