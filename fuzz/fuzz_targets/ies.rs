//! The IES LM-63 reader on arbitrary bytes: it returns, an error names the file and its line, and a
//! file it accepts has a finite, non-negative total flux.
#![no_main]

use lampyr::photometry::IesFile;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    match IesFile::parse(data, "fuzz.ies") {
        Ok(file) => {
            let flux = file.distribution.total_flux();
            assert!(flux.is_finite() && flux >= 0.0, "total flux {flux}");
            let luminaire = file.luminaire_distribution().total_flux();
            assert!(!luminaire.is_nan(), "luminaire flux {luminaire}");
        }
        Err(e) => {
            let message = e.to_string();
            assert!(message.starts_with("fuzz.ies:"), "the error does not name the file: {message}");
        }
    }
});
