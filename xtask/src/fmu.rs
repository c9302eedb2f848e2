//! Building and packaging the FMUs.

use crate::ssp::{self, BuiltFmu};
use crate::system::{ensure_debian_packages, output, run};
use crate::{root, Counts, Result};
use std::fs;
use std::io::Write;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;
use zip::write::SimpleFileOptions;

pub fn cargo() -> Command {
    Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
}

pub fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("target"))
}

/// The FMI 2.0 platform folder for this machine. FMI 2.0's `linux64` means x86-64 Linux and
/// the standard has no folder for 64-bit ARM Linux, so an ARM build is not packaged at all
/// (an importer on x86-64 would find a binary it cannot load).
pub fn platform() -> Result<&'static str> {
    match (std::env::consts::OS, std::env::consts::ARCH) {
        ("linux", "x86_64") => Ok("linux64"),
        (os, arch) => Err(format!(
            "packaging for {os}/{arch} is not supported: FMI 2.0 names no platform folder for \
             it (binaries/linux64 is x86-64 Linux only)"
        )),
    }
}

/// ELF e_machine of x86-64 (System V ABI).
const EM_X86_64: u16 = 62;

/// Refuses to package `binary` under binaries/linux64 unless it is a 64-bit little-endian
/// x86-64 ELF shared object: the header, not the build host, says what the file is.
fn check_linux64_binary(binary: &[u8], path: &Path) -> Result {
    let fail = |what: String| {
        Err(format!(
            "{} cannot go under binaries/linux64: {what}",
            path.display()
        ))
    };
    if binary.len() < 20 || binary[..4] != *b"\x7fELF" {
        return fail("not an ELF file".into());
    }
    if binary[4] != 2 || binary[5] != 1 {
        return fail(format!(
            "ELF class {} / data {}, expected 2 (64-bit) / 1 (little-endian)",
            binary[4], binary[5]
        ));
    }
    let machine = u16::from_le_bytes([binary[18], binary[19]]);
    if machine != EM_X86_64 {
        return fail(format!(
            "ELF e_machine {machine}, expected {EM_X86_64} (x86-64)"
        ));
    }
    Ok(())
}

/// `fmu-metadata <args>` from the release build.
fn metadata(args: &[&str]) -> Result<String> {
    output(Command::new(target_dir().join("release/fmu-metadata")).args(args))
}

fn model_identifiers() -> Result<Vec<String>> {
    Ok(metadata(&["list"])?.lines().map(str::to_owned).collect())
}

fn build_release() -> Result {
    // fmi-sys generates the fmi2 bindings with bindgen, which needs libclang.
    ensure_debian_packages(&["libclang-dev"], "bindgen in fmi-sys needs libclang")?;
    let started = Instant::now();
    run(cargo().current_dir(root()).args([
        "build",
        "--release",
        "-p",
        "lubejoint",
        "--lib",
        "--bin",
        "fmu-metadata",
    ]))?;
    eprintln!(
        "xtask: release build took {:.1} s",
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

fn committed_xml(identifier: &str) -> PathBuf {
    root()
        .join("modelDescription")
        .join(format!("{identifier}.xml"))
}

/// `cargo xtask xml`: rewrites the committed model descriptions from the code, and the
/// variable tables in docs/fmus.md.
pub fn write_xml() -> Result {
    build_release()?;
    let guide = root().join("docs/fmus.md");
    let mut text =
        fs::read_to_string(&guide).map_err(|e| format!("cannot read {}: {e}", guide.display()))?;
    for identifier in model_identifiers()? {
        let path = committed_xml(&identifier);
        fs::write(&path, metadata(&["xml", &identifier])?)
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        eprintln!("xtask: wrote {}", path.display());
        text = replace_generated(&text, &identifier, &metadata(&["md", &identifier])?)?;
    }
    fs::write(&guide, text).map_err(|e| format!("cannot write {}: {e}", guide.display()))?;
    eprintln!("xtask: updated the variable tables in {}", guide.display());
    Ok(())
}

/// Replaces what stands between `<!-- begin variables ID -->` and `<!-- end variables ID -->`
/// (the markers tests/model_description.rs reads too).
fn replace_generated(text: &str, identifier: &str, table: &str) -> Result<String> {
    let begin = format!("<!-- begin variables {identifier} -->\n");
    let end = format!("<!-- end variables {identifier} -->");
    let (Some(from), Some(to)) = (text.find(&begin), text.find(&end)) else {
        return Err(format!(
            "docs/fmus.md lacks the markers {begin:?} … {end:?}"
        ));
    };
    let from = from + begin.len();
    Ok(format!("{}{table}{}", &text[..from], &text[to..]))
}

/// `cargo xtask fmu`: builds and zips every FMU, then the coupled system's SSP (`ssp.rs`);
/// returns the FMU archives.
pub fn build_fmus() -> Result<Vec<PathBuf>> {
    let started = Instant::now();
    // The stamp of the source as it is when the build starts; removed until every archive is
    // written, so a failed build leaves FMUs that the tests refuse.
    let stamp = crate::source_stamp::source_stamp(&root())?;
    let stamp_path = root().join(crate::source_stamp::STAMP_FILE);
    match fs::remove_file(&stamp_path) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => return Err(format!("cannot remove {}: {e}", stamp_path.display())),
    }
    build_release()?;
    let library = crate::zig::build_glibc_baseline()?;
    let binary =
        fs::read(&library).map_err(|e| format!("cannot read {}: {e}", library.display()))?;
    check_linux64_binary(&binary, &library)?;
    let out_dir = root().join("fmu-build");
    fs::create_dir_all(&out_dir)
        .map_err(|e| format!("cannot create {}: {e}", out_dir.display()))?;
    let mut archives = Vec::new();
    let generated = generation_date_and_time()?;
    let mut built = Vec::new();
    for identifier in model_identifiers()? {
        let committed = fs::read_to_string(committed_xml(&identifier)).unwrap_or_default();
        if committed != metadata(&["xml", &identifier])? {
            return Err(format!(
                "{} differs from the code's variable table; run `cargo xtask xml` and commit it",
                committed_xml(&identifier).display()
            ));
        }
        let xml = metadata(&["xml", &identifier, &generated])?;
        let html = metadata(&["html", &identifier])?;
        let path = out_dir.join(format!("{identifier}.fmu"));
        let entries: [(String, &[u8]); 3] = [
            ("modelDescription.xml".into(), xml.as_bytes()),
            (format!("binaries/{}/{identifier}.so", platform()?), &binary),
            ("documentation/index.html".into(), html.as_bytes()),
        ];
        write_zip(&path, &entries)?;
        eprintln!("xtask: wrote {}", path.display());
        archives.push(path.clone());
        built.push(BuiltFmu {
            identifier,
            archive: path,
            model_description: xml,
        });
    }
    for system in ssp::write_ssps(&out_dir, &built)? {
        eprintln!("xtask: wrote {}", system.display());
    }
    fs::write(&stamp_path, format!("{stamp}\n"))
        .map_err(|e| format!("cannot write {}: {e}", stamp_path.display()))?;
    eprintln!(
        "xtask: `cargo xtask fmu` took {:.1} s",
        started.elapsed().as_secs_f64()
    );
    Ok(archives)
}

/// The packaged modelDescription's generationDateAndTime: `SOURCE_DATE_EPOCH` when set (the
/// reproducible-builds convention), else the time of the commit being packaged, so packaging
/// the same commit twice gives the same file. UTC, as xs:dateTime.
fn generation_date_and_time() -> Result<String> {
    let epoch = match std::env::var("SOURCE_DATE_EPOCH") {
        Ok(value) => value,
        Err(_) => output(Command::new("git").current_dir(root()).args([
            "log",
            "-1",
            "--format=%ct",
            "HEAD",
        ]))?,
    };
    let seconds: i64 = epoch
        .trim()
        .parse()
        .map_err(|e| format!("commit time or SOURCE_DATE_EPOCH {epoch:?}: {e}"))?;
    Ok(utc_date_time(seconds))
}

/// Seconds since 1970 as `YYYY-MM-DDThh:mm:ssZ` (the proleptic Gregorian calendar, by the
/// days-to-civil algorithm of H. Hinnant's "chrono-Compatible Low-Level Date Algorithms").
fn utc_date_time(seconds: i64) -> String {
    let (days, second_of_day) = (seconds.div_euclid(86_400), seconds.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let day_of_era = z.rem_euclid(146_097);
    let year_of_era =
        (day_of_era - day_of_era / 1460 + day_of_era / 36_524 - day_of_era / 146_096) / 365;
    let day_of_year = day_of_era - (365 * year_of_era + year_of_era / 4 - year_of_era / 100);
    let mp = (5 * day_of_year + 2) / 153;
    let day = day_of_year - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = year_of_era + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
        second_of_day / 3600,
        second_of_day / 60 % 60,
        second_of_day % 60
    )
}

/// Zip entry names always use '/', whatever the host, as the FMI standard requires.
pub fn write_zip(path: &Path, entries: &[(String, &[u8])]) -> Result {
    let fail = |e: &dyn std::fmt::Display| format!("cannot write {}: {e}", path.display());
    let file = fs::File::create(path).map_err(|e| fail(&e))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    for (name, data) in entries {
        debug_assert!(!name.contains('\\'));
        zip.start_file(name.as_str(), options)
            .map_err(|e| fail(&e))?;
        zip.write_all(data).map_err(|e| fail(&e))?;
    }
    zip.finish().map_err(|e| fail(&e))?;
    Ok(())
}

/// `cargo xtask test`, after `fmu`: the FMU tests find FMUs stamped with the current source
/// (they fail on missing or stale ones). The glibc 2.31 test is `#[ignore]`d, so reported as
/// skipped, unless an old root could be made. Returns the summed counts with the outcome.
pub fn cargo_test(extra: &[String]) -> (Counts, Result) {
    // Cargo's last "test result" line is often a binary without tests (doc tests); CI and
    // people want the total, so the output is passed through and summed.
    let mut counts = Counts::default();
    let mut command = cargo();
    command
        .current_dir(root())
        .args(["test", "--workspace", "--release", "--no-fail-fast"])
        .args(extra)
        .stdout(Stdio::piped());
    if let Some(old_root) = crate::old_root::old_glibc_root() {
        command.env("LUBEJOINT_OLD_GLIBC_ROOT", old_root);
        if !extra.iter().any(|a| a == "--") {
            command.arg("--");
        }
        command.arg("--include-ignored");
    }
    let child = command.spawn();
    let mut child = match child {
        Ok(child) => child,
        Err(e) => return (counts, Err(format!("cannot run cargo test: {e}"))),
    };
    let stdout = child.stdout.take().expect("piped");
    for line in BufReader::new(stdout).lines() {
        let Ok(line) = line else { break };
        println!("{line}");
        if let Some(rest) = line.strip_prefix("test result: ") {
            let count = |word: &str| -> u64 {
                rest.split(';')
                    .find_map(|part| part.trim().strip_suffix(word))
                    .and_then(|n| n.split_whitespace().last()?.parse().ok())
                    .unwrap_or(0)
            };
            counts.passed += count("passed");
            counts.failed += count("failed");
            counts.skipped += count("ignored");
        }
    }
    println!("rust: {counts}");
    let result = match child.wait() {
        Ok(status) if status.success() && counts.failed == 0 => Ok(()),
        Ok(status) => Err(format!("cargo test failed ({status})")),
        Err(e) => Err(format!("cargo test: {e}")),
    };
    (counts, result)
}

/// `cargo xtask reproduce`: the paper's study through the freshly built FMUs.
pub fn reproduce(extra: &[String]) -> Result {
    ensure_debian_packages(
        &["fonts-dejavu-core"],
        "the figures' text needs a TrueType font",
    )?;
    cosim("reproduce", extra)?;
    if extra.iter().any(|a| a.starts_with("--out-dir")) {
        return Ok(());
    }
    publish_study(&root().join("results"), &root().join("docs"))
}

const STUDY_BEGIN: &str = "<!-- begin study (written by `cargo xtask reproduce`) -->";
const STUDY_END: &str = "<!-- end study -->";
/// The L/D whose figures docs/results.md shows (the report has them for every L/D).
const PUBLISHED_FIGURES: &str = "ld0.5_";

/// Puts the study's REPORT.md into docs/results.md (between its markers, the rest of the page
/// kept) with the figures of one L/D copied to docs/figures/, so that a visitor sees the
/// results without running anything.
pub fn publish_study(results: &Path, docs: &Path) -> Result {
    let read = |path: &Path| {
        fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
    };
    let report = read(&results.join("REPORT.md"))?;
    let figures = docs.join("figures");
    fs::create_dir_all(&figures)
        .map_err(|e| format!("cannot create {}: {e}", figures.display()))?;
    let mut section = String::new();
    for line in report.lines() {
        // Figures: `![name](name)`, beside REPORT.md.
        if let Some(name) = line.strip_prefix("![").and_then(|l| l.split("](").nth(1)) {
            let name = name.trim_end_matches(')');
            if !name.starts_with(PUBLISHED_FIGURES) {
                continue;
            }
            let target = format!("study_{name}");
            fs::copy(results.join(name), figures.join(&target))
                .map_err(|e| format!("cannot copy the figure {name}: {e}"))?;
            section.push_str(&format!("![{name}](figures/{target})\n"));
            continue;
        }
        // The report's title becomes a section of the page.
        let line = match line.strip_prefix("# ") {
            Some(title) => format!("## {title}"),
            None if line.starts_with('#') => format!("#{line}"),
            None => line.to_string(),
        };
        section.push_str(&line);
        section.push('\n');
    }
    let page_path = docs.join("results.md");
    let page = fs::read_to_string(&page_path).unwrap_or_default();
    let marked = format!(
        "{STUDY_BEGIN}\n{section}\nFigures of the other L/D: results/ after `cargo xtask \
         reproduce`.\n{STUDY_END}"
    );
    let page = match (page.find(STUDY_BEGIN), page.find(STUDY_END)) {
        (Some(begin), Some(end)) if begin < end => {
            format!(
                "{}{marked}{}",
                &page[..begin],
                &page[end + STUDY_END.len()..]
            )
        }
        _ => format!(
            "# Results\n\n{marked}\n\n{}",
            page.trim_start_matches("# Results\n\n")
        ),
    };
    fs::write(&page_path, page)
        .map_err(|e| format!("cannot write {}: {e}", page_path.display()))?;
    eprintln!("xtask: wrote the study into {}", page_path.display());
    Ok(())
}

/// `cosim <subcommand> <extra>` from the release build, in the workspace root.
pub fn cosim(subcommand: &str, extra: &[String]) -> Result {
    run(cargo()
        .current_dir(root())
        .args([
            "run",
            "--release",
            "-p",
            "lubejoint-cosim",
            "--bin",
            "cosim",
            "--",
            subcommand,
        ])
        .args(extra))
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    /// A 20-byte ELF header prefix: magic, class, data, then e_machine at offset 18.
    fn header(class: u8, machine: u16) -> Vec<u8> {
        let mut bytes = b"\x7fELF".to_vec();
        bytes.extend([class, 1, 1, 0]);
        bytes.resize(18, 0);
        bytes.extend(machine.to_le_bytes());
        bytes
    }

    #[test]
    fn only_x86_64_elf_goes_under_linux64() {
        // e_machine values from the System V ABI: 62 = x86-64, 183 = AArch64, 3 = i386.
        let path = Path::new("lib.so");
        assert!(super::check_linux64_binary(&header(2, 62), path).is_ok());
        let arm = super::check_linux64_binary(&header(2, 183), path).unwrap_err();
        assert!(arm.contains("e_machine 183"), "{arm}");
        assert!(super::check_linux64_binary(&header(1, 3), path).is_err());
        assert!(super::check_linux64_binary(b"MZ not elf at all", path).is_err());
        // The library this machine builds (the xtask itself is such an ELF on x86-64).
        let own = std::fs::read(std::env::current_exe().unwrap()).unwrap();
        if cfg!(target_arch = "x86_64") {
            assert!(super::check_linux64_binary(&own, path).is_ok());
        }
    }

    #[test]
    fn utc_date_time_matches_known_dates() {
        // Reference values from `date -u -d @<seconds> +%FT%TZ`.
        assert_eq!(super::utc_date_time(0), "1970-01-01T00:00:00Z");
        assert_eq!(super::utc_date_time(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(super::utc_date_time(1_781_537_840), "2026-06-15T15:37:20Z");
    }
}
