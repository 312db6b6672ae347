//! `tplan validate` on arbitrary input: bytes → UTF-8 → split at the first
//! two NUL bytes into a domain, a problem and a plan file; the domain and
//! problem are loaded and checked as `tplan validate` does, the plans parsed
//! and checked, and every plan that passes the checks is validated. Any
//! outcome but a panic (or a hang: libFuzzer's -timeout) is fine.
#![no_main]
use libfuzzer_sys::fuzz_target;
use pddl::FileId;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let mut parts = text.splitn(3, '\0');
    let (Some(domain), Some(problem), Some(plan)) = (parts.next(), parts.next(), parts.next())
    else {
        return;
    };
    let Ok(loaded) = pddl::load::load_texts(("domain.pddl", domain), ("problem.pddl", problem))
    else {
        return;
    };
    let Some(problem) = loaded.problem.as_ref() else {
        return;
    };
    let Ok(plans) = pddl::parse::parse_plans(plan, FileId(2)) else {
        return;
    };
    for p in &plans {
        if pddl::check::check_plan(&loaded.domain, problem, p).has_errors() {
            continue;
        }
        let _ = validator::validate_plan(&loaded.domain, problem, p, &validator::Options::default());
    }
});
