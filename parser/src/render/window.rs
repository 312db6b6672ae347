//! Long lines in snippets: a line longer than [`MAX_LINE`] bytes that a label
//! points into is shown as a window around the labels, cut with `...` on
//! the sides that were dropped (as rustc does), so a problem written on one
//! 600 KB line prints a short snippet. The `file:line:col` header keeps the
//! column of the original line.

use crate::diagnostic::Diagnostic;
use crate::span::{FileId, SourceMap, Span};

/// Lines up to this many bytes are shown whole.
pub const MAX_LINE: usize = 160;
/// Bytes kept on each side of the labels of a cut line.
const MARGIN: usize = 50;
const ELLIPSIS: &str = "...";

/// One cut line: where the window starts in the original line and how the
/// shown line's bytes map back.
#[derive(Clone, Debug)]
pub struct Cut {
    pub file: FileId,
    pub line: usize,
    /// Byte range of the window in the original file.
    pub orig_lo: usize,
    pub orig_hi: usize,
    /// Byte offset of the shown line's start in the windowed file.
    pub shown_start: usize,
    /// Bytes of `...` before the window (0 when the window starts the line).
    pub prefix: usize,
}

/// The sources with long labelled lines cut, the diagnostic with its labels
/// moved onto them, and the cuts; `None` when no labelled line is long.
pub fn cut(d: &Diagnostic, sources: &SourceMap) -> Option<(SourceMap, Diagnostic, Vec<Cut>)> {
    // (file, line) -> (first label start, last label end), original bytes.
    let mut spans: Vec<(FileId, usize, usize, usize)> = Vec::new();
    for l in &d.labels {
        let Some(f) = sources.get(l.span.file) else {
            continue;
        };
        if l.span.is_dummy() {
            continue;
        }
        let start = (l.span.start as usize).min(f.text.len());
        let (line, _) = f.line_col(start);
        let line = line - 1;
        let (ls, le) = line_bounds(f.line_starts(), line, f.text.len());
        if le - ls <= MAX_LINE {
            continue;
        }
        let end = (l.span.end as usize).clamp(start, le);
        match spans.iter_mut().find(|s| s.0 == l.span.file && s.1 == line) {
            Some(s) => {
                s.2 = s.2.min(start);
                s.3 = s.3.max(end);
            }
            None => spans.push((l.span.file, line, start, end)),
        }
    }
    if spans.is_empty() {
        return None;
    }
    let mut out = SourceMap::new();
    let mut cuts = Vec::new();
    let mut id = 0u32;
    while let Some(f) = sources.get(FileId(id)) {
        let mut mine: Vec<&(FileId, usize, usize, usize)> =
            spans.iter().filter(|s| s.0 == FileId(id)).collect();
        mine.sort_by_key(|s| s.1);
        if mine.is_empty() {
            out.add(f.name.clone(), f.text.clone());
        } else {
            let mut text = String::with_capacity(f.text.len().min(1 << 16));
            let mut at = 0usize;
            for &&(file, line, lo_label, hi_label) in &mine {
                let (ls, le) = line_bounds(f.line_starts(), line, f.text.len());
                let lo = floor_char(&f.text, lo_label.saturating_sub(MARGIN).max(ls));
                let hi = ceil_char(
                    &f.text,
                    (hi_label.max(lo_label + 1) + MARGIN)
                        .min(le)
                        .min(lo + MAX_LINE),
                );
                text.push_str(&f.text[at..ls]);
                let shown_start = text.len();
                let prefix = if lo > ls { ELLIPSIS.len() } else { 0 };
                if prefix > 0 {
                    text.push_str(ELLIPSIS);
                }
                text.push_str(&f.text[lo..hi]);
                if hi < le {
                    text.push_str(ELLIPSIS);
                }
                at = le;
                cuts.push(Cut {
                    file,
                    line,
                    orig_lo: lo,
                    orig_hi: hi,
                    shown_start,
                    prefix,
                });
            }
            text.push_str(&f.text[at..]);
            out.add(f.name.clone(), text);
        }
        id += 1;
    }
    let mut moved = d.clone();
    for l in &mut moved.labels {
        if let Some(c) = cuts
            .iter()
            .find(|c| c.file == l.span.file && on_line(sources, l.span, c))
        {
            let shown = |orig: usize| {
                let off = orig.saturating_sub(c.orig_lo);
                c.shown_start + c.prefix + off
            };
            let start = (l.span.start as usize).clamp(c.orig_lo, c.orig_hi);
            let end = (l.span.end as usize).clamp(start, c.orig_hi);
            l.span = Span::new(l.span.file, shown(start), shown(end));
        } else if let Some(c) = cuts.iter().find(|c| c.file == l.span.file) {
            // A label on another line of a cut file: shift it past the cut lines before it.
            l.span = shift(sources, &out, l.span, c.file);
        }
    }
    Some((out, moved, cuts))
}

fn on_line(sources: &SourceMap, span: Span, c: &Cut) -> bool {
    sources.get(span.file).is_some_and(|f| {
        let start = (span.start as usize).min(f.text.len());
        f.line_col(start).0 - 1 == c.line
    })
}

/// Moves a span on an uncut line of a file with cut lines to the same line and column.
fn shift(sources: &SourceMap, out: &SourceMap, span: Span, file: FileId) -> Span {
    let (Some(orig), Some(new)) = (sources.get(file), out.get(file)) else {
        return span;
    };
    let start = (span.start as usize).min(orig.text.len());
    let end = (span.end as usize).clamp(start, orig.text.len());
    let (line, _) = orig.line_col(start);
    let line = line - 1;
    let (os, oe) = line_bounds(orig.line_starts(), line, orig.text.len());
    let (ns, _) = line_bounds(new.line_starts(), line, new.text.len());
    let end = end.min(oe);
    Span::new(file, ns + (start - os), ns + (end - os))
}

fn line_bounds(starts: &[usize], line: usize, len: usize) -> (usize, usize) {
    let s = starts.get(line).copied().unwrap_or(len);
    let e = starts
        .get(line + 1)
        .map_or(len, |&n| n.saturating_sub(1).max(s));
    (s, e)
}

fn floor_char(text: &str, mut i: usize) -> usize {
    while i > 0 && !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn ceil_char(text: &str, mut i: usize) -> usize {
    while i < text.len() && !text.is_char_boundary(i) {
        i += 1;
    }
    i
}
