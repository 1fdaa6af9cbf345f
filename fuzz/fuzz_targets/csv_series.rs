//! CSV series reader ([`gearwhirl::io::parse_series`] on text). The first byte picks the
//! `--column` (none, an index, or a name); the rest is the file. May return `Err`, never
//! panic or hang.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&pick, body)) = data.split_first() else {
        return;
    };
    let index = (pick % 4).to_string();
    let column = match pick % 8 {
        0..=3 => None,
        4 => Some("x"),
        _ => Some(index.as_str()),
    };
    let _ = gearwhirl::io::parse_series(body, column, "fuzz");
});
