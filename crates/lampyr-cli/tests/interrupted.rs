//! A `lampyr run` stopped part-way (SIGKILL, or SIGINT as Ctrl-C sends) leaves no half-written file:
//! every file under a real name is the complete file of an uninterrupted run, byte for byte; what
//! else is left has a temporary name (`.NAME.PID-N.partial`), and the next run into the folder
//! removes it. `report.json`, written last, is there only when the run finished writing.
#![cfg(unix)]

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use lampyr::io::atomic::parse_temporary_name;

/// A globe lamp and three receivers, every output on: 14 files, written in about a third of a
/// second after about a second of computing.
const SCENE: &str = r#"
[[surface]]
name = "lamp"
generator = { kind = "globe", diameter_mm = 60, base = false, segments_along = 4 }
emit = { flux_lm = 800 }

[[receiver]]
name = "floor"
kind = "grid"
centre_m = [0, 0, -1]
size_m = [2, 2]
cells = [6, 6]

[[receiver]]
name = "wall-a"
kind = "grid"
centre_m = [1, 0, 0]
normal = [-1, 0, 0]
u_axis = [0, 1, 0]
size_m = [2, 2]
cells = [6, 6]

[[receiver]]
name = "wall-b"
kind = "grid"
centre_m = [-1, 0, 0]
normal = [1, 0, 0]
u_axis = [0, 1, 0]
size_m = [2, 2]
cells = [6, 6]

[analysis]
self_interception = false
intensity = true
c_step_deg = 30
gamma_step_deg = 10
photometric_distance = false

[output]
report = true
ies = true
ldt = true
png = true
csv = true
ply = true
"#;

fn start(dir: &Path, out: &str) -> Child {
    Command::new(env!("CARGO_BIN_EXE_lampyr"))
        .args(["run", "scene.toml", "--out", out])
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("the binary starts")
}

/// The files of a folder by name, with their bytes.
fn files(folder: &Path) -> BTreeMap<String, Vec<u8>> {
    let Ok(entries) = std::fs::read_dir(folder) else { return BTreeMap::new() };
    entries
        .map(|e| {
            let e = e.unwrap();
            (e.file_name().into_string().unwrap(), std::fs::read(e.path()).unwrap_or_default())
        })
        .collect()
}

/// Whether `bytes` are the complete file `name` of the uninterrupted run: the same bytes, or for
/// `report.json` (which holds timings) the same JSON but for `timings_s`.
fn is_complete(name: &str, bytes: &[u8], reference: &BTreeMap<String, Vec<u8>>) -> bool {
    let Some(want) = reference.get(name) else { return false };
    if name == "report.html" {
        // The page gives the computing time, which differs from run to run.
        let without_time = |b: &[u8]| {
            let text = String::from_utf8_lossy(b).to_string();
            let at = text.find("computing time</th><td>")?;
            let end = at + text[at..].find("</td>")?;
            Some(format!("{}{}", &text[..at], &text[end..]))
        };
        return without_time(bytes).is_some() && without_time(bytes) == without_time(want);
    }
    if name != "report.json" {
        return bytes == want;
    }
    let without_timings = |b: &[u8]| {
        let mut v: serde_json::Value = serde_json::from_slice(b).ok()?;
        v.as_object_mut()?.remove("timings_s")?;
        Some(v)
    };
    without_timings(bytes).is_some_and(|v| Some(v) == without_timings(want))
}

/// How a stopped run left its folder.
struct Stopped {
    /// The run was still going when it was signalled.
    signalled_while_running: bool,
    /// Files under real names, and temporary files.
    complete: usize,
    temporary: Vec<String>,
}

/// Runs into `out`, stops the run with `signal` once the folder holds `entries` names (real or
/// temporary), and checks what is left against `reference`.
fn stop_and_check(
    dir: &Path,
    out: &str,
    entries: usize,
    signal: &str,
    reference: &BTreeMap<String, Vec<u8>>,
) -> Stopped {
    let folder = dir.join(out);
    let mut child = start(dir, out);
    let deadline = Instant::now() + Duration::from_secs(120);
    let mut signalled_while_running = false;
    loop {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        let seen = std::fs::read_dir(&folder).map(|d| d.count()).unwrap_or(0);
        if seen >= entries || Instant::now() > deadline {
            let status = Command::new("kill").args([signal, &child.id().to_string()]).status().unwrap();
            signalled_while_running = status.success();
            break;
        }
        std::thread::sleep(Duration::from_micros(200));
    }
    child.wait().unwrap();
    let mut stopped = Stopped { signalled_while_running, complete: 0, temporary: Vec::new() };
    for (name, bytes) in files(&folder) {
        if let Some((file, _)) = parse_temporary_name(&name) {
            assert!(reference.contains_key(file), "{out}: temporary {name} of a file the run does not write");
            stopped.temporary.push(name);
            continue;
        }
        let want = reference.get(&name).map_or(0, Vec::len);
        assert!(
            is_complete(&name, &bytes, reference),
            "{out}: {name} ({} bytes) is not the complete file ({want} bytes)",
            bytes.len()
        );
        stopped.complete += 1;
    }
    if stopped.signalled_while_running {
        assert!(
            !folder.join("report.json").exists() || stopped.complete == reference.len(),
            "{out}: report.json of an unfinished run"
        );
    }
    stopped
}

#[test]
fn killed_runs_leave_only_complete_files_and_clearly_temporary_ones() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scene.toml"), SCENE).unwrap();
    let status = start(dir.path(), "reference").wait().unwrap();
    assert!(status.success());
    let reference = files(&dir.path().join("reference"));
    assert_eq!(reference.len(), 20, "{:?}", reference.keys());
    assert!(reference.keys().all(|n| parse_temporary_name(n).is_none()));

    // Stop runs as their folders fill: after the first name appears, and further on; by kill and
    // by SIGINT (what Ctrl-C sends).
    let mut mid_write = 0;
    let mut leftovers = None;
    for (k, entries) in [1, 2, 4, 7, 10, 13].into_iter().enumerate() {
        let signal = if k % 2 == 0 { "-KILL" } else { "-INT" };
        let out = format!("stopped-{k}");
        let stopped = stop_and_check(dir.path(), &out, entries, signal, &reference);
        eprintln!(
            "{out}: {signal} at {entries} names: running {}, {} complete, temporary {:?}",
            stopped.signalled_while_running, stopped.complete, stopped.temporary
        );
        if stopped.signalled_while_running && stopped.complete < reference.len() {
            mid_write += 1;
        }
        if !stopped.temporary.is_empty() {
            leftovers = Some(out);
        }
    }
    assert!(mid_write >= 3, "only {mid_write} of 6 runs were stopped while writing");

    // A later run into a folder a stopped run left: its temporary files are gone, every file complete.
    // One more leftover, as a kill at just the wrong moment leaves it, makes sure there is one.
    let folder = leftovers.unwrap_or_else(|| "stopped-0".to_string());
    std::fs::write(dir.path().join(&folder).join(".lamp.ies.4000000-0.partial"), b"IES:LM-63-2019\r\n[TE").unwrap();
    assert!(start(dir.path(), &folder).wait().unwrap().success());
    let after = files(&dir.path().join(&folder));
    assert!(after.keys().eq(reference.keys()), "{:?}", after.keys());
    assert!(after.iter().all(|(name, bytes)| is_complete(name, bytes, &reference)));
}

/// Ctrl-C before the first file is written: status 130, a message that says nothing was written,
/// and nothing left behind, not even the output folder (`lampyr room` used to leave its room.toml).
#[test]
fn ctrl_c_while_computing_says_so_and_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scene.toml"), SCENE).unwrap();
    // The scene computes for about a second before it writes, the room for much longer.
    for (args, out) in
        [(&["run", "scene.toml", "--out"][..], "run-out"), (&["room", "--patch-size", "0.5", "--out"], "room-out")]
    {
        let child = Command::new(env!("CARGO_BIN_EXE_lampyr"))
            .args(args)
            .arg(out)
            .current_dir(dir.path())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the binary starts");
        std::thread::sleep(Duration::from_millis(300));
        assert!(Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap().success());
        let output = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(130), "{out}: {:?}: {err}", output.status);
        assert!(err.trim_end().ends_with("lampyr: interrupted, nothing written"), "{out}: {err}");
        assert!(!dir.path().join(out).exists(), "{out}: {:?}", files(&dir.path().join(out)).keys());
    }
}
