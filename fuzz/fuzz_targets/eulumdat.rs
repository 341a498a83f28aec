//! The EULUMDAT reader on arbitrary bytes: it returns, an error names the file and its line, and a
//! file it accepts has a finite, non-negative total flux.
#![no_main]

use lampyr::photometry::LdtFile;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    match LdtFile::parse(data, "fuzz.ldt") {
        Ok(file) => {
            let flux = file.intensities.total_flux();
            assert!(flux.is_finite() && flux >= 0.0, "total flux {flux}");
        }
        Err(e) => {
            let message = e.to_string();
            assert!(message.starts_with("fuzz.ldt:"), "the error does not name the file: {message}");
        }
    }
});
