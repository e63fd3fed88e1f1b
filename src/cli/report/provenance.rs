//! Provenance: the program's version and git commit, the command line, the date (UTC) and how
//! long each section took.

use super::html::{self, Section, Table};
use super::Context;
use crate::cli::format;
use std::time::{SystemTime, UNIX_EPOCH};

/// `YYYY-MM-DD HH:MM:SS UTC` of a count of seconds since 1970 (proleptic Gregorian calendar,
/// Howard Hinnant's days-to-civil algorithm).
pub fn utc(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02} {:02}:{:02}:{:02} UTC",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

/// The command line as typed, each argument quoted where the shell would need it.
fn command_line() -> String {
    std::env::args()
        .map(|a| {
            if !a.is_empty()
                && a.chars()
                    .all(|c| c.is_ascii_alphanumeric() || "-_./:=,+@%".contains(c))
            {
                a
            } else {
                format!("'{}'", a.replace('\'', "'\\''"))
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// The provenance section: `times` are each section's seconds, `total` the whole run's.
pub fn section(cx: &Context, times: &[(&str, f64)], total: f64) -> Section {
    let now = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let mut body = html::facts(&[
        ("program", format!("squeal {}", env!("CARGO_PKG_VERSION"))),
        (
            "git commit",
            option_env!("SQUEAL_GIT_REVISION")
                .unwrap_or("unknown (not built from a git checkout)")
                .to_string(),
        ),
        ("command line", command_line()),
        ("date", utc(now)),
        ("brake", cx.title.clone()),
    ]);
    let mut t = Table::new(&[("<section", ""), ("time", "s")]);
    for (name, secs) in times {
        t.row("", vec![name.to_string(), format::fixed(*secs, 3)]);
    }
    t.row("", vec!["whole report".into(), format::fixed(total, 3)]);
    body.push_str("<h3>Time per section</h3>\n");
    body.push_str(&t.html());
    Section {
        id: "provenance",
        title: "Provenance",
        body,
    }
}

#[cfg(test)]
mod tests {
    use super::utc;

    #[test]
    fn utc_dates_match_known_instants() {
        assert_eq!(utc(0), "1970-01-01 00:00:00 UTC");
        // 2000-02-29 (a leap day of a century leap year) 12:34:56.
        assert_eq!(utc(951_827_696), "2000-02-29 12:34:56 UTC");
        // 2026-12-24 13:45:15, as `date -u` printed it.
        assert_eq!(utc(1_798_119_915), "2026-12-24 13:45:15 UTC");
    }
}
