//! "Did you mean" suggestions by edit distance.

/// The candidate closest to `name` by Levenshtein distance, if it is close
/// enough to be a likely misspelling (at most a third of the name's length,
/// and at least one edit allowed). Ties go to the earliest candidate, so the
/// answer is deterministic.
pub fn did_you_mean<'a, I>(name: &str, candidates: I) -> Option<&'a str>
where
    I: IntoIterator<Item = &'a str>,
{
    let limit = (name.chars().count() / 3).max(1);
    let lower = name.to_ascii_lowercase();
    let first = lower.chars().next();
    // Score: edit distance, then whether the first letter differs (so `?t`
    // suggests `?to` before `?v`), then candidate order.
    let mut best: Option<((usize, bool), &'a str)> = None;
    for c in candidates {
        if c.eq_ignore_ascii_case(name) {
            continue;
        }
        let lc = c.to_ascii_lowercase();
        let d = strsim::levenshtein(&lower, &lc);
        let score = (d, lc.chars().next() != first);
        if d <= limit && best.is_none_or(|(bs, _)| score < bs) {
            best = Some((score, c));
        }
    }
    best.map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggests_close_names_only() {
        let c = ["at", "visited", "connected"];
        assert_eq!(did_you_mean("vistied", c), Some("visited"));
        assert_eq!(did_you_mean("conected", c), Some("connected"));
        assert_eq!(did_you_mean("xyzzy", c), None);
        assert_eq!(did_you_mean("AT", c), None);
        assert_eq!(did_you_mean("t", ["v", "from", "to"]), Some("to"));
    }
}
