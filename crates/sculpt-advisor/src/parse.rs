//! Request bodies and queries, parsed by hand so that every refusal is a
//! 400 naming the field and showing what would be accepted.

use sculpt_session::{Opening, Recommendation};
use serde_json::{Map, Value};

use crate::actor::Source;
use crate::bundled;
use crate::error::ApiError;

/// Parses a JSON body; `example` shows an accepted one.
pub(crate) fn json(body: &[u8], example: &str) -> Result<Value, ApiError> {
    if body.iter().all(u8::is_ascii_whitespace) {
        return Err(ApiError::bad_request("the body is empty: expected JSON")
            .with_hint(example.to_string()));
    }
    serde_json::from_slice(body).map_err(|e| {
        ApiError::bad_request(format!("the body is not valid JSON: {e}"))
            .with_hint(example.to_string())
    })
}

/// The body as a JSON object whose keys are all in `known`.
fn object<'v>(
    value: &'v Value,
    known: &[&str],
    example: &str,
) -> Result<&'v Map<String, Value>, ApiError> {
    let Value::Object(map) = value else {
        return Err(ApiError::bad_request(format!(
            "expected a JSON object, found {}",
            kind(value)
        ))
        .with_hint(example.to_string()));
    };
    if let Some(unknown) = map.keys().find(|k| !known.contains(&k.as_str())) {
        let fields: Vec<String> = known.iter().map(|k| format!("`{k}`")).collect();
        return Err(ApiError::bad_request(format!(
            "unknown field `{unknown}`: expected {}",
            fields.join(", ")
        ))
        .with_hint(example.to_string()));
    }
    Ok(map)
}

/// What a JSON value is, in words.
fn kind(value: &Value) -> &'static str {
    match value {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

fn field_error(field: &str, expected: &str, found: Option<&Value>, example: &str) -> ApiError {
    let found = found.map_or("nothing".to_string(), |v| kind(v).to_string());
    ApiError::bad_request(format!(
        "field `{field}`: expected {expected}, found {found}"
    ))
    .with_hint(example.to_string())
}

fn string(map: &Map<String, Value>, field: &str, example: &str) -> Result<String, ApiError> {
    match map.get(field) {
        Some(Value::String(s)) => Ok(s.clone()),
        other => Err(field_error(field, "a string", other, example)),
    }
}

fn optional_string(
    map: &Map<String, Value>,
    field: &str,
    example: &str,
) -> Result<Option<String>, ApiError> {
    match map.get(field) {
        None | Some(Value::Null) => Ok(None),
        Some(Value::String(s)) => Ok(Some(s.clone())),
        other => Err(field_error(field, "a string", other, example)),
    }
}

/// A non-negative integer that fits a `usize`.
fn count(value: Option<&Value>, field: &str, example: &str) -> Result<usize, ApiError> {
    match value {
        Some(Value::Number(n)) => {
            n.as_u64()
                .and_then(|n| usize::try_from(n).ok())
                .ok_or_else(|| {
                    ApiError::bad_request(format!(
                        "field `{field}`: expected a non-negative integer, found {n}"
                    ))
                    .with_hint(example.to_string())
                })
        }
        other => Err(field_error(field, "a non-negative integer", other, example)),
    }
}

const ADVICE: &str = r#"{"pair": ["start", "west-office"]}, {"state": "hall-n"} or {"state": "hall-n", "from": "west-office"}, or a recommendation as snapshots show it: {"kind": "pair", "state": "start", "action": "west-office"}"#;

/// `POST …/advice`: a [`Recommendation`] as the snapshots write it
/// (`{"kind": "pair", "state": S, "action": T}`, `{"kind": "state",
/// "state": S, "from": F}`), or the shorthand `{"pair": [FROM, TO]}`,
/// `{"state": S, "from": F}`.
pub(crate) fn advice(body: &[u8]) -> Result<Recommendation, ApiError> {
    let value = json(body, ADVICE)?;
    if let Value::Object(map) = &value
        && map.contains_key("kind")
    {
        return typed_advice(&value);
    }
    let map = object(&value, &["pair", "state", "from"], ADVICE)?;
    match (map.get("pair"), map.get("state")) {
        (Some(pair), None) => {
            if map.contains_key("from") {
                return Err(ApiError::bad_request(
                    "field `from` goes with `state`, not with `pair`",
                )
                .with_hint(ADVICE));
            }
            let expected = "an array of two via-point names [FROM, TO]";
            match pair {
                Value::Array(items) if items.len() == 2 => match (&items[0], &items[1]) {
                    (Value::String(from), Value::String(to)) => Ok(Recommendation::Pair {
                        state: from.clone(),
                        action: to.clone(),
                    }),
                    _ => Err(ApiError::bad_request(format!(
                        "field `pair`: expected {expected}, found an array with {} and {}",
                        kind(&items[0]),
                        kind(&items[1])
                    ))
                    .with_hint(ADVICE)),
                },
                Value::Array(items) => Err(ApiError::bad_request(format!(
                    "field `pair`: expected {expected}, found an array of {} items",
                    items.len()
                ))
                .with_hint(ADVICE)),
                other => Err(field_error("pair", expected, Some(other), ADVICE)),
            }
        }
        (None, Some(_)) => Ok(Recommendation::State {
            state: string(map, "state", ADVICE)?,
            from: optional_string(map, "from", ADVICE)?,
        }),
        (Some(_), Some(_)) => {
            Err(ApiError::bad_request("give either `pair` or `state`, not both").with_hint(ADVICE))
        }
        (None, None) => {
            Err(ApiError::bad_request("missing field `pair` or `state`").with_hint(ADVICE))
        }
    }
}

/// The typed form of a recommendation, `kind` `pair` or `state`.
fn typed_advice(value: &Value) -> Result<Recommendation, ApiError> {
    let map = object(value, &["kind", "state", "action", "from"], ADVICE)?;
    match map.get("kind") {
        Some(Value::String(k)) if k == "pair" => {
            if map.contains_key("from") {
                return Err(ApiError::bad_request(
                    "field `from` goes with kind `state`, not with `pair`",
                )
                .with_hint(ADVICE));
            }
            Ok(Recommendation::Pair {
                state: string(map, "state", ADVICE)?,
                action: string(map, "action", ADVICE)?,
            })
        }
        Some(Value::String(k)) if k == "state" => {
            if map.contains_key("action") {
                return Err(ApiError::bad_request(
                    "field `action` goes with kind `pair`, not with `state`",
                )
                .with_hint(ADVICE));
            }
            Ok(Recommendation::State {
                state: string(map, "state", ADVICE)?,
                from: optional_string(map, "from", ADVICE)?,
            })
        }
        Some(Value::String(k)) => Err(ApiError::bad_request(format!(
            "field `kind`: expected \"pair\" or \"state\", found {k:?}"
        ))
        .with_hint(ADVICE)),
        other => Err(field_error("kind", "\"pair\" or \"state\"", other, ADVICE)),
    }
}

const EXPLORE: &str = r#"{"episodes": 200}"#;

/// `POST …/explore`: `{"episodes": N}`.
pub(crate) fn explore(body: &[u8]) -> Result<usize, ApiError> {
    let value = json(body, EXPLORE)?;
    let map = object(&value, &["episodes"], EXPLORE)?;
    count(map.get("episodes"), "episodes", EXPLORE)
}

const VIA_POINT: &str = r#"{"name": "door", "cell": [12, 30]}"#;

/// `POST …/via-points`: `{"name": N, "cell": [ROW, COL]}`.
pub(crate) fn via_point(body: &[u8]) -> Result<(String, [usize; 2]), ApiError> {
    let value = json(body, VIA_POINT)?;
    let map = object(&value, &["name", "cell"], VIA_POINT)?;
    let name = string(map, "name", VIA_POINT)?;
    let cell = match map.get("cell") {
        Some(Value::Array(items)) if items.len() == 2 => [
            count(items.first(), "cell[0]", VIA_POINT)?,
            count(items.get(1), "cell[1]", VIA_POINT)?,
        ],
        other => {
            return Err(field_error(
                "cell",
                "[ROW, COL], two non-negative integers",
                other,
                VIA_POINT,
            ));
        }
    };
    Ok((name, cell))
}

const TASK: &str = r#"{"start": "door", "target": "desk"}"#;

/// `POST …/task`: `{"start": S, "target": T}`.
pub(crate) fn task(body: &[u8]) -> Result<(String, String), ApiError> {
    let value = json(body, TASK)?;
    let map = object(&value, &["start", "target"], TASK)?;
    Ok((string(map, "start", TASK)?, string(map, "target", TASK)?))
}

const OPEN: &str = r#"{"bundled": "paper"}, {"ron": "Scenario(...)", "fresh": false}, {"map_text": "....\n.##.", "name": "lab"}, or a scenario's RON text with another Content-Type"#;

/// `POST /api/sessions`: RON text, or JSON naming a bundled scenario,
/// carrying RON, or carrying a text map. Bundled names are resolved under
/// `root` from the fixed list; nothing the client sends is a path.
pub(crate) fn open(body: &[u8], is_json: bool, root: &std::path::Path) -> Result<Source, ApiError> {
    if !is_json {
        let text = std::str::from_utf8(body).map_err(|e| {
            ApiError::bad_request(format!("the scenario is not UTF-8 text: {e}")).with_hint(OPEN)
        })?;
        return Ok(Source::ScenarioText {
            text: text.to_string(),
            opening: Opening::KeepTimeline,
        });
    }
    let value = json(body, OPEN)?;
    let map = object(
        &value,
        &["bundled", "ron", "fresh", "map_text", "name"],
        OPEN,
    )?;
    let given: Vec<&str> = ["bundled", "ron", "map_text"]
        .into_iter()
        .filter(|k| map.contains_key(*k))
        .collect();
    let fresh = match map.get("fresh") {
        None | Some(Value::Null) => None,
        Some(Value::Bool(b)) => Some(*b),
        other => return Err(field_error("fresh", "true or false", other, OPEN)),
    };
    let opening = |fresh: bool| {
        if fresh {
            Opening::Fresh
        } else {
            Opening::KeepTimeline
        }
    };
    match given.as_slice() {
        ["bundled"] => {
            let name = string(map, "bundled", OPEN)?;
            let path = bundled::path(root, &name)?;
            Ok(Source::ScenarioFile {
                path,
                opening: opening(fresh.unwrap_or(true)),
            })
        }
        ["ron"] => Ok(Source::ScenarioText {
            text: string(map, "ron", OPEN)?,
            opening: opening(fresh.unwrap_or(false)),
        }),
        ["map_text"] => Ok(Source::MapText {
            text: string(map, "map_text", OPEN)?,
            name: optional_string(map, "name", OPEN)?.unwrap_or_else(|| "map".into()),
        }),
        [] => Err(
            ApiError::bad_request("missing field `bundled`, `ron` or `map_text`").with_hint(OPEN),
        ),
        _ => Err(ApiError::bad_request(format!(
            "give one of `bundled`, `ron` and `map_text`, not {}",
            given.join(" and ")
        ))
        .with_hint(OPEN)),
    }
}

/// `?world=false` leaves the world out of a snapshot (`true` by default).
pub(crate) fn world_flag(query: Option<&str>) -> Result<bool, ApiError> {
    let mut world = true;
    for pair in query.unwrap_or("").split('&').filter(|p| !p.is_empty()) {
        let (key, value) = pair.split_once('=').unwrap_or((pair, ""));
        if key == "world" {
            world = match value {
                "true" | "1" | "" => true,
                "false" | "0" => false,
                other => {
                    return Err(ApiError::bad_request(format!(
                        "query `world={}`: expected true or false",
                        other.chars().take(40).collect::<String>()
                    )));
                }
            };
        }
    }
    Ok(world)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn message(result: Result<impl std::fmt::Debug, ApiError>) -> String {
        let e = result.unwrap_err();
        assert_eq!(e.code, "bad_request");
        e.message
    }

    #[test]
    fn advice_shapes() {
        assert_eq!(
            advice(br#"{"pair": ["a", "b"]}"#).unwrap(),
            Recommendation::Pair {
                state: "a".into(),
                action: "b".into()
            }
        );
        // The typed form, as snapshots write it, is the same recommendation.
        assert_eq!(
            advice(br#"{"kind": "pair", "state": "a", "action": "b"}"#).unwrap(),
            advice(br#"{"pair": ["a", "b"]}"#).unwrap()
        );
        assert_eq!(
            advice(br#"{"kind": "state", "state": "s", "from": null}"#).unwrap(),
            Recommendation::State {
                state: "s".into(),
                from: None
            }
        );
        assert!(message(advice(br#"{"kind": "pear", "state": "a"}"#)).contains("found \"pear\""));
        assert!(message(advice(br#"{"kind": 1}"#)).contains("field `kind`"));
        assert!(message(advice(br#"{"kind": "pair", "state": "a"}"#)).contains("field `action`"));
        assert!(
            message(advice(
                br#"{"kind": "pair", "state": "a", "action": "b", "from": "c"}"#
            ))
            .contains("goes with kind `state`")
        );
        assert!(
            message(advice(br#"{"kind": "state", "state": "a", "action": "b"}"#))
                .contains("goes with kind `pair`")
        );
        assert!(
            message(advice(br#"{"kind": "state", "state": "a", "to": "b"}"#))
                .contains("unknown field `to`")
        );
        assert_eq!(
            advice(br#"{"state": "s", "from": "f"}"#).unwrap(),
            Recommendation::State {
                state: "s".into(),
                from: Some("f".into())
            }
        );
        assert!(message(advice(br#"{"pair": ["a"]}"#)).contains("array of 1 items"));
        assert!(message(advice(br#"{"pair": ["a", 3]}"#)).contains("a number"));
        assert!(message(advice(br#"{"state": 3}"#)).contains("field `state`"));
        assert!(message(advice(br#"{"pear": []}"#)).contains("unknown field `pear`"));
        assert!(message(advice(br#"{"pair": ["a""#)).contains("not valid JSON"));
        assert!(message(advice(b"")).contains("empty"));
        assert!(message(advice(b"[]")).contains("found an array"));
    }

    #[test]
    fn counts_and_cells() {
        assert_eq!(explore(br#"{"episodes": 5}"#).unwrap(), 5);
        assert!(message(explore(br#"{"episodes": -1}"#)).contains("non-negative"));
        assert!(message(explore(br#"{"episodes": 1e300}"#)).contains("non-negative"));
        assert!(message(explore(br#"{"episodes": "NaN"}"#)).contains("a string"));
        assert!(
            message(explore(br#"{"episodes": 123456789012345678901234567890}"#))
                .contains("non-negative")
        );
        assert_eq!(
            via_point(br#"{"name": "d", "cell": [1, 2]}"#).unwrap(),
            ("d".into(), [1, 2])
        );
        assert!(message(via_point(br#"{"name": "d", "cell": [1]}"#)).contains("field `cell`"));
        assert!(message(via_point(br#"{"name": "d", "cell": [1, 2.5]}"#)).contains("cell[1]"));
    }

    #[test]
    fn queries() {
        assert!(world_flag(None).unwrap());
        assert!(!world_flag(Some("world=false")).unwrap());
        assert!(world_flag(Some("x=1&world=true")).unwrap());
        assert!(world_flag(Some("world=maybe")).is_err());
    }

    #[test]
    fn openings() {
        let root = std::path::Path::new("/r");
        assert!(matches!(
            open(br#"{"bundled": "paper"}"#, true, root).unwrap(),
            Source::ScenarioFile {
                opening: Opening::Fresh,
                ..
            }
        ));
        let e = open(br#"{"bundled": "../../etc/passwd"}"#, true, root).unwrap_err();
        assert_eq!(e.code, "unknown_scenario");
        assert!(matches!(
            open(b"Scenario()", false, root).unwrap(),
            Source::ScenarioText {
                opening: Opening::KeepTimeline,
                ..
            }
        ));
        assert!(
            message(open(br#"{"ron": "x", "map_text": "y"}"#, true, root))
                .contains("not ron and map_text")
        );
        assert!(message(open(&[0xff, 0xfe], false, root)).contains("UTF-8"));
    }
}
