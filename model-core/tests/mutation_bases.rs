//! Seeded mutation test of variant base chains (issue 18): each case writes a chain of variant
//! files `v0.toml -> v1.toml -> ... -> the example spec` (0 to 11 bases deep) into a folder of
//! its own, each variant with a few overrides (changes, unknown fields, missing entries, removals,
//! additions, text that is not TOML), and breaks a link at times (a cycle, a missing file, a
//! base that is a folder or a device, an empty or non-string `base`, a name too long for the
//! file system). It opens `v0.toml` as the CLI does, `Brake::open(Source::SpecFile(..))`.
//!
//! Every case must end within the watchdog, never panic; an error is a short message (at most 4
//! lines of at most 160 characters, the folder's own path not counted); a chain deeper than
//! `MAX_BASE_DEPTH` never opens; a brake that opens has finite matrices. 300 cases by default;
//! `FUZZ_BASES_CASES=N` changes the count.

mod fuzz;

use fuzz::{guarded, scratch, short_message, Rng, Tally};
use model_core::__private::brake::{Brake, Source};
use model_core::__private::variant::MAX_BASE_DEPTH;
use model_core::Model;
use std::path::Path;

/// The root of every chain.
const EXAMPLE: &str = include_str!("../../examples/heavy_vehicle.toml");

/// Overrides a variant file may hold (each a block of TOML lines).
const OVERRIDES: &[&str] = &[
    "name = \"Variant\"",
    "doc = \"a variant\"",
    "[[params]]\nname = \"mu\"\nvalue = 0.5",
    "[[params]]\nname = \"mu\"\nvalue = \"0.5 m\"",
    "[[params]]\nname = \"nosuch\"\nvalue = 1.0",
    "[[params]]\nname = \"extra\"\nvalue = 1.0\nadd = true",
    "[[params]]\nname = \"mu\"\nremove = true",
    "[[bodies]]\nname = \"outer\"\nlength = \"200 mm\"",
    "[[bodies]]\nname = \"outer\"\nlenght = 0.2",
    "[[bodies]]\nname = \"outre\"\nlength = 0.2",
    "[[bodies]]\nname = \"outer\"\nkind = \"disc\"",
    "[[bodies]]\nname = \"disc\"\nfunctions = 0",
    "[[bodies]]\nname = \"disc\"\nmass = -1.0",
    "[[bodies]]\nname = \"disc\"\nei = \"1e400 N m^2\"",
    "[[bodies]]\nname = \"disc\"\nremove = true",
    "[[bodies]]\nlength = 0.2",
    "[[bodies]]\nname = \"outer\"\nadd = true\nremove = true",
    "[[springs]]\na = \"outer\"\nb = \"finger\"\nstiffness = [1e9]",
    "[[springs]]\na = \"outer\"\nb = \"nowhere\"\nstiffness = [1e9]",
    "[[springs]]\na = \"inner\"\nb = \"piston_a\"\nremove = true",
    "[[linings]]\npad = \"outer\"\nfriction = \"mu\"",
    "[[linings]]\npad = \"nopad\"\nfriction = 0.3",
    "[damping]\nalpha = 1.0",
    "[damping]\nalfa = 1.0",
    "damping = 3",
    "bodies = 3",
    "colour = \"red\"",
    "basis = \"v0.toml\"",
    "this is not TOML",
    "[[bodies]",
];

/// How a link is broken (`None`: a chain to the example).
#[derive(Clone, Copy, Debug)]
enum Link {
    /// To the next file of the chain.
    Next,
    /// Back to file `k` of the chain (a cycle).
    Back(usize),
    /// A file that is not there.
    Missing,
    /// A folder.
    Folder,
    /// A device.
    Device,
    /// The empty string.
    Empty,
    /// A number, not a string.
    Number,
    /// A name longer than file systems take.
    TooLong,
    /// The example's own folder, escaped with `..`.
    Up,
}

/// The `base = ...` line of a link from file `i`.
fn base_line(link: Link, i: usize) -> String {
    match link {
        Link::Next => format!("base = \"v{}.toml\"", i + 1),
        Link::Back(k) => format!("base = \"v{k}.toml\""),
        Link::Missing => "base = \"missing.toml\"".into(),
        Link::Folder => "base = \"sub\"".into(),
        Link::Device => "base = \"/dev/null\"".into(),
        Link::Empty => "base = \"\"".into(),
        Link::Number => "base = 3".into(),
        Link::TooLong => format!("base = \"{}.toml\"", "a".repeat(300)),
        Link::Up => "base = \"../../../../../../../../nothing/here.toml\"".into(),
    }
}

/// Writes one chain into `dir`; returns its depth (bases to the example, when unbroken), whether
/// a link is broken, and the files' texts for a failure report.
fn chain(rng: &mut Rng, dir: &Path) -> (usize, bool, String) {
    std::fs::create_dir_all(dir.join("sub")).expect("a folder");
    let depth = rng.below(12);
    let broken = rng.chance(40).then(|| rng.below(depth + 1));
    let mut described = String::new();
    for i in 0..=depth {
        let mut text = String::new();
        let link = match broken {
            Some(b) if b == i => match rng.below(9) {
                0 | 1 => Link::Back(rng.below(i + 1)),
                2 => Link::Missing,
                3 => Link::Folder,
                4 => Link::Device,
                5 => Link::Empty,
                6 => Link::Number,
                7 => Link::TooLong,
                _ => Link::Up,
            },
            _ => Link::Next,
        };
        if i == depth && matches!(link, Link::Next) {
            text.push_str(EXAMPLE);
        } else {
            text.push_str(&base_line(link, i));
            text.push('\n');
            for _ in 0..rng.below(3) {
                // Mostly harmless changes, so that many chains open.
                let o = if rng.chance(50) {
                    OVERRIDES[rng.below(3)]
                } else {
                    rng.pick(OVERRIDES)
                };
                text.push('\n');
                text.push_str(o);
                text.push('\n');
            }
        }
        if i < depth || !matches!(link, Link::Next) {
            described.push_str(&format!(
                "  v{i}.toml:\n    {}\n",
                text.replace('\n', "\n    ")
            ));
        }
        std::fs::write(dir.join(format!("v{i}.toml")), &text).expect("write a case file");
    }
    (depth, broken.is_some(), described)
}

/// How a case ended.
const OPENED: &str = "opened";
const REFUSED: &str = "refused";

/// Opens `dir/v0.toml`; `Err` when the contract is broken.
fn run(dir: &Path, depth: usize) -> Result<&'static str, String> {
    let brake = match Brake::open(Source::SpecFile(dir.join("v0.toml"))) {
        Ok(b) => b,
        Err(e) => {
            short_message(&e.to_string(), Some(dir))?;
            return Ok(REFUSED);
        }
    };
    if depth > MAX_BASE_DEPTH {
        return Err(format!(
            "a chain of {depth} bases opened (at most {MAX_BASE_DEPTH})"
        ));
    }
    let (m, k) = (brake.mass(), brake.stiffness());
    if m.nrows() == 0 || m.iter().chain(k.iter()).any(|x| !x.is_finite()) {
        return Err("a chain opened with an empty or non-finite matrix".into());
    }
    Ok(OPENED)
}

/// An unbroken chain of harmless variants opens, up to the depth limit, and not past it.
#[test]
fn plain_chains_open_up_to_the_depth_limit() {
    for depth in [0, 1, MAX_BASE_DEPTH, MAX_BASE_DEPTH + 1] {
        let dir = scratch("bases", 10_000 + depth);
        for i in 0..=depth {
            let text = if i == depth {
                EXAMPLE.to_string()
            } else {
                format!("base = \"v{}.toml\"\nname = \"V{i}\"\n", i + 1)
            };
            std::fs::write(dir.join(format!("v{i}.toml")), text).expect("write");
        }
        let opened = Brake::open(Source::SpecFile(dir.join("v0.toml")));
        assert_eq!(opened.is_ok(), depth <= MAX_BASE_DEPTH, "depth {depth}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// Mutated base chains open or give a short error: no panic, no hang, no chain past the limit.
#[test]
fn mutated_base_chains_open_or_give_a_short_error() {
    let cases = fuzz::cases("FUZZ_BASES_CASES", 300);
    let mut rng = Rng::new(0x6261_7365);
    let mut tally = Tally::default();
    for case in 0..cases {
        let dir = scratch("bases", case);
        let (depth, broken, described) = chain(&mut rng, &dir);
        let d = dir.clone();
        match guarded(move || run(&d, depth)) {
            Ok(Ok(end)) => tally.ended(end),
            Ok(Err(why)) | Err(why) => tally.failed(
                why,
                format!("  depth {depth}, broken link: {broken}\n{described}"),
            ),
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
    assert!(tally.count(OPENED) > 0, "no mutated chain opened");
    tally.finish("base chains");
}
