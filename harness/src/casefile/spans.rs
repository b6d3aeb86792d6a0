//! Lines of a case file's tables and keys, from the spans of the parsed
//! document (`toml_edit`, the parser `toml` itself uses): messages point at
//! the line a user must edit, whatever the layout of the file.

use toml_edit::{ImDocument, Table};

/// A parsed case file with the byte spans of its tables and keys.
pub(crate) struct Spans<'a> {
    text: &'a str,
    doc: Option<ImDocument<&'a str>>,
}

impl<'a> Spans<'a> {
    /// Parses `text` (a file that does not parse has no spans: every
    /// lookup is `None`).
    pub(crate) fn of(text: &'a str) -> Spans<'a> {
        Spans {
            text,
            doc: ImDocument::parse(text).ok(),
        }
    }

    fn table(&self, name: &str) -> Option<&Table> {
        self.doc.as_ref()?.as_table().get(name)?.as_table()
    }

    /// 1-based line of byte `offset`.
    pub(crate) fn line_of(&self, offset: usize) -> usize {
        line_of(self.text, offset)
    }

    /// The line of `[table]`'s header.
    pub(crate) fn table_line(&self, table: &str) -> Option<usize> {
        let root = self.doc.as_ref()?.as_table();
        let at = root
            .key(table)
            .and_then(|k| k.span())
            .or_else(|| self.table(table)?.span())?;
        Some(self.line_of(at.start))
    }

    /// The line of `key` inside `[table]`, `None` when the file does not
    /// hold it. A dotted `key` descends into sub-tables and inline tables
    /// (`source.divergence.relaxation`), `*` standing for the one key a
    /// table holds (an enum's variant).
    #[cfg_attr(not(test), allow(dead_code))]
    pub(crate) fn key_line(&self, table: &str, key: &str) -> Option<usize> {
        let w = self.walk(table, key);
        w.complete.then_some(w.line).flatten()
    }

    /// The line of `key`, or of the deepest of its leading keys that the
    /// file holds (a variant other than the one named).
    pub(crate) fn nearest_key_line(&self, table: &str, key: &str) -> Option<usize> {
        self.walk(table, key).line
    }

    /// `key` with each `*` replaced by the key the file holds there (as
    /// [`Spans::key_line`] reads it); a `*` the file does not resolve stays.
    pub(crate) fn resolve(&self, table: &str, key: &str) -> String {
        self.walk(table, key).path.join(".")
    }

    /// Follows the dotted `key` inside `[table]` as far as the file holds it.
    fn walk(&self, table: &str, key: &str) -> Walk {
        let segs: Vec<&str> = key.split('.').collect();
        let mut w = Walk {
            line: None,
            complete: false,
            path: Vec::new(),
        };
        let mut like = self.table(table).map(|t| t as &dyn toml_edit::TableLike);
        for (n, seg) in segs.iter().enumerate() {
            let found = like.and_then(|t| {
                let name = match *seg {
                    "*" => t.iter().next()?.0.to_string(),
                    _ => seg.to_string(),
                };
                let (k, item) = t.get_key_value(&name)?;
                Some((name, k, item))
            });
            let Some((name, k, item)) = found else {
                w.path.extend(segs[n..].iter().map(|s| s.to_string()));
                return w;
            };
            // Keys inside inline tables carry no span here: their value's.
            if let Some(at) = k.span().or_else(|| item.span()) {
                w.line = Some(self.line_of(at.start));
            }
            w.path.push(name);
            like = item.as_table_like();
            if like.is_none() {
                w.complete = n + 1 == segs.len();
                w.path.extend(segs[n + 1..].iter().map(|s| s.to_string()));
                return w;
            }
        }
        w.complete = true;
        w
    }

    /// The table and the key whose text holds byte `offset` (a key's text
    /// runs from its name to the end of its value).
    pub(crate) fn at(&self, offset: usize) -> (Option<String>, Option<String>) {
        let Some(doc) = self.doc.as_ref() else {
            return (None, None);
        };
        let root = doc.as_table();
        for (name, item) in root.iter() {
            let Some(t) = item.as_table() else { continue };
            let head = root.key(name).and_then(|k| k.span());
            let start = head.as_ref().map_or(usize::MAX, |h| h.start);
            let end = t.span().map_or(0, |s| s.end);
            let inside = |r: &Option<std::ops::Range<usize>>| {
                r.as_ref().is_some_and(|r| r.contains(&offset))
            };
            if !(inside(&t.span()) || inside(&head) || (start..end).contains(&offset)) {
                continue;
            }
            let key = t.iter().find_map(|(k, v)| {
                let ks = t.key(k)?.span()?;
                let ve = v.span().map_or(ks.end, |s| s.end);
                (ks.start..ve.max(ks.end))
                    .contains(&offset)
                    .then(|| k.to_string())
            });
            return (Some(name.to_string()), key);
        }
        (None, None)
    }
}

/// How far a dotted key was found: the deepest key's line, whether the
/// whole path is in the file, and the path with its `*` resolved.
struct Walk {
    line: Option<usize>,
    complete: bool,
    path: Vec<String>,
}

/// 1-based line of byte `offset` in `text`.
pub(crate) fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())]
        .bytes()
        .filter(|b| *b == b'\n')
        .count()
        + 1
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "# a comment\n[case]\nkind = \"plate\"\n\n[numerics]\nl0_m = 0.01\n  beta = 0.97 # note\n[tank]\nwall_layers = 2\n";

    #[test]
    fn tables_and_keys_have_their_lines() {
        let s = Spans::of(TEXT);
        assert_eq!(s.table_line("case"), Some(2));
        assert_eq!(s.table_line("numerics"), Some(5));
        assert_eq!(s.key_line("numerics", "beta"), Some(7));
        assert_eq!(s.key_line("tank", "wall_layers"), Some(9));
        assert_eq!(s.key_line("tank", "beta"), None);
        assert_eq!(s.table_line("physics"), None);
    }

    #[test]
    fn dotted_keys_descend_into_inline_tables() {
        let t = "[pressure]\ngradient = \"pairwise\"\noperator = \"laplacian\"\nsource = { divergence = { relaxation = 0.05, density_time_s = 0.01 } }\n";
        let s = Spans::of(t);
        assert_eq!(
            s.key_line("pressure", "source.divergence.density_time_s"),
            Some(4)
        );
        assert_eq!(s.key_line("pressure", "source.*.relaxation"), Some(4));
        assert_eq!(
            s.resolve("pressure", "source.*.relaxation"),
            "source.divergence.relaxation"
        );
        // A missing variant: not there, but the deepest key found is.
        assert_eq!(s.key_line("pressure", "source.mixed.relaxation"), None);
        assert_eq!(
            s.nearest_key_line("pressure", "source.mixed.relaxation"),
            Some(4)
        );
        // The same through sub-table headers.
        let s = Spans::of(
            "[pressure]\ngradient = \"pairwise\"\n[pressure.source.density]\nrelaxation = 0.2\n",
        );
        assert_eq!(s.key_line("pressure", "source.*.relaxation"), Some(4));
    }

    #[test]
    fn an_offset_names_its_table_and_key() {
        let s = Spans::of(TEXT);
        let value = TEXT.find("0.97").unwrap();
        assert_eq!(s.at(value), (Some("numerics".into()), Some("beta".into())));
        let header = TEXT.find("[tank]").unwrap();
        assert_eq!(s.at(header), (Some("tank".into()), None));
        assert_eq!(s.at(0), (None, None));
    }

    #[test]
    fn a_file_that_does_not_parse_has_no_spans() {
        let s = Spans::of("[case\nkind = 1");
        assert_eq!(s.table_line("case"), None);
        assert_eq!(s.at(3), (None, None));
    }
}
