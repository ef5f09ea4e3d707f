//! `index.html`: a static page (no scripts, no outside resources) with the demo's tables and
//! every picture it wrote, grouped by section in the order they were made.

use super::pictures::Picture;
use super::table::{escape, Table};

const STYLE: &str = "body{font-family:sans-serif;margin:2em;color:#222;background:#fafaf8}\
table{border-collapse:collapse;margin:1em 0}caption{font-weight:bold;text-align:left;padding:.3em 0}\
th,td{border:1px solid #ccc;padding:.25em .6em;text-align:right}th:first-child,td:first-child{text-align:left}\
th{background:#eee}.notes{font-size:90%;color:#555}figure{margin:1em 0}\
img{max-width:100%;height:auto;border:1px solid #ddd}figcaption{font-size:90%;color:#444}";

/// The page: a heading, the `intro` paragraph, the `tables`, then the `pictures` under a
/// heading per section. Picture paths are relative to the page (`pictures/<file>`).
pub fn index_page(intro: &str, tables: &[&Table], pictures: &[Picture]) -> String {
    let mut html = format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>cagecast demo</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<h1>cagecast demo</h1>\n<p>{}</p>\n",
        escape(intro)
    );
    html.push_str("<h2>Figures</h2>\n");
    for table in tables {
        html.push_str(&table.to_html());
    }
    let mut section = None;
    for picture in pictures {
        if section != Some(&picture.section) {
            html.push_str(&format!("<h2>{}</h2>\n", escape(&picture.section)));
            section = Some(&picture.section);
        }
        html.push_str(&format!(
            "<figure>\n<img src=\"pictures/{}\" width=\"{}\" height=\"{}\" alt=\"{}\">\n<figcaption>{}</figcaption>\n</figure>\n",
            escape(&picture.file),
            picture.width,
            picture.height,
            escape(&picture.title),
            escape(&picture.title)
        ));
    }
    html.push_str("</body>\n</html>\n");
    html
}

#[cfg(test)]
mod tests {
    use super::*;

    fn picture(file: &str, section: &str) -> Picture {
        Picture {
            file: file.into(),
            section: section.into(),
            title: format!("the {file}"),
            width: 10,
            height: 20,
        }
    }

    #[test]
    fn every_picture_and_table_is_on_the_page_without_scripts() {
        let mut table = Table::new("Fit", &["character", "mean %"]);
        table.push(vec!["fat".into(), "0.15".into()]);
        let pictures = [
            picture("a.png", "fat"),
            picture("b.png", "fat"),
            picture("c.png", "density"),
        ];
        let html = index_page("intro & more", &[&table], &pictures);
        for p in &pictures {
            assert!(html.contains(&format!(
                "<img src=\"pictures/{}\" width=\"10\" height=\"20\"",
                p.file
            )));
        }
        assert_eq!(html.matches("<h2>fat</h2>").count(), 1);
        assert!(html.contains("<h2>density</h2>"));
        assert!(html.contains("<td>0.15</td>"));
        assert!(html.contains("intro &amp; more"));
        assert!(!html.contains("<script"));
    }
}
