//! Where each value of a RON document starts, by its path in the document.
//!
//! serde gives the scenario's values but not their places, so the text is
//! read a second time by a small tokenizer and walker that records, for
//! every value, its path and its span:
//!
//! - a struct field or a named field of an enum variant: `task.final_reward`,
//!   `world.sensing_radius`, `learning.probabilities.model.per_cell`;
//! - a list element: `timeline[3]`, `world.maps[2]`;
//! - a tuple element, an argument of a tuple variant or of `Some`:
//!   `task.avoid[0].1`, `timeline[1].0.0`, `world.points.0`;
//! - the document itself: the empty path.
//!
//! Comments (line, nested block), strings (escaped, raw, byte), chars,
//! numbers, raw identifiers (`r#name`) and `#![enable(...)]` attributes are
//! read and skipped as RON reads them, so a word inside a comment or a
//! string never counts as a place. The walker never fails: on text that is
//! not RON it records what it could read and stops.

/// One recorded value.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Entry {
    path: String,
    /// Byte offsets of the value's first and one-past-last character (`end`
    /// is `usize::MAX` for a value left open by truncated text).
    start: usize,
    end: usize,
}

/// The places of one document's values.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct Spans {
    text: String,
    entries: Vec<Entry>,
}

/// Deeper nesting is not walked (RON's own recursion limit is 128).
const MAX_DEPTH: usize = 128;

impl Spans {
    /// Reads `text` (any text: nothing here fails).
    pub fn parse(text: &str) -> Spans {
        let tokens = tokenize(text);
        let mut walker = Walker {
            text,
            tokens: &tokens,
            at: 0,
            entries: Vec::new(),
        };
        walker.value(String::new(), 0);
        Spans {
            text: text.to_string(),
            entries: walker.entries,
        }
    }

    /// 1-based line and column (in characters) of the value at `path`.
    pub fn get(&self, path: &str) -> Option<(usize, usize)> {
        let e = self.entries.iter().find(|e| e.path == path)?;
        Some(line_column(&self.text, e.start))
    }

    /// The value at `path`, or else at its closest recorded ancestor (a
    /// field left to its default is located at the struct that omits it),
    /// or else 1:1.
    pub fn locate(&self, path: &str) -> (usize, usize) {
        let mut path = path;
        loop {
            if let Some(at) = self.get(path) {
                return at;
            }
            match parent(path) {
                Some(p) => path = p,
                None => return (1, 1),
            }
        }
    }

    /// The path of the innermost value that contains 1-based `line:column`
    /// (where a parser stopped), if any but the document itself.
    pub fn path_at(&self, line: usize, column: usize) -> Option<&str> {
        let offset = offset_of(&self.text, line, column)?;
        self.entries
            .iter()
            .filter(|e| e.start <= offset && offset < e.end && !e.path.is_empty())
            .max_by_key(|e| e.start)
            .map(|e| e.path.as_str())
    }
}

/// The path one level up: `a.b[2]` → `a.b`, `a.b` → `a`, `a` → ``, `` →
/// none.
fn parent(path: &str) -> Option<&str> {
    if path.is_empty() {
        return None;
    }
    Some(match path.rfind(['.', '[']) {
        Some(i) => &path[..i],
        None => "",
    })
}

/// 1-based line and column (in characters) of byte `offset` in `text`.
pub(crate) fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// The byte offset of 1-based `line:column` (in characters), if in `text`.
fn offset_of(text: &str, line: usize, column: usize) -> Option<usize> {
    let mut start = 0;
    for _ in 1..line {
        start += text[start..].find('\n')? + 1;
    }
    let rest = &text[start..];
    let within = rest
        .char_indices()
        .nth(column.saturating_sub(1))
        .map_or(rest.len(), |(i, _)| i);
    Some(start + within)
}

/// A token's kind; its text is `text[start..end]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    /// An identifier (a raw one included), which may name a struct, a
    /// variant, a field or a unit value (`true`, `None`, `inf`).
    Ident,
    /// A string, char or number.
    Literal,
    /// One of `( ) [ ] { } , :`.
    Punct(u8),
}

#[derive(Clone, Copy, Debug)]
struct Token {
    kind: Kind,
    start: usize,
    end: usize,
}

fn tokenize(text: &str) -> Vec<Token> {
    let bytes = text.as_bytes();
    let mut tokens = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let (kind, end) = match bytes[i] {
            b if b.is_ascii_whitespace() => (None, i + 1),
            b'/' if bytes.get(i + 1) == Some(&b'/') => (None, line_end(bytes, i)),
            b'/' if bytes.get(i + 1) == Some(&b'*') => (None, block_comment_end(bytes, i)),
            b'#' if bytes.get(i + 1) == Some(&b'!') => (None, attribute_end(bytes, i)),
            b'"' => (Some(Kind::Literal), string_end(bytes, i + 1)),
            b'\'' => (Some(Kind::Literal), char_end(bytes, i + 1)),
            b'r' | b'b' if raw_string_at(bytes, i).is_some() => {
                let (hashes, open) = raw_string_at(bytes, i).unwrap_or((0, i));
                (Some(Kind::Literal), raw_string_end(bytes, open + 1, hashes))
            }
            b'b' if bytes.get(i + 1) == Some(&b'"') => {
                (Some(Kind::Literal), string_end(bytes, i + 2))
            }
            b'r' if bytes.get(i + 1) == Some(&b'#') => (Some(Kind::Ident), word_end(bytes, i + 2)),
            b'(' | b')' | b'[' | b']' | b'{' | b'}' | b',' | b':' => {
                (Some(Kind::Punct(bytes[i])), i + 1)
            }
            b'+' | b'-' | b'.' | b'0'..=b'9' => (Some(Kind::Literal), number_end(bytes, i)),
            b if b == b'_' || b.is_ascii_alphabetic() => (Some(Kind::Ident), word_end(bytes, i)),
            // Any other character (non-ASCII included) is skipped whole.
            _ => (None, i + text[i..].chars().next().map_or(1, char::len_utf8)),
        };
        if let Some(kind) = kind {
            tokens.push(Token {
                kind,
                start: i,
                end,
            });
        }
        i = end.max(i + 1);
    }
    tokens
}

fn line_end(bytes: &[u8], from: usize) -> usize {
    bytes[from..]
        .iter()
        .position(|&b| b == b'\n')
        .map_or(bytes.len(), |p| from + p)
}

/// Block comments nest in RON.
fn block_comment_end(bytes: &[u8], from: usize) -> usize {
    let mut depth = 0usize;
    let mut i = from;
    while i + 1 < bytes.len() {
        match (bytes[i], bytes[i + 1]) {
            (b'/', b'*') => {
                depth += 1;
                i += 2;
            }
            (b'*', b'/') => {
                depth -= 1;
                i += 2;
                if depth == 0 {
                    return i;
                }
            }
            _ => i += 1,
        }
    }
    bytes.len()
}

/// `#![enable(...)]`: up to the closing `]`.
fn attribute_end(bytes: &[u8], from: usize) -> usize {
    bytes[from..]
        .iter()
        .position(|&b| b == b']')
        .map_or(bytes.len(), |p| from + p + 1)
}

/// After the opening quote: past the closing one, escapes skipped.
fn string_end(bytes: &[u8], mut i: usize) -> usize {
    while i < bytes.len() {
        match bytes[i] {
            b'\\' => i += 2,
            b'"' => return i + 1,
            _ => i += 1,
        }
    }
    bytes.len()
}

fn char_end(bytes: &[u8], mut i: usize) -> usize {
    while i < bytes.len() {
        match bytes[i] {
            b'\\' => i += 2,
            b'\'' => return i + 1,
            b'\n' => return i,
            _ => i += 1,
        }
    }
    bytes.len()
}

/// `r"…"`, `r#"…"#`, `br"…"`: the number of `#` and the offset of the
/// opening quote.
fn raw_string_at(bytes: &[u8], i: usize) -> Option<(usize, usize)> {
    let mut j = i;
    if bytes[j] == b'b' {
        j += 1;
    }
    if bytes.get(j) != Some(&b'r') {
        return None;
    }
    j += 1;
    let hashes = bytes[j..].iter().take_while(|&&b| b == b'#').count();
    (bytes.get(j + hashes) == Some(&b'"')).then_some((hashes, j + hashes))
}

fn raw_string_end(bytes: &[u8], mut i: usize, hashes: usize) -> usize {
    while i < bytes.len() {
        if bytes[i] == b'"'
            && bytes.len() >= i + 1 + hashes
            && bytes[i + 1..i + 1 + hashes].iter().all(|&b| b == b'#')
        {
            return i + 1 + hashes;
        }
        i += 1;
    }
    bytes.len()
}

fn word_end(bytes: &[u8], from: usize) -> usize {
    bytes[from..]
        .iter()
        .position(|&b| !(b == b'_' || b.is_ascii_alphanumeric()))
        .map_or(bytes.len(), |p| from + p)
}

/// A number, signed or not (`-1.5e-3`, `0x1F`, `1_000`, `-inf`).
fn number_end(bytes: &[u8], from: usize) -> usize {
    let mut i = from;
    if matches!(bytes[i], b'+' | b'-') {
        i += 1;
    }
    let hex = bytes.get(i) == Some(&b'0') && matches!(bytes.get(i + 1), Some(b'x' | b'X'));
    while i < bytes.len() {
        let b = bytes[i];
        let exponent_sign = !hex
            && matches!(b, b'+' | b'-')
            && matches!(bytes.get(i.wrapping_sub(1)), Some(b'e' | b'E'));
        if b == b'_' || b == b'.' || b.is_ascii_alphanumeric() || exponent_sign {
            i += 1;
        } else {
            break;
        }
    }
    i.max(from + 1)
}

/// Walks the tokens, recording every value's path and span.
struct Walker<'t> {
    text: &'t str,
    tokens: &'t [Token],
    at: usize,
    entries: Vec<Entry>,
}

impl Walker<'_> {
    fn peek(&self, ahead: usize) -> Option<Token> {
        self.tokens.get(self.at + ahead).copied()
    }

    fn is_punct(&self, ahead: usize, p: u8) -> bool {
        self.peek(ahead).is_some_and(|t| t.kind == Kind::Punct(p))
    }

    /// One value at `path`; returns false when the text stops making sense.
    fn value(&mut self, path: String, depth: usize) -> bool {
        let Some(first) = self.peek(0) else {
            return false;
        };
        if depth > MAX_DEPTH {
            return false;
        }
        let index = self.entries.len();
        self.entries.push(Entry {
            path: path.clone(),
            start: first.start,
            end: usize::MAX,
        });
        let ok = match first.kind {
            Kind::Ident if self.is_punct(1, b'(') => {
                self.at += 2;
                self.group(&path, b')', depth)
            }
            Kind::Ident | Kind::Literal => {
                self.at += 1;
                true
            }
            Kind::Punct(b'(') => {
                self.at += 1;
                self.group(&path, b')', depth)
            }
            Kind::Punct(b'[') => {
                self.at += 1;
                self.list(&path, depth)
            }
            Kind::Punct(b'{') => {
                self.at += 1;
                self.map(&path, depth)
            }
            Kind::Punct(_) => false,
        };
        if ok {
            let last = self.tokens[self.at - 1];
            self.entries[index].end = last.end;
        }
        ok
    }

    /// The inside of `(...)`: named fields (`key: value`) or positional
    /// elements, up to and including the closing `)`.
    fn group(&mut self, path: &str, close: u8, depth: usize) -> bool {
        let mut position = 0;
        loop {
            if self.is_punct(0, close) {
                self.at += 1;
                return true;
            }
            let named =
                self.peek(0).is_some_and(|t| t.kind == Kind::Ident) && self.is_punct(1, b':');
            let child = if named {
                let key = self.tokens[self.at];
                self.at += 2;
                join_field(path, &self.key_text(key))
            } else {
                position += 1;
                join_field(path, &(position - 1).to_string())
            };
            if !self.value(child, depth + 1) || !self.separator(close) {
                return false;
            }
        }
    }

    fn list(&mut self, path: &str, depth: usize) -> bool {
        let mut index = 0;
        loop {
            if self.is_punct(0, b']') {
                self.at += 1;
                return true;
            }
            if !self.value(format!("{path}[{index}]"), depth + 1) || !self.separator(b']') {
                return false;
            }
            index += 1;
        }
    }

    /// `{key: value, ...}`: values recorded as `path[i]`, keys not recorded.
    fn map(&mut self, path: &str, depth: usize) -> bool {
        let mut index = 0;
        loop {
            if self.is_punct(0, b'}') {
                self.at += 1;
                return true;
            }
            let mark = self.entries.len();
            if !self.value(String::new(), depth + 1) || !self.is_punct(0, b':') {
                return false;
            }
            self.entries.truncate(mark);
            self.at += 1;
            if !self.value(format!("{path}[{index}]"), depth + 1) || !self.separator(b'}') {
                return false;
            }
            index += 1;
        }
    }

    /// After an element: a comma, or the closing bracket (left unread).
    fn separator(&mut self, close: u8) -> bool {
        if self.is_punct(0, b',') {
            self.at += 1;
            true
        } else {
            self.is_punct(0, close)
        }
    }

    /// A field name, without a raw identifier's `r#`.
    fn key_text(&self, key: Token) -> String {
        self.text_of(key).trim_start_matches("r#").to_string()
    }

    fn text_of(&self, t: Token) -> &str {
        &self.text[t.start..t.end]
    }
}

fn join_field(path: &str, field: &str) -> String {
    if path.is_empty() {
        field.to_string()
    } else {
        format!("{path}.{field}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `(path, line, column)` of every recorded value of `text`.
    fn places(text: &str) -> Vec<(String, usize, usize)> {
        let spans = Spans::parse(text);
        spans
            .entries
            .iter()
            .map(|e| {
                let (l, c) = line_column(text, e.start);
                (e.path.clone(), l, c)
            })
            .collect()
    }

    fn at(text: &str, path: &str) -> Option<(usize, usize)> {
        Spans::parse(text).get(path)
    }

    #[test]
    fn structs_lists_tuples_and_variants_by_path() {
        let text =
            "S(\n  a: 1,\n  b: [T(x: \"p\"), U(\"q\", (2, 3))],\n  c: Some(\"f\"),\n  d: None,\n)";
        assert_eq!(
            places(text),
            [
                ("", 1, 1),
                ("a", 2, 6),
                ("b", 3, 6),
                ("b[0]", 3, 7),
                ("b[0].x", 3, 12),
                ("b[1]", 3, 18),
                ("b[1].0", 3, 20),
                ("b[1].1", 3, 25),
                ("b[1].1.0", 3, 26),
                ("b[1].1.1", 3, 29),
                ("c", 4, 6),
                ("c.0", 4, 11),
                ("d", 5, 6),
            ]
            .map(|(p, l, c)| (p.to_string(), l, c))
        );
    }

    #[test]
    fn comments_and_strings_hide_their_words() {
        let text = r##"// k: 1, task: (k: 2)
/* a block /* nested k: */ still a comment */
S(
    name: "k: [ ( \" ,",   // a string with brackets, an escaped quote
    raw: r#"k: ")" "#,
    c: 'k',
    k: -1.5e-3,
)"##;
        assert_eq!(at(text, "k"), Some((7, 8)));
        assert_eq!(at(text, "raw"), Some((5, 10)));
        assert_eq!(at(text, "c"), Some((6, 8)));
        assert_eq!(places(text).len(), 5, "{:?}", places(text));
    }

    #[test]
    fn raw_identifiers_attributes_and_maps() {
        let text = "#![enable(implicit_some)]\n(r#type: 1, m: {\"a\": [2], \"b\": 3}, t: ())";
        assert_eq!(at(text, "type"), Some((2, 10)));
        assert_eq!(at(text, "m[0][0]"), Some((2, 23)));
        assert_eq!(at(text, "m[1]"), Some((2, 32)));
        assert_eq!(at(text, "t"), Some((2, 39)));
    }

    #[test]
    fn missing_values_fall_back_to_their_parents() {
        let spans = Spans::parse("X(\n  task: T(start: \"a\"),\n)");
        assert_eq!(spans.locate("task.final_reward"), (2, 9));
        assert_eq!(spans.locate("timeline[3].0"), (1, 1));
        assert_eq!(Spans::parse("").locate("a.b"), (1, 1));
    }

    #[test]
    fn positions_find_the_innermost_value() {
        let spans = Spans::parse("X(\n  l: L(max: -3, y: 2),\n)");
        assert_eq!(spans.path_at(2, 14), Some("l.max"));
        assert_eq!(spans.path_at(2, 7), Some("l"));
        // Just past a value (the comma after `-3`) is its parent's.
        assert_eq!(spans.path_at(2, 15), Some("l"));
        assert_eq!(spans.path_at(1, 1), None);
    }

    /// `(kind, text)` of every token of `text`.
    fn tokens(text: &str) -> Vec<(Kind, &str)> {
        tokenize(text)
            .into_iter()
            .map(|t| (t.kind, &text[t.start..t.end]))
            .collect()
    }

    /// Every kind of token at its exact extent, as RON reads it: an
    /// attribute and a nested block comment on the line of a value, raw
    /// identifiers (`r#type`) beside a plain `r`, byte and raw strings (with
    /// and without `#`, an inner quote followed by too few), chars with an
    /// escape, `_`-names, a non-ASCII character skipped whole, numbers.
    #[test]
    fn tokens_end_where_ron_ends_them() {
        use Kind::{Ident as I, Literal as L, Punct as P};
        let text = r###"#![enable(x)] /* a /* b */ c */ (r#type: b"q\"", r"x", br#"y"#, r##"a"#b"##, 'c', '\'', _u: é-1.5e-3, r: 1) // end"###;
        assert_eq!(
            tokens(text),
            [
                (P(b'('), "("),
                (I, "r#type"),
                (P(b':'), ":"),
                (L, r#"b"q\"""#),
                (P(b','), ","),
                (L, r#"r"x""#),
                (P(b','), ","),
                (L, r##"br#"y"#"##),
                (P(b','), ","),
                (L, r###"r##"a"#b"##"###),
                (P(b','), ","),
                (L, "'c'"),
                (P(b','), ","),
                (L, r"'\''"),
                (P(b','), ","),
                (I, "_u"),
                (P(b':'), ":"),
                (L, "-1.5e-3"),
                (P(b','), ","),
                (I, "r"),
                (P(b':'), ":"),
                (L, "1"),
                (P(b')'), ")"),
            ]
        );
        // A lone `/` or `#` is skipped, not read as a comment or attribute.
        assert_eq!(tokens("a / # b"), [(I, "a"), (I, "b")]);
        // A char left open ends at its line.
        assert_eq!(tokens("'a\nb"), [(L, "'a"), (I, "b")]);
        // A raw string at the very start, more `#` than characters before
        // its quote.
        assert_eq!(tokens("r##\"a\"##"), [(L, "r##\"a\"##")]);
        // A raw string left open, its last quote followed by too few `#`.
        assert_eq!(tokens("x r##\"a\"#"), [(I, "x"), (L, "r##\"a\"#")]);
    }

    /// A decimal's exponent keeps its sign; a hexadecimal number has no
    /// exponent, so a sign after its `E` starts the next number.
    #[test]
    fn numbers_end_at_their_last_digit() {
        use Kind::Literal as L;
        assert_eq!(tokens("0.5e-3 1E+2"), [(L, "0.5e-3"), (L, "1E+2")]);
        assert_eq!(tokens("0x1E-2"), [(L, "0x1E"), (L, "-2")]);
    }

    /// Lists, groups and maps nested past the limit record exactly the
    /// values at depths 0 to `MAX_DEPTH`, and stop.
    #[test]
    fn nesting_stops_at_the_depth_limit() {
        for open in ["[", "(", "{\"k\": "] {
            let text = open.repeat(1000);
            assert_eq!(Spans::parse(&text).entries.len(), MAX_DEPTH + 1, "{open}");
        }
        // A map's key is one level down too, however deep it nests.
        let text = format!("{{{}", "[".repeat(1000));
        assert_eq!(Spans::parse(&text).entries.len(), MAX_DEPTH + 1);
    }

    /// A map key without its `:` ends the walk: nothing after it is a value
    /// (the key read is left unnamed, where no lookup by path finds it).
    #[test]
    fn a_map_key_needs_its_colon() {
        assert_eq!(
            places("{\"a\" 1}"),
            [(String::new(), 1, 1), (String::new(), 1, 2)]
        );
        assert_eq!(Spans::parse("{\"a\" 1}").path_at(1, 7), None);
        assert_eq!(places("{\"a\": 1}").len(), 2);
    }

    #[test]
    fn bad_text_never_panics() {
        for text in [
            "(",
            ")",
            "S(a:",
            "S(a: [1, 2",
            "\"open",
            "r#\"open",
            "/* open",
            "'",
            "-",
            "[,]",
            "S(a: 1 b: 2)",
            "((((((",
            "é(ü: 1)",
            "b\"x",
            "br\"x\"",
            "S(a:: 1)",
        ] {
            let spans = Spans::parse(text);
            let _ = spans.locate("a.b[0]");
            let _ = spans.path_at(1, 3);
            let _ = spans.path_at(9, 9);
        }
        let deep = "[".repeat(10_000);
        assert!(Spans::parse(&deep).entries.len() <= MAX_DEPTH + 2);
    }
}
