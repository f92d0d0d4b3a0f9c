//! Reading AgentSpeak text: whole programs (`.asl` files) with [`parse_agent`], and single
//! terms such as `object_seen(ball, 1.5, -2)` (scenario files) with [`parse_term`].

use crate::parser::SyntaxError;
use crate::{Agent, Term, lex, lower, parser};

/// A place in text: 1-based line and column (columns count characters).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Pos {
    /// The line, from 1.
    pub line: u32,
    /// The column, from 1.
    pub column: u32,
}

/// Text that could not be read: what was expected, and where.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{message} at {line}:{column}")]
pub struct ParseError {
    /// What was expected (and what was found).
    pub message: String,
    /// The line, from 1.
    pub line: u32,
    /// The column, from 1.
    pub column: u32,
}

impl ParseError {
    pub(crate) fn new(message: impl Into<String>, at: Pos) -> ParseError {
        ParseError { message: message.into(), line: at.line, column: at.column }
    }
}

impl From<SyntaxError<Pos>> for ParseError {
    fn from(e: SyntaxError<Pos>) -> ParseError {
        ParseError::new(e.message, e.span)
    }
}

/// A parsed term and the names of its variables (`Term::Var(i)` is `vars[i]`).
#[derive(Clone, Debug, PartialEq)]
pub struct Parsed {
    /// The term.
    pub term: Term,
    /// Variable names in order of first appearance; each `_` is named `_N` after its index.
    pub vars: Vec<String>,
}

/// Parses one term (or formula, such as `p(X) & X > 1`); the whole text must be consumed.
pub fn parse_term(text: &str) -> Result<Parsed, ParseError> {
    let tokens = lex::lex(text)?;
    let expr = parser::expression(&tokens)?;
    let mut scope = lower::Scope::default();
    let term = lower::term(&expr, &mut scope)?;
    Ok(Parsed { term, vars: scope.names() })
}

/// Parses a whole program in Jason's dialect: initial beliefs, rules, initial goals and plans,
/// in any order. Actions that are not internal (`.name`) become environment actions
/// ([`crate::ActionDecl::rust`] false), numbered in order of first use. The first syntax
/// error is returned.
pub fn parse_agent(text: &str) -> Result<Agent, ParseError> {
    let tokens = lex::lex(text)?;
    let (clauses, errors) = parser::clauses(&tokens);
    if let Some(first) = errors.into_iter().next() {
        return Err(first.into());
    }
    Ok(lower::agent(&clauses)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn show(text: &str) -> String {
        let parsed = parse_term(text).unwrap();
        parsed.term.named(&parsed.vars).to_string()
    }

    fn error(text: &str) -> String {
        parse_agent(text).unwrap_err().to_string()
    }

    #[test]
    fn reads_what_display_writes() {
        assert_eq!(show("object_seen(ball, 1.5, -2)"), "object_seen(ball,1.5,-2)");
        assert_eq!(show(r#"reach_corn("c0")"#), r#"reach_corn("c0")"#);
        assert_eq!(show("corns(N + 1 * 2)"), "corns(N + (1 * 2))");
        assert_eq!(show("p([1, X, [a]], 'Big one', X)"), "p([1,X,[a]],'Big one',X)");
        assert_eq!(show("go"), "go");
        assert_eq!(show("f(N mod 3, - X)"), "f(N mod 3,-X)");
        assert_eq!(show("[H|T]"), "[H|T]");
        assert_eq!(show("~seen(1)[source(percept)]"), "~seen(1)[source(percept)]");
        assert_eq!(show("p(X) & not q(X) | r"), "(p(X) & not q(X)) | r");
        assert_eq!(show("2 ** 3 ** 2"), "2 ** (3 ** 2)");
        assert_eq!(show("{+!g(X)}"), "{+!g(X)}");
        let parsed = parse_term("p(_, _, X)").unwrap();
        assert_eq!(parsed.vars, ["_0", "_1", "X"]);
        assert_eq!(parse_term("p(_1, _)").unwrap().vars, ["_1", "__1"]);
    }

    #[test]
    fn reports_where_it_stopped() {
        let err = parse_term("p(1,").unwrap_err();
        assert_eq!((err.line, err.column), (1, 5));
        assert_eq!(
            err.to_string(),
            "expected a term: a variable, an atom, a number, a string, a list or `f(args)`, \
             found the end of the input at 1:5"
        );
        assert!(parse_term("p(1) q").is_err());
        assert!(parse_term("\"open").unwrap_err().message.contains("unterminated"));
        let deep = format!("{}1{}", "f(".repeat(1000), ")".repeat(1000));
        assert_eq!(parse_term(&deep).unwrap_err().message, "nested too deeply");
        assert_eq!(parse_term(&"-".repeat(1000)).unwrap_err().message, "nested too deeply");
        let long = vec!["1"; 5000].join(" + ");
        assert_eq!(parse_term(&long).unwrap_err().message, "too many `+` in a row");
    }

    #[test]
    fn deep_programs_are_refused_not_overflowed() {
        let plan = format!("+!g <- {}a{}.", "if (true) { ".repeat(500), " }".repeat(500));
        assert!(error(&plan).starts_with("nested too deeply at 1:"));
        let context = format!("+!g : {}a{} <- b.", "(".repeat(500), ")".repeat(500));
        assert!(error(&context).starts_with("nested too deeply at 1:"));
        let wide = format!("+!g : {} <- b.", vec!["a"; 900].join(" & "));
        assert_eq!(parse_agent(&wide).unwrap().plans[0].context.len(), 900);
    }

    #[test]
    fn errors_name_line_and_column() {
        assert_eq!(
            error("!start.\n+!start <- a b."),
            "expected `;` or `.` at the end of the plan, found `b` at 2:14"
        );
        assert_eq!(
            error("go <- wait."),
            "expected a trigger (`+!g`, `-!g`, `+b`, `-b`, `+?g`, `-?g`) at 1:1"
        );
        assert!(error("+!go <- X = .").ends_with("or `f(args)`, found `.` at 1:13"));
        assert_eq!(
            error("+!go <- wait"),
            "expected `;` or `.` at the end of the plan, found the end of the input at 1:13"
        );
        assert_eq!(
            error("+!g <- .print(a) .print(b)."),
            "expected `;` or `.` at the end of the plan, found `.print` at 1:18"
        );
        assert_eq!(error("b(X)."), "initial beliefs must be ground: no variables at 1:3");
        assert_eq!(error("+!X <- a."), "`X` is a variable; expected a name at 1:3");
        assert_eq!(
            error("+!g : 3 <- a."),
            "expected a belief, `not`, a relation or an internal action in the condition at 1:7"
        );
        assert!(error("+!g <- 3.").starts_with("expected a body step"));
        assert!(error("+!g <- 3.").ends_with("at 1:8"));
        assert_eq!(error("/* never closed\n+!g."), "unclosed comment (`/*` without `*/`) at 1:1");
        assert_eq!(error("+!g <- .print(\"\\x\")."), "unknown escape `\\x` at 1:16");
    }
}
