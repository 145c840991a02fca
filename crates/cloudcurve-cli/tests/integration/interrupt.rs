//! Interrupting `cloudcurve reconstruct` (issue 5, item 5): SIGINT, SIGTERM and SIGKILL
//! while it computes and while it writes, and an output that fails after another was
//! written. The guarantee (RELIABILITY.md, "Interruption"): a run that does not finish
//! leaves none of its outputs and, unless killed by SIGKILL, no temporary file; an output
//! that exists is complete.
//!
//! Each run reconstructs a generated 600 000-point spiral (several seconds on two cores),
//! so there is time to interrupt it. The tests wait for the process to reach the stage they
//! interrupt (the input read, a temporary file present) instead of sleeping for a fixed
//! time, and run one at a time.

use super::util::{command, sample_cloud, stderr, Dir};
use std::os::unix::process::ExitStatusExt;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::Mutex;
use std::time::{Duration, Instant};

const SIGINT: i32 = 2;
const SIGKILL: i32 = 9;
const SIGTERM: i32 = 15;

/// Points of the generated cloud.
const POINTS: &str = "600000";

/// The outputs every run asks for.
const OUTPUTS: [&str; 6] = [
    "out.json",
    "out.svg",
    "thin.ply",
    "curve.ply",
    "curve.obj",
    "samples.csv",
];

/// One heavy run at a time: the tests time their signals against the run's progress.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// Temporary files of `write_files_atomic` (`.NAME.PID.N.tmp`) in `d`.
fn temporaries(d: &Dir) -> Vec<String> {
    d.entries()
        .into_iter()
        .filter(|n| n.starts_with('.') && n.ends_with(".tmp"))
        .collect()
}

/// A fresh directory holding the big cloud `big.xyz`.
fn with_big_cloud(name: &str) -> Dir {
    let d = Dir::new(name);
    let o = command()
        .args(["generate", "spiral", "-n", POINTS, "--seed", "3"])
        .args(["-o", "big.xyz"])
        .current_dir(d.root())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    d
}

/// Starts `cloudcurve reconstruct big.xyz` with every output, in `d`.
fn start(d: &Dir) -> Child {
    command()
        .args([
            "reconstruct",
            "big.xyz",
            "-o",
            OUTPUTS[0],
            "--svg",
            OUTPUTS[1],
        ])
        .args(["--thin-ply", OUTPUTS[2], "--curve-ply", OUTPUTS[3]])
        .args(["--curve-obj", OUTPUTS[4], "--samples-csv", OUTPUTS[5]])
        // Many samples: the JSON, PLY, OBJ and CSV take long enough to write to be caught.
        .args(["--samples", "400000", "--quiet"])
        .current_dir(d.root())
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Sends `signal` to the child with the shell's `kill` (a builtin, so no procps needed).
fn send(child: &Child, signal: i32) {
    let status = Command::new("sh")
        .arg("-c")
        .arg(format!("kill -{signal} {}", child.id()))
        .status()
        .unwrap();
    assert!(status.success(), "kill -{signal} failed");
}

/// Bytes the child has read so far (`rchar` of `/proc/PID/io`), if Linux tells.
fn bytes_read(child: &Child) -> Option<u64> {
    let io = std::fs::read_to_string(format!("/proc/{}/io", child.id())).ok()?;
    io.lines()
        .find_map(|l| l.strip_prefix("rchar:"))
        .and_then(|v| v.trim().parse().ok())
}

/// Waits (up to two minutes) until the child has read its whole input, i.e. is computing.
/// Without `/proc`, waits until it has run for half a second.
fn wait_until_computing(child: &mut Child, d: &Dir) {
    let size = std::fs::metadata(d.path("big.xyz")).unwrap().len();
    let begin = Instant::now();
    loop {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before it could be interrupted"
        );
        match bytes_read(child) {
            Some(n) if n >= size => return,
            None if begin.elapsed() > Duration::from_millis(500) => return,
            _ => {}
        }
        assert!(
            begin.elapsed() < Duration::from_secs(120),
            "the input was not read in two minutes"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Waits until a temporary output file appears (`true`), or the child ends first (`false`).
fn wait_for_a_temporary_file(child: &mut Child, d: &Dir) -> bool {
    let begin = Instant::now();
    loop {
        if !temporaries(d).is_empty() {
            return true;
        }
        if child.try_wait().unwrap().is_some() {
            return false;
        }
        assert!(
            begin.elapsed() < Duration::from_secs(300),
            "no output was written in five minutes"
        );
        std::thread::sleep(Duration::from_micros(200));
    }
}

fn finish(mut child: Child) -> (ExitStatus, String) {
    let status = child.wait().unwrap();
    let mut stderr = String::new();
    if let Some(mut e) = child.stderr.take() {
        use std::io::Read;
        let _ = e.read_to_string(&mut stderr);
    }
    (status, stderr)
}

/// Interrupts a run while it computes: it must die by `signal` and leave only its input.
fn interrupt_while_computing(name: &str, signal: i32) {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let d = with_big_cloud(name);
    let mut child = start(&d);
    wait_until_computing(&mut child, &d);
    send(&child, signal);
    let (status, stderr) = finish(child);
    assert!(!status.success(), "{status:?} {stderr}");
    assert_eq!(status.signal(), Some(signal), "{status:?} {stderr}");
    assert_eq!(d.entries(), ["big.xyz"]);
}

#[test]
fn sigint_while_computing_leaves_no_output() {
    interrupt_while_computing("int-compute", SIGINT);
}

#[test]
fn sigterm_while_computing_leaves_no_output() {
    interrupt_while_computing("term-compute", SIGTERM);
}

#[test]
fn sigkill_while_computing_leaves_no_output() {
    interrupt_while_computing("kill-compute", SIGKILL);
}

/// Interrupts a run while it writes its outputs (a temporary file exists): retried up to
/// three times should the run finish before the signal lands. Returns the directory and
/// the status of the interrupted run.
fn interrupt_while_writing(name: &str, signal: i32) -> (Dir, ExitStatus) {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let d = with_big_cloud(name);
    for attempt in 1..=3 {
        for f in OUTPUTS {
            let _ = std::fs::remove_file(d.path(f));
        }
        let mut child = start(&d);
        if !wait_for_a_temporary_file(&mut child, &d) {
            // Finished between two looks at the directory (a very slow poll): try again.
            let (status, stderr) = finish(child);
            assert!(status.success(), "{status:?} {stderr}");
            eprintln!("{name}: attempt {attempt} wrote its outputs between two polls");
            continue;
        }
        send(&child, signal);
        let (status, stderr) = finish(child);
        if status.success() {
            // The last rename was done before the signal arrived: nothing interrupted.
            eprintln!("{name}: attempt {attempt} finished before the signal");
            continue;
        }
        assert_eq!(status.signal(), Some(signal), "{status:?} {stderr}");
        return (d, status);
    }
    panic!("{name}: three runs finished before their signal");
}

/// The outputs present in `d`; each must be complete.
fn complete_outputs(d: &Dir) -> Vec<&'static str> {
    let present: Vec<&str> = OUTPUTS.into_iter().filter(|f| d.path(f).exists()).collect();
    if present.contains(&"out.json") {
        let text = d.text("out.json");
        let v: serde_json::Value = serde_json::from_str(&text).expect("a complete JSON");
        assert_eq!(v["samples"].as_array().map(Vec::len), Some(400_000));
    }
    if present.contains(&"samples.csv") {
        let text = d.text("samples.csv");
        assert_eq!(text.lines().count(), 400_001, "header and every sample");
    }
    present
}

/// Interrupts a run while it writes by a signal it handles: no temporary file stays, and the
/// outputs are all there or none is.
fn handled_signal_while_writing(name: &str, signal: i32) {
    let (d, _) = interrupt_while_writing(name, signal);
    assert_eq!(temporaries(&d), Vec::<String>::new());
    // The handler waits for renames under way, so the outputs are all there or none is.
    let present = complete_outputs(&d);
    assert!(
        present.is_empty() || present.len() == OUTPUTS.len(),
        "part of the outputs: {:?}",
        d.entries()
    );
}

#[test]
fn sigint_while_writing_removes_the_temporary_files() {
    handled_signal_while_writing("int-write", SIGINT);
}

#[test]
fn sigterm_while_writing_removes_the_temporary_files() {
    handled_signal_while_writing("term-write", SIGTERM);
}

#[test]
fn sigkill_while_writing_leaves_no_partial_output() {
    // No handler runs: temporary files may stay, but every output present is complete.
    let (d, _) = interrupt_while_writing("kill-write", SIGKILL);
    complete_outputs(&d);
    eprintln!("left by SIGKILL: {:?}", d.entries());
}

/// The second of two outputs cannot be written (it is a directory, or its directory is a
/// file): the first is not written either, and no temporary file stays.
#[test]
fn an_unwritable_second_output_leaves_neither() {
    let d = Dir::new("second");
    let sample = sample_cloud();
    std::fs::create_dir(d.path("fig.svg")).unwrap();
    std::fs::write(d.path("file.txt"), "x").unwrap();
    for (svg, expected) in [
        ("fig.svg", "cannot write fig.svg: it is a directory"),
        (
            "file.txt/fig.svg",
            "cannot write file.txt/fig.svg: the output directory file.txt is not a directory",
        ),
    ] {
        let o = command()
            .arg("reconstruct")
            .arg(&sample)
            .args(["-o", "out.json", "--svg", svg])
            .current_dir(d.root())
            .output()
            .unwrap();
        let stderr = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{stderr}");
        assert_eq!(stderr.trim_end(), format!("cloudcurve: error: {expected}"));
        assert_eq!(d.entries(), ["fig.svg", "file.txt"], "{svg}");
    }
}
