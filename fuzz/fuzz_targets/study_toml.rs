//! Study-file reader: every family's loader on arbitrary TOML text. May return `Err`, never
//! panic or hang.
#![no_main]
use gearwhirl::config::RawStudy;
use gearwhirl::gear_pair::study::GearPairStudy;
use gearwhirl::model::bearing::finite::study::BearingStudy;
use gearwhirl::reference::kahraman_singh_study::KahramanSinghStudy;
use gearwhirl::reference::{ReferenceSource, ReferenceStudy};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let _ = gearwhirl::family::preset_of_toml(text);
    if let Ok(raw) = RawStudy::from_toml(text, "fuzz") {
        let _ = raw.validate();
    }
    let _ = GearPairStudy::load(Some(text), "fuzz", &[]);
    let _ = KahramanSinghStudy::load(Some(text), "fuzz", &[]);
    let _ = BearingStudy::load(Some(text), "fuzz", &[]);
    let _ = ReferenceStudy::load(
        ReferenceSource::File {
            text,
            source: "fuzz",
        },
        &[],
    );
});
