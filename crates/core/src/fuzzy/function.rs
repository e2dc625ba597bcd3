//! The fuzzylite `Function` term: an arithmetic expression over the system's variables, e.g.
//! `sin(inputX)/inputX`. The text is parsed once into a flat tree whose variables are indices
//! into the engine's value array, so evaluation neither allocates nor looks a name up.
//!
//! Grammar (lowest precedence first): `or`, `and`, comparisons (`== != < <= > >=`), `+ -`,
//! `* / %`, unary `- + !`, `^` (right associative), then numbers, `pi`, `e`, variables,
//! `x` (the argument: the input value for an input term, the activation degree for a
//! consequent) and calls `f(a)` / `f(a, b)` of: abs acos acosh asin asinh atan atanh ceil cos
//! cosh exp floor log log10 log1p log2 round sin sinh sqrt tan tanh (one argument); atan2 fmod
//! max min pow and fuzzylite's comparisons eq neq lt le gt ge (two); `pi()` (none). `**` is
//! `^` and `~` is unary minus, as in fuzzylite. Logical and comparison results are 1 or 0.
//!
//! `%` is the remainder as the file's dialect defines it ([`Remainder`]): C++ fuzzylite's
//! `fmod` (the sign of the dividend) or pyfuzzylite's floored remainder (numpy's `remainder`,
//! the sign of the divisor). `fmod(a, b)` is always the truncated one.

use crate::Error;
use alloc::{format, string::String, vec::Vec};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // unused when a dev-dependency brings std into the build
use num_traits::Float;

/// Deepest nesting accepted, so that hostile text cannot overflow the stack.
const MAX_DEPTH: usize = 64;
/// Most nodes of an expression (bounds the evaluation's recursion depth).
const MAX_NODES: usize = 1000;

#[derive(Clone, Copy, Debug, PartialEq)]
enum F1 {
    Abs, Acos, Acosh, Asin, Asinh, Atan, Atanh, Ceil, Cos, Cosh, Exp, Floor, Log, Log10, Log1p, Log2, Round, Sin, Sinh, Sqrt, Tan, Tanh, Neg, Not,
}
#[derive(Clone, Copy, Debug, PartialEq)]
enum F2 {
    Add, Sub, Mul, Div, Floored, Pow, Atan2, Fmod, Max, Min, Eq, Ne, Lt, Le, Gt, Ge, And, Or,
}

/// What `%` means: the dialect of the file an expression comes from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Remainder {
    /// C's `fmod` (C++ fuzzylite, MATLAB): `a - b trunc(a / b)`, the sign of `a`.
    #[default]
    Truncated,
    /// numpy's `remainder` (pyfuzzylite): `a - b floor(a / b)`, the sign of `b`.
    Floored,
}

impl Remainder {
    /// "fmod" or "floored".
    pub fn name(self) -> &'static str {
        match self {
            Remainder::Truncated => "fmod",
            Remainder::Floored => "floored",
        }
    }

    pub fn parse(name: &str) -> crate::Result<Remainder> {
        match name {
            "fmod" | "truncated" => Ok(Remainder::Truncated),
            "floored" => Ok(Remainder::Floored),
            _ => Err(Error::new("remainder", format!("must be \"fmod\" or \"floored\", got {name:?}"))),
        }
    }
}

/// numpy's `remainder`: the floored modulo, with the sign of `b` (NaN for b = 0, `a` for a
/// finite `a` and an infinite `b` of the same sign, `b` for one of the opposite sign).
#[inline]
fn floored(a: f64, b: f64) -> f64 {
    let r = a % b;
    if r == 0.0 {
        0.0f64.copysign(b)
    } else if (r < 0.0) != (b < 0.0) {
        r + b
    } else {
        r
    }
}

#[derive(Clone, Debug, PartialEq)]
enum Node {
    Num(f64),
    /// Index into the value array; `usize::MAX` is the argument `x`.
    Var(usize),
    Call1(F1, u32),
    Call2(F2, u32, u32),
}

const X: usize = usize::MAX;

/// A parsed expression.
#[derive(Clone, Debug, PartialEq)]
pub struct Function {
    text: String,
    nodes: Vec<Node>,
    root: u32,
}

impl Function {
    /// Parse `text`; `names[i]` is the variable at index `i` of the value array given to
    /// [`eval`](Self::eval). Errors name the offending token and its character position.
    pub fn parse(text: &str, names: &[&str]) -> crate::Result<Function> {
        Function::parse_with(text, names, Remainder::Truncated)
    }

    /// [`parse`](Self::parse) with `%` read as `remainder` defines it.
    pub fn parse_with(text: &str, names: &[&str], remainder: Remainder) -> crate::Result<Function> {
        let tokens = tokenize(text)?;
        let mut p = Parser { toks: &tokens, pos: 0, names, nodes: Vec::new(), depth: 0, remainder };
        let root = p.expr(0)?;
        if p.nodes.len() > MAX_NODES {
            return Err(Error::new("function", format!("expression has more than {MAX_NODES} operations")));
        }
        if p.pos < tokens.len() {
            return Err(Error::new("function", format!("unexpected {:?} at character {} in {text:?}", tokens[p.pos].text, tokens[p.pos].at)));
        }
        Ok(Function { text: String::from(text), nodes: p.nodes, root })
    }

    pub fn text(&self) -> &str {
        &self.text
    }

    /// Whether the expression reads the variable at `index`.
    pub fn uses(&self, index: usize) -> bool {
        self.nodes.contains(&Node::Var(index))
    }

    /// Value at argument `x` with variable values `vars`.
    #[inline]
    pub fn eval(&self, x: f64, vars: &[f64]) -> f64 {
        self.node(self.root, x, vars)
    }

    fn node(&self, i: u32, x: f64, vars: &[f64]) -> f64 {
        match self.nodes[i as usize] {
            Node::Num(v) => v,
            Node::Var(k) => {
                if k == X { x } else { vars.get(k).copied().unwrap_or(f64::NAN) }
            }
            Node::Call1(f, a) => {
                let a = self.node(a, x, vars);
                match f {
                    F1::Abs => a.abs(),
                    F1::Acos => a.acos(),
                    F1::Acosh => a.acosh(),
                    F1::Asin => a.asin(),
                    F1::Asinh => a.asinh(),
                    F1::Atan => a.atan(),
                    F1::Atanh => a.atanh(),
                    F1::Ceil => a.ceil(),
                    F1::Cos => a.cos(),
                    F1::Cosh => a.cosh(),
                    F1::Exp => a.exp(),
                    F1::Floor => a.floor(),
                    F1::Log => a.ln(),
                    F1::Log10 => a.log10(),
                    F1::Log1p => a.ln_1p(),
                    F1::Log2 => a.log2(),
                    F1::Round => a.round(),
                    F1::Sin => a.sin(),
                    F1::Sinh => a.sinh(),
                    F1::Sqrt => a.sqrt(),
                    F1::Tan => a.tan(),
                    F1::Tanh => a.tanh(),
                    F1::Neg => -a,
                    F1::Not => b2f(a == 0.0),
                }
            }
            Node::Call2(f, a, b) => {
                let a = self.node(a, x, vars);
                let b = self.node(b, x, vars);
                match f {
                    F2::Add => a + b,
                    F2::Sub => a - b,
                    F2::Mul => a * b,
                    F2::Div => a / b,
                    F2::Fmod => a % b,
                    F2::Floored => floored(a, b),
                    F2::Pow => a.powf(b),
                    F2::Atan2 => a.atan2(b),
                    F2::Max => a.max(b),
                    F2::Min => a.min(b),
                    F2::Eq => b2f(a == b),
                    F2::Ne => b2f(a != b),
                    F2::Lt => b2f(a < b),
                    F2::Le => b2f(a <= b),
                    F2::Gt => b2f(a > b),
                    F2::Ge => b2f(a >= b),
                    F2::And => b2f(a != 0.0 && b != 0.0),
                    F2::Or => b2f(a != 0.0 || b != 0.0),
                }
            }
        }
    }
}

#[inline]
fn b2f(b: bool) -> f64 {
    if b { 1.0 } else { 0.0 }
}

struct Tok {
    text: String,
    at: usize,
}

fn tokenize(text: &str) -> crate::Result<Vec<Tok>> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        let start = i;
        if c.is_ascii_digit() || (c == b'.' && i + 1 < b.len() && b[i + 1].is_ascii_digit()) {
            while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
                i += 1;
            }
            if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
                let mut j = i + 1;
                if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
                    j += 1;
                }
                if j < b.len() && b[j].is_ascii_digit() {
                    i = j;
                    while i < b.len() && b[i].is_ascii_digit() {
                        i += 1;
                    }
                }
            }
        } else if c.is_ascii_alphabetic() || c == b'_' {
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_' || b[i] == b'.') {
                i += 1;
            }
        } else if i + 1 < b.len() && matches!(&b[i..i + 2], b"==" | b"!=" | b"<=" | b">=" | b"&&" | b"||" | b"**") {
            i += 2;
        } else if b"+-*/%^(),<>!~".contains(&c) {
            i += 1;
        } else {
            let ch = text[i..].chars().next().unwrap_or('?');
            return Err(Error::new("function", format!("unexpected character {ch:?} at character {i} in {text:?}")));
        }
        out.push(Tok { text: String::from(&text[start..i]), at: start });
    }
    Ok(out)
}

struct Parser<'a> {
    toks: &'a [Tok],
    pos: usize,
    names: &'a [&'a str],
    nodes: Vec<Node>,
    depth: usize,
    remainder: Remainder,
}

fn binop(t: &str, remainder: Remainder) -> Option<(F2, u8, bool)> {
    // (operator, precedence, right associative)
    Some(match t {
        "or" | "||" => (F2::Or, 1, false),
        "and" | "&&" => (F2::And, 2, false),
        "==" => (F2::Eq, 3, false),
        "!=" => (F2::Ne, 3, false),
        "<" => (F2::Lt, 3, false),
        "<=" => (F2::Le, 3, false),
        ">" => (F2::Gt, 3, false),
        ">=" => (F2::Ge, 3, false),
        "+" => (F2::Add, 4, false),
        "-" => (F2::Sub, 4, false),
        "*" => (F2::Mul, 5, false),
        "/" => (F2::Div, 5, false),
        "%" => (if remainder == Remainder::Floored { F2::Floored } else { F2::Fmod }, 5, false),
        "^" | "**" => (F2::Pow, 7, true),
        _ => return None,
    })
}

impl Parser<'_> {
    fn push(&mut self, n: Node) -> u32 {
        self.nodes.push(n);
        (self.nodes.len() - 1) as u32
    }

    fn peek(&self) -> Option<&str> {
        self.toks.get(self.pos).map(|t| t.text.as_str())
    }

    fn err_here(&self, what: &str) -> Error {
        match self.toks.get(self.pos) {
            Some(t) => Error::new("function", format!("expected {what}, found {:?} at character {}", t.text, t.at)),
            None => Error::new("function", format!("expected {what}, found the end of the expression")),
        }
    }

    fn expr(&mut self, min_prec: u8) -> crate::Result<u32> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(Error::new("function", format!("expression nested deeper than {MAX_DEPTH} levels")));
        }
        let mut lhs = self.unary()?;
        let remainder = self.remainder;
        while let Some((op, prec, right)) = self.peek().and_then(|t| binop(t, remainder)) {
            if prec < min_prec {
                break;
            }
            self.pos += 1;
            let rhs = self.expr(if right { prec } else { prec + 1 })?;
            lhs = self.push(Node::Call2(op, lhs, rhs));
        }
        self.depth -= 1;
        Ok(lhs)
    }

    fn unary(&mut self) -> crate::Result<u32> {
        match self.peek() {
            Some("-") | Some("~") => {
                self.pos += 1;
                // binds looser than ^: -x^2 = -(x^2)
                let a = self.expr(6)?;
                Ok(self.push(Node::Call1(F1::Neg, a)))
            }
            Some("+") => {
                self.pos += 1;
                self.expr(6)
            }
            Some("!") | Some("not") => {
                self.pos += 1;
                let a = self.expr(6)?;
                Ok(self.push(Node::Call1(F1::Not, a)))
            }
            _ => self.primary(),
        }
    }

    fn primary(&mut self) -> crate::Result<u32> {
        let Some(tok) = self.toks.get(self.pos) else { return Err(self.err_here("a value")) };
        let t = tok.text.as_str();
        if t == "(" {
            self.pos += 1;
            let e = self.expr(0)?;
            if self.peek() != Some(")") {
                return Err(self.err_here("')'"));
            }
            self.pos += 1;
            return Ok(e);
        }
        let first = t.as_bytes()[0];
        if first.is_ascii_digit() || first == b'.' {
            let v: f64 = t.parse().map_err(|_| Error::new("function", format!("bad number {t:?} at character {}", tok.at)))?;
            self.pos += 1;
            return Ok(self.push(Node::Num(v)));
        }
        if !(first.is_ascii_alphabetic() || first == b'_') {
            return Err(self.err_here("a value"));
        }
        self.pos += 1;
        if self.peek() == Some("(") {
            self.pos += 1;
            if t == "pi" && self.peek() == Some(")") {
                self.pos += 1;
                return Ok(self.push(Node::Num(core::f64::consts::PI)));
            }
            let a = self.expr(0)?;
            let node = if self.peek() == Some(",") {
                self.pos += 1;
                let b = self.expr(0)?;
                let f = match t {
                    "atan2" => F2::Atan2,
                    "fmod" => F2::Fmod,
                    "max" => F2::Max,
                    "min" => F2::Min,
                    "pow" => F2::Pow,
                    "eq" => F2::Eq,
                    "neq" => F2::Ne,
                    "lt" => F2::Lt,
                    "le" => F2::Le,
                    "gt" => F2::Gt,
                    "ge" => F2::Ge,
                    _ => return Err(Error::new("function", format!("unknown function {t:?} of two arguments at character {}", tok.at))),
                };
                Node::Call2(f, a, b)
            } else {
                let f = match t {
                    "abs" | "fabs" => F1::Abs,
                    "acos" => F1::Acos,
                    "acosh" => F1::Acosh,
                    "asin" => F1::Asin,
                    "asinh" => F1::Asinh,
                    "atan" => F1::Atan,
                    "atanh" => F1::Atanh,
                    "ceil" => F1::Ceil,
                    "cos" => F1::Cos,
                    "cosh" => F1::Cosh,
                    "exp" => F1::Exp,
                    "floor" => F1::Floor,
                    "log" => F1::Log,
                    "log10" => F1::Log10,
                    "log1p" => F1::Log1p,
                    "log2" => F1::Log2,
                    "round" => F1::Round,
                    "sin" => F1::Sin,
                    "sinh" => F1::Sinh,
                    "sqrt" => F1::Sqrt,
                    "tan" => F1::Tan,
                    "tanh" => F1::Tanh,
                    _ => return Err(Error::new("function", format!("unknown function {t:?} of one argument at character {}", tok.at))),
                };
                Node::Call1(f, a)
            };
            if self.peek() != Some(")") {
                return Err(self.err_here("')'"));
            }
            self.pos += 1;
            return Ok(self.push(node));
        }
        if let Some(k) = self.names.iter().position(|n| *n == t) {
            return Ok(self.push(Node::Var(k)));
        }
        match t {
            "x" => Ok(self.push(Node::Var(X))),
            "pi" => Ok(self.push(Node::Num(core::f64::consts::PI))),
            "e" => Ok(self.push(Node::Num(core::f64::consts::E))),
            "inf" => Ok(self.push(Node::Num(f64::INFINITY))),
            "nan" => Ok(self.push(Node::Num(f64::NAN))),
            _ => Err(Error::new("function", format!("unknown variable {t:?} at character {}", tok.at))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ev(t: &str, x: f64, vars: &[f64]) -> f64 {
        Function::parse(t, &["a", "b"]).unwrap().eval(x, vars)
    }

    #[test]
    fn arithmetic_and_precedence() {
        assert_eq!(ev("1 + 2 * 3", 0.0, &[]), 7.0);
        assert_eq!(ev("(1 + 2) * 3", 0.0, &[]), 9.0);
        assert_eq!(ev("2 ^ 3 ^ 2", 0.0, &[]), 512.0);
        assert_eq!(ev("-2 ^ 2", 0.0, &[]), -4.0);
        assert_eq!(ev("10 % 4 - 1", 0.0, &[]), 1.0);
        assert_eq!(ev("a * x + b", 2.0, &[3.0, 1.0]), 7.0);
        assert_eq!(ev("max(a, b) + min(a, b)", 0.0, &[3.0, 1.0]), 4.0);
        assert_eq!(ev("a > b and b >= 1", 0.0, &[3.0, 1.0]), 1.0);
        assert_eq!(ev("a < b or !1", 0.0, &[3.0, 1.0]), 0.0);
        assert!((ev("sin(a)/a", 0.0, &[0.5, 0.0]) - 0.5f64.sin() / 0.5).abs() < 1e-15);
        assert!((ev("2*pi + e + 1e-3 + .5", 0.0, &[]) - (2.0 * core::f64::consts::PI + core::f64::consts::E + 0.501)).abs() < 1e-12);
        assert!(ev("sin(a)/a", 0.0, &[0.0, 0.0]).is_nan());
    }

    #[test]
    fn comparison_functions_and_remainders() {
        // fuzzylite's comparison functions are its operators spelled as calls
        for (f, op) in [("eq", "=="), ("neq", "!="), ("lt", "<"), ("le", "<="), ("gt", ">"), ("ge", ">=")] {
            for (a, b) in [(1.0, 2.0), (2.0, 2.0), (3.0, 2.0)] {
                let call = ev(&format!("{f}(a, b)"), 0.0, &[a, b]);
                assert_eq!(call, ev(&format!("a {op} b"), 0.0, &[a, b]), "{f}({a}, {b})");
            }
        }
        assert_eq!(ev("ge(a, 1) * 10 + lt(b, 0)", 0.0, &[1.0, -1.0]), 11.0);
        assert_eq!(ev("2 ** 3 + ~1", 0.0, &[]), 7.0);
        assert_eq!(ev("pi()", 0.0, &[]), core::f64::consts::PI);
        assert!((ev("log1p(a) + asinh(a) - atanh(b) + acosh(2)", 0.0, &[0.5, 0.25]) - (0.5f64.ln_1p() + 0.5f64.asinh() - 0.25f64.atanh() + 2f64.acosh())).abs() < 1e-15);
        // % by dialect: -7 % 3 is -1 in C (fmod) and 2 in numpy (remainder)
        let rem = |t: &str, r: Remainder, a: f64, b: f64| Function::parse_with(t, &["a", "b"], r).unwrap().eval(0.0, &[a, b]);
        for (a, b, trunc, floor) in [(-7.0, 3.0, -1.0, 2.0), (7.0, -3.0, 1.0, -2.0), (7.0, 3.0, 1.0, 1.0), (-7.0, -3.0, -1.0, -1.0), (5.5, 2.0, 1.5, 1.5), (-6.0, 3.0, -0.0, 0.0)] {
            assert_eq!(rem("a % b", Remainder::Truncated, a, b), trunc, "fmod({a}, {b})");
            assert_eq!(rem("a % b", Remainder::Floored, a, b), floor, "remainder({a}, {b})");
            assert_eq!(rem("fmod(a, b)", Remainder::Floored, a, b), trunc, "fmod stays truncated");
        }
        // numpy: remainder(x, 0) and remainder(inf, y) are NaN; remainder(1, -inf) is -inf
        assert!(rem("a % b", Remainder::Floored, 1.0, 0.0).is_nan());
        assert!(rem("a % b", Remainder::Floored, f64::INFINITY, 2.0).is_nan());
        assert_eq!(rem("a % b", Remainder::Floored, 1.0, f64::INFINITY), 1.0);
        assert_eq!(rem("a % b", Remainder::Floored, 1.0, f64::NEG_INFINITY), f64::NEG_INFINITY);
        assert_eq!(Remainder::parse("floored").unwrap(), Remainder::Floored);
        assert!(Remainder::parse("euclid").unwrap_err().to_string().starts_with("remainder: must be"));
    }

    proptest::proptest! {
        #[test]
        fn floored_remainder_has_the_sign_of_the_divisor(a in -1e6f64..1e6, b in -1e3f64..1e3) {
            proptest::prop_assume!(b != 0.0);
            let r = floored(a, b);
            proptest::prop_assert!(r == 0.0 || (r < 0.0) == (b < 0.0), "{a} % {b} = {r}");
            proptest::prop_assert!(r.abs() <= b.abs(), "{a} % {b} = {r}");
            let q = ((a - r) / b).round();
            proptest::prop_assert!((a - (q * b + r)).abs() <= 1e-9 * a.abs().max(1.0), "{a} = {q} {b} + {r}");
        }

        #[test]
        fn arbitrary_text_never_panics(text in "[a-z0-9().,+*/^%<>=!&| -]{0,40}", x in -10.0f64..10.0) {
            if let Ok(f) = Function::parse(&text, &["a", "b"]) {
                let _ = f.eval(x, &[1.0, 2.0]);
                let _ = f.eval(x, &[]); // missing variables read as NaN
            }
        }
    }

    #[test]
    fn errors_are_clean() {
        let names = ["a"];
        for (t, want) in [
            ("1 +", "found the end"),
            ("foo + 1", "unknown variable \"foo\" at character 0"),
            ("bar(1)", "unknown function \"bar\""),
            ("(1", "expected ')'"),
            ("1 $ 2", "unexpected character '$' at character 2"),
            ("1 2", "unexpected \"2\" at character 2"),
            ("1..2", "bad number"),
        ] {
            let e = Function::parse(t, &names).unwrap_err().to_string();
            assert!(e.contains(want), "{t}: {e}");
        }
        let deep = "(".repeat(1000) + "1" + &")".repeat(1000);
        assert!(Function::parse(&deep, &names).unwrap_err().to_string().contains("nested deeper"));
        let long = "1".to_string() + &"+1".repeat(2000);
        assert!(Function::parse(&long, &names).unwrap_err().to_string().contains("more than 1000 operations"));
    }
}
