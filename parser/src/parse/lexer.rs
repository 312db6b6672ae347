//! The tokenizer: a hand-written byte scanner (the hot loop of the front end).
//!
//! PDDL has three token kinds: `(`, `)` and words (every maximal run of bytes
//! that are not whitespace, parentheses or `;`). Comments run from `;` to the
//! end of the line. A word is classified later by the parser (name, variable,
//! keyword, number), because the same text means different things in
//! different places. Bytes that cannot appear in PDDL outside comments
//! (control characters, non-ASCII, quotes, commas, braces) form a `Bad` token
//! so the parser can report them precisely.

/// What a token is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum TokKind {
    Open,
    Close,
    Word,
    /// A character PDDL does not allow outside comments.
    Bad,
    Eof,
}

/// A token: its kind and its byte range in the source.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Token {
    pub kind: TokKind,
    pub start: u32,
    pub end: u32,
}

/// Byte classes of the scanner.
const WS: u8 = 1;
const WORD: u8 = 2;
const OPEN: u8 = 3;
const CLOSE: u8 = 4;
const SEMI: u8 = 5;
const BAD: u8 = 0;

const fn class_table() -> [u8; 256] {
    let mut t = [BAD; 256];
    let mut b = 0usize;
    while b < 128 {
        let c = b as u8;
        t[b] = if c == b' ' || c == b'\t' || c == b'\n' || c == b'\r' || c == 0x0b || c == 0x0c {
            WS
        } else if c == b'(' {
            OPEN
        } else if c == b')' {
            CLOSE
        } else if c == b';' {
            SEMI
        } else if c.is_ascii_alphanumeric() {
            WORD
        } else {
            match c {
                b'-' | b'_' | b'?' | b':' | b'.' | b'+' | b'*' | b'/' | b'<' | b'>' | b'='
                | b'#' | b'[' | b']' | b'@' | b'!' | b'$' | b'%' | b'&' | b'^' | b'~' | b'|' => {
                    WORD
                }
                _ => BAD,
            }
        };
        b += 1;
    }
    t
}

static CLASS: [u8; 256] = class_table();

/// The scanner state: a position in the source. It is `Copy`, so a parser
/// can look ahead by scanning a copy.
#[derive(Clone, Copy)]
pub(crate) struct Lexer<'a> {
    src: &'a [u8],
    pos: usize,
}

impl<'a> Lexer<'a> {
    pub fn new(text: &'a str) -> Lexer<'a> {
        Lexer {
            src: text.as_bytes(),
            pos: 0,
        }
    }

    /// Moves to byte offset `pos` (clamped to the end of the text).
    pub fn seek(&mut self, pos: usize) {
        self.pos = pos.min(self.src.len());
    }

    /// Scans the next token, skipping whitespace and comments.
    #[inline]
    pub fn next_token(&mut self) -> Token {
        let src = self.src;
        let mut i = self.pos;
        loop {
            let Some(&b) = src.get(i) else {
                self.pos = i;
                return Token {
                    kind: TokKind::Eof,
                    start: i as u32,
                    end: i as u32,
                };
            };
            match CLASS[b as usize] {
                WS => i += 1,
                SEMI => {
                    i += 1;
                    while let Some(&c) = src.get(i) {
                        if c == b'\n' {
                            break;
                        }
                        i += 1;
                    }
                }
                OPEN | CLOSE => {
                    self.pos = i + 1;
                    let kind = if b == b'(' {
                        TokKind::Open
                    } else {
                        TokKind::Close
                    };
                    return Token {
                        kind,
                        start: i as u32,
                        end: i as u32 + 1,
                    };
                }
                WORD => {
                    let start = i;
                    i += 1;
                    while let Some(&c) = src.get(i) {
                        if CLASS[c as usize] != WORD {
                            break;
                        }
                        i += 1;
                    }
                    self.pos = i;
                    return Token {
                        kind: TokKind::Word,
                        start: start as u32,
                        end: i as u32,
                    };
                }
                _ => {
                    // One whole UTF-8 character (the text is valid UTF-8), or
                    // a whole run of control bytes (binary data: one token, so
                    // one diagnostic, however long the run).
                    let end = if is_binary(b) {
                        let mut j = i + 1;
                        while j < src.len() && is_binary(src[j]) {
                            j += 1;
                        }
                        j
                    } else {
                        (i + utf8_len(b)).min(src.len())
                    };
                    self.pos = end;
                    return Token {
                        kind: TokKind::Bad,
                        start: i as u32,
                        end: end as u32,
                    };
                }
            }
        }
    }
}

/// A control byte that is not whitespace (NUL, ^A, DEL, ...).
fn is_binary(b: u8) -> bool {
    b.is_ascii_control() && !b.is_ascii_whitespace()
}

fn utf8_len(first: u8) -> usize {
    match first {
        0xF0..=0xFF => 4,
        0xE0..=0xEF => 3,
        0xC0..=0xDF => 2,
        _ => 1,
    }
}

/// Parses a PDDL number: optional sign, digits with an optional `.` (at least
/// one digit on either side: `5`, `5.`, `.5`), optional exponent (`e`/`E`,
/// optional sign, digits). Returns `None` for anything else (`inf`, `nan`,
/// `1e`, `--1`) and for values that overflow to infinity.
pub(crate) fn parse_number(text: &str) -> Option<f64> {
    let b = text.as_bytes();
    let mut i = 0;
    if matches!(b.first(), Some(b'-') | Some(b'+')) {
        i += 1;
    }
    let int_start = i;
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    let mut digits = i - int_start;
    if i < b.len() && b[i] == b'.' {
        i += 1;
        let frac_start = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        digits += i - frac_start;
    }
    if digits == 0 {
        return None;
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        i += 1;
        if i < b.len() && (b[i] == b'-' || b[i] == b'+') {
            i += 1;
        }
        let exp_start = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        if i == exp_start {
            return None;
        }
    }
    if i != b.len() {
        return None;
    }
    if let Some(v) = simple_decimal(b) {
        return Some(v);
    }
    // Rust's float parser accepts everything the grammar above admits
    // (`5.`, `.5`, `+1`), except a bare trailing-dot-with-exponent, which
    // it also accepts. Reject overflow to infinity.
    let v: f64 = text.parse().ok()?;
    v.is_finite().then_some(v)
}

/// The value of a plain decimal (`12`, `-3.25`, `.5`; no exponent) with at
/// most 15 significant digits, or `None` for anything else. Such a mantissa
/// and its power of ten are exact doubles, so one division is correctly
/// rounded and gives the same bits as `str::parse` (the classic fast path
/// of decimal conversion), without a second scan of the text.
#[inline]
fn simple_decimal(b: &[u8]) -> Option<f64> {
    const POW10: [f64; 16] = [
        1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
    ];
    let (neg, digits) = match b.first() {
        Some(b'-') => (true, &b[1..]),
        Some(b'+') => (false, &b[1..]),
        _ => (false, b),
    };
    if digits.len() > 16 {
        return None;
    }
    let mut mantissa: u64 = 0;
    let mut frac_digits = 0usize;
    let mut seen_dot = false;
    for &c in digits {
        match c {
            b'0'..=b'9' => {
                mantissa = mantissa * 10 + u64::from(c - b'0');
                frac_digits += usize::from(seen_dot);
            }
            b'.' if !seen_dot => seen_dot = true,
            _ => return None,
        }
    }
    // At most 15 digits (16 bytes with the dot): the mantissa is below 2^53.
    if digits.len() - usize::from(seen_dot) > 15 {
        return None;
    }
    let v = mantissa as f64 / POW10[frac_digits];
    Some(if neg { -v } else { v })
}

/// True when the word looks like the start of a number (so a malformed one
/// is reported as a bad number rather than as a name).
pub(crate) fn looks_numeric(text: &str) -> bool {
    let b = text.as_bytes();
    match b.first() {
        Some(c) if c.is_ascii_digit() => true,
        Some(b'.') => b.get(1).is_some_and(u8::is_ascii_digit),
        Some(b'-') | Some(b'+') => match b.get(1) {
            Some(c) if c.is_ascii_digit() => true,
            Some(b'.') => b.get(2).is_some_and(u8::is_ascii_digit),
            _ => false,
        },
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(text: &str) -> Vec<(TokKind, String)> {
        let mut l = Lexer::new(text);
        let mut out = Vec::new();
        loop {
            let t = l.next_token();
            if t.kind == TokKind::Eof {
                return out;
            }
            out.push((t.kind, text[t.start as usize..t.end as usize].to_string()));
        }
    }

    #[test]
    fn tokens_comments_and_whitespace() {
        let toks = kinds("(at ?x\r\n\tb) ; comment (\n)x;y");
        let words: Vec<&str> = toks.iter().map(|(_, s)| s.as_str()).collect();
        assert_eq!(words, ["(", "at", "?x", "b", ")", ")", "x"]);
        assert_eq!(toks[0].0, TokKind::Open);
        assert_eq!(toks[4].0, TokKind::Close);
    }

    #[test]
    fn a_run_of_control_bytes_is_one_token() {
        let toks = kinds("a \0\0\u{1}\u{7f} b");
        assert_eq!(toks.len(), 3);
        assert_eq!(toks[1], (TokKind::Bad, "\0\0\u{1}\u{7f}".to_string()));
        assert_eq!(toks[2], (TokKind::Word, "b".to_string()));
    }

    #[test]
    fn bad_characters_are_single_tokens() {
        let toks = kinds("a \"b é,");
        assert_eq!(toks[1], (TokKind::Bad, "\"".to_string()));
        assert_eq!(toks[3], (TokKind::Bad, "é".to_string()));
        assert_eq!(toks[4], (TokKind::Bad, ",".to_string()));
    }

    #[test]
    fn numbers() {
        assert_eq!(parse_number("5"), Some(5.0));
        assert_eq!(parse_number("5."), Some(5.0));
        assert_eq!(parse_number(".5"), Some(0.5));
        assert_eq!(parse_number("-3e2"), Some(-300.0));
        assert_eq!(parse_number("1.5E+3"), Some(1500.0));
        assert_eq!(parse_number("0.723"), Some(0.723));
        assert_eq!(
            parse_number("-0").map(f64::to_bits),
            Some((-0.0f64).to_bits())
        );
        // The fast path gives the bits `str::parse` gives.
        for text in [
            "0.1",
            "0.2",
            "0.3",
            "1.1",
            "2.675",
            "-7.1",
            "123456789012345",
            "12345678901234.5",
            ".000000000000001",
            "999999999999999",
            "5.",
            ".5",
            "+3.25",
            "1234567890123456",
            "0.1234567890123456",
            "97.36",
            "0.723",
            "100000",
        ] {
            let want: f64 = text.parse().unwrap();
            assert_eq!(
                parse_number(text).map(f64::to_bits),
                Some(want.to_bits()),
                "{text}"
            );
        }
        for bad in [
            "", "-", ".", "inf", "nan", "1e", "1e+", "--1", "1.2.3", "1x", "1e999",
        ] {
            assert_eq!(parse_number(bad), None, "{bad}");
        }
        assert!(
            looks_numeric("1x")
                && looks_numeric("-.5")
                && !looks_numeric("-")
                && !looks_numeric("a1")
        );
    }
}
