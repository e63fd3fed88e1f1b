//! `--pdf FILE`: the same page printed to PDF by headless Chromium (its print CSS: A4 pages),
//! when a Chromium is installed; otherwise a short error that says how to install one.

use crate::cli::error::CliError;
use model_core::__private::brake::shown;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The browsers tried, in order.
const BROWSERS: [&str; 3] = ["chromium-headless-shell", "chromium", "chromium-browser"];

/// Longest a print may take before the browser is stopped (a hung browser is a failure).
const TIMEOUT: Duration = Duration::from_secs(120);

/// The first headless Chromium on PATH; a usage error naming how to install one when none is.
pub fn browser() -> Result<PathBuf, CliError> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    BROWSERS
        .iter()
        .flat_map(|b| std::env::split_paths(&path).map(move |d| d.join(b)))
        .find(|p| p.is_file())
        .ok_or_else(|| {
            CliError::usage(
                "--pdf needs headless Chromium on PATH (chromium-headless-shell or chromium); \
                 on Debian: apt-get install chromium-headless-shell",
            )
        })
}

/// A `file://` URL of an absolute path, every byte outside the unreserved set and `/`
/// percent-encoded (so spaces, `#` and `%` in a file name survive).
fn file_url(path: &Path) -> String {
    let mut url = String::from("file://");
    for b in path.to_string_lossy().bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) {
            url.push(b as char);
        } else {
            url.push_str(&format!("%{b:02X}"));
        }
    }
    url
}

/// Prints the HTML file `html` to `pdf` with `browser` (through a file beside `pdf`, renamed
/// into place), stopping the browser after [`TIMEOUT`].
pub fn print(browser: &Path, html: &Path, pdf: &Path) -> Result<(), CliError> {
    let page = html
        .canonicalize()
        .map_err(|e| CliError::failure(format!("--pdf: {}: {e}", shown(html))))?;
    super::super::files::write_file(pdf, "--pdf", |tmp| {
        let mut child = Command::new(browser)
            .args([
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--disable-background-networking",
                "--no-pdf-header-footer",
            ])
            .arg(format!("--print-to-pdf={}", tmp.display()))
            .arg(file_url(&page))
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .map_err(|e| {
                CliError::failure(format!("--pdf: starting {}: {e}", browser.display()))
            })?;
        let start = Instant::now();
        let status = loop {
            match child.try_wait() {
                Ok(Some(status)) => break status,
                Ok(None) if start.elapsed() < TIMEOUT => {
                    std::thread::sleep(Duration::from_millis(50))
                }
                Ok(None) => {
                    let _ = child.kill();
                    let _ = child.wait();
                    return Err(CliError::failure(format!(
                        "--pdf: {} did not finish within {} s",
                        browser.display(),
                        TIMEOUT.as_secs()
                    )));
                }
                Err(e) => return Err(CliError::failure(format!("--pdf: {e}"))),
            }
        };
        let written = std::fs::metadata(tmp).map(|m| m.len()).unwrap_or(0);
        if !status.success() || written == 0 {
            return Err(CliError::failure(format!(
                "--pdf: {} printed no PDF ({status})",
                browser.display()
            )));
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::file_url;
    use std::path::Path;

    #[test]
    fn file_urls_encode_what_a_url_cannot_hold() {
        assert_eq!(
            file_url(Path::new("/tmp/a b#1%.html")),
            "file:///tmp/a%20b%231%25.html"
        );
    }
}
