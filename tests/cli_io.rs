//! What `squeal` reads and writes: a FIFO or a directory among its inputs is refused at once, a
//! plot never replaces an input (through a symlink or a hard link, bases and .mtx files
//! included), a stderr or stdout that cannot be written is no panic, control characters in file
//! names are escaped, and `--set NAME=VALUE` equals a spec with that value.

mod support;
use support::*;

use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Runs `squeal` with `args`, killing it if it runs past `limit` (then the test fails).
fn squeal_within(args: &[&str], limit: Duration) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_squeal"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run squeal");
    let start = Instant::now();
    while child.try_wait().expect("wait for squeal").is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("squeal {args:?} ran past {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().expect("squeal's output")
}

/// Makes a FIFO at `path` with the system's `mkfifo`; false (and says so) where there is none.
fn mkfifo(path: &Path) -> bool {
    let made = Command::new("mkfifo")
        .arg(path)
        .status()
        .is_ok_and(|s| s.success());
    if !made {
        eprintln!("SKIPPED: no mkfifo on this system, the FIFO case is not run");
    }
    made
}

/// Asserts a usage error (exit 2) whose message contains `needle`.
fn refused(o: &Output, needle: &str) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains(needle), "`{needle}` not in: {err}");
}

#[test]
fn a_fifo_or_a_directory_as_an_input_is_refused_at_once() {
    let dir = scratch("fifo");
    let limit = Duration::from_secs(20);
    let variant = write(&dir, "v.toml", "base = \"fifo.toml\"\n");
    let manifest = write(
        &dir,
        "m.toml",
        "mass = \"fifo.mtx\"\nstiffness = \"fifo.mtx\"\n",
    );
    if mkfifo(&dir.join("fifo.toml")) && mkfifo(&dir.join("fifo.mtx")) {
        let fifo = dir.join("fifo.toml");
        for args in [
            vec!["analyze", "--spec", variant.to_str().unwrap()],
            vec!["analyze", "--spec", fifo.to_str().unwrap()],
            vec!["analyze", "--matrices", manifest.to_str().unwrap()],
        ] {
            let o = squeal_within(&args, limit);
            refused(&o, "not a regular file");
        }
    }
    // A directory as a base.
    std::fs::create_dir_all(dir.join("sub.toml")).unwrap();
    let variant = write(&dir, "d.toml", "base = \"sub.toml\"\n");
    let o = squeal_within(&["analyze", "--spec", variant.to_str().unwrap()], limit);
    refused(&o, "not a regular file");
}

/// The example spec written to `dir/b.toml`.
fn spec_file(dir: &Path) -> std::path::PathBuf {
    let o = squeal(&["spec"]);
    assert!(o.status.success(), "{}", stderr(&o));
    write(dir, "b.toml", &stdout(&o))
}

/// Links `link` to `target`: a symlink or a hard link.
fn link(target: &Path, link: &Path, hard: bool) {
    let _ = std::fs::remove_file(link);
    if hard {
        std::fs::hard_link(target, link).unwrap();
    } else {
        #[cfg(unix)]
        std::os::unix::fs::symlink(target, link).unwrap();
    }
}

/// `sweep ... --plot p.svg --force` must refuse when `p.svg` is a link to `input`, and leave
/// `input` as it was.
fn plot_over_link_is_refused(dir: &Path, sweep: &[&str], input: &Path) {
    let before = std::fs::read(input).unwrap();
    let plot = dir.join("p.svg");
    for hard in [false, true] {
        if !hard && !cfg!(unix) {
            continue;
        }
        link(input, &plot, hard);
        let mut args = sweep.to_vec();
        args.extend(["--plot", plot.to_str().unwrap(), "--force"]);
        let o = squeal(&args);
        refused(&o, "refusing to write over it");
        assert_eq!(std::fs::read(input).unwrap(), before, "{input:?} changed");
    }
    let _ = std::fs::remove_file(&plot);
}

#[test]
fn a_plot_never_replaces_an_input_through_a_link() {
    let dir = scratch("links");
    let spec = spec_file(&dir);
    let spec_arg = spec.to_str().unwrap().to_string();
    let sweep = ["sweep", "--steps", "3", "--spec", &spec_arg];
    plot_over_link_is_refused(&dir, &sweep, &spec);
    // A variant's base: read only while the command runs, refused when the plot is written.
    let variant = write(&dir, "v.toml", "base = \"b.toml\"\nname = \"V\"\n");
    let variant_arg = variant.to_str().unwrap().to_string();
    let sweep = ["sweep", "--steps", "3", "--spec", &variant_arg];
    plot_over_link_is_refused(&dir, &sweep, &spec);
    // A .mtx file of a manifest (a copy of the shipped one, so the original is never at risk).
    for file in ["model.toml", "M.mtx", "K0.mtx", "K_mu.mtx"] {
        std::fs::copy(minimal_2dof(file), dir.join(file)).unwrap();
    }
    let manifest = dir.join("model.toml").display().to_string();
    let sweep = [
        "sweep",
        "--matrices",
        &manifest,
        "--from",
        "0",
        "--to",
        "1",
        "--steps",
        "3",
    ];
    plot_over_link_is_refused(&dir, &sweep, &dir.join("K_mu.mtx"));
    // An ordinary old file is replaced, through a file beside it that does not stay.
    let old = write(&dir, "old.svg", "old");
    let mut args = sweep.to_vec();
    args.extend(["--plot", old.to_str().unwrap(), "--force"]);
    let o = squeal(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::read_to_string(&old).unwrap().contains("<svg"));
    let left: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("partial"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn a_full_stderr_or_stdout_is_no_panic() {
    if !Path::new("/dev/full").exists() {
        eprintln!("SKIPPED: no /dev/full on this system");
        return;
    }
    let full = || {
        std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap()
    };
    let run = |args: &[&str], out: bool, err: bool| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_squeal"));
        c.args(args);
        if out {
            c.stdout(full());
        }
        if err {
            c.stderr(full());
        }
        c.status().expect("run squeal").code()
    };
    // A bad --mu is a usage error whether or not it can be said.
    assert_eq!(run(&["analyze", "--mu", "-1"], false, true), Some(2));
    // Output that cannot be written is a failure (exit 1), said or not.
    assert_eq!(run(&["analyze"], true, false), Some(1));
    assert_eq!(run(&["analyze"], true, true), Some(1));
    assert_eq!(run(&["analyze", "--json"], true, true), Some(1));
}

#[test]
fn control_characters_in_file_names_are_escaped() {
    let o = squeal(&["analyze", "--spec", "no\u{1b}[31mred.toml"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("no\\x1b[31mred.toml"), "{err}");
    assert!(!err.contains('\u{1b}'), "{err:?}");
    // A base named with a NUL and a newline (argv cannot carry a NUL; TOML can).
    let dir = scratch("escape");
    let variant = write(&dir, "v.toml", "base = \"a\\u0000b\\nc.toml\"\n");
    let o = squeal(&["analyze", "--spec", variant.to_str().unwrap()]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("a\\0b\\nc.toml"), "{err}");
    assert!(
        !err.contains('\0') && err.trim_end().lines().count() <= 4,
        "{err:?}"
    );
}

/// The example spec with parameter `name`'s value line replaced by `value = {value}`.
fn with_param(text: &str, name: &str, value: &str) -> String {
    let key = format!("name = \"{name}\"\nvalue = ");
    let at = text.find(&key).expect("the parameter") + key.len();
    let end = at + text[at..].find('\n').unwrap();
    format!("{}{value}{}", &text[..at], &text[end..])
}

#[test]
fn set_gives_the_modes_of_a_spec_with_those_values_bit_for_bit() {
    let dir = scratch("set");
    let text = stdout(&squeal(&["spec"]));
    let edited = with_param(&with_param(&text, "k_l", "1e10"), "mu", "0.4");
    assert_ne!(edited, text);
    let spec = write(&dir, "s.toml", &edited);
    let by_set = modes(&["--set", "k_l=1e10", "--set", "mu=0.4"]);
    let by_spec = modes(&["--spec", spec.to_str().unwrap()]);
    // serde_json keeps every f64 bit (float_roundtrip): equal documents are equal bits.
    assert_eq!(by_set, by_spec);
    assert_ne!(by_set, modes(&[]));
    // With a unit where the coefficient has one: 1.215e10 N/m^2 written in N/mm^2.
    assert_eq!(modes(&["--set", "k_l=1.215e4 N/mm^2"]), modes(&[]));
    // A matrix model's coefficient, and --mu as the shorthand of setting it.
    let m = minimal_2dof("model.toml");
    assert_eq!(
        modes(&["--matrices", &m, "--set", "mu=0.6"]),
        modes(&["--matrices", &m, "--mu", "0.6"])
    );
}

#[test]
fn bad_settings_are_usage_errors_naming_them() {
    let o = squeal(&["analyze", "--set", "k_ll=1e10"]);
    refused(
        &o,
        "--set k_ll=1e10: unknown coefficient `k_ll` (did you mean `k_l`?)",
    );
    let o = squeal(&["analyze", "--set", "k_l=3 mm"]);
    refused(&o, "--set k_l=3 mm: k_l is in N/m^2, `3 mm` is in m");
    let o = squeal(&["analyze", "--set", "k_l"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("is not NAME=VALUE"), "{}", stderr(&o));
    let o = squeal(&["analyze", "--set", "k_l=-1"]);
    refused(&o, "k_l");
}

/// A command without a bar of its own shows a spinner on a terminal's stderr once it runs past
/// two seconds (issue 18): `analyze` of DEVX6 (a dense solve of 4,669 dofs, far longer than two
/// seconds) on a pseudo-terminal, read for four seconds, then stopped. Python's `pty` module
/// opens the terminal; the test says when it skips.
#[test]
fn a_long_command_shows_a_spinner_on_a_terminal() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    if !root.join("../shared/fe/devx6").is_dir() {
        eprintln!("SKIP: ../shared/fe/devx6 not found (the spinner test needs a long solve)");
        return;
    }
    let script = r#"
import os, pty, select, subprocess, sys, time
m, s = pty.openpty()
p = subprocess.Popen(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=s)
os.close(s)
out, t = b"", time.time()
while time.time() - t < 4:
    if select.select([m], [], [], 0.2)[0]:
        try:
            out += os.read(m, 4096)
        except OSError:
            break
p.kill()
sys.stdout.write(out.decode("utf-8", "replace"))
"#;
    let manifest = root.join("examples/devx6.toml");
    let run = std::process::Command::new("python3")
        .args([
            "-c",
            script,
            env!("CARGO_BIN_EXE_squeal"),
            "analyze",
            "--matrices",
        ])
        .arg(&manifest)
        .output();
    let Ok(run) = run else {
        eprintln!("SKIP: python3 not found (it opens the pseudo-terminal)");
        return;
    };
    let seen = String::from_utf8_lossy(&run.stdout);
    assert!(
        seen.contains("squeal analyze: solving"),
        "stderr on the terminal: {seen:?}"
    );
}
