//! Diagnostics as rustc-style snippets:
//!
//! ```text
//! error[E0202]: undeclared predicate `vistied`
//!   --> domain.pddl:12:20
//!    |
//! 12 |     :effect (and (vistied ?to))
//!    |                   ^^^^^^^ not declared in `:predicates`
//!    |
//!    = help: did you mean `visited`?
//! ```
//!
//! Rendering is done by `codespan-reporting` over the [`SourceMap`]; plain
//! text unless colour is asked for. Spans are clamped to their file and to
//! character boundaries first, so a bad span never makes rendering fail; a
//! label whose file is unknown (or a dummy span) is dropped and the
//! diagnostic keeps its message.

use crate::diagnostic::{Diagnostic, Diagnostics, Severity};
use crate::span::{FileId, SourceMap, Span};
use codespan_reporting::diagnostic as cs;
use codespan_reporting::files::{Error as FilesError, Files};
use codespan_reporting::term::{self, termcolor, Chars, Config, Styles, StylesWriter};
use std::ops::Range;

mod window;

/// Rendering options.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Options {
    /// ANSI colours (for a terminal).
    pub color: bool,
}

/// Renders every diagnostic, separated as rustc does (each ends with a blank line).
pub fn render(diags: &Diagnostics, sources: &SourceMap) -> String {
    render_with(diags, sources, Options::default())
}

/// Renders one diagnostic.
pub fn render_one(d: &Diagnostic, sources: &SourceMap) -> String {
    render_one_with(d, sources, Options::default())
}

/// [`render`] with options.
pub fn render_with(diags: &Diagnostics, sources: &SourceMap, options: Options) -> String {
    diags
        .iter()
        .map(|d| render_one_with(d, sources, options))
        .collect()
}

/// [`render_one`] with options.
pub fn render_one_with(d: &Diagnostic, sources: &SourceMap, options: Options) -> String {
    match window::cut(d, sources) {
        Some((shown, moved, cuts)) => emit(&moved, &shown, sources, &cuts, options),
        None => emit(d, sources, sources, &[], options),
    }
}

/// Renders `d` over `shown` (the sources, with long lines cut by `cuts`);
/// columns in the header are those of `original`.
fn emit(
    d: &Diagnostic,
    shown: &SourceMap,
    original: &SourceMap,
    cuts: &[window::Cut],
    options: Options,
) -> String {
    let files = MapFiles {
        shown,
        original,
        cuts,
    };
    let diag = convert(d, shown);
    let config = Config {
        chars: Chars::ascii(),
        ..Config::default()
    };
    let result = if options.color {
        let mut buf = termcolor::Ansi::new(Vec::new());
        let styles = Styles::default();
        let r = term::emit_to_write_style(
            &mut StylesWriter::new(&mut buf, &styles),
            &config,
            &files,
            &diag,
        );
        r.map(|()| String::from_utf8_lossy(&buf.into_inner()).into_owned())
    } else {
        term::emit_into_string(&config, &files, &diag)
    };
    match result {
        Ok(s) => s,
        // Cannot happen with clamped spans over known files; never lose the message.
        Err(_) => fallback(d),
    }
}

/// The one-line form `error[E0202]: message` (plus `file:line:col` when known).
pub fn short(d: &Diagnostic, sources: &SourceMap) -> String {
    let sev = severity_word(d.severity);
    match d.primary_span().and_then(|s| location(s, sources)) {
        Some(loc) => format!("{loc}: {sev}[{}]: {}", d.code, d.message),
        None => format!("{sev}[{}]: {}", d.code, d.message),
    }
}

/// `file:line:col` of the start of `span`, if its file is known.
pub fn location(span: Span, sources: &SourceMap) -> Option<String> {
    let f = sources.get(span.file)?;
    let start = clamp(span, sources)?.start;
    let (line, col) = f.line_col(start);
    Some(format!("{}:{line}:{col}", f.name))
}

fn severity_word(s: Severity) -> &'static str {
    match s {
        Severity::Error => "error",
        Severity::Warning => "warning",
        Severity::Note => "note",
    }
}

fn fallback(d: &Diagnostic) -> String {
    let mut s = format!("{}[{}]: {}\n", severity_word(d.severity), d.code, d.message);
    for n in &d.notes {
        s.push_str(&format!("  = note: {n}\n"));
    }
    if let Some(h) = &d.help {
        s.push_str(&format!("  = help: {h}\n"));
    }
    s.push('\n');
    s
}

fn convert(d: &Diagnostic, sources: &SourceMap) -> cs::Diagnostic<FileId> {
    let severity = match d.severity {
        Severity::Error => cs::Severity::Error,
        Severity::Warning => cs::Severity::Warning,
        Severity::Note => cs::Severity::Note,
    };
    let labels = d
        .labels
        .iter()
        .filter_map(|l| {
            let range = clamp(l.span, sources)?;
            let style = if l.primary {
                cs::LabelStyle::Primary
            } else {
                cs::LabelStyle::Secondary
            };
            Some(cs::Label::new(style, l.span.file, range).with_message(l.message.clone()))
        })
        .collect();
    let mut notes: Vec<String> = d.notes.iter().map(|n| format!("note: {n}")).collect();
    if let Some(h) = &d.help {
        notes.push(format!("help: {h}"));
    }
    cs::Diagnostic::new(severity)
        .with_code(d.code)
        .with_message(d.message.clone())
        .with_labels(labels)
        .with_notes(notes)
}

/// The span's byte range inside its file, on character boundaries.
fn clamp(span: Span, sources: &SourceMap) -> Option<Range<usize>> {
    if span.is_dummy() {
        return None;
    }
    let text = &sources.get(span.file)?.text;
    let mut start = (span.start as usize).min(text.len());
    let mut end = (span.end as usize).clamp(start, text.len());
    while !text.is_char_boundary(start) {
        start -= 1;
    }
    while !text.is_char_boundary(end) {
        end += 1;
    }
    Some(start..end)
}

/// The [`SourceMap`] seen through codespan's `Files` trait: snippets from
/// `shown`, columns of cut lines from `original`.
struct MapFiles<'m> {
    shown: &'m SourceMap,
    original: &'m SourceMap,
    cuts: &'m [window::Cut],
}

impl<'a, 'm: 'a> Files<'a> for MapFiles<'m> {
    type FileId = FileId;
    type Name = &'a str;
    type Source = &'a str;

    fn name(&'a self, id: FileId) -> Result<&'a str, FilesError> {
        self.shown
            .get(id)
            .map(|f| f.name.as_str())
            .ok_or(FilesError::FileMissing)
    }

    fn source(&'a self, id: FileId) -> Result<&'a str, FilesError> {
        self.shown
            .get(id)
            .map(|f| f.text.as_str())
            .ok_or(FilesError::FileMissing)
    }

    fn line_index(&'a self, id: FileId, byte_index: usize) -> Result<usize, FilesError> {
        let f = self.shown.get(id).ok_or(FilesError::FileMissing)?;
        Ok(match f.line_starts().binary_search(&byte_index) {
            Ok(i) => i,
            Err(i) => i.saturating_sub(1),
        })
    }

    fn line_range(&'a self, id: FileId, line_index: usize) -> Result<Range<usize>, FilesError> {
        let f = self.shown.get(id).ok_or(FilesError::FileMissing)?;
        let starts = f.line_starts();
        let start = *starts.get(line_index).ok_or(FilesError::LineTooLarge {
            given: line_index,
            max: starts.len().saturating_sub(1),
        })?;
        let end = starts.get(line_index + 1).copied().unwrap_or(f.text.len());
        Ok(start..end)
    }

    fn column_number(
        &'a self,
        id: FileId,
        line_index: usize,
        byte_index: usize,
    ) -> Result<usize, FilesError> {
        let cut = self
            .cuts
            .iter()
            .find(|c| c.file == id && c.line == line_index);
        let (text, line_start, byte) = match cut {
            Some(c) => {
                let f = self.original.get(id).ok_or(FilesError::FileMissing)?;
                let start = f.line_starts().get(line_index).copied().unwrap_or(0);
                let orig = c.orig_lo + byte_index.saturating_sub(c.shown_start + c.prefix);
                (f.text.as_str(), start, orig.min(f.text.len()))
            }
            None => {
                let f = self.shown.get(id).ok_or(FilesError::FileMissing)?;
                let start = f.line_starts().get(line_index).copied().unwrap_or(0);
                (f.text.as_str(), start, byte_index.min(f.text.len()))
            }
        };
        let head = text.get(line_start..byte).unwrap_or("");
        Ok(head.chars().count() + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn renders_rustc_style_with_location_and_help() {
        let mut map = SourceMap::new();
        let f = map.add("d.pddl", "(define (domain d)\n  (:predicates (at ?x)))\n");
        let d = Diagnostic::error("E0202", "undeclared predicate `ta`")
            .at(Span::new(f, 16, 17), "here")
            .also(Span::new(f, 36, 38), "declared here")
            .note("a note")
            .help("did you mean `at`?");
        let s = render_one(&d, &map);
        assert!(
            s.starts_with("error[E0202]: undeclared predicate `ta`\n"),
            "{s}"
        );
        assert!(s.contains("--> d.pddl:1:17"), "{s}");
        assert!(s.contains("= help: did you mean `at`?"), "{s}");
        assert!(s.contains("= note: a note"), "{s}");
        assert!(!s.contains('\u{1b}'), "no colour by default");
        let c = render_one_with(&d, &map, Options { color: true });
        assert!(c.contains('\u{1b}'), "colour when asked");
    }

    #[test]
    fn bad_spans_do_not_break_rendering() {
        let mut map = SourceMap::new();
        let f = map.add("x", "é(");
        let d = Diagnostic::error("E0000", "m")
            .at(Span::new(f, 1, 99), "inside a char and past the end")
            .also(Span::DUMMY, "dummy")
            .also(Span::new(FileId(7), 0, 1), "unknown file");
        let s = render_one(&d, &map);
        assert!(s.contains("--> x:1:1"), "{s}");
        assert_eq!(short(&d, &map), "x:1:1: error[E0000]: m");
        let empty = SourceMap::new();
        let e = Diagnostic::warning("W0000", "w").at(Span::new(FileId(0), 0, 0), "x");
        assert!(render_one(&e, &empty).starts_with("warning[W0000]: w"));
    }
}
