//! `squeal report`: the HTML file of the built-in brake quotes the same unstable modes as
//! `squeal analyze --json`, parses as HTML5 without error, names no URL, escapes user strings,
//! refuses to overwrite, and loads in a real headless browser (skipped visibly without one).

mod support;

use std::path::{Path, PathBuf};
use std::process::Command;
use support::{modes, scratch, squeal, stderr, stdout, write};

/// Writes the report of `args` into `dir/name` and returns its text.
fn report(dir: &Path, name: &str, args: &[&str]) -> String {
    let path = dir.join(name);
    let mut all = vec!["report", "-o", path.to_str().unwrap()];
    all.extend_from_slice(args);
    let o = squeal(&all);
    assert!(o.status.success(), "{all:?}: {}", stderr(&o));
    assert!(stdout(&o).contains("Report written to"), "{}", stdout(&o));
    std::fs::read_to_string(&path).expect("the report file")
}

/// The text cells of every `<tr class="CLASS">` row of `html`.
fn rows(html: &str, class: &str) -> Vec<Vec<String>> {
    let open = format!("<tr class=\"{class}\">");
    html.split(&open)
        .skip(1)
        .map(|rest| {
            let row = &rest[..rest.find("</tr>").expect("a closed row")];
            row.split("<td")
                .skip(1)
                .map(|c| {
                    let c = &c[c.find('>').unwrap() + 1..];
                    c[..c.find("</td>").unwrap()].to_string()
                })
                .collect()
        })
        .collect()
}

/// A cell printed in exponent form (`6.5e-8`) or fixed form, as a number.
fn num(cell: &str) -> f64 {
    cell.trim_start_matches('+')
        .parse()
        .unwrap_or_else(|_| panic!("`{cell}` is not a number"))
}

#[test]
fn unstable_modes_table_quotes_analyze_json_to_the_printed_precision() {
    let dir = scratch("report-modes");
    let html = report(&dir, "r.html", &[]);
    let json = modes(&[]);
    let unstable: Vec<&serde_json::Value> = json
        .as_array()
        .unwrap()
        .iter()
        .filter(|m| m["class"] == "unstable")
        .collect();
    let table = rows(&html, "unstable");
    assert_eq!(table.len(), unstable.len(), "one row per unstable mode");
    assert!(!unstable.is_empty());
    for m in &unstable {
        let index = m["index"].as_u64().unwrap().to_string();
        let row = table
            .iter()
            .find(|r| r[0] == index)
            .unwrap_or_else(|| panic!("mode {index} is not in the table"));
        // Printed with one decimal (Hz), three decimals (1/s), one mantissa decimal (bounds).
        let f = m["frequency_hz"].as_f64().unwrap();
        assert!((num(&row[1]) - f).abs() <= 0.05 + 1e-9, "{row:?} vs {f}");
        let g = m["growth_rate"].as_f64().unwrap();
        assert!((num(&row[2]) - g).abs() <= 0.0005 + 1e-12, "{row:?} vs {g}");
        assert_eq!(row[4], m["nodal_diameters"].as_u64().unwrap().to_string());
        assert_eq!(row[6], m["wave"].as_str().unwrap());
        let bound = m["error_bound"].as_f64().unwrap();
        assert!(
            (num(&row[10]) - bound).abs() <= 0.051 * bound,
            "{row:?} vs {bound}"
        );
        let residual = m["residual"].as_f64().unwrap();
        assert!((num(&row[9]) - residual).abs() <= 0.051 * residual);
        assert_eq!(row[11], "unstable");
    }
    // The README's squealing mode: near 6487 Hz with 6 nodal diameters, forward.
    assert!(
        table
            .iter()
            .any(|r| r[1].starts_with("6487.") && r[4] == "6" && r[6] == "forward"),
        "{table:?}"
    );
    assert!(html.contains("Squeals: 5 unstable modes"), "the verdict");
    for id in [
        "verdict",
        "brake",
        "locus",
        "map",
        "shapes",
        "sensitivity",
        "provenance",
    ] {
        assert!(html.contains(&format!("<section id=\"{id}\">")), "{id}");
    }
    assert_eq!(html.matches("<svg").count(), 2 + unstable.len(), "figures");
}

/// Every `needle` found in `html`, with some context, for a failure message.
fn found(html: &str, needle: &str) -> Vec<String> {
    html.match_indices(needle)
        .map(|(i, _)| html[i.saturating_sub(40)..(i + 60).min(html.len())].to_string())
        .collect()
}

/// No resource reference of any kind: nothing fetched when the page is opened.
fn assert_self_contained(html: &str) {
    for needle in [
        "http://",
        "https://",
        "src=",
        "@import",
        "url(",
        "<link",
        "<script",
        "<iframe",
        "<img",
        "href=\"/",
        "href=\"//",
        "@font-face",
    ] {
        let hits = found(html, needle);
        assert!(hits.is_empty(), "`{needle}` in the report: {hits:?}");
    }
    // Every link is to an anchor of the page itself.
    for (i, _) in html.match_indices("href=\"") {
        assert_eq!(
            &html[i + 6..i + 7],
            "#",
            "{}",
            &html[i..(i + 40).min(html.len())]
        );
    }
}

/// The parse errors html5ever (the HTML5 parsing algorithm of the browsers) reports.
fn parse_errors(html: &str) -> Vec<String> {
    use html5ever::tendril::TendrilSink;
    let opts = html5ever::ParseOpts {
        tokenizer: html5ever::tokenizer::TokenizerOpts {
            exact_errors: true,
            ..Default::default()
        },
        ..Default::default()
    };
    let dom = html5ever::parse_document(markup5ever_rcdom::RcDom::default(), opts)
        .from_utf8()
        .read_from(&mut html.as_bytes())
        .expect("parse from memory");
    let errors = dom.errors.borrow();
    errors.iter().map(|e| e.to_string()).collect()
}

#[test]
fn report_is_self_contained_well_formed_html5() {
    let dir = scratch("report-html");
    let html = report(&dir, "r.html", &[]);
    assert_self_contained(&html);
    let errors = parse_errors(&html);
    assert!(
        errors.is_empty(),
        "{} parse errors: {errors:?}",
        errors.len()
    );
    // The parser check is not vacuous: a stray end tag and an unclosed attribute are reported.
    assert!(!parse_errors("<!DOCTYPE html><p>x</div><a href=\"y>").is_empty());
    assert!(html.len() < 5 << 20, "{} bytes", html.len());
}

#[test]
fn user_strings_are_escaped() {
    let dir = scratch("report-escape");
    let spec = stdout(&squeal(&["spec"]));
    let name = "Brake <script>alert(1)</script> & \"Co\"";
    let line = spec
        .lines()
        .find(|l| l.starts_with("name = "))
        .expect("a name line")
        .to_string();
    let evil = spec.replacen(&line, &format!("name = {name:?}"), 1);
    let path = write(&dir, "a&b<i>.toml", &evil);
    let o = squeal(&["analyze", "--spec", path.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let html = report(&dir, "r.html", &["--spec", path.to_str().unwrap()]);
    assert!(!html.contains("<script>"), "an unescaped name");
    assert!(!html.contains("<i>"), "an unescaped file name");
    assert!(html.contains("Brake &lt;script&gt;alert(1)&lt;/script&gt; &amp; &quot;Co&quot;"));
    assert!(html.contains("a&amp;b&lt;i&gt;.toml"));
    assert!(parse_errors(&html).is_empty());
    // The file's SHA-256, by another road where coreutils has it.
    match Command::new("sha256sum").arg(&path).output() {
        Ok(o) if o.status.success() => {
            let sum = String::from_utf8_lossy(&o.stdout);
            let sum = sum.split_whitespace().next().unwrap();
            assert!(html.contains(sum), "the spec's SHA-256 {sum}");
        }
        _ => eprintln!("SKIP: sha256sum not found; the SHA-256 is not cross-checked"),
    }
}

#[test]
fn existing_files_and_inputs_are_not_overwritten() {
    let dir = scratch("report-force");
    let old = write(&dir, "old.html", "keep me");
    let o = squeal(&["report", "-o", old.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&old).unwrap(), "keep me");
    let spec = write(&dir, "brake.toml", &stdout(&squeal(&["spec"])));
    let s = spec.to_str().unwrap();
    let o = squeal(&["report", "--spec", s, "-o", s, "--force"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("input"), "{}", stderr(&o));
    let o = squeal(&["report", "-o", old.to_str().unwrap(), "--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::read_to_string(&old)
        .unwrap()
        .starts_with("<!DOCTYPE html>"));
}

#[test]
fn matrix_models_and_propensity_sections() {
    let dir = scratch("report-matrices");
    let manifest = support::minimal_2dof("model.toml");
    let html = report(
        &dir,
        "m.html",
        &[
            "--matrices",
            &manifest,
            "--sweep",
            "mu:0:1:41",
            "--mu",
            "0.6",
        ],
    );
    assert!(
        html.contains("no bodies to draw"),
        "shapes need a beam model"
    );
    assert!(html.contains("SHA-256"));
    assert!(parse_errors(&html).is_empty());
    assert_self_contained(&html);
    // The flutter onset of the 2-dof model is mu = 0.508333 (examples/minimal_2dof/README.md).
    assert!(
        html.contains("<td>0.5083</td>"),
        "the onset in the locus table"
    );
    let html = report(
        &dir,
        "p.html",
        &["--vary", "mu=uniform(0,0.15)", "--samples", "300"],
    );
    assert!(html.contains("<section id=\"propensity\">"));
    assert!(html.contains("SAE J2521"));
    let json = support::json(&[
        "propensity",
        "--vary",
        "mu=uniform(0,0.15)",
        "--samples",
        "300",
        "--json",
    ]);
    let at = |k: &str| 100.0 * json["squeal"][k].as_f64().expect("squeal.p, lo, hi");
    let quoted = format!("{:.2} % ({:.2} to {:.2})", at("p"), at("lo"), at("hi"));
    assert!(
        html.contains(&quoted),
        "P(squeal) {quoted} as `squeal propensity` gives it"
    );
}

/// A headless Chromium on PATH, if any.
fn browser() -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    ["chromium-headless-shell", "chromium", "chromium-browser"]
        .iter()
        .flat_map(|b| std::env::split_paths(&path).map(move |d| d.join(b)))
        .find(|p| p.is_file())
}

/// Runs the browser headless on `page` with `extra` flags; returns its stdout.
fn headless(browser: &Path, page: &Path, extra: &[&str]) -> String {
    let url = format!("file://{}", page.display());
    let o = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--hide-scrollbars",
        ])
        .args(extra)
        .arg(&url)
        .output()
        .expect("run the browser");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn report_renders_in_a_headless_browser() {
    let Some(browser) = browser() else {
        eprintln!(
            "SKIP: no chromium-headless-shell or chromium on PATH (.ci/report-browser installs it)"
        );
        return;
    };
    let dir = scratch("report-browser");
    report(&dir, "r.html", &[]);
    let page = dir.join("r.html");
    let dom = headless(&browser, &page, &["--dump-dom"]);
    assert!(dom.contains("Squeals: 5 unstable modes"), "the verdict");
    assert!(dom.contains("<tr class=\"unstable\">"), "the modes table");
    assert!(dom.contains("6487.1"), "the 6-diameter mode");
    // Without JavaScript: the page has no script (report_is_self_contained_well_formed_html5),
    // so the browser's DOM is the file's own; the verdict and the table are in the file as
    // written. (The headless shell cannot dump or draw a page with scripting off: its
    // --dump-dom and --screenshot run through script, so that road is not open.)
    let file = std::fs::read_to_string(&page).unwrap();
    assert!(!file.contains("<script"));
    for needle in [
        "Squeals: 5 unstable modes",
        "<tr class=\"unstable\">",
        "6487.1",
    ] {
        assert!(file.contains(needle), "{needle} without JavaScript");
    }
    // A screenshot taller than the page: the content's height is the last row not white.
    let png = dir.join("shot.png");
    let shot = format!("--screenshot={}", png.display());
    let (width, height) = (1000usize, 24_000usize);
    headless(
        &browser,
        &page,
        &[&shot, &format!("--window-size={width},{height}")],
    );
    let decoder = png::Decoder::new(std::fs::File::open(&png).expect("a screenshot"));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("a frame");
    assert_eq!((info.width as usize, info.height as usize), (width, height));
    let channels = info.line_size / width;
    let grey = |row: usize, col: usize| {
        let p = &buf[row * info.line_size + col * channels..][..3.min(channels)];
        p.iter().map(|&c| c as f64).sum::<f64>() / p.len() as f64
    };
    // The first screen: not blank (text and tables on white have a large variance).
    let first: Vec<f64> = (0..1400)
        .flat_map(|r| (0..width).map(move |c| (r, c)))
        .map(|(r, c)| grey(r, c))
        .collect();
    let mean = first.iter().sum::<f64>() / first.len() as f64;
    let var = first.iter().map(|g| (g - mean).powi(2)).sum::<f64>() / first.len() as f64;
    assert!(var > 100.0, "pixel variance {var}: a blank page?");
    assert!(mean > 150.0, "mostly white paper, mean {mean}");
    let content = (0..height)
        .rev()
        .find(|&r| (0..width).any(|c| grey(r, c) < 250.0))
        .unwrap_or(0);
    // Seven sections with four figures and five small multiples: some screens, not a few lines
    // and not an endless page.
    assert!(
        (4_000..20_000).contains(&content),
        "the page is {content} px high"
    );
    eprintln!("report page: {content} px high at {width} px wide, pixel variance {var:.0}");
}

#[test]
fn pdf_without_a_browser_says_how_to_install_one_before_computing() {
    let dir = scratch("report-pdf-none");
    let (html, pdf) = (dir.join("r.html"), dir.join("r.pdf"));
    let o = Command::new(env!("CARGO_BIN_EXE_squeal"))
        .args(["report", "-o", html.to_str().unwrap()])
        .args(["--pdf", pdf.to_str().unwrap()])
        .env("PATH", "")
        .output()
        .expect("run squeal");
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("apt-get install chromium-headless-shell"));
    assert!(!html.exists() && !pdf.exists(), "nothing written");
}

#[test]
fn pdf_is_printed_by_headless_chromium() {
    let Some(_) = browser() else {
        eprintln!("SKIP: no chromium-headless-shell or chromium on PATH: --pdf not tried");
        return;
    };
    let dir = scratch("report-pdf");
    let pdf = dir.join("r.pdf");
    report(&dir, "r.html", &["--pdf", pdf.to_str().unwrap()]);
    let bytes = std::fs::read(&pdf).expect("the PDF");
    assert!(bytes.starts_with(b"%PDF-"), "a PDF");
    // A4 pages (595 x 842 pt) from the print CSS, several of them.
    let pages = String::from_utf8_lossy(&bytes)
        .matches("/MediaBox [0 0 594.9")
        .count();
    assert!(pages >= 3, "{pages} A4 pages");
}

#[test]
fn damping_paradox_only_when_the_brake_declares_damping() {
    let dir = scratch("report-paradox");
    let spec = Path::new(env!("CARGO_MANIFEST_DIR")).join("specs/brakes/heavy_vehicle_damped.toml");
    let html = report(&dir, "d.html", &["--spec", spec.to_str().unwrap()]);
    assert!(html.contains("<section id=\"paradox\">"));
    assert!(
        html.contains("modal damping ratio zeta_pad"),
        "the damping declared"
    );
    // The undamped onset of the 6-diameter pair starts each path's table (docs/model.md).
    assert!(html.contains("6 nd"));
    assert!(parse_errors(&html).is_empty());
    let html = report(&dir, "u.html", &[]);
    assert!(!html.contains("<section id=\"paradox\">"));
    assert!(html.contains("none (undamped)"));
}
