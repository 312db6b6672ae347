//! `tplan check DOMAIN [PROBLEM [PLAN...]]`: parse and check the files.
//!
//! Diagnostics (errors and warnings) are rendered to stderr; a summary of
//! clean input goes to stdout (text, or JSON with `--json`, which also
//! carries the diagnostics). Exit code 0 when there is no error (warnings
//! alone do not fail), 3 when the input has errors (docs/exit-codes.md).

use crate::exit::Code;
use clap::Args;
use pddl::check::summary::{summarize, Summary};
use pddl::load::{load, LoadError, Loaded};
use pddl::render::{self, Options};
use pddl::{Diagnostics, Severity, SourceMap};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct CheckArgs {
    /// The domain file.
    pub domain: PathBuf,
    /// The problem file.
    pub problem: Option<PathBuf>,
    /// Plan files (IPC/VAL format; several plans per file allowed).
    pub plans: Vec<PathBuf>,
    /// Print a JSON summary (with the diagnostics) to stdout.
    #[arg(long)]
    pub json: bool,
    /// Colour the diagnostics: auto (when stderr is a terminal), always, never.
    #[arg(long, value_name = "WHEN", default_value = "auto")]
    pub color: ColorChoice,
}

/// When to colour diagnostics.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ColorChoice {
    Auto,
    Always,
    Never,
}

pub fn run(args: CheckArgs) -> anyhow::Result<ExitCode> {
    let color = match args.color {
        ColorChoice::Always => true,
        ColorChoice::Never => false,
        ColorChoice::Auto => {
            std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none()
        }
    };
    let options = Options { color };
    match load(&args.domain, args.problem.as_deref(), &args.plans) {
        Ok(loaded) => {
            let summary = summary_of(&loaded);
            eprint!(
                "{}",
                render::render_with(&loaded.warnings, &loaded.sources, options)
            );
            if args.json {
                print_json(Some(&summary), &loaded.warnings, &loaded.sources)?;
            } else {
                print!("{}", summary.to_text());
                println!("{}", verdict(&loaded.warnings));
            }
            Ok(Code::Success.into())
        }
        Err(LoadError {
            sources,
            diagnostics,
        }) => {
            eprint!("{}", render::render_with(&diagnostics, &sources, options));
            if args.json {
                print_json(None, &diagnostics, &sources)?;
            } else {
                eprintln!("{}", verdict(&diagnostics));
            }
            Ok(Code::InputError.into())
        }
    }
}

fn summary_of(loaded: &Loaded) -> Summary {
    let plans: Vec<(String, &[pddl::ast::Plan])> = loaded
        .plans
        .iter()
        .map(|(id, ps)| {
            let name = loaded
                .sources
                .get(*id)
                .map(|f| f.name.clone())
                .unwrap_or_default();
            (name, ps.as_slice())
        })
        .collect();
    summarize(&loaded.domain, loaded.problem.as_ref(), &plans)
}

/// The last line: `ok (2 warnings)` or `failed: 3 errors, 1 warning`.
fn verdict(diags: &Diagnostics) -> String {
    let (e, w) = (diags.error_count(), diags.warning_count());
    let plural = |n: usize, word: &str| format!("{n} {word}{}", if n == 1 { "" } else { "s" });
    if e == 0 {
        if w == 0 {
            "ok".to_string()
        } else {
            format!("ok ({})", plural(w, "warning"))
        }
    } else {
        format!("failed: {}, {}", plural(e, "error"), plural(w, "warning"))
    }
}

/// The JSON printer: `{ok, errors, warnings, summary, diagnostics: [...]}`.
fn print_json(
    summary: Option<&Summary>,
    diags: &Diagnostics,
    sources: &SourceMap,
) -> anyhow::Result<()> {
    let diagnostics: Vec<serde_json::Value> = diags
        .iter()
        .map(|d| {
            serde_json::json!({
                "severity": match d.severity {
                    Severity::Error => "error",
                    Severity::Warning => "warning",
                    Severity::Note => "note",
                },
                "code": d.code,
                "message": d.message,
                "location": d.primary_span().and_then(|s| render::location(s, sources)),
                "help": d.help,
            })
        })
        .collect();
    let report = serde_json::json!({
        "ok": !diags.has_errors(),
        "errors": diags.error_count(),
        "warnings": diags.warning_count(),
        "summary": summary.map(serde_json::to_value).transpose()?,
        "diagnostics": diagnostics,
    });
    println!("{}", serde_json::to_string_pretty(&report)?);
    Ok(())
}
