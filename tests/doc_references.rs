//! Every citation of docs/theory.md names a part that exists: "theory.md section 2.3" (or
//! "sections 2 and 3", "§4") needs a heading "## 2." / "### 2.3", and a quoted name after it
//! (`section 2.4, "The Petroff assumption"`) needs a heading or a bold term of that text.
//! Inside theory.md itself every lower-case "section" followed by a number is such a citation
//! (the paper's own sections are written "Section").

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// What theory.md offers to cite.
struct Theory {
    /// "1", "2", "2.1", …
    sections: BTreeSet<String>,
    /// Heading titles and bold terms, lower case.
    names: BTreeSet<String>,
}

impl Theory {
    fn parse(text: &str) -> Self {
        let mut sections = BTreeSet::new();
        let mut names = BTreeSet::new();
        for line in text.lines() {
            let Some(heading) = line
                .strip_prefix("## ")
                .or_else(|| line.strip_prefix("### "))
            else {
                continue;
            };
            let (number, title) = heading.split_once(' ').unwrap_or((heading, ""));
            if number.starts_with(|c: char| c.is_ascii_digit()) {
                sections.insert(number.trim_end_matches('.').to_string());
                names.insert(title.trim().to_lowercase());
            } else {
                names.insert(heading.trim().to_lowercase());
            }
        }
        for bold in text.split("**").skip(1).step_by(2) {
            names.insert(bold.trim().trim_end_matches('.').to_lowercase());
        }
        Self { sections, names }
    }
}

/// The file as one line of prose: line breaks, indentation and comment leaders become one
/// space, so a citation wrapped across comment lines reads as written.
fn prose(text: &str) -> String {
    text.lines()
        .map(|line| {
            let line = line.trim_start();
            let line = ["//!", "///", "//", "#", "* "]
                .iter()
                .find_map(|leader| line.strip_prefix(leader))
                .unwrap_or(line);
            line.trim()
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// The section numbers of a citation list at the start of `text` ("2.3", "2 and 3", "2-3",
/// "1, 2 and 4") and what follows the list.
fn section_numbers(text: &str) -> (Vec<String>, &str) {
    let mut numbers = Vec::new();
    let mut rest = text;
    loop {
        let end = rest
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap_or(rest.len());
        let number = rest[..end].trim_end_matches('.');
        if number.is_empty() {
            break;
        }
        numbers.push(number.to_string());
        rest = &rest[end..];
        let separator = [" and ", ", ", "-", "–", " or "].iter().find(|s| {
            rest.starts_with(*s) && rest[s.len()..].starts_with(|c: char| c.is_ascii_digit())
        });
        match separator {
            Some(s) => rest = &rest[s.len()..],
            None => break,
        }
    }
    (numbers, rest)
}

/// The problems of the citations in `text` (`label` names the file). `inside_theory`: every
/// "section N" counts, not only those after "theory.md".
fn check_citations(theory: &Theory, label: &str, text: &str, inside_theory: bool) -> Vec<String> {
    let text = prose(text);
    let mut problems = Vec::new();
    let mut check = |after: &str, context: &str, need_number: bool| {
        let after = after.trim_start();
        let Some(list) = ["sections ", "section ", "§"]
            .iter()
            .find_map(|word| after.strip_prefix(word))
        else {
            return;
        };
        let (numbers, rest) = section_numbers(list.trim_start());
        if numbers.is_empty() && need_number {
            problems.push(format!("{label}: a section without a number: {context:?}"));
        }
        for number in &numbers {
            if !theory.sections.contains(number) {
                problems.push(format!(
                    "{label}: no section {number} in theory.md: {context:?}"
                ));
            }
        }
        // A name cited after the number: `section 2.4, "The Petroff assumption"`.
        let rest = rest.trim_start_matches([',', ' ', '(']);
        if let Some(quoted) = rest.strip_prefix('"') {
            let name = quoted
                .split('"')
                .next()
                .unwrap_or("")
                .trim_end_matches(['.', ',']);
            if !theory.names.contains(&name.to_lowercase()) {
                problems.push(format!(
                    "{label}: no heading or bold term {name:?} in theory.md: {context:?}"
                ));
            }
        }
    };
    let context_of = |at: usize| {
        let mut from = at.saturating_sub(40);
        while !text.is_char_boundary(from) {
            from -= 1;
        }
        let mut to = (at + 80).min(text.len());
        while !text.is_char_boundary(to) {
            to += 1;
        }
        text[from..to].to_string()
    };
    if inside_theory {
        for (at, _) in text.match_indices("section ") {
            check(&text[at..], &context_of(at), false);
        }
    } else {
        for (at, cited) in text.match_indices("theory.md") {
            let mut after = &text[at + cited.len()..];
            // "[theory.md](theory.md) section 1", "docs/theory.md's section", "theory.md,".
            for skip in ["](theory.md)", "](docs/theory.md)", "'s", ")", ","] {
                after = after.strip_prefix(skip).unwrap_or(after);
            }
            check(after, &context_of(at), true);
        }
    }
    problems
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn text_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if path.is_dir() {
            if ![
                "target",
                "fmu-build",
                ".venv",
                ".git",
                "__pycache__",
                "results",
            ]
            .contains(&name.as_str())
            {
                text_files(&path, out);
            }
        } else if [
            "rs", "md", "py", "xml", "ssd", "ssv", "toml", "html", "ini", "txt",
        ]
        .iter()
        .any(|ext| name.ends_with(&format!(".{ext}")))
        {
            out.push(path);
        }
    }
}

#[test]
fn every_cited_section_of_theory_md_exists() {
    let theory_text = std::fs::read_to_string(root().join("docs/theory.md")).unwrap();
    let theory = Theory::parse(&theory_text);
    assert!(
        theory.sections.contains("2.3"),
        "the headings parse: {:?}",
        theory.sections
    );
    let mut files = Vec::new();
    text_files(&root(), &mut files);
    let mut problems = check_citations(&theory, "docs/theory.md", &theory_text, true);
    let mut citing = 0;
    for path in &files {
        let text = std::fs::read_to_string(path).unwrap();
        let label = path.strip_prefix(root()).unwrap().display().to_string();
        if label != "docs/theory.md" && text.contains("theory.md") {
            citing += 1;
            problems.extend(check_citations(&theory, &label, &text, false));
        }
    }
    // This file's own examples are in its tests below, written to fail; skip them here.
    problems.retain(|p| !p.starts_with("tests/doc_references.rs"));
    assert!(citing >= 20, "the scan finds the citing files ({citing})");
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_check_finds_what_does_not_exist() {
    let theory = Theory::parse(
        "# T\n## 1. Conventions\n## 2. Film models\n### 2.1 The Reynolds equation\n\
         **The Petroff assumption.** text",
    );
    let problems = |text: &str| check_citations(&theory, "x", text, false);
    assert!(problems("see docs/theory.md section 2.1 and theory.md sections 1 and 2").is_empty());
    assert!(problems("// (docs/theory.md\n// section 2.1, \"The Reynolds equation\")").is_empty());
    assert!(problems("[theory.md](theory.md) section 2, \"The Petroff assumption\"").is_empty());
    assert_eq!(problems("docs/theory.md section 2.4").len(), 1);
    assert_eq!(problems("docs/theory.md sections 1-3").len(), 1);
    assert_eq!(problems("docs/theory.md §5").len(), 1);
    assert_eq!(
        problems("docs/theory.md section 2, \"Petroff-type\"").len(),
        1
    );
    assert_eq!(
        check_citations(&theory, "x", "as section 3 shows", true).len(),
        1
    );
    assert!(check_citations(&theory, "x", "the paper's Section 3", true).is_empty());
}
