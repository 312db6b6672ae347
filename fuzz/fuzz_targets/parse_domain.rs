//! Arbitrary bytes → UTF-8 → `parse_domain`; on success the printed domain
//! must reparse and print identically.
#![no_main]
use libfuzzer_sys::fuzz_target;
use pddl::parse::parse_domain;
use pddl::print::domain_to_string;
use pddl::FileId;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(d) = parse_domain(text, FileId(0)) {
        let printed = domain_to_string(&d);
        let again = parse_domain(&printed, FileId(0))
            .unwrap_or_else(|e| panic!("printed domain does not reparse: {e}\n{printed}"));
        assert_eq!(domain_to_string(&again), printed, "print is not idempotent");
    }
});
