//! NPY series reader ([`gearwhirl::io::parse_series`] on bytes that start with the NPY
//! magic, prepended here so every input reaches the NPY parser). The first byte picks the
//! `--column` (none or an index); the rest follows the magic. May return `Err`, never panic
//! or hang.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&pick, body)) = data.split_first() else {
        return;
    };
    let mut bytes = b"\x93NUMPY".to_vec();
    // Inputs that already carry the magic (seeds from real files) are taken as they are.
    bytes.extend_from_slice(body.strip_prefix(b"\x93NUMPY").unwrap_or(body));
    let index = (pick % 4).to_string();
    let column = if pick % 2 == 0 {
        None
    } else {
        Some(index.as_str())
    };
    let _ = gearwhirl::io::parse_series(&bytes, column, "fuzz");
});
