//! Every loader error: the right variant, and a message naming the source
//! and the place in it. Data is inline or in `tests/data/`.

use std::path::{Path, PathBuf};

use sculpt_grid::{
    GrayImage, Grid, GridError, LoadOptions, MapFormat, OccupancyRule, RosMapMeta, load_map,
    load_pgm, load_ros_yaml, load_text, read_pgm,
};

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn pgm(bytes: &[u8]) -> GridError {
    GrayImage::parse_pgm(bytes, "<bytes>").unwrap_err()
}

/// Asserts that `err`'s message starts with `prefix`.
#[track_caller]
fn starts(err: &GridError, prefix: &str) {
    let msg = err.to_string();
    assert!(
        msg.starts_with(prefix),
        "message {msg:?} does not start with {prefix:?}"
    );
    assert!(!msg.ends_with('.'), "message {msg:?} ends with a period");
}

// ---- text ----------------------------------------------------------------

#[test]
fn text_ragged_rows() {
    let err = Grid::parse_text("....\n...\n....\n").unwrap_err();
    assert!(
        matches!(
            err,
            GridError::TextRaggedRow {
                line: 2,
                len: 3,
                expected: 4,
                first_line: 1,
                ..
            }
        ),
        "{err:?}"
    );
    assert_eq!(
        err.to_string(),
        "<text>:2: row of 3 cells, expected 4 like the first row (line 1)"
    );

    let path = data("ragged.txt");
    let err = load_text(&path).unwrap_err();
    assert!(matches!(&err, GridError::TextRaggedRow { path: p, line: 2, .. } if *p == path));
    starts(&err, &format!("{}:2: row of 3 cells", path.display()));
}

#[test]
fn text_unknown_characters() {
    let err = Grid::parse_text("#..\n.S.\n").unwrap_err();
    assert!(
        matches!(
            err,
            GridError::TextUnexpectedChar {
                line: 2,
                column: 2,
                found: 'S',
                ..
            }
        ),
        "{err:?}"
    );
    assert_eq!(
        err.to_string(),
        "<text>:2:2: unexpected character 'S', expected `#` (obstacle) or `.` (free)"
    );
    // Whitespace is not a cell, and neither is a lone CR.
    let err = Grid::parse_text("..\n.. \n").unwrap_err();
    assert!(matches!(
        err,
        GridError::TextUnexpectedChar {
            line: 2,
            column: 3,
            found: ' ',
            ..
        }
    ));
    let err = Grid::parse_text("..\r.\n").unwrap_err();
    assert!(matches!(
        err,
        GridError::TextUnexpectedChar {
            line: 1,
            column: 3,
            found: '\r',
            ..
        }
    ));
}

#[test]
fn text_named_source_and_empty_map() {
    let err = Grid::parse_text_named("", "maps/empty.txt").unwrap_err();
    assert!(matches!(err, GridError::TextEmpty { .. }));
    starts(&err, "maps/empty.txt: empty map");
}

#[test]
fn text_invalid_utf8_names_the_offset() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sculpt-grid-errors");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("latin1.txt");
    std::fs::write(&path, b"..\n.\xe9\n").unwrap();
    let err = load_text(&path).unwrap_err();
    assert!(
        matches!(
            err,
            GridError::TextNotUtf8 {
                offset: 4,
                line: 2,
                column: 2,
                ..
            }
        ),
        "{err:?}"
    );
    starts(
        &err,
        &format!("{}:2:2: invalid UTF-8 at byte offset 4", path.display()),
    );
}

#[test]
fn missing_files_are_io_errors_naming_the_file() {
    let path = data("no_such_map.txt");
    let err = load_text(&path).unwrap_err();
    assert!(
        matches!(&err, GridError::Io { path: p, .. } if *p == path),
        "{err:?}"
    );
    assert_eq!(err.to_string(), format!("cannot read {}", path.display()));
    assert!(std::error::Error::source(&err).is_some());
    for name in ["no_such.pgm", "no_such.yaml"] {
        let err = load_map(data(name), &LoadOptions::default()).unwrap_err();
        assert!(
            matches!(&err, GridError::Io { path, .. } if *path == data(name)),
            "{err:?}"
        );
    }
}

// ---- PGM -----------------------------------------------------------------

#[test]
fn pgm_bad_magic() {
    for (bytes, found) in [
        (&b"P6 1 1 255\n\0"[..], "P6"),
        (b"\x89PNG", "\\x89P"),
        (b"x", "x"),
    ] {
        let err = pgm(bytes);
        assert!(
            matches!(&err, GridError::PgmMagic { found: f, .. } if f == found),
            "{err:?}"
        );
        starts(
            &err,
            "<bytes>: byte offset 0: expected the PGM magic number `P5` or `P2`",
        );
    }
}

#[test]
fn pgm_truncated_header() {
    let cases: [(&[u8], usize); 7] = [
        (b"", 0),
        (b"P", 1),
        (b"P5", 2),
        (b"P5 12", 5),
        (b"P5 12 ", 6),
        (b"P5 12 12 # comment to the end", 29),
        (b"P5 12 12 255", 12),
    ];
    for (bytes, offset) in cases {
        let err = pgm(bytes);
        assert!(
            matches!(err, GridError::PgmTruncatedHeader { offset: o, .. } if o == offset),
            "{:?}: {err:?}",
            bytes.escape_ascii().to_string()
        );
        starts(
            &err,
            &format!("<bytes>: byte offset {offset}: header ends, expected"),
        );
    }
}

#[test]
fn pgm_truncated_data() {
    let path = data("truncated.pgm");
    let err = read_pgm(&path).unwrap_err();
    assert!(
        matches!(&err, GridError::PgmTruncatedData { path: p, offset: 11, expected: 16, found: 5 } if *p == path),
        "{err:?}"
    );
    assert_eq!(
        err.to_string(),
        format!(
            "{}: byte offset 11: pixel data truncated, expected 16 bytes, found 5",
            path.display()
        )
    );
    // 16-bit samples count two bytes each.
    let err = pgm(b"P5 2 2 1000\n\x00\x01\x00");
    assert!(
        matches!(
            err,
            GridError::PgmTruncatedData {
                expected: 8,
                found: 3,
                ..
            }
        ),
        "{err:?}"
    );
    // Plain PGM counts samples.
    let err = pgm(b"P2 2 2 255\n1 2 3\n");
    assert!(
        matches!(
            err,
            GridError::PgmTruncatedSamples {
                offset: 17,
                expected: 4,
                found: 3,
                ..
            }
        ),
        "{err:?}"
    );
    starts(
        &err,
        "<bytes>: byte offset 17: pixel data truncated, expected 4 samples, found 3",
    );
}

#[test]
fn pgm_maxval_out_of_range() {
    let err = pgm(b"P5 1 1 0\n\x00");
    assert!(
        matches!(
            err,
            GridError::PgmMaxval {
                offset: 7,
                maxval: 0,
                ..
            }
        ),
        "{err:?}"
    );
    assert_eq!(
        err.to_string(),
        "<bytes>: byte offset 7: maxval 0, expected 1 to 65535"
    );
    let err = pgm(b"P2 1 1 65536\n0");
    assert!(
        matches!(err, GridError::PgmMaxval { maxval: 65536, .. }),
        "{err:?}"
    );
}

#[test]
fn pgm_sample_above_maxval() {
    let err = pgm(b"P5 3 1 100\n\x00\x64\x65");
    assert!(
        matches!(
            err,
            GridError::PgmSample {
                offset: 13,
                sample: 101,
                maxval: 100,
                ..
            }
        ),
        "{err:?}"
    );
    starts(
        &err,
        "<bytes>: byte offset 13: sample 101, expected at most maxval 100",
    );
    let err = pgm(b"P5 1 1 300\n\x01\x2d");
    assert!(
        matches!(err, GridError::PgmSample { sample: 301, .. }),
        "{err:?}"
    );
    let err = pgm(b"P2 2 1 9\n9 10\n");
    assert!(
        matches!(
            err,
            GridError::PgmSample {
                offset: 11,
                sample: 10,
                ..
            }
        ),
        "{err:?}"
    );
}

#[test]
fn pgm_zero_and_huge_sizes() {
    let err = pgm(b"P5 0 4 255\n");
    assert!(matches!(
        err,
        GridError::PgmZeroSize {
            offset: 3,
            width: 0,
            height: 4,
            ..
        }
    ));
    starts(
        &err,
        "<bytes>: byte offset 3: image of 0×4 pixels, expected at least 1×1",
    );
    let err = pgm(b"P5 4294967296 2 255\n");
    assert!(
        matches!(
            err,
            GridError::TooLarge {
                rows: 2,
                cols: 4_294_967_296,
                ..
            }
        ),
        "{err:?}"
    );
    let err = pgm(b"P5 18446744073709551616 2 255\n");
    assert!(
        matches!(err, GridError::PgmSyntax { offset: 3, .. }),
        "{err:?}"
    );
}

#[test]
fn pgm_syntax() {
    let err = pgm(b"P5 12 twelve 255\n");
    assert!(
        matches!(err, GridError::PgmSyntax { offset: 6, .. }),
        "{err:?}"
    );
    assert_eq!(
        err.to_string(),
        "<bytes>: byte offset 6: expected the height (a decimal number), found `t`"
    );
    let err = pgm(b"P5 1 1 255x\x00");
    assert!(
        matches!(err, GridError::PgmSyntax { offset: 10, .. }),
        "{err:?}"
    );
}

#[test]
fn pgm_rule_is_validated() {
    let options = LoadOptions {
        pgm_rule: OccupancyRule {
            free_thresh: 0.7,
            ..OccupancyRule::default()
        },
        ..LoadOptions::default()
    };
    let err = load_pgm(data("small.pgm"), &options).unwrap_err();
    assert!(
        matches!(err, GridError::InvalidThresholds { .. }),
        "{err:?}"
    );
}

// ---- ROS YAML ------------------------------------------------------------

#[track_caller]
fn yaml_err(name: &str) -> (PathBuf, GridError) {
    let path = data(name);
    let err = load_ros_yaml(&path, &LoadOptions::default()).unwrap_err();
    (path, err)
}

fn loc(path: &Path, line: usize) -> String {
    format!("{}:{line}: ", path.display())
}

#[test]
fn ros_small_map_loads() {
    let map = load_map(data("small.yaml"), &LoadOptions::default()).unwrap();
    assert_eq!(map.format, MapFormat::RosYaml);
    assert_eq!(map.grid.to_string(), "#.#\n.#.\n");
    let text = load_map(data("small.txt"), &LoadOptions::default()).unwrap();
    assert_eq!(text.format, MapFormat::Text);
    assert_eq!(text.grid.to_string(), "#..#\n....\n##.#\n");
}

#[test]
fn ros_non_positive_resolution() {
    let (path, err) = yaml_err("bad_resolution.yaml");
    assert!(
        matches!(
            err,
            GridError::YamlValue {
                line: 3,
                key: "resolution",
                ..
            }
        ),
        "{err:?}"
    );
    assert_eq!(
        err.to_string(),
        format!(
            "{}invalid `resolution`: expected a finite number > 0, found `0`",
            loc(&path, 3)
        )
    );
    let src = "image: a.pgm\nresolution: -0.05\norigin: [0, 0, 0]\nnegate: 0\n\
               occupied_thresh: 0.65\nfree_thresh: 0.196\n";
    let err = RosMapMeta::parse(src, "<yaml>").unwrap_err();
    assert!(
        matches!(
            err,
            GridError::YamlValue {
                line: 2,
                key: "resolution",
                ..
            }
        ),
        "{err:?}"
    );
    starts(&err, "<yaml>:2: invalid `resolution`");
}

#[test]
fn ros_threshold_outside_unit_interval() {
    let (path, err) = yaml_err("bad_threshold.yaml");
    assert!(
        matches!(
            err,
            GridError::YamlValue {
                line: 6,
                key: "occupied_thresh",
                ..
            }
        ),
        "{err:?}"
    );
    assert_eq!(
        err.to_string(),
        format!(
            "{}invalid `occupied_thresh`: expected a number from 0 to 1, found `1.2`",
            loc(&path, 6)
        )
    );
}

#[test]
fn ros_free_not_below_occupied() {
    let (path, err) = yaml_err("free_above_occupied.yaml");
    assert!(
        matches!(
            err,
            GridError::YamlThresholds {
                line: 7,
                occupied_line: 6,
                free: 0.7,
                occupied: 0.65,
                ..
            }
        ),
        "{err:?}"
    );
    assert_eq!(
        err.to_string(),
        format!(
            "{}free_thresh 0.7, expected below occupied_thresh 0.65 (line 6)",
            loc(&path, 7)
        )
    );
    let src = "image: a.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 0\n\
               occupied_thresh: 0.5\nfree_thresh: 0.5\n";
    let err = RosMapMeta::parse(src, "<yaml>").unwrap_err();
    assert!(
        matches!(err, GridError::YamlThresholds { line: 6, .. }),
        "{err:?}"
    );
}

#[test]
fn ros_missing_image_file() {
    let (path, err) = yaml_err("missing_image.yaml");
    let image = data("no_such_image.pgm");
    match &err {
        GridError::RosImage {
            path: p,
            line: 2,
            image: i,
            source,
        } => {
            assert_eq!((p, i), (&path, &image));
            assert!(
                matches!(&**source, GridError::Io { path, .. } if *path == image),
                "{source:?}"
            );
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        err.to_string(),
        format!(
            "{}cannot load the map image {}",
            loc(&path, 2),
            image.display()
        )
    );
    let source = std::error::Error::source(&err).unwrap();
    assert_eq!(
        source.to_string(),
        format!("cannot read {}", image.display())
    );
}

#[test]
fn ros_bad_image_file() {
    let (path, err) = yaml_err("bad_image.yaml");
    let GridError::RosImage { source, .. } = &err else {
        panic!("{err:?}")
    };
    assert!(
        matches!(**source, GridError::PgmTruncatedData { .. }),
        "{source:?}"
    );
    starts(&err, &loc(&path, 2));
}

#[test]
fn ros_missing_key() {
    let (path, err) = yaml_err("missing_key.yaml");
    assert!(
        matches!(err, GridError::YamlMissingKey { key: "origin", .. }),
        "{err:?}"
    );
    assert_eq!(
        err.to_string(),
        format!("{}: missing required key `origin`", path.display())
    );
    for key in [
        "image",
        "resolution",
        "negate",
        "occupied_thresh",
        "free_thresh",
    ] {
        let src: String = std::fs::read_to_string(data("small.yaml"))
            .unwrap()
            .lines()
            .filter(|l| !l.starts_with(key))
            .map(|l| format!("{l}\n"))
            .collect();
        let err = RosMapMeta::parse(&src, "<yaml>").unwrap_err();
        assert!(
            matches!(err, GridError::YamlMissingKey { key: k, .. } if k == key),
            "{err:?}"
        );
    }
}

#[test]
fn ros_duplicate_key_and_syntax() {
    let src = "image: a.pgm\nimage: b.pgm\n";
    let err = RosMapMeta::parse(src, "<yaml>").unwrap_err();
    assert!(matches!(
        err,
        GridError::YamlDuplicateKey {
            line: 2,
            first_line: 1,
            key: "image",
            ..
        }
    ));
    assert_eq!(
        err.to_string(),
        "<yaml>:2: duplicate key `image`, first given on line 1"
    );
    let err = RosMapMeta::parse("image: a.pgm\nthis is not yaml\n", "<yaml>").unwrap_err();
    assert!(
        matches!(err, GridError::YamlSyntax { line: 2, .. }),
        "{err:?}"
    );
    assert_eq!(
        err.to_string(),
        "<yaml>:2: expected a `key: value` line, found `this is not yaml`"
    );
}

/// The full message of every error branch of the metadata parser, and which
/// error wins when a file has several (the first bad line while reading;
/// then the keys in the order image, resolution, origin, negate,
/// occupied_thresh, free_thresh, mode).
#[test]
fn ros_meta_error_messages_and_precedence() {
    const BASE: &str = "image: a.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n\
                        occupied_thresh: 0.65\nfree_thresh: 0.196\n";
    let cases: [(String, &str); 22] = [
        (
            format!("{BASE}  indented: 1\n"),
            "<yaml>:7: expected a `key: value` line at the start of the line \
             (nested values are not supported), found `indented: 1`",
        ),
        (
            format!("{BASE}bad key: 1\n"),
            "<yaml>:7: expected a key of letters, digits, `_`, `-` and `.`, found `bad key`",
        ),
        (
            format!("{BASE}: 1\n"),
            "<yaml>:7: expected a key of letters, digits, `_`, `-` and `.`, found ``",
        ),
        (
            format!("{BASE}mode: \"raw\" junk\n"),
            "<yaml>:7: expected the end of the line or a comment, found `junk`",
        ),
        (
            format!("{BASE}mode: &anchor\n"),
            "<yaml>:7: expected a plain scalar, a quoted string or a flow sequence \
             `[a, b, c]`, found `&anchor`",
        ),
        (
            format!("{BASE}mode: [a b\n"),
            "<yaml>:7: expected `,` or `]` in the sequence (on one line), found ``",
        ),
        // A duplicate is reported before its value is read.
        (
            format!("{BASE}negate: {{\n"),
            "<yaml>:7: duplicate key `negate`, first given on line 4",
        ),
        // A syntax error on any line comes before a missing key.
        (
            "image: a.pgm\nx\n".to_owned(),
            "<yaml>:2: expected a `key: value` line, found `x`",
        ),
        // Unknown keys: their values and nested blocks are skipped, across
        // blank and comment lines; they may repeat.
        (
            format!("x: {{\n\n  # c\n  nested: [\nx: 1\n{BASE}  more: 1\n"),
            "<yaml>:12: expected a `key: value` line at the start of the line \
             (nested values are not supported), found `more: 1`",
        ),
        (
            BASE.replace("image: a.pgm", "image:"),
            "<yaml>:1: invalid `image`: expected a file name, found `(nothing)`",
        ),
        (
            BASE.replace("image: a.pgm", "image: ''  # empty"),
            "<yaml>:1: invalid `image`: expected a file name, found `''  # empty`",
        ),
        (
            BASE.replace("image: a.pgm", "image: [a.pgm]"),
            "<yaml>:1: invalid `image`: expected a file name, found `[a.pgm]`",
        ),
        (
            BASE.replace("resolution: 0.05", "resolution: fast # very"),
            "<yaml>:2: invalid `resolution`: expected a finite number > 0, found `fast`",
        ),
        (
            BASE.replace("origin: [0, 0, 0]", "origin: [0, x, 0]"),
            "<yaml>:3: invalid `origin`: expected `[x, y, yaw]`, three finite numbers, \
             found `[0, x, 0]`",
        ),
        (
            BASE.replace("origin: [0, 0, 0]", "origin: 0"),
            "<yaml>:3: invalid `origin`: expected `[x, y, yaw]`, three finite numbers, \
             found `0`",
        ),
        (
            BASE.replace("negate: 0", "negate: \"yes\" # no"),
            "<yaml>:4: invalid `negate`: expected 0, 1, true or false, found `\"yes\" # no`",
        ),
        (
            BASE.replace("free_thresh: 0.196", "free_thresh: [0.1]"),
            "<yaml>:6: invalid `free_thresh`: expected a number from 0 to 1, found `[0.1]`",
        ),
        (
            format!("{BASE}mode: Raw\n"),
            "<yaml>:7: invalid `mode`: expected trinary, scale or raw, found `Raw`",
        ),
        // Precedence among the keys, whatever the order of the lines.
        (
            "mode: x\nfree_thresh: 2\noccupied_thresh: 2\nnegate: 2\norigin: 0\n\
             resolution: 0\nimage:\n"
                .to_owned(),
            "<yaml>:7: invalid `image`: expected a file name, found `(nothing)`",
        ),
        (
            "mode: x\nfree_thresh: 2\noccupied_thresh: 2\nnegate: 2\norigin: 0\n\
             resolution: 0\n"
                .to_owned(),
            "<yaml>: missing required key `image`",
        ),
        (
            "image: a.pgm\nmode: x\nfree_thresh: 0.9\noccupied_thresh: 0.5\nnegate: 1\n\
             origin: [0, 0, 0]\nresolution: 1\n"
                .to_owned(),
            "<yaml>:3: free_thresh 0.9, expected below occupied_thresh 0.5 (line 4)",
        ),
        (
            "image: a.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 1\nfree_thresh: 2\n\
             occupied_thresh: 2\n"
                .to_owned(),
            "<yaml>:6: invalid `occupied_thresh`: expected a number from 0 to 1, found `2`",
        ),
    ];
    for (src, message) in cases {
        let err = RosMapMeta::parse(&src, "<yaml>").unwrap_err();
        assert_eq!(err.to_string(), message, "{src:?}");
    }
}
