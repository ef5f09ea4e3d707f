//! A table of figures, printed as aligned text on the terminal and as HTML in the page, from
//! one source so both always show the same numbers.

/// A titled table; every row has one cell per header.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub title: String,
    pub headers: Vec<String>,
    pub rows: Vec<Vec<String>>,
    /// Notes printed under the table (what the columns mean).
    pub notes: Vec<String>,
}

impl Table {
    pub fn new(title: &str, headers: &[&str]) -> Table {
        Table {
            title: title.to_string(),
            headers: headers.iter().map(|h| h.to_string()).collect(),
            rows: Vec::new(),
            notes: Vec::new(),
        }
    }

    /// Adds a row; missing cells are left blank and extra ones dropped.
    pub fn push(&mut self, mut row: Vec<String>) {
        row.resize(self.headers.len(), String::new());
        self.rows.push(row);
    }

    pub fn note(&mut self, note: &str) {
        self.notes.push(note.to_string());
    }

    /// The title, then the columns aligned (the first to the left, the others to the right),
    /// then the notes.
    pub fn to_text(&self) -> String {
        let widths: Vec<usize> = (0..self.headers.len())
            .map(|c| {
                self.rows
                    .iter()
                    .map(|r| r[c].chars().count())
                    .chain([self.headers[c].chars().count()])
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let line = |cells: &[String]| {
            let parts: Vec<String> = cells
                .iter()
                .zip(&widths)
                .enumerate()
                .map(|(c, (cell, &w))| {
                    if c == 0 {
                        format!("{cell:<w$}")
                    } else {
                        format!("{cell:>w$}")
                    }
                })
                .collect();
            parts.join("  ").trim_end().to_string()
        };
        let mut text = format!("{}\n{}\n", self.title, line(&self.headers));
        for row in &self.rows {
            text.push_str(&line(row));
            text.push('\n');
        }
        for note in &self.notes {
            text.push_str(&format!("  {note}\n"));
        }
        text
    }

    /// An HTML `<table>` with the title as its caption and the notes in a paragraph after it.
    pub fn to_html(&self) -> String {
        let cells = |tag: &str, row: &[String]| -> String {
            row.iter()
                .map(|c| format!("<{tag}>{}</{tag}>", escape(c)))
                .collect()
        };
        let mut html = format!(
            "<table>\n<caption>{}</caption>\n<thead><tr>{}</tr></thead>\n<tbody>\n",
            escape(&self.title),
            cells("th", &self.headers)
        );
        for row in &self.rows {
            html.push_str(&format!("<tr>{}</tr>\n", cells("td", row)));
        }
        html.push_str("</tbody>\n</table>\n");
        if !self.notes.is_empty() {
            let notes: Vec<String> = self.notes.iter().map(|n| escape(n)).collect();
            html.push_str(&format!(
                "<p class=\"notes\">{}</p>\n",
                notes.join("<br>\n")
            ));
        }
        html
    }
}

/// `text` with the characters HTML gives a meaning to replaced by entities.
pub fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A figure with `decimals` decimals, or "-" when it is missing or not finite.
pub fn figure(value: Option<f64>, decimals: usize) -> String {
    match value {
        Some(v) if v.is_finite() => format!("{v:.decimals$}"),
        _ => "-".to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Table {
        let mut table = Table::new("Fit", &["character", "mean %"]);
        table.push(vec!["fat".into(), "0.152".into()]);
        table.push(vec!["slim_female".into()]);
        table.note("a <note>");
        table
    }

    #[test]
    fn text_aligns_columns() {
        assert_eq!(
            sample().to_text(),
            "Fit\ncharacter    mean %\nfat           0.152\nslim_female\n  a <note>\n"
        );
    }

    #[test]
    fn html_escapes_and_keeps_every_cell() {
        let html = sample().to_html();
        assert!(html.contains("<caption>Fit</caption>"));
        assert!(html.contains("<tr><td>fat</td><td>0.152</td></tr>"));
        assert!(html.contains("<tr><td>slim_female</td><td></td></tr>"));
        assert!(html.contains("a &lt;note&gt;"));
    }

    #[test]
    fn figures_show_missing_values_as_a_dash() {
        assert_eq!(figure(Some(1.23456), 3), "1.235");
        assert_eq!(figure(None, 2), "-");
        assert_eq!(figure(Some(f64::NAN), 2), "-");
    }
}
