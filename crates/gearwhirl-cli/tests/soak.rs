//! Hardening of interrupted sweeps (issue 9): a kill-and-resume soak, damaged point files and
//! an output folder that fills up or turns read-only in the middle of a sweep.
//!
//! Oracle of every test: an uninterrupted run of the same sweep. The data files (CSV, NPY,
//! figures) must equal its bytes, the point JSONs and the manifest its content but for the
//! wall times (and the manifest's command line). The assertions do not depend on where a kill
//! lands, and the kill moments follow observed progress (point files), so the tests pass
//! under any machine load.

mod common;

use common::{bin, json_content, s};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn tmp(name: &str) -> PathBuf {
    common::tmp("soak", name)
}

/// Number of sweep values (the brief's 12-point speed sweep).
const STEPS: usize = 12;

/// The sweep: 12 fresh-start points of the speed ratio s, with short runs (a point takes
/// a fraction of a second, so a kill can land before, between and after points).
fn sweep_args(out: &Path) -> Vec<String> {
    let mut a: Vec<String> = [
        "bifurcation",
        "--param",
        "s",
        "--from",
        "0.5",
        "--to",
        "2",
        "--steps",
        "12",
        "--set",
        "integration.transient_revolutions=30",
        "--set",
        "integration.recorded_revolutions=10",
        "--out",
    ]
    .iter()
    .map(|x| x.to_string())
    .collect();
    a.push(s(out).to_string());
    a
}

fn points_dir(out: &Path) -> PathBuf {
    out.join("points").join("bifurcation-s")
}

/// Complete point files (not the temporary files of a write in progress).
fn point_files(out: &Path) -> usize {
    std::fs::read_dir(points_dir(out))
        .map(|d| {
            d.filter_map(Result::ok)
                .filter(|e| {
                    let n = e.file_name();
                    let n = n.to_string_lossy();
                    n.starts_with("fresh-") && n.ends_with(".json")
                })
                .count()
        })
        .unwrap_or(0)
}

fn run_to_end(out: &Path, resume: bool) -> Output {
    let mut c = bin();
    c.args(sweep_args(out));
    if resume {
        c.arg("--resume");
    }
    c.output().expect("binary runs")
}

fn assert_ok(o: &Output, what: &str) {
    assert_eq!(
        o.status.code(),
        Some(0),
        "{what}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// `got` equals the uninterrupted `whole` ([`common::assert_same_output`]), with at least the
/// CSV and the NPY compared byte for byte. Returns the number of files so compared.
fn assert_same_output(whole: &Path, got: &Path) -> usize {
    let bytes = common::assert_same_output(whole, got);
    assert!(
        bytes >= 2,
        "CSV and NPY compared byte for byte ({bytes} files)"
    );
    bytes
}

/// The uninterrupted reference run, computed once per test binary.
fn whole() -> &'static Path {
    static WHOLE: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    WHOLE.get_or_init(|| {
        let out = tmp("whole");
        assert_ok(&run_to_end(&out, false), "uninterrupted run");
        assert_eq!(point_files(&out), STEPS);
        out
    })
}

/// A fixed-seed pseudo-random generator (SplitMix64): the same kill plan on every run.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
}

/// Longest a single run may take before the test gives up (a hang, not a slow machine).
const RUN_DEADLINE: Duration = Duration::from_secs(300);

/// Kills wanted in a row.
const KILLS: usize = 10;

/// Soak: the 12-point sweep is started, SIGKILLed, resumed with `--resume` and killed again,
/// ten kills in a row, then resumed to the end. Each kill waits until `d` more point files
/// than at the start of that run exist (`d` = 0, 1 or 2, from a fixed seed), then a further
/// 0–79 ms, so kills land before the first point, between points, in the middle of a point
/// file's write and in the final writing of the data files, whatever the machine's load. A
/// run that finishes before its kill moment simply counts as a resume and is started again
/// (the next kill then lands in a resumed run's re-reading and writing).
/// Oracle: the uninterrupted run; tolerance: none (bytes of data files, JSON content of
/// point files and manifest but for wall times).
#[test]
fn killed_and_resumed_ten_times_equals_the_uninterrupted_run() {
    let whole = whole();
    let out = tmp("soak");
    let mut rng = SplitMix(0x5eed_0009);
    let (mut kills, mut finished_early, mut starts) = (0, 0, 0);
    let mut plan = Vec::new();
    while kills < KILLS {
        starts += 1;
        assert!(starts <= 100, "no ten kills in 100 starts: {plan:?}");
        let before = point_files(&out);
        let more = match rng.below(4) {
            0 => 0,
            1 | 2 => 1,
            _ => 2,
        };
        let target = (before + more).min(STEPS);
        let delay = Duration::from_millis(rng.below(80));
        let mut c = bin();
        c.args(sweep_args(&out))
            .stdout(Stdio::null())
            .stderr(Stdio::null());
        if starts > 1 {
            c.arg("--resume");
        }
        let mut child = c.spawn().expect("binary starts");
        let started = Instant::now();
        let mut reached: Option<Instant> = None;
        let exited = loop {
            if let Some(status) = child.try_wait().unwrap() {
                break Some(status);
            }
            if reached.is_none() && point_files(&out) >= target {
                reached = Some(Instant::now());
            }
            if reached.is_some_and(|t| t.elapsed() >= delay) {
                break None;
            }
            assert!(started.elapsed() < RUN_DEADLINE, "run {starts} hangs");
            std::thread::sleep(Duration::from_millis(2));
        };
        match exited {
            Some(status) => {
                assert!(status.success(), "run {starts} failed: {status}");
                finished_early += 1;
                plan.push(format!("finished({before}->{})", point_files(&out)));
            }
            None => {
                child.kill().expect("SIGKILL");
                child.wait().unwrap();
                kills += 1;
                plan.push(format!("kill({before}->{})", point_files(&out)));
            }
        }
    }
    assert_ok(&run_to_end(&out, true), "final resume");
    let bytes = assert_same_output(whole, &out);
    eprintln!(
        "soak: {kills} kills, {finished_early} runs finished before their kill, {starts} starts, \
         {bytes} files byte-identical; plan {plan:?}"
    );
}

/// A point file truncated or garbled (as by a crash mid-write, or a file copied half-way),
/// one holding another point and a stale temporary file of a killed write are detected on
/// `--resume`: the points are recomputed (never read as data) and the temporary file is
/// removed. Oracle: the uninterrupted run, as in the soak test.
#[test]
fn damaged_point_files_are_recomputed_on_resume() {
    let whole = whole();
    let out = tmp("damaged");
    assert_ok(&run_to_end(&out, false), "first run");
    let pd = points_dir(&out);
    let p = |i: usize| pd.join(format!("fresh-{i:05}.json"));
    // Truncated half-way.
    let full = std::fs::read(p(3)).unwrap();
    std::fs::write(p(3), &full[..full.len() / 2]).unwrap();
    // Garbled: a valid start, then noise.
    std::fs::write(p(5), b"{\"index\":5,\"value\":0.\x00\x17garbage").unwrap();
    // Empty (a crash between create and write of a non-atomic writer).
    std::fs::write(p(7), b"").unwrap();
    // Another point's complete file under this point's name.
    std::fs::copy(p(8), p(9)).unwrap();
    // A stale temporary file of a killed write.
    std::fs::write(pd.join(".fresh-00010.json.tmp-99999"), b"{\"ind").unwrap();
    std::fs::write(out.join(".bifurcation-s.csv.tmp-99999"), b"s,x").unwrap();
    // The `--out` write probe of a run killed between its create and remove.
    std::fs::write(out.join(".gearwhirl-write-probe-99999"), b"").unwrap();
    let o = run_to_end(&out, true);
    assert_ok(&o, "resume");
    assert_same_output(whole, &out);
}

/// A tmpfs mounted for one test (needs root with CAP_SYS_ADMIN: `mount -t tmpfs`), unmounted
/// on drop. `None` when mounting is not possible here.
struct Tmpfs(PathBuf);

impl Tmpfs {
    fn mount(name: &str, size: &str) -> Option<Tmpfs> {
        let dir = tmp(name);
        let ok = Command::new("mount")
            .args([
                "-t",
                "tmpfs",
                "-o",
                &format!("size={size}"),
                "tmpfs",
                s(&dir),
            ])
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|st| st.success());
        ok.then_some(Tmpfs(dir))
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg("-l").arg(&self.0).status();
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Starts the sweep into `out`, waits for `k` point files, calls `break_it`, and returns the
/// run's output (it must fail) together with the point files saved before the break.
fn break_mid_run(out: &Path, k: usize, break_it: impl FnOnce()) -> Output {
    let child = bin()
        .args(sweep_args(out))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("binary starts");
    let started = Instant::now();
    while point_files(out) < k {
        assert!(started.elapsed() < RUN_DEADLINE, "no {k} points");
        std::thread::sleep(Duration::from_millis(2));
    }
    break_it();
    child.wait_with_output().unwrap()
}

/// After a failed run: exit code 1, an error naming a file in the point folder and the
/// system's reason, and every point file still there equal to the uninterrupted run's.
fn assert_failed_cleanly(o: &Output, out: &Path, reason: &str, at_least: usize) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "exit 1 on a failed save: {err}");
    let pd = points_dir(out);
    assert!(
        err.contains(s(&pd)) && err.contains(reason),
        "the error names the file and says {reason:?}: {err}"
    );
    assert!(
        err.contains("--resume"),
        "the error says how to go on: {err}"
    );
    let kept = point_files(out);
    assert!(kept >= at_least && kept < STEPS, "{kept} points kept");
    for e in std::fs::read_dir(&pd).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_str().unwrap().to_string();
        if name.starts_with("fresh-") {
            let reference = points_dir(whole()).join(&name);
            assert_eq!(json_content(&p), json_content(&reference), "{name} intact");
        }
    }
}

/// Full disk: the output folder is a 4 MiB tmpfs filled to the last byte after 3 points.
/// The sweep stops at the next failed save with exit 1 and an error naming the point file and
/// "No space left on device", the earlier points are intact, and after space is freed
/// `--resume` finishes with the uninterrupted run's result. Oracle: the uninterrupted run.
/// Skipped (with a message) where a tmpfs cannot be mounted (not root): then the same
/// behaviour is covered only by the read-only case's documentation in docs/validation.md.
#[test]
fn full_disk_stops_the_sweep_with_the_path_and_keeps_earlier_points() {
    let whole = whole();
    let Some(fs) = Tmpfs::mount("full", "4m") else {
        eprintln!("skipped: cannot mount a tmpfs here (needs root)");
        return;
    };
    let out = fs.0.join("out");
    let filler = fs.0.join("filler");
    let o = break_mid_run(&out, 3, || {
        use std::io::Write;
        let mut f = std::fs::File::create(&filler).unwrap();
        let block = vec![0u8; 4096];
        while f.write_all(&block).is_ok() {}
        while f.write_all(&[0]).is_ok() {}
        let _ = f.sync_all();
    });
    assert_failed_cleanly(&o, &out, "No space left on device", 3);
    std::fs::remove_file(&filler).unwrap();
    assert_ok(&run_to_end(&out, true), "resume after freeing space");
    assert_same_output(whole, &out);
}

/// Unwritable output folder: the tmpfs holding it is remounted read-only after 3 points (as
/// root, `chmod` would not stop the writes). Exit 1, an error naming the point file and
/// "Read-only file system", earlier points intact; after remounting read-write, `--resume`
/// finishes with the uninterrupted run's result. Skipped where a tmpfs cannot be mounted.
#[test]
fn read_only_output_stops_the_sweep_with_the_path_and_keeps_earlier_points() {
    let whole = whole();
    let Some(fs) = Tmpfs::mount("readonly", "16m") else {
        eprintln!("skipped: cannot mount a tmpfs here (needs root)");
        return;
    };
    let out = fs.0.join("out");
    let remount = |how: &str| {
        // A remount fails (busy) while a file is open for writing: retry briefly.
        for _ in 0..500 {
            let ok = Command::new("mount")
                .args(["-o", &format!("remount,{how}"), s(&fs.0)])
                .stderr(Stdio::null())
                .status()
                .is_ok_and(|st| st.success());
            if ok {
                return;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        panic!("cannot remount {how}");
    };
    let o = break_mid_run(&out, 3, || remount("ro"));
    assert_failed_cleanly(&o, &out, "Read-only file system", 3);
    remount("rw");
    assert_ok(
        &run_to_end(&out, true),
        "resume after remounting read-write",
    );
    assert_same_output(whole, &out);
}
