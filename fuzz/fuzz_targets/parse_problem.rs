//! Arbitrary bytes → UTF-8 → `parse_problem`; on success the printed problem
//! must reparse and print identically.
#![no_main]
use libfuzzer_sys::fuzz_target;
use pddl::parse::parse_problem;
use pddl::print::problem_to_string;
use pddl::FileId;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(p) = parse_problem(text, FileId(0)) {
        let printed = problem_to_string(&p);
        let again = parse_problem(&printed, FileId(0))
            .unwrap_or_else(|e| panic!("printed problem does not reparse: {e}\n{printed}"));
        assert_eq!(
            problem_to_string(&again),
            printed,
            "print is not idempotent"
        );
    }
});
