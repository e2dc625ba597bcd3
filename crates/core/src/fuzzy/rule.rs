//! Fuzzy rules: `if <antecedent> then <consequent> [with <weight>]`, in fuzzylite's text.
//!
//! The antecedent is an expression tree of propositions `variable is [hedges] term` (or
//! `variable is [hedges] any`) joined by `and` / `or` (`and` binds tighter), with parentheses and
//! a prefix `not` (the complement of a parenthesised expression or proposition). The
//! consequent is `output is [hedges] term` joined by `and`. Everything after `#` is a comment.
//!
//! A term is named by its name (the first term of that name when a variable repeats one, as
//! fuzzylite resolves it) or by its name and 1-based position, `poor[2]`: how a MATLAB .fis,
//! whose rules refer to terms by index, reaches a repeated name other than the first.
//!
//! As in fuzzylite, a conclusion's hedges modify the rule's degree and the modified degree
//! carries into the rule's later conclusions: `then y is very A and z is B` activates B with
//! very(degree). [`Consequent::hedges`] holds every hedge applied to a conclusion's degree.
//!
//! Parsing resolves names once to indices; the antecedent becomes a postfix program over
//! proposition indices, evaluated without allocation by the engine.

use super::hedge::Hedge;
use crate::Error;
use alloc::{format, string::String, vec::Vec};

/// A variable an antecedent refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarRef {
    Input(usize),
    /// An output variable: its degree is the activation of the term in that output's fuzzy
    /// output so far (fuzzylite's chaining).
    Output(usize),
}

/// Resolves names while parsing.
pub trait Names {
    fn variable(&self, name: &str) -> Option<VarRef>;
    fn term(&self, var: VarRef, name: &str) -> Option<usize>;
    /// Name of term `index` (0-based) of `var`, to check a positional reference `name[k]`;
    /// None when there is no such term (the default: positional references are refused).
    fn term_name(&self, var: VarRef, index: usize) -> Option<&str> {
        let _ = (var, index);
        None
    }
    /// A hedge by name: the built-in ones unless the system defines more.
    fn hedge(&self, name: &str) -> Option<Hedge> {
        Hedge::parse(name)
    }
    fn output(&self, name: &str) -> Option<usize> {
        match self.variable(name) {
            Some(VarRef::Output(o)) => Some(o),
            _ => None,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Proposition {
    pub var: VarRef,
    /// None for `any`.
    pub term: Option<usize>,
    /// Hedges as written, outermost first (applied last to first).
    pub hedges: Vec<Hedge>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    Prop(u32),
    And,
    Or,
    Not,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Consequent {
    pub output: usize,
    pub term: usize,
    /// Hedges applied to the rule's degree for this conclusion, outermost first (applied last
    /// to first): its own as written, then those of the conclusions before it, which carry.
    pub hedges: Vec<Hedge>,
}

/// Resolve a term token: `name`, or `name[k]` for the k-th (1-based) term, which must be
/// named `name`.
fn resolve_term(names: &dyn Names, var: VarRef, token: &str) -> Option<usize> {
    if let Some(open) = token.strip_suffix(']').and_then(|t| t.rfind('[').map(|i| (i, t))) {
        let (i, t) = open;
        let (name, k) = (&t[..i], &t[i + 1..]);
        let k: usize = k.parse().ok().filter(|k| *k >= 1)?;
        return (names.term_name(var, k - 1)? == name).then_some(k - 1);
    }
    names.term(var, token)
}

#[derive(Clone, Debug, PartialEq)]
pub struct Rule {
    /// The text as given (without surrounding spaces).
    pub text: String,
    pub propositions: Vec<Proposition>,
    /// Postfix program of the antecedent.
    pub antecedent: Vec<Op>,
    pub consequents: Vec<Consequent>,
    pub weight: f64,
    /// Stack depth the postfix program needs.
    pub depth: usize,
}

const MAX_NESTING: usize = 64;

fn tokens(text: &str) -> Vec<&str> {
    let mut out = Vec::new();
    for word in text.split_whitespace() {
        let mut rest = word;
        while !rest.is_empty() {
            if let Some(i) = rest.find(['(', ')']) {
                if i > 0 {
                    out.push(&rest[..i]);
                }
                out.push(&rest[i..i + 1]);
                rest = &rest[i + 1..];
            } else {
                out.push(rest);
                break;
            }
        }
    }
    out
}

impl Rule {
    /// Parse `text`. Errors quote the rule and say what was expected.
    pub fn parse(text: &str, names: &dyn Names) -> crate::Result<Rule> {
        let body = text.split('#').next().unwrap_or("").trim();
        let err = |m: String| Error::new("rule", format!("{m} in rule {:?}", text.trim()));
        let toks = tokens(body);
        if toks.first() != Some(&"if") {
            return Err(err(match toks.first() {
                None => String::from("empty rule"),
                Some(t) => format!("expected 'if', found {t:?}"),
            }));
        }
        let then = toks.iter().position(|t| *t == "then").ok_or_else(|| err(String::from("keyword 'then' not found")))?;
        let with = toks[then..].iter().position(|t| *t == "with").map(|i| i + then);
        let (cons, weight) = match with {
            Some(w) => {
                if toks.len() != w + 2 {
                    return Err(err(String::from("expected one number after 'with'")));
                }
                let v: f64 = toks[w + 1].parse().map_err(|_| err(format!("weight {:?} is not a number", toks[w + 1])))?;
                if !(v.is_finite() && v >= 0.0) {
                    return Err(err(format!("weight must be finite and >= 0, got {v}")));
                }
                (&toks[then + 1..w], v)
            }
            None => (&toks[then + 1..], 1.0),
        };
        let ante = &toks[1..then];
        if ante.is_empty() {
            return Err(err(String::from("empty antecedent")));
        }
        let mut p = AnteParser { toks: ante, pos: 0, names, props: Vec::new(), ops: Vec::new(), nesting: 0 };
        p.or_expr().map_err(&err)?;
        if p.pos < ante.len() {
            return Err(err(format!("unexpected {:?} in antecedent; expected 'and', 'or' or 'then'", ante[p.pos])));
        }
        // consequents
        if cons.is_empty() {
            return Err(err(String::from("empty consequent")));
        }
        let mut consequents: Vec<Consequent> = Vec::new();
        for part in cons.split(|t| *t == "and") {
            if part.len() < 3 || part[1] != "is" {
                return Err(err(format!("consequent {:?} must read '<output> is [hedges] <term>'", part.join(" "))));
            }
            let output = names.output(part[0]).ok_or_else(|| err(format!("{:?} is not an output variable", part[0])))?;
            let mut hedges = Vec::new();
            for h in &part[2..part.len() - 1] {
                let hh = names.hedge(h).filter(|h| *h != Hedge::Any).ok_or_else(|| err(format!("{h:?} is not a hedge")))?;
                hedges.push(hh);
            }
            let tname = part[part.len() - 1];
            let term = resolve_term(names, VarRef::Output(output), tname).ok_or_else(|| err(format!("output {:?} has no term {tname:?}", part[0])))?;
            // the hedges of the conclusions before this one carry (applied before its own)
            if let Some(prev) = consequents.last() {
                hedges.extend_from_slice(&prev.hedges);
            }
            consequents.push(Consequent { output, term, hedges });
        }
        // stack depth of the postfix program
        let (mut d, mut depth) = (0usize, 0usize);
        for op in &p.ops {
            match op {
                Op::Prop(_) => {
                    d += 1;
                    depth = depth.max(d);
                }
                Op::And | Op::Or => d -= 1,
                Op::Not => {}
            }
        }
        Ok(Rule { text: String::from(text.trim()), propositions: p.props, antecedent: p.ops, consequents, weight, depth })
    }

    /// Every variable the antecedent reads.
    pub fn reads(&self) -> impl Iterator<Item = VarRef> + '_ {
        self.propositions.iter().map(|p| p.var)
    }
}

struct AnteParser<'a> {
    toks: &'a [&'a str],
    pos: usize,
    names: &'a dyn Names,
    props: Vec<Proposition>,
    ops: Vec<Op>,
    nesting: usize,
}

impl<'a> AnteParser<'a> {
    fn peek(&self) -> Option<&'a str> {
        self.toks.get(self.pos).copied()
    }
    fn or_expr(&mut self) -> core::result::Result<(), String> {
        self.and_expr()?;
        while self.peek() == Some("or") {
            self.pos += 1;
            self.and_expr()?;
            self.ops.push(Op::Or);
        }
        Ok(())
    }
    fn and_expr(&mut self) -> core::result::Result<(), String> {
        self.unary()?;
        while self.peek() == Some("and") {
            self.pos += 1;
            self.unary()?;
            self.ops.push(Op::And);
        }
        Ok(())
    }
    fn unary(&mut self) -> core::result::Result<(), String> {
        self.nesting += 1;
        if self.nesting > MAX_NESTING {
            return Err(format!("antecedent nested deeper than {MAX_NESTING} levels"));
        }
        match self.peek() {
            Some("not") => {
                self.pos += 1;
                self.unary()?;
                self.ops.push(Op::Not);
            }
            Some("(") => {
                self.pos += 1;
                self.or_expr()?;
                if self.peek() != Some(")") {
                    return Err(match self.peek() {
                        Some(t) => format!("expected ')', found {t:?}"),
                        None => String::from("missing ')'"),
                    });
                }
                self.pos += 1;
            }
            _ => self.proposition()?,
        }
        self.nesting -= 1;
        Ok(())
    }
    fn proposition(&mut self) -> core::result::Result<(), String> {
        let Some(vname) = self.peek() else { return Err(String::from("expected a variable, found the end of the antecedent")) };
        let var = self.names.variable(vname).ok_or_else(|| format!("unknown variable {vname:?}"))?;
        self.pos += 1;
        if self.peek() != Some("is") {
            return Err(format!("expected 'is' after {vname:?}, found {}", self.peek().map(|t| format!("{t:?}")).unwrap_or_else(|| String::from("the end"))));
        }
        self.pos += 1;
        let mut hedges = Vec::new();
        loop {
            let Some(t) = self.peek() else { return Err(format!("expected a hedge or a term of {vname:?}, found the end")) };
            // a term name wins over a hedge of the same spelling only when nothing follows it
            if let Some(h) = self.names.hedge(t) {
                let term_here = resolve_term(self.names, var, t);
                let next_is_word = matches!(self.toks.get(self.pos + 1), Some(n) if !matches!(*n, "and" | "or" | ")"));
                if term_here.is_none() || next_is_word {
                    self.pos += 1;
                    let any = h == Hedge::Any;
                    hedges.push(h);
                    if any {
                        self.props.push(Proposition { var, term: None, hedges });
                        self.ops.push(Op::Prop((self.props.len() - 1) as u32));
                        return Ok(());
                    }
                    continue;
                }
            }
            let term = resolve_term(self.names, var, t).ok_or_else(|| format!("variable {vname:?} has no term {t:?}"))?;
            self.pos += 1;
            self.props.push(Proposition { var, term: Some(term), hedges });
            self.ops.push(Op::Prop((self.props.len() - 1) as u32));
            return Ok(());
        }
    }
}

/// Rules of a 2-input grid system from a table like the paper's Table 1:
///
/// ```text
/// e2\e1 NL NS Z PS PL
/// PL    Z  PL PL PL PL
/// ...
/// ```
/// The first header cell names the row variable and the column variable (`row\col`), the rest
/// of the header the column terms; each row starts with its row term. Cells give the term of
/// `output`; `-` leaves the cell without a rule. Returns rule texts in fuzzylite's syntax.
pub fn table_rules(table: &str, output: &str) -> crate::Result<Vec<String>> {
    let mut lines = table.lines().map(str::trim).filter(|l| !l.is_empty() && !l.starts_with('#'));
    let header: Vec<&str> = lines.next().ok_or_else(|| Error::new("table", "is empty"))?.split_whitespace().collect();
    let (row_var, col_var) = header[0].split_once('\\').ok_or_else(|| Error::new("table", format!("header must start with 'row_variable\\column_variable', got {:?}", header[0])))?;
    let cols = &header[1..];
    if cols.is_empty() {
        return Err(Error::new("table", "header names no column terms"));
    }
    let mut out = Vec::new();
    for (i, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split_whitespace().collect();
        if cells.len() != cols.len() + 1 {
            return Err(Error::new("table", format!("row {} has {} cells, expected {} (its term and one per column)", i + 1, cells.len(), cols.len() + 1)));
        }
        for (c, cell) in cols.iter().zip(&cells[1..]) {
            if *cell != "-" {
                out.push(format!("if {col_var} is {c} and {row_var} is {} then {output} is {cell}", cells[0]));
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec;

    struct N;
    impl Names for N {
        fn variable(&self, name: &str) -> Option<VarRef> {
            match name {
                "e1" => Some(VarRef::Input(0)),
                "e2" => Some(VarRef::Input(1)),
                "u" => Some(VarRef::Output(0)),
                _ => None,
            }
        }
        fn term(&self, _v: VarRef, name: &str) -> Option<usize> {
            TERMS.iter().position(|t| *t == name)
        }
        fn term_name(&self, _v: VarRef, index: usize) -> Option<&str> {
            TERMS.get(index).copied()
        }
    }
    const TERMS: [&str; 6] = ["NL", "NS", "Z", "PS", "PL", "Z"];

    #[test]
    fn positional_terms_and_carried_hedges() {
        // a repeated name: the plain name is the first term, name[k] the k-th
        let r = Rule::parse("if e1 is Z[6] and e2 is very Z then u is Z[6]", &N).unwrap();
        assert_eq!((r.propositions[0].term, r.propositions[1].term), (Some(5), Some(2)));
        assert_eq!(r.consequents[0].term, 5);
        for bad in ["if e1 is Z[5] then u is Z", "if e1 is Z[0] then u is Z", "if e1 is Z[x] then u is Z", "if e1 is Z[9] then u is Z"] {
            assert!(Rule::parse(bad, &N).unwrap_err().to_string().contains("has no term"), "{bad}");
        }
        // fuzzylite: the hedges of a conclusion carry into the later ones
        let r = Rule::parse("if e1 is NL then u is very Z and u is somewhat PL and u is NS", &N).unwrap();
        let h: Vec<Vec<Hedge>> = r.consequents.iter().map(|c| c.hedges.clone()).collect();
        assert_eq!(h, vec![vec![Hedge::Very], vec![Hedge::Somewhat, Hedge::Very], vec![Hedge::Somewhat, Hedge::Very]]);
    }

    #[test]
    fn parses_precedence_hedges_weight() {
        let r = Rule::parse("if e1 is NL or e1 is very not Z and (e2 is PS) then u is somewhat PL with 0.5 # c", &N).unwrap();
        assert_eq!(r.weight, 0.5);
        assert_eq!(r.antecedent, vec![Op::Prop(0), Op::Prop(1), Op::Prop(2), Op::And, Op::Or]);
        assert_eq!(r.propositions[1].hedges, vec![Hedge::Very, Hedge::Not]);
        assert_eq!(r.consequents, vec![Consequent { output: 0, term: 4, hedges: vec![Hedge::Somewhat] }]);
        assert_eq!(r.depth, 3);
        let r = Rule::parse("if not (e1 is NL or e2 is any) then u is Z and u is PL", &N).unwrap();
        assert_eq!(r.antecedent, vec![Op::Prop(0), Op::Prop(1), Op::Or, Op::Not]);
        assert_eq!(r.propositions[1].term, None);
        assert_eq!(r.consequents.len(), 2);
    }

    #[test]
    fn errors_quote_the_rule() {
        for (t, want) in [
            ("", "empty rule"),
            ("when e1 is NL then u is Z", "expected 'if', found \"when\""),
            ("if e1 is NL", "keyword 'then' not found"),
            ("if e3 is NL then u is Z", "unknown variable \"e3\""),
            ("if e1 NL then u is Z", "expected 'is' after \"e1\""),
            ("if e1 is XX then u is Z", "variable \"e1\" has no term \"XX\""),
            ("if e1 is NL e2 is Z then u is Z", "unexpected \"e2\""),
            ("if (e1 is NL then u is Z", "missing ')'"),
            ("if e1 is NL then e1 is Z", "\"e1\" is not an output variable"),
            ("if e1 is NL then u is Z with x", "weight \"x\" is not a number"),
            ("if e1 is NL then u is Z with 1 2", "expected one number after 'with'"),
            ("if e1 is NL then u is", "must read"),
            ("if then u is Z", "empty antecedent"),
        ] {
            let e = Rule::parse(t, &N).unwrap_err().to_string();
            assert!(e.starts_with("rule: ") && e.contains(want), "{t}: {e}");
        }
        let deep = format!("if {}e1 is NL{} then u is Z", "( ".repeat(200), " )".repeat(200));
        assert!(Rule::parse(&deep, &N).unwrap_err().to_string().contains("nested deeper"));
    }

    proptest::proptest! {
        #[test]
        fn arbitrary_text_never_panics(words in proptest::collection::vec(proptest::sample::select(vec![
            "if", "then", "with", "is", "and", "or", "not", "(", ")", "e1", "e2", "u", "NL", "Z", "PL", "very", "any",
            "somewhat", "0.5", "-1", "nan", "#", "x", "", "((", "))",
        ]), 0..24)) {
            let text = words.join(" ");
            if let Ok(r) = Rule::parse(&text, &N) {
                // a parsed program is well formed: the stack never underflows and ends with one value
                let mut d = 0i64;
                for op in &r.antecedent {
                    match op {
                        Op::Prop(_) => d += 1,
                        Op::And | Op::Or => { proptest::prop_assert!(d >= 2); d -= 1 }
                        Op::Not => proptest::prop_assert!(d >= 1),
                    }
                }
                proptest::prop_assert_eq!(d, 1);
                proptest::prop_assert!(!r.consequents.is_empty());
            }
        }
    }

    #[test]
    fn table_one() {
        let t = "e2\\e1 NL NS Z PS PL\nPL Z PL PL PL PL\nPS NL Z PS PL PL\n";
        let r = table_rules(t, "u").unwrap();
        assert_eq!(r.len(), 10);
        assert_eq!(r[0], "if e1 is NL and e2 is PL then u is Z");
        assert_eq!(r[6], "if e1 is NS and e2 is PS then u is Z");
        assert!(table_rules("e2\\e1 NL NS\nPL Z", "u").unwrap_err().to_string().contains("row 1 has 2 cells, expected 3"));
    }
}
