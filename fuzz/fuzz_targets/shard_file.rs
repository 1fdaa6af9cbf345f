//! Shard reader: `--shard K/N` ([`Shard::parse`], then what a shard does with it) and a shard
//! result file (JSON, as `gearwhirl merge` reads it, then its consistency check). May return
//! `Err`, never panic or hang.
#![no_main]
use gearwhirl::runner::shard::{check_shards, ShardFile, SHARD_FORMAT};
use gearwhirl::runner::Shard;
use libfuzzer_sys::fuzz_target;
use std::path::PathBuf;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(shard) = Shard::parse(text) {
        let _ = shard.file_name();
        let _ = shard.to_string();
        let _ = shard.owns(7);
        let _ = shard.indices(64);
    }
    if let Ok(file) = serde_json::from_str::<ShardFile>(text) {
        if file.format == SHARD_FORMAT {
            let _ = check_shards(&[(PathBuf::from("fuzz.json"), file)]);
        }
    }
});
