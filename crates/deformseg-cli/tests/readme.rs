//! The README's samples come from the program: a test reruns the commands they show and
//! compares, so they cannot drift. `DEFORMSEG_UPDATE_README=1 cargo test -p deformseg-cli
//! --test readme` writes the program's output into README.md instead of failing.

use std::path::{Path, PathBuf};
use std::process::Command;

fn readme() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md")
}

fn deformseg(args: &[&str]) -> String {
    let output = Command::new(env!("CARGO_BIN_EXE_deformseg"))
        .args(args)
        .output()
        .expect("the binary runs");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout).unwrap()
}

/// The README's rendering of `segment --json` (pretty-printed, keys in the program's order):
/// each segment on one line and only the first two, then "…"; the boundaries on one line.
fn sample(printed: &str) -> String {
    let mut out: Vec<String> = Vec::new();
    let mut lines = printed.trim_end().lines();
    while let Some(line) = lines.next() {
        match line.trim() {
            "\"segments\": [" => {
                out.push(line.to_owned());
                out.extend(segment_lines(&mut lines));
            }
            "\"boundaries\": [" => {
                let values: Vec<String> = lines
                    .by_ref()
                    .take_while(|l| !l.trim().starts_with(']'))
                    .map(|l| l.trim().trim_end_matches(',').to_owned())
                    .collect();
                out.push(format!("  \"boundaries\": [{}]", values.join(", ")));
            }
            _ => out.push(line.to_owned()),
        }
    }
    out.join("\n")
}

/// The first two segment objects of a pretty-printed list, one line each, then "…" and the
/// list's closing line.
fn segment_lines<'a>(lines: &mut impl Iterator<Item = &'a str>) -> Vec<String> {
    let mut objects: Vec<String> = Vec::new();
    let mut fields: Vec<String> = Vec::new();
    for line in lines.by_ref() {
        match line.trim() {
            "{" => fields.clear(),
            "}" | "}," => objects.push(format!("    {{ {} }}", fields.join(" "))),
            "]" | "]," => {
                let mut out: Vec<String> =
                    objects.iter().take(2).map(|o| format!("{o},")).collect();
                out.push("    \"…\"".to_owned());
                out.push(line.to_owned());
                return out;
            }
            field => fields.push(field.to_owned()),
        }
    }
    objects
}

/// Replaces the code block after `marker` in the README's text with `block`.
fn with_block(text: &str, marker: &str, block: &str) -> String {
    let at = text
        .find(marker)
        .expect("the README has the sample's sentence");
    let open = at + text[at..].find("```json\n").expect("a json block follows") + 8;
    let close = open + text[open..].find("\n```").expect("the block ends");
    format!("{}{}{}", &text[..open], block, &text[close..])
}

#[test]
fn readme_json_sample_is_what_the_program_prints() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("creature");
    let out_text = out.to_str().unwrap();
    deformseg(&["demo", "--out", out_text]);
    let printed = deformseg(&["segment", out_text, "--theta1", "0.6", "--json"]);
    // The README shows the folder as /tmp/creature.
    let printed = printed.replace(out_text, "/tmp/creature");
    let expected = sample(&printed);
    let marker = "The JSON, here for `deformseg demo --out /tmp/creature`";
    let text = std::fs::read_to_string(readme()).unwrap();
    let updated = with_block(&text, marker, &expected);
    if updated != text {
        if std::env::var_os("DEFORMSEG_UPDATE_README").is_some() {
            std::fs::write(readme(), updated).unwrap();
            return;
        }
        panic!(
            "README.md's JSON sample differs from the program's output; run \
             DEFORMSEG_UPDATE_README=1 cargo test -p deformseg-cli --test readme. The program \
             prints:\n{expected}"
        );
    }
}

#[test]
fn readme_flags_are_the_ones_help_lists() {
    // Every `--flag` the README's flag table names exists in `segment --help`.
    let help = deformseg(&["segment", "--help"]);
    let text = std::fs::read_to_string(readme()).unwrap();
    for line in text.lines().filter(|l| l.starts_with("| `--")) {
        let flag = line[3..].split([' ', '`']).next().unwrap();
        assert!(
            help.contains(flag),
            "README names {flag}, which `segment --help` lacks"
        );
    }
}
