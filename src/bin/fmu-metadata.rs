//! Prints the generated metadata of the FMUs this crate exports (used by `cargo xtask`).
//!
//! ```text
//! fmu-metadata list                   model identifiers, one per line
//! fmu-metadata xml  <modelIdentifier> [<dateTime>]
//!                                     modelDescription.xml (generationDateAndTime = dateTime)
//! fmu-metadata html <modelIdentifier> documentation/index.html
//! fmu-metadata md   <modelIdentifier> the variable table as Markdown (docs/fmus.md)
//! ```

use lubejoint::fmi2::xml;
use lubejoint::fmus::{find_by_identifier, REGISTRY};
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    match args.as_slice() {
        ["list"] => {
            for entry in REGISTRY {
                println!("{}", entry.info.model_identifier);
            }
        }
        [kind @ ("xml" | "html" | "md"), identifier, rest @ ..] if rest.len() <= 1 => {
            let Some(info) = find_by_identifier(identifier) else {
                eprintln!("fmu-metadata: no FMU with modelIdentifier '{identifier}'");
                return ExitCode::FAILURE;
            };
            match *kind {
                "xml" => print!(
                    "{}",
                    xml::model_description_generated(info, rest.first().copied())
                ),
                "html" => print!("{}", xml::documentation(info)),
                _ => print!("{}", xml::variables_markdown(info)),
            }
        }
        _ => {
            eprintln!(
                "usage: fmu-metadata list | xml <modelIdentifier> [<dateTime>] | \
                 html <modelIdentifier> | md <modelIdentifier>"
            );
            return ExitCode::FAILURE;
        }
    }
    ExitCode::SUCCESS
}
