//! The `--set KEY=VALUE` path: the input is one override per line, split as the CLI splits
//! them ([`Request::set_pairs`]), parsed ([`parse_set_value`]) and applied to each family's
//! default study, which is then validated. May return `Err`, never panic or hang.
#![no_main]
use gearwhirl::config::{parse_set_value, RawStudy};
use gearwhirl::gear_pair::study::GearPairStudy;
use gearwhirl::model::bearing::finite::study::BearingStudy;
use gearwhirl::reference::kahraman_singh_study::KahramanSinghStudy;
use gearwhirl::reference::{ReferenceSource, ReferenceStudy};
use gearwhirl::runner::Request;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let sets: Vec<String> = text.lines().take(8).map(str::to_string).collect();
    for s in &sets {
        let _ = parse_set_value(s);
    }
    let request = Request {
        sets,
        ..Request::default()
    };
    let Ok(pairs) = request.set_pairs() else {
        return;
    };
    if let Ok(raw) = RawStudy::minimal().with_sets(&pairs) {
        let _ = raw.validate();
    }
    let _ = GearPairStudy::load(None, "fuzz", &pairs);
    let _ = KahramanSinghStudy::load(None, "fuzz", &pairs);
    let _ = BearingStudy::load(None, "fuzz", &pairs);
    let _ = ReferenceStudy::load(ReferenceSource::Preset("lorenz"), &pairs);
});
