//! A table of figures, printed as aligned text on the terminal and as HTML in the page, from
//! one source so both always show the same numbers. The text fits [`TEXT_WIDTH`] columns.

/// Widest line of a table's text: columns beyond it continue in another block of the same
/// rows, and titles and notes wrap at word boundaries.
pub const TEXT_WIDTH: usize = 120;
/// Between two columns of the text.
const COLUMN_GAP: &str = "  ";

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
    /// then the notes, every line at most [`TEXT_WIDTH`] characters (unless one cell alone is
    /// wider): columns that do not fit continue in further blocks, each led by the first
    /// column again, and the title and notes wrap.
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
        let line = |cells: &[String], columns: &[usize]| {
            let parts: Vec<String> = columns
                .iter()
                .map(|&c| {
                    let (cell, w) = (&cells[c], widths[c]);
                    if c == 0 {
                        format!("{cell:<w$}")
                    } else {
                        format!("{cell:>w$}")
                    }
                })
                .collect();
            parts.join(COLUMN_GAP).trim_end().to_string()
        };
        let mut text = wrap(&self.title, "", "");
        for (k, columns) in column_blocks(&widths).iter().enumerate() {
            if k > 0 {
                text.push('\n');
            }
            text.push_str(&line(&self.headers, columns));
            text.push('\n');
            for row in &self.rows {
                text.push_str(&line(row, columns));
                text.push('\n');
            }
        }
        for note in &self.notes {
            text.push_str(&wrap(note, "  ", "    "));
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

/// The columns of each text block: the first column, then as many of the others, in order,
/// as fit in [`TEXT_WIDTH`] (at least one per block).
fn column_blocks(widths: &[usize]) -> Vec<Vec<usize>> {
    let Some(&first) = widths.first() else {
        return vec![vec![]];
    };
    let mut blocks = vec![vec![0]];
    let mut used = first;
    for (c, &w) in widths.iter().enumerate().skip(1) {
        let block = blocks.last_mut().expect("blocks start non-empty");
        if block.len() > 1 && used + COLUMN_GAP.len() + w > TEXT_WIDTH {
            blocks.push(vec![0, c]);
            used = first + COLUMN_GAP.len() + w;
        } else {
            block.push(c);
            used += COLUMN_GAP.len() + w;
        }
    }
    blocks
}

/// `text` broken at spaces into lines of at most [`TEXT_WIDTH`] characters (a longer word
/// stays whole), the first led by `first`, the others by `rest`, each ending in a newline.
fn wrap(text: &str, first: &str, rest: &str) -> String {
    let mut out = String::new();
    let mut line = first.to_string();
    let mut empty = true;
    for word in text.split(' ').filter(|w| !w.is_empty()) {
        if !empty && line.chars().count() + 1 + word.chars().count() > TEXT_WIDTH {
            out.push_str(&line);
            out.push('\n');
            line = rest.to_string();
            empty = true;
        }
        if !empty {
            line.push(' ');
        }
        line.push_str(word);
        empty = false;
    }
    out.push_str(&line);
    out.push('\n');
    out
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
    fn wide_tables_continue_in_blocks_that_fit_and_notes_wrap() {
        let headers: Vec<String> = (0..14).map(|k| format!("column number {k}")).collect();
        let header_refs: Vec<&str> = headers.iter().map(String::as_str).collect();
        let mut table = Table::new(&"a long title ".repeat(12), &header_refs);
        table.push((0..14).map(|k| format!("{}", k * 1000)).collect());
        table.push(vec!["second row".into()]);
        table.note(&"a note that goes on and on ".repeat(10));
        let text = table.to_text();
        for line in text.lines() {
            assert!(
                line.chars().count() <= TEXT_WIDTH,
                "{} chars: {line}",
                line.len()
            );
        }
        // Every header and cell is still there, and each block starts with the first column.
        for header in &headers {
            assert!(text.contains(header.as_str()), "{header}");
        }
        assert!(text.contains("13000"));
        let blocks = text.matches("column number 0").count();
        assert!(blocks >= 2, "{text}");
        assert_eq!(text.matches("second row").count(), blocks);
        let note_lines: Vec<&str> = text.lines().filter(|l| l.contains("on and on")).collect();
        assert!(note_lines.len() >= 2);
        assert!(note_lines[0].starts_with("  a note") && note_lines[1].starts_with("    "));
        assert_eq!(
            sample().to_text().lines().count(),
            5,
            "a narrow table stays one block"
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
