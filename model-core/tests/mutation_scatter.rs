//! Seeded mutation test of scatter strings (issue 18), the `--vary NAME=DIST(ARGS)[LO,HI]` of
//! `squeal propensity`: distributions known and not, missing, extra, extreme and non-numeric
//! parameters, truncations that are empty, reversed, far in a tail or malformed, broken
//! brackets, whitespace, non-ASCII and very long strings, read by `scatter::parse_vary`.
//!
//! Every case must end within the watchdog, never panic; an error is a short message (at most 4
//! lines of at most 160 characters); a declaration that reads gives a sampler whose values, by
//! inverse CDF and by Monte Carlo draws, are finite and inside the declaration's support. 600
//! cases by default; `FUZZ_SCATTER_CASES=N` changes the count.

mod fuzz;

use fuzz::{guarded, short_message, Rng, Tally};
use model_core::__private::studies::propensity::scatter::{parse_vary, support, Sampler, Scatter};
use rand::SeedableRng;

/// Coefficient names.
const NAMES: &[&str] = &[
    "mu",
    "k_l",
    "bodies.disc.ei",
    "springs[0].stiffness[0]",
    "",
    " ",
    "m u",
    "ｍｕ",
    "\u{1b}[31mmu",
];

/// Distribution names.
const KINDS: &[&str] = &[
    "normal",
    "normal",
    "lognormal",
    "uniform",
    "uniform",
    "triangular",
    "Normal",
    "gamma",
    "beta",
    "",
    "normal ",
    "uni form",
];

/// Parameters and truncation ends.
const ARGS: &[&str] = &[
    "0.35",
    "0.05",
    "0.1",
    "0.5",
    "1",
    "2",
    "0",
    "-0",
    "-1",
    "1e10",
    "1.215e10",
    "1e-300",
    "5e-324",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "1e400",
    "nan",
    "NaN",
    "inf",
    "-inf",
    "",
    " ",
    "abc",
    "0x10",
    "1,5",
    "１",
    "1e",
    "--1",
];

/// A random `--vary` string.
fn vary(rng: &mut Rng) -> String {
    let name = rng.pick(NAMES);
    let kind = rng.pick(KINDS);
    let n = match rng.below(10) {
        0 => 0,
        1 => 1,
        2 => 4,
        3..=5 => 3,
        _ => 2,
    };
    // Mostly plausible numbers, so that many declarations read.
    let arg = |rng: &mut Rng| -> String {
        if rng.chance(50) {
            rng.pick(&ARGS[..6]).to_string()
        } else {
            rng.pick(ARGS).to_string()
        }
    };
    if rng.chance(40) {
        return plausible(rng);
    }
    let args: Vec<String> = (0..n).map(|_| arg(rng)).collect();
    let mut text = format!("{name}={kind}({})", args.join(","));
    if rng.chance(40) {
        let ends: Vec<String> = (0..rng.below(4)).map(|_| arg(rng)).collect();
        text.push_str(&format!("[{}]", ends.join(",")));
    }
    match rng.below(14) {
        0 => text = text.replacen('=', "", 1),
        1 => text = text.replacen(')', "", 1),
        2 => text = text.replacen('(', "", 1),
        3 => text = text.replacen('(', ")(", 1),
        4 => text.push_str(" junk"),
        5 => text = text.replace(',', " , "),
        6 => text = text.repeat(1 + rng.below(200)),
        7 => {
            text = format!(
                "{name}={kind}({})",
                vec!["1"; 500 + rng.below(500)].join(",")
            )
        }
        8 => text.push_str("[0.1,0.5][0.2,0.3]"),
        _ => {}
    }
    text
}

/// A well-formed declaration with numbers of every magnitude, most of which read: what the
/// sampler is tested on.
fn plausible(rng: &mut Rng) -> String {
    const MAGNITUDES: &[f64] = &[
        1e-300, 1e-30, 1e-6, 0.01, 0.05, 0.35, 1.0, 3.0, 1e3, 1.215e10, 1e30, 1e100, 1e300,
    ];
    let x = |rng: &mut Rng| {
        let v = *rng.pick(MAGNITUDES);
        if rng.chance(20) {
            -v
        } else {
            v
        }
    };
    let (a, b, c) = (x(rng), x(rng), x(rng));
    let (lo, hi) = (a.min(b), a.max(b));
    let body = match rng.below(4) {
        0 => format!("normal({a:e},{:e})", b.abs()),
        1 => format!("lognormal({:e},{:e})", a.abs(), b.abs().min(50.0)),
        2 => format!("uniform({lo:e},{hi:e})"),
        _ => format!("triangular({lo:e},{:e},{hi:e})", c.clamp(lo, hi)),
    };
    let mut text = format!("{}={body}", rng.pick(&NAMES[..4]));
    if rng.chance(40) {
        let (t1, t2) = (x(rng), x(rng));
        text.push_str(&format!("[{:e},{:e}]", t1.min(t2), t1.max(t2)));
    }
    text
}

/// How a case ended.
const READ: &str = "read and sampled";
const REFUSED: &str = "refused";

/// Unit numbers in (0, 1) at which the inverse CDF is evaluated: the middle and both far
/// tails (`Sampler::at` takes the open interval).
const UNITS: [f64; 7] = [
    1e-300,
    1e-12,
    0.001,
    0.5,
    0.999,
    1.0 - 1e-12,
    1.0 - f64::EPSILON,
];

/// Reads one declaration and samples it; `Err` when the contract is broken.
fn run(text: &str) -> Result<&'static str, String> {
    let s = match parse_vary(text) {
        Ok(s) => s,
        Err(e) => {
            short_message(&e.to_string(), None)?;
            return Ok(REFUSED);
        }
    };
    let sampler = Sampler::new(&s).map_err(|e| format!("parsed, but no sampler: {e}"))?;
    let (lo, hi) = support(&s);
    let inside = |x: f64, how: &str| -> Result<(), String> {
        if x.is_finite() && lo <= x && x <= hi {
            Ok(())
        } else {
            Err(format!(
                "{} gave {x} by {how}, outside [{lo}, {hi}]",
                show(&s)
            ))
        }
    };
    for u in UNITS {
        inside(sampler.at(u), &format!("the inverse CDF at {u:e}"))?;
        let r = sampler.unit(sampler.at(u));
        if !(0.0..=1.0).contains(&r) {
            return Err(format!("{}: unit(at({u:e})) = {r}", show(&s)));
        }
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    for _ in 0..64 {
        inside(sampler.draw(&mut rng), "a Monte Carlo draw")?;
    }
    Ok(READ)
}

/// A declaration as its Display shows it.
fn show(s: &Scatter) -> String {
    s.to_string()
}

/// Mutated `--vary` strings read and sample within their support, or give a short error.
#[test]
fn mutated_scatter_strings_sample_inside_their_support_or_give_a_short_error() {
    let cases = fuzz::cases("FUZZ_SCATTER_CASES", 600);
    let mut rng = Rng::new(0x7661_7279);
    let mut tally = Tally::default();
    for _ in 0..cases {
        let text = vary(&mut rng);
        let t = text.clone();
        match guarded(move || run(&t)) {
            Ok(Ok(end)) => tally.ended(end),
            Ok(Err(why)) | Err(why) => {
                tally.failed(why, format!("    --vary {:?}", fuzz::clip(&text)))
            }
        }
    }
    assert!(tally.count(READ) > 0, "no mutated declaration read");
    tally.finish("scatter strings");
}

/// The README's declarations read and sample, so the cases start from a working parser.
#[test]
fn documented_declarations_sample() {
    for text in [
        "mu=uniform(0.1,0.5)",
        "k_l=normal(1.215e10,1e9)[1e10,1.4e10]",
        "mu=normal(0.35,0.05)[0,1]",
        "t=triangular(1,2,4)",
        "t=lognormal(1,0.1)",
    ] {
        assert_eq!(run(text), Ok(READ), "{text}");
    }
}
