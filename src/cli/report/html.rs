//! The page of `squeal report`: escaping of every user string, the inline stylesheet (screen and
//! A4 print), tables, figures and the page skeleton. Nothing here refers to any URL: the file
//! opens without a network and without JavaScript.

use std::fmt::Write as _;

/// `text` escaped for HTML text and attribute values (`&`, `<`, `>`, `"`, `'`).
pub fn esc(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// The inline stylesheet: system fonts only (nothing fetched), colours that stay apart in
/// greyscale (the class of a mode is also a word and a border style), A4 pages in print.
const CSS: &str = r#"
:root { --ink: #1b1b1b; --muted: #555; --rule: #c8c8c8; --bad: #8b0000; --warn: #7a5600; --ok: #1f5130; }
* { box-sizing: border-box; }
body { font-family: "Helvetica Neue", Helvetica, Arial, "DejaVu Sans", sans-serif; color: var(--ink);
  max-width: 64rem; margin: 0 auto; padding: 1.5rem; line-height: 1.45; font-size: 15px; }
h1 { font-size: 1.7rem; margin: 0 0 .3rem; }
h2 { font-size: 1.25rem; border-bottom: 2px solid var(--ink); padding-bottom: .15rem; margin-top: 2rem; }
h3 { font-size: 1.05rem; margin: 1.2rem 0 .4rem; }
p.sub { color: var(--muted); margin-top: 0; }
table { border-collapse: collapse; margin: .5rem 0 1rem; font-variant-numeric: tabular-nums; font-size: .92em; }
.scroll { overflow-x: auto; }
th, td { border-bottom: 1px solid var(--rule); padding: .2rem .4rem; text-align: right; vertical-align: top; }
th { border-bottom: 2px solid var(--ink); font-weight: 600; }
th small { display: block; font-weight: 400; color: var(--muted); }
td.l, th.l { text-align: left; }
tr.unstable td.class { color: var(--bad); font-weight: 700; }
tr.unresolved td.class { color: var(--warn); font-style: italic; font-weight: 700; }
tr.stable td.class { color: var(--ok); }
.verdict { border: 3px solid var(--ink); padding: .8rem 1rem; margin: 1rem 0; }
.verdict.squeals { border-color: var(--bad); border-style: double; border-width: 6px; }
.verdict.unresolved { border-style: dashed; }
.verdict p { margin: .25rem 0; }
.verdict .big { font-size: 1.35rem; font-weight: 700; }
figure { margin: .8rem 0 1.2rem; }
figure svg { max-width: 100%; height: auto; display: block; }
figcaption { color: var(--muted); font-size: .9rem; }
.multiples { display: flex; flex-wrap: wrap; gap: .8rem; }
.multiples > div { flex: 1 1 26rem; min-width: 0; }
pre { background: #f4f4f4; padding: .6rem; overflow-x: auto; font-size: .85rem; }
td.cell { text-align: center; min-width: 3.2rem; }
dl.facts { display: grid; grid-template-columns: max-content 1fr; gap: .15rem 1rem; }
dl.facts dt { font-weight: 600; } dl.facts dd { margin: 0; overflow-wrap: anywhere; }
nav ol { columns: 2; }
.note { color: var(--muted); font-size: .9rem; }
@page { size: A4; margin: 15mm; }
@media print {
  body { max-width: none; padding: 0; font-size: 10.5pt; }
  nav { display: none; }
  h2 { break-after: avoid; } table, figure, .verdict { break-inside: avoid; }
  section { break-before: auto; }
}
"#;

/// One section of the report: its anchor, its heading and its HTML body (already escaped).
#[derive(Clone, Debug)]
pub struct Section {
    /// Anchor id (`verdict`, `locus`, ...).
    pub id: &'static str,
    /// Heading text.
    pub title: &'static str,
    /// The body, HTML.
    pub body: String,
}

/// The whole page: title, summary line, table of contents, then the sections in order.
pub fn page(title: &str, subtitle: &str, sections: &[Section]) -> String {
    let mut out = String::with_capacity(1 << 20);
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{}</title>\n<style>{CSS}</style>\n</head>\n<body>\n<header>\n<h1>{}</h1>\n\
         <p class=\"sub\">{}</p>\n</header>\n<nav><ol>",
        esc(title),
        esc(title),
        esc(subtitle)
    );
    for s in sections {
        let _ = write!(out, "<li><a href=\"#{}\">{}</a></li>", s.id, esc(s.title));
    }
    out.push_str("</ol></nav>\n<main>\n");
    for s in sections {
        let _ = write!(
            out,
            "<section id=\"{}\">\n<h2>{}</h2>\n{}\n</section>\n",
            s.id,
            esc(s.title),
            s.body
        );
    }
    out.push_str("</main>\n</body>\n</html>\n");
    out
}

/// A table with headings (each with an optional unit line) and rows of text cells; each row
/// may carry a class (`unstable`, `unresolved`, `stable`) that styles its `class` cell.
#[derive(Clone, Debug, Default)]
pub struct Table {
    /// Heading and unit of each column; a left-aligned column's heading starts with `<`.
    head: Vec<(String, String)>,
    /// Row class and cells.
    rows: Vec<(String, Vec<String>)>,
}

impl Table {
    /// A table with these `(heading, unit)` columns (`<heading` aligns the column left).
    pub fn new(head: &[(&str, &str)]) -> Table {
        Table {
            head: head
                .iter()
                .map(|(h, u)| (h.to_string(), u.to_string()))
                .collect(),
            rows: Vec::new(),
        }
    }

    /// Adds a row of text cells with a row class (empty for none).
    pub fn row(&mut self, class: &str, cells: Vec<String>) {
        self.rows.push((class.to_string(), cells));
    }

    /// The table as HTML, every cell escaped; the column headed `class` gets the class cell style.
    pub fn html(&self) -> String {
        let left: Vec<bool> = self.head.iter().map(|(h, _)| h.starts_with('<')).collect();
        let mut out = String::from("<div class=\"scroll\"><table>\n<thead><tr>");
        for (k, (h, u)) in self.head.iter().enumerate() {
            let _ = write!(
                out,
                "<th{}>{}{}</th>",
                if left[k] { " class=\"l\"" } else { "" },
                esc(h.trim_start_matches('<')),
                if u.is_empty() {
                    String::new()
                } else {
                    format!("<small>{}</small>", esc(u))
                }
            );
        }
        out.push_str("</tr></thead>\n<tbody>\n");
        for (class, cells) in &self.rows {
            if class.is_empty() {
                out.push_str("<tr>");
            } else {
                let _ = write!(out, "<tr class=\"{}\">", esc(class));
            }
            for (k, c) in cells.iter().enumerate() {
                let head = self.head.get(k).map_or("", |(h, _)| h.as_str());
                let attr = if head.trim_start_matches('<') == "class" {
                    " class=\"class l\""
                } else if left.get(k) == Some(&true) {
                    " class=\"l\""
                } else {
                    ""
                };
                let _ = write!(out, "<td{attr}>{}</td>", esc(c));
            }
            out.push_str("</tr>\n");
        }
        out.push_str("</tbody>\n</table></div>\n");
        out
    }
}

/// An inline SVG figure with a caption. The SVG comes from plotters; its XML namespace
/// attribute (a URI, not needed inline in HTML) is dropped so the page names no URL at all.
pub fn figure(svg: &str, caption: &str) -> String {
    let svg = svg
        .replace(" xmlns=\"http://www.w3.org/2000/svg\"", "")
        .replace(" xmlns:xlink=\"http://www.w3.org/1999/xlink\"", "");
    let svg = match svg.find("<svg") {
        Some(at) => &svg[at..],
        None => svg.as_str(),
    };
    format!(
        "<figure>\n{svg}\n<figcaption>{}</figcaption>\n</figure>\n",
        esc(caption)
    )
}

/// A paragraph of text.
pub fn p(text: &str) -> String {
    format!("<p>{}</p>\n", esc(text))
}

/// A note paragraph (muted).
pub fn note(text: &str) -> String {
    format!("<p class=\"note\">{}</p>\n", esc(text))
}

/// Preformatted text.
pub fn pre(text: &str) -> String {
    format!("<pre>{}</pre>\n", esc(text))
}

/// A definition list of `(term, text)` facts.
pub fn facts(items: &[(&str, String)]) -> String {
    let mut out = String::from("<dl class=\"facts\">\n");
    for (k, v) in items {
        let _ = writeln!(out, "<dt>{}</dt><dd>{}</dd>", esc(k), esc(v));
    }
    out.push_str("</dl>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn user_text_is_escaped_everywhere() {
        let evil = "<script>alert('x')</script> & \"q\"";
        assert_eq!(
            esc(evil),
            "&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt; &amp; &quot;q&quot;"
        );
        let mut t = Table::new(&[("<name", ""), ("value", "Hz")]);
        t.row("x\"y", vec![evil.into(), "1".into()]);
        let page = page(
            evil,
            evil,
            &[Section {
                id: "a",
                title: "T",
                body: t.html() + &facts(&[("k", evil.into())]),
            }],
        );
        assert!(!page.contains("<script>"), "{page}");
        assert!(page.contains("class=\"x&quot;y\""));
    }

    #[test]
    fn figures_name_no_url() {
        let svg = "<svg width=\"10\" height=\"10\" viewBox=\"0 0 10 10\" xmlns=\"http://www.w3.org/2000/svg\">\n</svg>";
        let f = figure(svg, "c <b>");
        assert!(!f.contains("http"), "{f}");
        assert!(f.contains("c &lt;b&gt;"));
    }
}
