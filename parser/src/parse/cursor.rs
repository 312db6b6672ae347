//! The parser's token cursor: one token of lookahead (more by scanning a copy
//! of the lexer), the stack of open lists, error reporting with precise spans,
//! and recovery by skipping to the end of an enclosing list.

use super::lexer::{looks_numeric, parse_number, Lexer, TokKind, Token};
use super::{codes, MAX_DEPTH, MAX_ERRORS};
use crate::ast::{Name, Term};
use crate::diagnostic::Diagnostic;
use crate::span::{FileId, Span};
use crate::symbol::Symbol;
use rustc_hash::{FxHashMap, FxHashSet};

/// Marker: an error has been recorded in [`Parser::diags`]; the caller
/// either recovers or passes it up.
#[derive(Debug)]
pub(crate) struct Fail;

pub(crate) type PResult<T> = Result<T, Fail>;

/// The state of one parse.
pub(crate) struct Parser<'a> {
    pub text: &'a str,
    lex: Lexer<'a>,
    tok: Token,
    pub file: FileId,
    pub diags: Vec<Diagnostic>,
    /// Byte offsets of the `(` of every list being parsed, outermost first.
    opens: Vec<u32>,
    /// Set after an error that makes further parsing pointless (nesting too
    /// deep, end of file inside a list): recovery stops and the parse ends.
    pub fatal: bool,
    /// Functions declared (so far, in this domain file) with an object type:
    /// `(= (f ?x) ?y)` and `(assign (f ?x) y)` on them are object-valued.
    pub object_functions: FxHashSet<Symbol>,
    /// Functions declared numeric (untyped or `- number`).
    pub numeric_functions: FxHashSet<Symbol>,
    /// Scratch stack for argument lists (see `expr::terms`).
    pub scratch: Vec<Term>,
    /// Departures from the grammar accepted so far (see [`crate::ast::Dialect`]).
    pub dialects: Vec<crate::ast::Dialect>,
    /// Names already interned in this parse, by source text.
    names: FxHashMap<&'a str, (Symbol, Symbol)>,
}

impl<'a> Parser<'a> {
    pub fn new(text: &'a str, file: FileId) -> Parser<'a> {
        let mut lex = Lexer::new(text);
        let tok = lex.next_token();
        Parser {
            text,
            lex,
            tok,
            file,
            diags: Vec::new(),
            opens: Vec::new(),
            fatal: false,
            object_functions: FxHashSet::default(),
            numeric_functions: FxHashSet::default(),
            names: FxHashMap::default(),
            scratch: Vec::new(),
            dialects: Vec::new(),
        }
    }

    /// Bytes from the current token to the end of the text.
    pub fn remaining_len(&self) -> usize {
        self.text.len().saturating_sub(self.tok.start as usize)
    }

    // ----- tokens -------------------------------------------------------

    #[inline]
    pub fn peek(&self) -> Token {
        self.tok
    }

    /// The token after the current one (and the one after that, for `n = 2`).
    pub fn peek_nth(&self, n: usize) -> Token {
        let mut lex = self.lex;
        let mut t = self.tok;
        for _ in 0..n {
            if t.kind == TokKind::Eof {
                break;
            }
            t = lex.next_token();
        }
        t
    }

    /// Splits a word `-name` into `-` (consumed) and `name` (current).
    pub fn split_dash(&mut self) {
        if self.tok.kind == TokKind::Word && self.tok.end > self.tok.start + 1 {
            self.tok.start += 1;
        }
    }

    #[inline]
    fn advance(&mut self) -> Token {
        let t = self.tok;
        self.tok = self.lex.next_token();
        t
    }

    #[inline]
    pub fn text_of(&self, t: Token) -> &'a str {
        self.text
            .get(t.start as usize..t.end as usize)
            .unwrap_or("")
    }

    #[inline]
    pub fn span(&self, t: Token) -> Span {
        Span {
            file: self.file,
            start: t.start,
            end: t.end,
        }
    }

    /// A span from byte `start` to the end of the previous token.
    pub fn span_from(&self, start: u32, end: u32) -> Span {
        Span {
            file: self.file,
            start,
            end,
        }
    }

    #[inline]
    pub fn at_close(&self) -> bool {
        self.tok.kind == TokKind::Close
    }

    #[inline]
    pub fn at_open(&self) -> bool {
        self.tok.kind == TokKind::Open
    }

    /// True when the current token is the word `kw` (ASCII case-insensitive).
    #[inline]
    pub fn at_word(&self, kw: &str) -> bool {
        self.tok.kind == TokKind::Word && self.text_of(self.tok).eq_ignore_ascii_case(kw)
    }

    /// The current word lowercased (on the stack), for keyword matching;
    /// `None` if the current token is not a word.
    #[inline]
    pub fn head_lower(&self) -> Option<Lower> {
        (self.tok.kind == TokKind::Word).then(|| Lower::new(self.text_of(self.tok)))
    }

    /// How the current token reads in a message.
    pub fn describe(&self, t: Token) -> String {
        match t.kind {
            TokKind::Open => "`(`".into(),
            TokKind::Close => "`)`".into(),
            TokKind::Eof => "end of file".into(),
            TokKind::Word => format!("`{}`", self.text_of(t)),
            TokKind::Bad => format!("character `{}`", self.text_of(t).escape_debug()),
        }
    }

    // ----- lists --------------------------------------------------------

    /// Consumes `(`; `what` names the expected list in the error message.
    pub fn open(&mut self, what: &str) -> PResult<u32> {
        if self.tok.kind != TokKind::Open {
            return self.expected(what);
        }
        let t = self.advance();
        self.opens.push(t.start);
        if self.opens.len() > MAX_DEPTH {
            let d = Diagnostic::error(
                codes::TOO_DEEP,
                format!("lists nested more than {MAX_DEPTH} deep"),
            )
            .at(self.span(t), "this list is too deeply nested")
            .note("real PDDL files nest a few dozen levels at most; the parser refuses deeper input to protect its stack");
            self.push_diag(d);
            self.fatal = true;
            return Err(Fail);
        }
        Ok(t.start)
    }

    /// Consumes the `)` closing the list opened at `open`.
    pub fn close(&mut self, open: u32) -> PResult<u32> {
        match self.tok.kind {
            TokKind::Close => {
                let t = self.advance();
                self.opens.pop();
                Ok(t.end)
            }
            TokKind::Eof => self.unterminated(),
            _ => {
                let head = self.list_head(open);
                let (l, c) = self.line_col(open as usize);
                let found = self.describe(self.tok);
                let d = Diagnostic::error(
                    codes::EXPECTED,
                    format!("expected `)` to close `{head}` opened at {l}:{c}, found {found}"),
                )
                .at(self.span(self.tok), "expected `)` here")
                .also(self.span_from(open, open + 1), "list opened here");
                self.fail(d)
            }
        }
    }

    /// The current nesting depth (number of open lists).
    pub fn depth(&self) -> usize {
        self.opens.len()
    }

    /// Skips tokens until only `depth` lists are open (that is, past the
    /// `)` closing the list at depth `depth + 1`). Stops at end of file.
    pub fn recover_to(&mut self, depth: usize) {
        while self.opens.len() > depth {
            match self.tok.kind {
                TokKind::Open => {
                    let t = self.advance();
                    self.opens.push(t.start);
                }
                TokKind::Close => {
                    self.advance();
                    self.opens.pop();
                }
                TokKind::Eof => return,
                _ => {
                    self.advance();
                }
            }
        }
    }

    /// Skips one element: a word, or a whole list.
    pub fn skip_element(&mut self) {
        let depth = self.opens.len();
        if self.tok.kind == TokKind::Open {
            let t = self.advance();
            self.opens.push(t.start);
            self.recover_to(depth);
        } else if self.tok.kind != TokKind::Eof {
            self.advance();
        }
    }

    /// `(head` as written at byte `open`, for messages.
    pub fn list_head(&self, open: u32) -> String {
        let mut lex = Lexer::new(self.text);
        lex.seek(open as usize + 1);
        let t = lex.next_token();
        if t.kind == TokKind::Word {
            format!("({}", self.text_of(t))
        } else {
            "(".to_string()
        }
    }

    // ----- words --------------------------------------------------------

    /// Consumes any word.
    pub fn word(&mut self, what: &str) -> PResult<Token> {
        if self.tok.kind == TokKind::Word {
            Ok(self.advance())
        } else {
            self.expected(what)
        }
    }

    /// Consumes the keyword `kw` (case-insensitive).
    pub fn keyword(&mut self, kw: &str) -> PResult<Token> {
        if self.at_word(kw) {
            Ok(self.advance())
        } else {
            self.expected(&format!("`{kw}`"))
        }
    }

    /// Consumes a name (an object, type, predicate, function or action name).
    #[inline]
    pub fn name(&mut self, what: &str) -> PResult<Name> {
        match self.try_name() {
            Some(n) => Ok(n),
            None => self.expected(what),
        }
    }

    /// Consumes the current token when it is a name. The per-parse cache
    /// holds only words read as names (every caller of [`Parser::make_name`]
    /// has checked), so a word seen before needs one lookup and no scan.
    #[inline]
    pub fn try_name(&mut self) -> Option<Name> {
        if self.tok.kind != TokKind::Word {
            return None;
        }
        let text = self.text_of(self.tok);
        let (sym, orig) = match self.names.get(text) {
            Some(&pair) => pair,
            None if is_name(text) => self.intern_new(text),
            None => return None,
        };
        let t = self.advance();
        Some(Name {
            sym,
            orig,
            span: self.span(t),
        })
    }

    /// True at a variable: `?x`, or `? x` as a few published domains
    /// write it (a lone `?` followed by a name).
    pub fn at_var(&self) -> bool {
        if self.tok.kind != TokKind::Word {
            return false;
        }
        let text = self.text_of(self.tok);
        if text == "?" {
            let n = self.peek_nth(1);
            n.kind == TokKind::Word && is_name(self.text_of(n))
        } else {
            is_var(text)
        }
    }

    /// True at `?duration` (or `? duration`).
    pub fn at_duration(&self) -> bool {
        self.at_word("?duration")
            || (self.at_word("?") && {
                let n = self.peek_nth(1);
                n.kind == TokKind::Word && self.text_of(n).eq_ignore_ascii_case("duration")
            })
    }

    /// Consumes a variable `?x` (or `? x`); the name is stored without `?`,
    /// the span covers the `?`.
    pub fn var(&mut self, what: &str) -> PResult<Name> {
        if !self.at_var() {
            return self.expected(what);
        }
        let t = self.advance();
        if self.text_of(t) == "?" {
            let n = self.advance();
            let mut name = self.make_name(n);
            name.span.start = t.start;
            Ok(name)
        } else {
            Ok(self.make_var(t))
        }
    }

    /// Consumes a number.
    pub fn number(&mut self, what: &str) -> PResult<(f64, Span)> {
        if self.tok.kind == TokKind::Word {
            if let Some(v) = parse_number(self.text_of(self.tok)) {
                let t = self.advance();
                return Ok((v, self.span(t)));
            }
        }
        self.expected(what)
    }

    /// Interns a name token, lowercasing for the canonical symbol.
    #[inline]
    pub fn make_name(&mut self, t: Token) -> Name {
        let text = self.text_of(t);
        let (sym, orig) = self.intern_pair(text);
        Name {
            sym,
            orig,
            span: self.span(t),
        }
    }

    /// Interns a variable token without its `?` (the span keeps the `?`).
    pub fn make_var(&mut self, t: Token) -> Name {
        let text = self.text_of(t);
        let body = text.get(1..).unwrap_or("");
        let (sym, orig) = self.intern_pair(body);
        Name {
            sym,
            orig,
            span: self.span(t),
        }
    }

    /// (canonical, original) symbols of a source word, through a per-parse
    /// cache keyed by the source text (one hash lookup per name read).
    #[inline]
    fn intern_pair(&mut self, text: &'a str) -> (Symbol, Symbol) {
        if let Some(&pair) = self.names.get(text) {
            return pair;
        }
        self.intern_new(text)
    }

    /// Interns a word not in the per-parse cache and caches it.
    #[cold]
    fn intern_new(&mut self, text: &'a str) -> (Symbol, Symbol) {
        let orig = Symbol::intern(text);
        let sym = if text.bytes().any(|b| b.is_ascii_uppercase()) {
            Symbol::intern_lower(text)
        } else {
            orig
        };
        self.names.insert(text, (sym, orig));
        (sym, orig)
    }

    // ----- errors -------------------------------------------------------

    pub fn push_diag(&mut self, d: Diagnostic) {
        if self.diags.len() < MAX_ERRORS {
            self.diags.push(d);
        } else {
            self.fatal = true;
        }
    }

    /// Records `d` and fails.
    pub fn fail<T>(&mut self, d: Diagnostic) -> PResult<T> {
        self.push_diag(d);
        Err(Fail)
    }

    /// "expected X, found Y" at the current token, with the right code for
    /// the kind of thing expected.
    pub fn expected<T>(&mut self, what: &str) -> PResult<T> {
        let t = self.tok;
        if t.kind == TokKind::Eof && !self.opens.is_empty() {
            return self.unterminated();
        }
        if t.kind == TokKind::Bad {
            return self.bad_char(t);
        }
        let found = self.describe(t);
        let text = self.text_of(t);
        let malformed =
            t.kind == TokKind::Word && looks_numeric(text) && parse_number(text).is_none();
        let code = if what.contains("number") || malformed {
            codes::NUMBER
        } else {
            codes::EXPECTED
        };
        let mut d = Diagnostic::error(code, format!("{what} expected, found {found}"))
            .at(self.span(t), format!("expected {what}"));
        if t.kind == TokKind::Word && text.starts_with(':') && self.opens.len() > 2 {
            d = d.help(format!("is a `)` missing before `{text}`?"));
        }
        if malformed {
            d = d.note(format!("`{text}` is not a valid number"));
        }
        self.fail(d)
    }

    fn bad_char<T>(&mut self, t: Token) -> PResult<T> {
        let text = self.text_of(t);
        let n = text.len();
        let d = if text.bytes().all(|b| b.is_ascii_control()) {
            Diagnostic::error(
                codes::BAD_CHAR,
                format!(
                    "binary data in PDDL: {n} control byte{} starting with `{}`",
                    if n == 1 { "" } else { "s" },
                    text.chars().next().unwrap_or('\0').escape_debug()
                ),
            )
            .at(self.span(t), "not text")
            .help("is this the right file? PDDL files are plain text")
        } else {
            Diagnostic::error(
                codes::BAD_CHAR,
                format!("unexpected character `{}` in PDDL", text.escape_debug()),
            )
            .at(self.span(t), "not allowed here")
        }
        .note("PDDL text is ASCII names, numbers, `?variables`, `:keywords`, parentheses and `;` comments");
        self.fail(d)
    }

    /// The file ended inside a list: report the innermost open list.
    pub fn unterminated<T>(&mut self) -> PResult<T> {
        self.fatal = true;
        let end = self.text.len() as u32;
        let Some(&open) = self.opens.last() else {
            let d = Diagnostic::error(codes::UNTERMINATED, "unexpected end of file")
                .at(self.span_from(end, end), "file ends here");
            return self.fail(d);
        };
        let head = self.list_head(open);
        let (l, c) = self.line_col(open as usize);
        let mut d = Diagnostic::error(
            codes::UNTERMINATED,
            format!("unterminated list: file ends inside `{head}` opened at {l}:{c}"),
        )
        .at(self.span_from(end, end), "file ends here")
        .also(
            self.span_from(open, open + 1),
            format!("`{head}` opened here"),
        );
        if self.opens.len() > 2 {
            if let Some(&section) = self.opens.get(1) {
                let sh = self.list_head(section);
                d = d.also(
                    self.span_from(section, section + 1),
                    format!("inside `{sh}`"),
                );
            }
        }
        let missing = self.opens.len();
        d = d.help(format!(
            "{missing} list{} still open at the end of the file",
            if missing == 1 { " is" } else { "s are" }
        ));
        self.fail(d)
    }

    /// 1-based line and column (characters) of a byte offset.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let before = self.text.as_bytes().get(..offset).unwrap_or(&[]);
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        let line_start = before
            .iter()
            .rposition(|&b| b == b'\n')
            .map_or(0, |p| p + 1);
        let col = self
            .text
            .get(line_start..offset)
            .map_or(offset - line_start, |s| s.chars().count())
            + 1;
        (line, col)
    }
}

/// A word lowercased into a small stack buffer. Words longer than the
/// buffer (never keywords) read as the empty string.
pub(crate) struct Lower {
    buf: [u8; 24],
    len: usize,
}

impl Lower {
    #[inline]
    pub fn new(text: &str) -> Lower {
        let mut buf = [0u8; 24];
        let b = text.as_bytes();
        if b.len() > buf.len() {
            return Lower { buf, len: 0 };
        }
        for (d, s) in buf.iter_mut().zip(b) {
            *d = s.to_ascii_lowercase();
        }
        Lower { buf, len: b.len() }
    }

    #[inline]
    pub fn as_str(&self) -> &str {
        std::str::from_utf8(self.buf.get(..self.len).unwrap_or(&[])).unwrap_or("")
    }
}

/// A name: a letter or `_` first, then letters, digits, `-`, `_`.
pub(crate) fn is_name(text: &str) -> bool {
    let b = text.as_bytes();
    match b.first() {
        Some(c) if c.is_ascii_alphabetic() || *c == b'_' => b[1..]
            .iter()
            .all(|c| c.is_ascii_alphanumeric() || *c == b'-' || *c == b'_'),
        _ => false,
    }
}

/// A variable: `?` followed by a name.
pub(crate) fn is_var(text: &str) -> bool {
    text.strip_prefix('?').is_some_and(is_name)
}
