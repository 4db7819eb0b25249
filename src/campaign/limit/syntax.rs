//! The limit grammar (see the parent module): tokenizer, recursive-descent parser and the
//! expression tree it builds.

use super::context::{Context, LimitError, MAX_DEPTH, MAX_TOKENS, format_number};
use super::unit::Unit;

/// A binary operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
}

/// A built-in function.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Func {
    Min,
    Max,
    Clamp,
}

impl Func {
    fn name(self) -> &'static str {
        match self {
            Func::Min => "min",
            Func::Max => "max",
            Func::Clamp => "clamp",
        }
    }
}

/// The expression of a limit bound.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    Number(f64),
    /// `L`, the vessel length [m].
    Length,
    /// `V`, the approach speed [m/s].
    Speed,
    Neg(Box<Expr>),
    Binary(BinOp, Box<Expr>, Box<Expr>),
    /// `column` is where the function name starts.
    Call {
        func: Func,
        args: Vec<Expr>,
        column: usize,
    },
}

impl Expr {
    /// The value for `ctx`; a NaN argument makes `min`/`max`/`clamp` NaN (never silently
    /// dropped). `Err` only for `clamp` with `lo > hi`.
    pub fn eval(&self, ctx: &Context) -> Result<f64, String> {
        Ok(match self {
            Expr::Number(x) => *x,
            Expr::Length => ctx.length_m,
            Expr::Speed => ctx.approach_speed_mps,
            Expr::Neg(e) => -e.eval(ctx)?,
            Expr::Binary(op, a, b) => {
                let (a, b) = (a.eval(ctx)?, b.eval(ctx)?);
                match op {
                    BinOp::Add => a + b,
                    BinOp::Sub => a - b,
                    BinOp::Mul => a * b,
                    BinOp::Div => a / b,
                }
            }
            Expr::Call { func, args, .. } => {
                let values = args
                    .iter()
                    .map(|a| a.eval(ctx))
                    .collect::<Result<Vec<f64>, String>>()?;
                if values.iter().any(|v| v.is_nan()) {
                    return Ok(f64::NAN);
                }
                match (func, values.as_slice()) {
                    (Func::Min, _) => values.iter().copied().fold(f64::INFINITY, f64::min),
                    (Func::Max, _) => values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                    (Func::Clamp, &[x, lo, hi]) => {
                        if lo > hi {
                            return Err(format!(
                                "clamp: lower bound {lo} is above upper bound {hi}"
                            ));
                        }
                        lo.max(x.min(hi))
                    }
                    (Func::Clamp, _) => f64::NAN, // the parser admits exactly 3 arguments
                }
            }
        })
    }

    /// Whether the expression refers to `L` and to `V`.
    pub(super) fn uses(&self) -> (bool, bool) {
        match self {
            Expr::Number(_) => (false, false),
            Expr::Length => (true, false),
            Expr::Speed => (false, true),
            Expr::Neg(e) => e.uses(),
            Expr::Binary(_, a, b) => or(a.uses(), b.uses()),
            Expr::Call { args, .. } => args.iter().map(Expr::uses).fold((false, false), or),
        }
    }
}

pub(super) fn or(a: (bool, bool), b: (bool, bool)) -> (bool, bool) {
    (a.0 || b.0, a.1 || b.1)
}

/// The comparison of a limit, with its bound expressions.
#[derive(Debug, Clone, PartialEq)]
pub enum Comparison {
    AtMost(Expr),
    Below(Expr),
    AtLeast(Expr),
    Above(Expr),
    /// Inclusive range.
    Between(Expr, Expr),
}

impl Comparison {
    pub(super) fn exprs(&self) -> Vec<&Expr> {
        match self {
            Comparison::AtMost(e)
            | Comparison::Below(e)
            | Comparison::AtLeast(e)
            | Comparison::Above(e) => vec![e],
            Comparison::Between(lo, hi) => vec![lo, hi],
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Tokenizer

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Cmp {
    Le,
    Lt,
    Ge,
    Gt,
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(f64),
    Ident(String),
    Plus,
    Minus,
    Star,
    Slash,
    LParen,
    RParen,
    Comma,
    Cmp(Cmp),
    DotDot,
    Percent,
    End,
}

#[derive(Debug, Clone, PartialEq)]
struct Token {
    tok: Tok,
    /// 1-based character column of the first character.
    column: usize,
    text: String,
}

impl Token {
    /// "`x`", or "the end of the limit": what an error says it found.
    fn found(&self) -> String {
        match self.tok {
            Tok::End => "the end of the limit".to_string(),
            _ => format!("`{}`", self.text),
        }
    }

    fn is_ident(&self, word: &str) -> bool {
        matches!(&self.tok, Tok::Ident(w) if w == word)
    }
}

fn tokenize(text: &str) -> Result<Vec<Token>, LimitError> {
    let chars: Vec<char> = text.chars().collect();
    let mut tokens = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let column = i + 1;
        let next = chars.get(i + 1).copied();
        let start = i;
        if c.is_whitespace() {
            i += 1;
            continue;
        }
        if tokens.len() == MAX_TOKENS {
            return Err(LimitError::at(
                column,
                format_args!("limit longer than {MAX_TOKENS} tokens (numbers, names, operators)"),
                "; write a shorter expression",
            ));
        }
        let tok = if c.is_ascii_digit() || (c == '.' && next.is_some_and(|n| n.is_ascii_digit())) {
            i = scan_number(&chars, i);
            let literal: String = chars[start..i].iter().collect();
            match literal.parse::<f64>() {
                Ok(x) if x.is_finite() => Tok::Num(x),
                _ => {
                    return Err(LimitError::at(
                        column,
                        format_args!("number `{literal}` is out of range"),
                        "",
                    ));
                }
            }
        } else if c.is_ascii_alphabetic() || c == '_' {
            while i < chars.len() && (chars[i].is_ascii_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            Tok::Ident(chars[start..i].iter().collect())
        } else {
            let (tok, len) = match (c, next) {
                ('<', Some('=')) => (Tok::Cmp(Cmp::Le), 2),
                ('>', Some('=')) => (Tok::Cmp(Cmp::Ge), 2),
                ('<', _) => (Tok::Cmp(Cmp::Lt), 1),
                ('>', _) => (Tok::Cmp(Cmp::Gt), 1),
                ('≤', _) => (Tok::Cmp(Cmp::Le), 1),
                ('≥', _) => (Tok::Cmp(Cmp::Ge), 1),
                ('.', Some('.')) => (Tok::DotDot, 2),
                ('+', _) => (Tok::Plus, 1),
                ('-', _) => (Tok::Minus, 1),
                ('*', _) => (Tok::Star, 1),
                ('/', _) => (Tok::Slash, 1),
                ('(', _) => (Tok::LParen, 1),
                (')', _) => (Tok::RParen, 1),
                (',', _) => (Tok::Comma, 1),
                ('%', _) => (Tok::Percent, 1),
                _ => {
                    let hint = match c {
                        '=' => "; a comparison is one of `<=`, `<`, `>=` or `>`",
                        '.' => "; a range is written `a .. b`",
                        _ => "",
                    };
                    return Err(LimitError::at(
                        column,
                        format_args!("unexpected character `{c}`"),
                        hint,
                    ));
                }
            };
            i += len;
            tok
        };
        tokens.push(Token {
            tok,
            column,
            text: chars[start..i].iter().collect(),
        });
    }
    tokens.push(Token {
        tok: Tok::End,
        column: chars.len() + 1,
        text: String::new(),
    });
    Ok(tokens)
}

/// The index just past the number starting at `i`.
fn scan_number(chars: &[char], mut i: usize) -> usize {
    let digit = |j: usize| chars.get(j).is_some_and(char::is_ascii_digit);
    while digit(i) {
        i += 1;
    }
    if chars.get(i) == Some(&'.') && digit(i + 1) {
        i += 1;
        while digit(i) {
            i += 1;
        }
    }
    if matches!(chars.get(i), Some('e' | 'E')) {
        let sign = usize::from(matches!(chars.get(i + 1), Some('+' | '-')));
        if digit(i + 1 + sign) {
            i += 1 + sign;
            while digit(i) {
                i += 1;
            }
        }
    }
    i
}

// ---------------------------------------------------------------------------------------------
// Parser

/// What the parser makes of a limit string, before units are resolved.
pub(super) struct Syntax {
    pub(super) comparison: Comparison,
    /// The written unit and its column.
    pub(super) unit: Option<(Unit, usize)>,
    /// Column of the first bound expression.
    pub(super) expr_column: usize,
    /// Column just past the end of the string.
    pub(super) end_column: usize,
}

pub(super) struct Parser {
    tokens: Vec<Token>,
    pos: usize,
    depth: usize,
}

const UNIT_WORDS: [&str; 9] = ["m", "deg", "s", "kn", "rpm", "kNm", "kN", "kg", "m3"];

/// Spellings people write for units, and the unit meant: for "did you mean" hints only.
const UNIT_ALIASES: [(&str, &str); 14] = [
    ("m^3", "m3"),
    ("kilogram", "kg"),
    ("kN", "kNm"),
    ("Nm", "kNm"),
    ("knot", "kn"),
    ("knots", "kn"),
    ("kt", "kn"),
    ("kts", "kn"),
    ("degree", "deg"),
    ("degrees", "deg"),
    ("sec", "s"),
    ("mps", "m/s"),
    ("RPM", "rpm"),
    ("pct", "%"),
];

impl Parser {
    pub(super) fn new(text: &str) -> Result<Parser, LimitError> {
        Ok(Parser {
            tokens: tokenize(text)?,
            pos: 0,
            depth: 0,
        })
    }

    fn peek(&self) -> &Token {
        self.peek_at(0)
    }

    fn peek_at(&self, ahead: usize) -> &Token {
        let last = self.tokens.len() - 1; // the End token is always there
        &self.tokens[(self.pos + ahead).min(last)]
    }

    fn bump(&mut self) -> Token {
        let t = self.peek().clone();
        if self.pos < self.tokens.len() - 1 {
            self.pos += 1;
        }
        t
    }

    fn expected(&self, what: &str) -> LimitError {
        let t = self.peek();
        LimitError::at(t.column, what, format_args!(", found {}", t.found()))
    }

    pub(super) fn limit(&mut self) -> Result<Syntax, LimitError> {
        let first = self.peek().clone();
        let end_column = self.tokens[self.tokens.len() - 1].column;
        let (comparison, expr_column) = if let Tok::Cmp(cmp) = first.tok {
            self.bump();
            let expr_column = self.peek().column;
            let e = self.sum()?;
            let c = match cmp {
                Cmp::Le => Comparison::AtMost(e),
                Cmp::Lt => Comparison::Below(e),
                Cmp::Ge => Comparison::AtLeast(e),
                Cmp::Gt => Comparison::Above(e),
            };
            (c, expr_column)
        } else if first.is_ident("between") {
            self.bump();
            let expr_column = self.peek().column;
            let lo = self.sum()?;
            self.no_unit_before_upper_bound()?;
            if !self.peek().is_ident("and") {
                return Err(self.expected("expected `and`"));
            }
            self.bump();
            (Comparison::Between(lo, self.sum()?), expr_column)
        } else if self.tokens.iter().any(|t| t.tok == Tok::DotDot) {
            let lo = self.sum()?;
            self.no_unit_before_upper_bound()?;
            if self.peek().tok != Tok::DotDot {
                return Err(self.expected("expected `..`"));
            }
            self.bump();
            (Comparison::Between(lo, self.sum()?), first.column)
        } else {
            return Err(LimitError::at(
                first.column,
                "expected a comparison (`<=`, `<`, `>=` or `>`) or a range (`a .. b` or \
                 `between a and b`)",
                format_args!(", found {}", first.found()),
            ));
        };
        let unit = self.unit()?;
        if self.peek().tok != Tok::End {
            let what = if unit.is_some() {
                "expected the end of the limit after its unit"
            } else {
                "expected an operator (`+`, `-`, `*`, `/`), a unit or the end of the limit"
            };
            return Err(self.expected(what));
        }
        Ok(Syntax {
            comparison,
            unit,
            expr_column,
            end_column,
        })
    }

    fn no_unit_before_upper_bound(&self) -> Result<(), LimitError> {
        let t = self.peek();
        let unit_like = matches!(&t.tok, Tok::Ident(w) if UNIT_WORDS.contains(&w.as_str()))
            || t.tok == Tok::Percent;
        if unit_like {
            return Err(LimitError::at(
                t.column,
                format_args!("unit `{}`", t.text),
                "; a range has one unit, after its upper bound, e.g. `10 .. 20 deg`",
            ));
        }
        Ok(())
    }

    /// The optional trailing unit and its column.
    fn unit(&mut self) -> Result<Option<(Unit, usize)>, LimitError> {
        let t = self.peek().clone();
        let word = match &t.tok {
            Tok::Percent => "%".to_string(),
            Tok::Minus => "-".to_string(),
            Tok::Ident(w) if w == "m" && self.peek_at(1).tok == Tok::Slash => {
                if !self.peek_at(2).is_ident("s") {
                    self.bump();
                    return Ok(Some((Unit::Metre, t.column)));
                }
                self.bump();
                self.bump();
                "m/s".to_string()
            }
            Tok::Ident(w) if w == "kN" && self.peek_at(1).is_ident("m") => {
                self.bump();
                "kNm".to_string()
            }
            Tok::Ident(w) if !["L", "V", "min", "max", "clamp"].contains(&w.as_str()) => w.clone(),
            _ => return Ok(None),
        };
        self.bump();
        match Unit::from_symbol(&word) {
            Some(u) => Ok(Some((u, t.column))),
            None => {
                let guess = UNIT_ALIASES
                    .iter()
                    .find(|(alias, _)| *alias == word)
                    .map(|&(_, unit)| unit)
                    .or_else(|| {
                        (word.len() >= 3)
                            .then(|| crate::yaml::nearest(&word, &UNIT_WORDS))
                            .flatten()
                    });
                let hint = guess.map_or_else(String::new, |g| format!("; did you mean `{g}`?"));
                Err(LimitError::at(
                    t.column,
                    format_args!("unknown unit `{word}`"),
                    format_args!(
                        "{hint} (units: m, deg, s, kn, m/s, rpm, kNm, kg, m3, % and - for dimensionless)"
                    ),
                ))
            }
        }
    }

    fn enter(&mut self) -> Result<(), LimitError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            let column = self.peek().column;
            return Err(LimitError::at(
                column,
                format_args!("expression nested more than {MAX_DEPTH} levels deep"),
                "",
            ));
        }
        Ok(())
    }

    fn sum(&mut self) -> Result<Expr, LimitError> {
        let mut e = self.product()?;
        loop {
            let op = match self.peek().tok {
                Tok::Plus => BinOp::Add,
                // A `-` at the very end is the dimensionless unit, not an operator.
                Tok::Minus if self.peek_at(1).tok != Tok::End => BinOp::Sub,
                _ => return Ok(e),
            };
            self.bump();
            e = Expr::Binary(op, Box::new(e), Box::new(self.product()?));
        }
    }

    fn product(&mut self) -> Result<Expr, LimitError> {
        let mut e = self.unary()?;
        loop {
            let op = match self.peek().tok {
                Tok::Star => BinOp::Mul,
                Tok::Slash => BinOp::Div,
                _ => return Ok(e),
            };
            self.bump();
            e = Expr::Binary(op, Box::new(e), Box::new(self.unary()?));
        }
    }

    fn unary(&mut self) -> Result<Expr, LimitError> {
        self.enter()?;
        let e = match self.peek().tok {
            Tok::Minus => {
                self.bump();
                Expr::Neg(Box::new(self.unary()?))
            }
            Tok::Plus => {
                self.bump();
                self.unary()?
            }
            _ => self.atom()?,
        };
        self.depth -= 1;
        Ok(e)
    }

    fn atom(&mut self) -> Result<Expr, LimitError> {
        let t = self.peek().clone();
        match &t.tok {
            Tok::Num(x) => {
                self.bump();
                let var = match self.peek() {
                    v if v.is_ident("L") => Expr::Length,
                    v if v.is_ident("V") => Expr::Speed,
                    _ => return Ok(Expr::Number(*x)),
                };
                self.bump();
                Ok(Expr::Binary(
                    BinOp::Mul,
                    Box::new(Expr::Number(*x)),
                    Box::new(var),
                ))
            }
            Tok::Ident(w) if w == "L" => {
                self.bump();
                Ok(Expr::Length)
            }
            Tok::Ident(w) if w == "V" => {
                self.bump();
                Ok(Expr::Speed)
            }
            Tok::LParen => {
                self.bump();
                let e = self.sum()?;
                if self.peek().tok != Tok::RParen {
                    return Err(self.expected("expected `)`"));
                }
                self.bump();
                Ok(e)
            }
            Tok::Ident(w) if self.peek_at(1).tok == Tok::LParen => {
                let func = match w.as_str() {
                    "min" => Func::Min,
                    "max" => Func::Max,
                    "clamp" => Func::Clamp,
                    _ => {
                        return Err(LimitError::at(
                            t.column,
                            format_args!("unknown function `{w}`"),
                            "; the functions are min, max and clamp",
                        ));
                    }
                };
                self.call(func, t.column)
            }
            Tok::Ident(w) if w == "l" || w == "v" => Err(LimitError::at(
                t.column,
                "expected a number, `L`, `V` or `(`",
                format_args!(", found `{w}`; did you mean `{}`?", w.to_uppercase()),
            )),
            _ => Err(self.expected("expected a number, `L`, `V` or `(`")),
        }
    }

    /// `func ( sum , ... )`, the name being the current token.
    fn call(&mut self, func: Func, column: usize) -> Result<Expr, LimitError> {
        self.bump();
        self.bump();
        let mut args = vec![self.sum()?];
        while self.peek().tok == Tok::Comma {
            self.bump();
            args.push(self.sum()?);
        }
        if self.peek().tok != Tok::RParen {
            return Err(self.expected("expected `,` or `)`"));
        }
        self.bump();
        let arity_ok = match func {
            Func::Min | Func::Max => args.len() >= 2,
            Func::Clamp => args.len() == 3,
        };
        if !arity_ok {
            let wants = match func {
                Func::Clamp => "exactly 3 arguments (x, lo, hi)",
                _ => "at least 2 arguments",
            };
            return Err(LimitError::at(
                column,
                format_args!("`{}` takes {wants}", func.name()),
                format_args!(", found {}", args.len()),
            ));
        }
        let call = Expr::Call { func, args, column };
        if let Expr::Call { args, .. } = &call
            && func == Func::Clamp
            && args[1].uses() == (false, false)
            && args[2].uses() == (false, false)
        {
            let nowhere = Context {
                length_m: f64::NAN,
                approach_speed_mps: f64::NAN,
            };
            let lo = args[1]
                .eval(&nowhere)
                .map_err(|m| LimitError::at(column, m, ""))?;
            let hi = args[2]
                .eval(&nowhere)
                .map_err(|m| LimitError::at(column, m, ""))?;
            if lo > hi {
                return Err(LimitError::at(
                    column,
                    format_args!(
                        "clamp: lower bound {} is above upper bound {}",
                        format_number(lo),
                        format_number(hi)
                    ),
                    "",
                ));
            }
        }
        Ok(call)
    }
}
