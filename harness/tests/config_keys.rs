//! Every check of the core's `Config` names the case-file key whose value it
//! rejects. The core's checks name their parameter by table and key
//! (`mps_core::ConfigKey`), written beside the check; this test breaks each
//! number of the solver's tables of a shipped case file in turn and asserts
//! that the error the core returns names exactly that key (so a mistyped or
//! stale key in a check, which would point the user's message at the wrong
//! line, fails here), and that every number has a check that rejects a bad
//! value.

use mps_core::{Config, Error, Param};
use toml::{Table, Value};

/// The shipped plate case, with the optional tables and variants that it
/// leaves off switched on, so that their checks are reached too.
fn documents() -> Vec<Table> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../cases/plate.toml");
    let mut doc: Table = std::fs::read_to_string(path).unwrap().parse().unwrap();
    let table = |text: &str| Value::Table(text.parse().unwrap());
    doc.insert(
        "collision".into(),
        table("distance_l0 = 0.5\nrestitution = 0.2"),
    );
    doc.insert("shifting".into(), table("coefficient = 0.1"));
    let mut distribution = doc.clone();
    let surface = distribution["surface"].as_table_mut().unwrap();
    surface.insert(
        "test".into(),
        table("distribution = { threshold_l0 = 0.2 }"),
    );
    vec![doc, distribution]
}

/// The dotted paths (below the solver's tables) of every number.
fn numbers(v: &Value, path: &str, out: &mut Vec<String>) {
    match v {
        Value::Float(_) | Value::Integer(_) => out.push(path.to_string()),
        Value::Table(t) => {
            for (k, v) in t {
                numbers(v, &format!("{path}.{k}"), out);
            }
        }
        _ => {}
    }
}

fn set(doc: &mut Table, path: &str, value: Value) {
    let mut parts = path.split('.').peekable();
    let mut t = doc;
    while let Some(p) = parts.next() {
        if parts.peek().is_none() {
            t.insert(p.into(), value);
            return;
        }
        t = t.get_mut(p).and_then(Value::as_table_mut).unwrap();
    }
}

/// Whether a check's `table.key` names `path` (`*` matches one variant).
fn names(table: &str, key: &str, path: &str) -> bool {
    let want: Vec<&str> = core::iter::once(table).chain(key.split('.')).collect();
    let got: Vec<&str> = path.split('.').collect();
    want.len() == got.len() && want.iter().zip(&got).all(|(w, g)| *w == "*" || w == g)
}

#[test]
fn each_check_names_the_key_it_rejects() {
    let bad = [0.0, -1.0, 2.0, 1.0e30, f64::NAN, f64::INFINITY];
    let mut checked = 0;
    for doc in documents() {
        let base: Config = Value::Table(doc.clone()).try_into().unwrap();
        base.validate().expect("the shipped values are valid");
        let mut paths = Vec::new();
        // The tables read into `Config` (its serde groups).
        for t in harness::casefile::solver_tables() {
            numbers(&doc[*t], t, &mut paths);
        }
        for path in &paths {
            let mut rejected = false;
            for b in bad {
                let mut d = doc.clone();
                let v = match doc_value(&doc, path) {
                    Value::Integer(_) if b.is_finite() && b >= 0.0 => Value::Integer(b as i64),
                    Value::Integer(_) => continue,
                    _ => Value::Float(b),
                };
                set(&mut d, path, v);
                // A value serde refuses (a negative count) is the parser's
                // error, not a check's.
                let Ok(cfg) = Value::Table(d).try_into::<Config>() else {
                    continue;
                };
                match cfg.validate() {
                    Ok(()) => {}
                    Err(Error::InvalidParameter {
                        name: Param::Config(k),
                        ..
                    }) => {
                        assert!(
                            names(k.table, k.key, path),
                            "{path} = {b}: the check names {k:?}"
                        );
                        rejected = true;
                    }
                    Err(e) => panic!("{path} = {b}: {e}"),
                }
            }
            assert!(rejected, "{path}: no bad value is rejected");
            checked += 1;
        }
    }
    assert!(checked >= 20, "{checked} keys checked");
}

fn doc_value<'a>(doc: &'a Table, path: &str) -> &'a Value {
    let mut parts = path.split('.');
    let mut v = &doc[parts.next().unwrap()];
    for p in parts {
        v = &v[p];
    }
    v
}
