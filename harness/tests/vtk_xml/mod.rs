//! A minimal XML reader for the tests' checks of the harness's VTK files
//! (`.pvd` and ASCII `.vtu`): elements, attributes and character data, with
//! the predefined and numeric entities, comments, processing instructions
//! (`<?xml ...?>`) and CDATA sections. It is no general XML parser (no
//! DOCTYPE, no namespaces, no encodings other than UTF-8), but it is
//! strict about what it reads: malformed input (an unclosed tag, a
//! mismatched close tag, a bad attribute, text outside the root, an
//! unknown entity) panics with the file, the line and column, and the
//! reason.

use std::path::Path;

/// An element: its name, attributes in document order, child elements and
/// character data.
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    pub name: String,
    pub attrs: Vec<(String, String)>,
    pub children: Vec<Element>,
    /// The character data directly inside the element (all of it,
    /// entities decoded), `None` when there is none at all (`<a/>`,
    /// `<a></a>`, `<a><b/></a>`).
    pub text: Option<String>,
}

impl Element {
    /// The value of attribute `name`.
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }

    /// The first child element called `name`.
    pub fn child(&self, name: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == name)
    }

    /// The child elements called `name`, in document order.
    pub fn children_named<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Element> {
        self.children.iter().filter(move |c| c.name == name)
    }

    /// This element and every element below it called `name`, in
    /// document order.
    pub fn descendants<'a>(&'a self, name: &str) -> Vec<&'a Element> {
        fn walk<'a>(e: &'a Element, name: &str, out: &mut Vec<&'a Element>) {
            if e.name == name {
                out.push(e);
            }
            for c in &e.children {
                walk(c, name, out);
            }
        }
        let mut out = Vec::new();
        walk(self, name, &mut out);
        out
    }
}

/// Reads and parses the XML file `path`; panics when it cannot be read or
/// is malformed.
pub fn parse_file(path: &Path) -> Element {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{}: cannot read: {e}", path.display()));
    parse(&text, &path.display().to_string())
}

/// Parses the XML document `src` and returns its root element. `what`
/// names the document in the panic message of malformed input.
pub fn parse(src: &str, what: &str) -> Element {
    build(src, what, tokens(src, what))
}

/// One piece of the document.
#[derive(Debug, Clone, PartialEq)]
enum Token {
    /// `<name a="v">` or, with `empty`, `<name a="v"/>`.
    Start {
        name: String,
        attrs: Vec<(String, String)>,
        empty: bool,
        at: usize,
    },
    /// `</name>`.
    End { name: String, at: usize },
    /// Character data (entities decoded) or a CDATA section.
    Text { text: String, at: usize },
}

/// Panics with `what`, the line and column of byte offset `at` of `src`,
/// and `msg`.
fn fail(src: &str, what: &str, at: usize, msg: &str) -> ! {
    let (line, col) = line_col(src, at);
    panic!("malformed XML in {what} at line {line}, column {col}: {msg}");
}

fn line_col(src: &str, at: usize) -> (usize, usize) {
    let before = &src[..at.min(src.len())];
    let line = before.matches('\n').count() + 1;
    let col = before
        .rfind('\n')
        .map_or(before.len(), |k| before.len() - k - 1)
        + 1;
    (line, col)
}

fn is_name_start(c: char) -> bool {
    c.is_ascii_alphabetic() || c == '_' || c == ':' || !c.is_ascii()
}

fn is_name_char(c: char) -> bool {
    is_name_start(c) || c.is_ascii_digit() || c == '-' || c == '.'
}

/// The XML name at byte `at` of `src` and the offset after it, or `None`
/// when no name starts there.
fn name_at(src: &str, at: usize) -> Option<(String, usize)> {
    let rest = &src[at..];
    let first = rest.chars().next()?;
    if !is_name_start(first) {
        return None;
    }
    let len = rest
        .char_indices()
        .find(|&(_, c)| !is_name_char(c))
        .map_or(rest.len(), |(k, _)| k);
    Some((rest[..len].to_string(), at + len))
}

/// The offset of the first non-whitespace byte at or after `at`.
fn skip_ws(src: &str, at: usize) -> usize {
    let rest = &src[at..];
    at + (rest.len() - rest.trim_start_matches([' ', '\t', '\r', '\n']).len())
}

/// Decodes the entities of `raw`, which starts at byte `at` of `src`.
fn decode(src: &str, what: &str, raw: &str, at: usize) -> String {
    let mut out = String::with_capacity(raw.len());
    let mut rest = raw;
    let mut off = at;
    while let Some(k) = rest.find('&') {
        out.push_str(&rest[..k]);
        let after = &rest[k + 1..];
        let end = after
            .find(';')
            .filter(|&e| e <= 12)
            .unwrap_or_else(|| fail(src, what, off + k, "`&` that starts no entity (`&...;`)"));
        let ent = &after[..end];
        let c = match ent {
            "lt" => '<',
            "gt" => '>',
            "amp" => '&',
            "quot" => '"',
            "apos" => '\'',
            _ => {
                let code = if let Some(h) = ent.strip_prefix("#x") {
                    u32::from_str_radix(h, 16).ok()
                } else if let Some(d) = ent.strip_prefix('#') {
                    d.parse::<u32>().ok()
                } else {
                    None
                };
                code.and_then(char::from_u32).unwrap_or_else(|| {
                    fail(src, what, off + k, &format!("unknown entity `&{ent};`"))
                })
            }
        };
        out.push(c);
        rest = &after[end + 1..];
        off += k + 1 + end + 1;
    }
    out.push_str(rest);
    out
}

/// Splits `src` into tokens; comments and processing instructions are
/// skipped.
fn tokens(src: &str, what: &str) -> Vec<Token> {
    let mut out = Vec::new();
    let mut pos = 0;
    while pos < src.len() {
        let rest = &src[pos..];
        if let Some(body) = rest.strip_prefix("<!--") {
            let end = body
                .find("-->")
                .unwrap_or_else(|| fail(src, what, pos, "unclosed comment `<!--`"));
            pos += 4 + end + 3;
        } else if rest.starts_with("<?") {
            let end = rest
                .find("?>")
                .unwrap_or_else(|| fail(src, what, pos, "unclosed processing instruction `<?`"));
            pos += end + 2;
        } else if let Some(body) = rest.strip_prefix("<![CDATA[") {
            let end = body
                .find("]]>")
                .unwrap_or_else(|| fail(src, what, pos, "unclosed CDATA section"));
            out.push(Token::Text {
                text: body[..end].to_string(),
                at: pos,
            });
            pos += 9 + end + 3;
        } else if rest.starts_with("<!") {
            fail(
                src,
                what,
                pos,
                "unsupported markup `<!` (DOCTYPE or declaration)",
            );
        } else if rest.starts_with("</") {
            let (name, after) = name_at(src, pos + 2)
                .unwrap_or_else(|| fail(src, what, pos, "expected an element name after `</`"));
            let close = skip_ws(src, after);
            if !src[close..].starts_with('>') {
                let msg = if close >= src.len() {
                    format!("unclosed tag `</{name}` (end of file)")
                } else {
                    format!("close tag `</{name}` is not ended by `>`")
                };
                fail(src, what, pos, &msg);
            }
            out.push(Token::End { name, at: pos });
            pos = close + 1;
        } else if rest.starts_with('<') {
            let (t, next) = start_tag(src, what, pos);
            out.push(t);
            pos = next;
        } else {
            let len = rest.find('<').unwrap_or(rest.len());
            out.push(Token::Text {
                text: decode(src, what, &rest[..len], pos),
                at: pos,
            });
            pos += len;
        }
    }
    out
}

/// The start tag at byte `at` (a `<`) and the offset after it.
fn start_tag(src: &str, what: &str, at: usize) -> (Token, usize) {
    let (name, mut pos) = name_at(src, at + 1)
        .unwrap_or_else(|| fail(src, what, at, "expected an element name after `<`"));
    let mut attrs: Vec<(String, String)> = Vec::new();
    loop {
        let ws = skip_ws(src, pos);
        let had_ws = ws > pos;
        pos = ws;
        let rest = &src[pos..];
        if rest.is_empty() {
            fail(
                src,
                what,
                at,
                &format!("unclosed tag `<{name}` (end of file)"),
            );
        }
        if rest.starts_with('>') {
            return (
                Token::Start {
                    name,
                    attrs,
                    empty: false,
                    at,
                },
                pos + 1,
            );
        }
        if rest.starts_with("/>") {
            return (
                Token::Start {
                    name,
                    attrs,
                    empty: true,
                    at,
                },
                pos + 2,
            );
        }
        let bad = |msg: String| -> ! {
            fail(src, what, pos, &format!("bad attribute in <{name}>: {msg}"))
        };
        if !had_ws {
            bad(format!(
                "expected whitespace, `>` or `/>`, found `{}`",
                rest.chars().next().unwrap_or(' ')
            ));
        }
        let (key, after) = name_at(src, pos).unwrap_or_else(|| {
            bad(format!(
                "expected an attribute name, found `{}`",
                rest.chars().next().unwrap_or(' ')
            ))
        });
        let eq = skip_ws(src, after);
        if !src[eq..].starts_with('=') {
            bad(format!("`{key}` has no `=value`"));
        }
        let q = skip_ws(src, eq + 1);
        let quote = match src[q..].chars().next() {
            Some(c @ ('"' | '\'')) => c,
            _ => bad(format!("the value of `{key}` is not quoted")),
        };
        let len = src[q + 1..]
            .find(quote)
            .unwrap_or_else(|| bad(format!("the value of `{key}` is not closed")));
        let raw = &src[q + 1..q + 1 + len];
        if raw.contains('<') {
            bad(format!("the value of `{key}` contains `<`"));
        }
        if attrs.iter().any(|(k, _)| *k == key) {
            bad(format!("`{key}` is given twice"));
        }
        let value = decode(src, what, raw, q + 1);
        attrs.push((key, value));
        pos = q + 1 + len + 1;
    }
}

/// Builds the element tree of `toks`: one root element, every tag closed
/// by its own close tag, no text outside the root but whitespace.
fn build(src: &str, what: &str, toks: Vec<Token>) -> Element {
    let mut stack: Vec<(Element, usize)> = Vec::new();
    let mut root: Option<Element> = None;
    let attach =
        |stack: &mut Vec<(Element, usize)>, root: &mut Option<Element>, e: Element| match stack
            .last_mut()
        {
            Some((parent, _)) => parent.children.push(e),
            None => *root = Some(e),
        };
    for t in toks {
        match t {
            Token::Start {
                name,
                attrs,
                empty,
                at,
            } => {
                if stack.is_empty() && root.is_some() {
                    fail(src, what, at, &format!("a second root element <{name}>"));
                }
                let e = Element {
                    name,
                    attrs,
                    children: Vec::new(),
                    text: None,
                };
                if empty {
                    attach(&mut stack, &mut root, e);
                } else {
                    stack.push((e, at));
                }
            }
            Token::End { name, at } => {
                let (e, _) = stack.pop().unwrap_or_else(|| {
                    fail(
                        src,
                        what,
                        at,
                        &format!("close tag </{name}> without an open element"),
                    )
                });
                if e.name != name {
                    fail(
                        src,
                        what,
                        at,
                        &format!("mismatched close tag </{name}>: <{}> is open", e.name),
                    );
                }
                attach(&mut stack, &mut root, e);
            }
            Token::Text { text, at } => match stack.last_mut() {
                Some((e, _)) => e.text.get_or_insert_with(String::new).push_str(&text),
                None => {
                    if !text.trim().is_empty() {
                        fail(src, what, at, "text outside the root element");
                    }
                }
            },
        }
    }
    if let Some((e, at)) = stack.last() {
        fail(
            src,
            what,
            *at,
            &format!(
                "unclosed tag <{}> (no </{}> before the end)",
                e.name, e.name
            ),
        );
    }
    root.unwrap_or_else(|| fail(src, what, src.len(), "no root element"))
}

#[test]
fn reads_attributes_text_and_entities() {
    let doc = "<?xml version=\"1.0\"?>\n<!-- a comment -->\n<VTKFile type=\"Collection\" v='0.1'>\n  <A x = \"1 &amp; 2\" y=\"&lt;&#65;&#x42;&gt;\"/>\n  <B>  1 2\n3 <![CDATA[<4>]]></B>\n  <B></B>\n</VTKFile>\n";
    let root = parse(doc, "doc");
    assert_eq!(root.name, "VTKFile");
    assert_eq!(root.attr("type"), Some("Collection"));
    assert_eq!(root.attr("v"), Some("0.1"));
    assert_eq!(root.attr("missing"), None);
    assert_eq!(root.children.len(), 3);
    let a = root.child("A").unwrap();
    assert_eq!(
        a.attrs,
        vec![("x".into(), "1 & 2".into()), ("y".into(), "<AB>".into())]
    );
    assert_eq!(a.text, None);
    let bs: Vec<&Element> = root.children_named("B").collect();
    assert_eq!(bs[0].text.as_deref(), Some("  1 2\n3 <4>"));
    assert_eq!(bs[1].text, None);
    assert_eq!(root.descendants("B").len(), 2);
    assert_eq!(root.text.as_deref().map(str::trim), Some(""));
}

#[test]
#[should_panic(expected = "mismatched close tag </a>: <b> is open")]
fn a_mismatched_close_tag_panics() {
    parse("<a><b></a></b>", "doc");
}

#[test]
#[should_panic(expected = "unclosed tag <a>")]
fn an_unclosed_tag_panics() {
    parse("<a><b>text</b>", "doc");
}

#[test]
#[should_panic(expected = "bad attribute in <a>: the value of `x` is not quoted")]
fn an_unquoted_attribute_panics() {
    parse("<a x=1/>", "doc");
}
