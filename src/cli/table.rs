//! Aligned plain-text tables: a name row, a unit row, then data rows.

/// How a column's cells line up.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Align {
    /// Flush left (text).
    Left,
    /// Flush right (numbers).
    Right,
}

/// A plain-text table with a header of names and units.
#[derive(Clone, Debug, Default)]
pub struct Table {
    names: Vec<String>,
    units: Vec<String>,
    align: Vec<Align>,
    rows: Vec<Vec<String>>,
}

impl Table {
    /// A table with columns `(name, unit, alignment)`.
    pub fn new(columns: &[(&str, &str, Align)]) -> Table {
        Table {
            names: columns.iter().map(|c| c.0.to_string()).collect(),
            units: columns.iter().map(|c| c.1.to_string()).collect(),
            align: columns.iter().map(|c| c.2).collect(),
            rows: Vec::new(),
        }
    }

    /// Appends a row (one cell per column).
    pub fn row(&mut self, cells: Vec<String>) {
        debug_assert_eq!(cells.len(), self.names.len());
        self.rows.push(cells);
    }

    /// The table as lines indented by `indent` spaces, columns two spaces apart.
    pub fn render(&self, indent: usize) -> String {
        let width = |s: &str| s.chars().count();
        let widths: Vec<usize> = (0..self.names.len())
            .map(|j| {
                std::iter::once(&self.names[j])
                    .chain(std::iter::once(&self.units[j]))
                    .chain(self.rows.iter().map(|r| &r[j]))
                    .map(|s| width(s))
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let mut out = String::new();
        let has_units = self.units.iter().any(|u| !u.is_empty());
        let header = std::iter::once(&self.names).chain(has_units.then_some(&self.units));
        for cells in header.chain(self.rows.iter()) {
            let mut line = " ".repeat(indent);
            for (j, cell) in cells.iter().enumerate() {
                if j > 0 {
                    line.push_str("  ");
                }
                let pad = " ".repeat(widths[j] - width(cell));
                match self.align[j] {
                    Align::Left => {
                        line.push_str(cell);
                        line.push_str(&pad);
                    }
                    Align::Right => {
                        line.push_str(&pad);
                        line.push_str(cell);
                    }
                }
            }
            out.push_str(line.trim_end());
            out.push('\n');
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_line_up() {
        let mut t = Table::new(&[("a", "", Align::Left), ("value", "Hz", Align::Right)]);
        t.row(vec!["long text".into(), "1.5".into()]);
        t.row(vec!["x".into(), "12345.25".into()]);
        let s = t.render(1);
        let lines: Vec<&str> = s.lines().collect();
        assert_eq!(lines[0], " a             value");
        assert_eq!(lines[1], "                  Hz");
        assert_eq!(lines[2], " long text       1.5");
        assert_eq!(lines[3], " x          12345.25");
    }
}
