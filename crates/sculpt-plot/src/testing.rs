//! Helpers for the unit tests: a tiny reader of the SVG that plotters writes
//! (one element per line, attributes in double quotes).

/// The contents of the `<text>` elements, unescaped.
pub(crate) fn texts(svg: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(start) = rest.find("<text") {
        let after = &rest[start..];
        let open_end = after.find('>').expect("an unclosed <text> tag");
        let body = &after[open_end + 1..];
        let close = body.find("</text>").expect("a <text> without </text>");
        out.push(
            body[..close]
                .trim()
                .replace("&lt;", "<")
                .replace("&gt;", ">")
                .replace("&quot;", "\"")
                .replace("&apos;", "'")
                .replace("&amp;", "&"),
        );
        rest = &body[close..];
    }
    out
}

/// `svg` is a whole SVG document containing every text of `expected`.
pub(crate) fn assert_texts(svg: &str, expected: &[&str]) {
    assert!(
        svg.starts_with("<svg"),
        "not an SVG: {}",
        &svg[..svg.len().min(80)]
    );
    assert!(svg.trim_end().ends_with("</svg>"));
    let texts = texts(svg);
    for e in expected {
        assert!(texts.iter().any(|t| t == e), "no text {e:?} in {texts:?}");
    }
}

/// One element's attributes, as written.
#[derive(Debug, Clone)]
pub(crate) struct Element {
    attrs: Vec<(String, String)>,
}

impl Element {
    /// The value of attribute `key`.
    pub(crate) fn attr(&self, key: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    /// A numeric attribute.
    pub(crate) fn num(&self, key: &str) -> f64 {
        let v = self
            .attr(key)
            .unwrap_or_else(|| panic!("no {key} in {self:?}"));
        v.parse()
            .unwrap_or_else(|_| panic!("{key}={v:?} is not a number"))
    }

    /// The `points` of a polyline or polygon.
    pub(crate) fn points(&self) -> Vec<(i32, i32)> {
        self.attr("points")
            .unwrap_or_default()
            .split_whitespace()
            .map(|p| {
                let (x, y) = p.split_once(',').expect("x,y");
                (x.parse().expect("x"), y.parse().expect("y"))
            })
            .collect()
    }
}

/// The elements named `name` (`polyline`, `circle`, …), in document order.
pub(crate) fn elements(svg: &str, name: &str) -> Vec<Element> {
    let open = format!("<{name} ");
    svg.lines()
        .filter_map(|l| l.trim_start().strip_prefix(open.as_str()))
        .map(|rest| Element {
            attrs: parse_attrs(rest),
        })
        .collect()
}

fn parse_attrs(mut rest: &str) -> Vec<(String, String)> {
    let mut attrs = Vec::new();
    while let Some(eq) = rest.find("=\"") {
        let key = rest[..eq].trim().to_owned();
        let value_start = eq + 2;
        let len = rest[value_start..].find('"').expect("a closing quote");
        attrs.push((key, rest[value_start..value_start + len].to_owned()));
        rest = &rest[value_start + len + 1..];
    }
    attrs
}

/// The polylines stroked in `color` (e.g. `"#0072B2"`).
pub(crate) fn polylines_in(svg: &str, color: &str) -> Vec<Element> {
    elements(svg, "polyline")
        .into_iter()
        .filter(|e| e.attr("stroke") == Some(color))
        .collect()
}

/// The y of the `<text>` element whose content is `content`.
pub(crate) fn text_y(svg: &str, content: &str) -> i32 {
    let end = svg
        .find(&format!(">\n{content}\n</text>"))
        .unwrap_or_else(|| panic!("no text {content:?}"));
    let tag = &svg[svg[..end].rfind("<text").expect("<text")..end];
    let y = tag.split(" y=\"").nth(1).expect("y");
    y[..y.find('"').expect("quote")].parse().expect("a number")
}
