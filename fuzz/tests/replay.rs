//! The fuzz targets on stable Rust: every file of the corpus (corpus/<target>/, in the
//! repository) and random inputs from proptest, text built from each parser's own words and
//! arbitrary bytes, go through the same functions libFuzzer calls. None may panic.

use proptest::prelude::*;
use std::path::Path;

fn replay(target: &str, run: fn(&[u8])) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("corpus").join(target);
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
        let path = entry.unwrap().path();
        run(&std::fs::read(&path).unwrap());
        n += 1;
    }
    assert!(n >= 5, "the corpus of {target} has {n} inputs");
}

#[test]
fn the_corpus_replays_without_a_panic() {
    replay("rule", adaptfuzz_fuzz::rule);
    replay("function", adaptfuzz_fuzz::function);
    replay("table", adaptfuzz_fuzz::table);
}

/// Text made of a parser's words, numbers, operators and brackets in any order.
fn words(vocabulary: &'static [&'static str]) -> impl Strategy<Value = String> {
    prop::collection::vec(prop_oneof![prop::sample::select(vocabulary).prop_map(String::from), "[ -~]{0,3}", "-?[0-9]{1,3}(\\.[0-9]+)?(e-?[0-9]{1,3})?"], 0..40)
        .prop_map(|w| w.join(" "))
}

const RULE_WORDS: &[&str] = &["if", "then", "and", "or", "is", "not", "very", "somewhat", "extremely", "seldom", "any", "with",
                              "e", "de", "u", "N", "Z", "P", "a", "b", "c", "(", ")", "#", "N[0]", "\n"];
const FUNCTION_WORDS: &[&str] = &["e", "de", "x", "+", "-", "*", "/", "^", "%", "(", ")", ",", "sin", "cos", "exp", "log", "sqrt",
                                  "pow", "min", "max", "abs", "pi", "1e308", "0", "and", "or", "=="];
const TABLE_WORDS: &[&str] = &["NL", "NS", "Z", "PS", "PL", "\n", ",", "|", "e1", "e2", " "];

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn rules_of_the_parser_s_words(t in words(RULE_WORDS)) { adaptfuzz_fuzz::rule(t.as_bytes()); }

    #[test]
    fn expressions_of_the_parser_s_words(t in words(FUNCTION_WORDS)) { adaptfuzz_fuzz::function(t.as_bytes()); }

    #[test]
    fn tables_of_the_parser_s_words(t in words(TABLE_WORDS)) { adaptfuzz_fuzz::table(t.as_bytes()); }

    #[test]
    fn arbitrary_bytes(data in prop::collection::vec(any::<u8>(), 0..200)) {
        adaptfuzz_fuzz::rule(&data);
        adaptfuzz_fuzz::function(&data);
        adaptfuzz_fuzz::table(&data);
    }
}

#[test]
fn deep_nesting_and_long_inputs_are_refused_or_parsed() {
    for depth in [10, 64, 65, 1000, 100_000] {
        let nested = format!("{}e{}", "(".repeat(depth), ")".repeat(depth));
        adaptfuzz_fuzz::function(nested.as_bytes());
        let rule = format!("if {}e is N{} then u is a", "(".repeat(depth), ")".repeat(depth));
        adaptfuzz_fuzz::rule(rule.as_bytes());
        adaptfuzz_fuzz::function("e+".repeat(depth).trim_end_matches('+').as_bytes());
        adaptfuzz_fuzz::rule(format!("if {} then u is a", vec!["e is N"; depth].join(" and ")).as_bytes());
        adaptfuzz_fuzz::function(format!("{}e", "-".repeat(depth)).as_bytes());
    }
}
