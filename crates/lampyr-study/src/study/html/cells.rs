//! The page's numbers: each one read from `report.json` by its JSON pointer and written with the
//! pointer and the exact value beside it (`data-key`, `data-value`), so that a reader's script, a
//! test or a person checking the page can find where every figure comes from.

use serde_json::Value;

/// `text` with HTML's special characters escaped (for text and attribute values): XML's escapes,
/// which HTML reads alike.
pub fn escape(text: &str) -> String {
    lampyr::render::svg::escape(text)
}

/// `value` with `decimals` decimals, a minus as '-', never "-0".
pub fn fixed(value: f64, decimals: usize) -> String {
    let text = format!("{:.*}", decimals, value);
    if text.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        text.trim_start_matches('-').to_string()
    } else {
        text
    }
}

/// How a figure is shown.
#[derive(Clone, Copy, Debug)]
pub struct Shown<'a> {
    /// Decimals written.
    pub decimals: usize,
    /// Multiplies the value for showing (100 for a fraction shown in %); the `data-scale` attribute
    /// says so where it is not 1.
    pub scale: f64,
    /// The unit written after the number (and a space), or "" for none.
    pub unit: &'a str,
    /// Written as `m.mmme-x` (`decimals` decimals in the mantissa), for figures near zero such as
    /// a relative error.
    pub scientific: bool,
}

impl<'a> Shown<'a> {
    pub fn new(decimals: usize, unit: &'a str) -> Shown<'a> {
        Shown { decimals, scale: 1.0, unit, scientific: false }
    }
    /// A fraction shown in % with `decimals` decimals.
    pub fn percent(decimals: usize) -> Shown<'static> {
        Shown { decimals, scale: 100.0, unit: "%", scientific: false }
    }
    /// A figure in scientific notation with `decimals` decimals in the mantissa.
    pub fn scientific(decimals: usize) -> Shown<'static> {
        Shown { decimals, scale: 1.0, unit: "", scientific: true }
    }
    /// The number as shown, without its unit.
    pub fn number(&self, v: f64) -> String {
        if self.scientific {
            let text = format!("{:.*e}", self.decimals, v * self.scale);
            text.strip_prefix("-")
                .filter(|t| t.trim_start_matches(['0', '.']).starts_with('e'))
                .map_or(text.clone(), String::from)
        } else {
            fixed(v * self.scale, self.decimals)
        }
    }
}

/// The number at `pointer` in `report`, as an element `tag` (`td`, `span`) holding it shown as
/// `shown`, with its pointer and exact value; a null value shows as "–" with `data-value="null"`,
/// and a key the report lacks as a bare "–".
pub fn figure(report: &Value, pointer: &str, shown: Shown, tag: &str) -> String {
    let class = if tag == "td" { " class=\"num\"" } else { " class=\"figure\"" };
    let Some(found) = report.pointer(pointer) else { return format!("<{tag}{class}>–</{tag}>") };
    let scale = if shown.scale != 1.0 { format!(" data-scale=\"{}\"", shown.scale) } else { String::new() };
    match found.as_f64() {
        Some(v) => {
            let unit = if shown.unit.is_empty() { String::new() } else { format!("\u{a0}{}", escape(shown.unit)) };
            // The value exactly as report.json writes it.
            format!(
                "<{tag}{class} data-key=\"{}\" data-value=\"{}\"{scale}>{}{unit}</{tag}>",
                escape(pointer),
                escape(&found.to_string()),
                shown.number(v)
            )
        }
        None => format!("<{tag}{class} data-key=\"{}\" data-value=\"null\"{scale}>–</{tag}>", escape(pointer)),
    }
}

/// [`figure`] in a table cell.
pub fn cell(report: &Value, pointer: &str, shown: Shown) -> String {
    figure(report, pointer, shown, "td")
}

/// A row of a two-column table of figures: the name, then the figure; none where the report lacks
/// the key (a part of the study that did not run).
pub fn row(name: &str, report: &Value, pointer: &str, shown: Shown) -> String {
    if report.pointer(pointer).is_none() {
        return String::new();
    }
    format!("<tr><th scope=\"row\">{name}</th>{}</tr>\n", cell(report, pointer, shown))
}

/// A table cell holding text that is not a figure of the report.
pub fn text_cell(text: &str) -> String {
    format!("<td>{}</td>", escape(text))
}

/// The string at `pointer`, or "".
pub fn text<'a>(report: &'a Value, pointer: &str) -> &'a str {
    report.pointer(pointer).and_then(Value::as_str).unwrap_or("")
}

/// Whether `pointer` holds something other than null.
pub fn has(report: &Value, pointer: &str) -> bool {
    report.pointer(pointer).is_some_and(|v| !v.is_null())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn figures_carry_their_pointer_and_exact_value() {
        let r = json!({ "a": { "b": 33.41281386276829, "f": 0.5435 }, "n": null });
        let c = cell(&r, "/a/b", Shown::new(1, "lx"));
        assert_eq!(c, "<td class=\"num\" data-key=\"/a/b\" data-value=\"33.41281386276829\">33.4\u{a0}lx</td>");
        let p = figure(&r, "/a/f", Shown::percent(2), "span");
        assert!(p.contains("data-scale=\"100\"") && p.contains(">54.35\u{a0}%</span>"), "{p}");
        assert!(cell(&r, "/n", Shown::new(1, "")).contains("data-value=\"null\">–<"));
        assert_eq!(cell(&r, "/missing", Shown::new(1, "")), "<td class=\"num\">–</td>");
        assert_eq!(row("missing", &r, "/missing", Shown::new(1, "")), "");
        assert_eq!(fixed(-0.0001, 2), "0.00");
        assert_eq!(Shown::scientific(2).number(-1.171248283545387e-15), "-1.17e-15");
        assert_eq!(Shown::scientific(1).number(-0.0), "0.0e0");
        assert_eq!(escape("<a href=\"x\">&'"), "&lt;a href=&quot;x&quot;&gt;&amp;&apos;");
    }
}
