//! AgentSpeak text for terms and plans, in Jason's style (`reach_corn("c0")`, `go_to(1,2)`).

use std::fmt::{self, Display, Formatter, Write};

use crate::{Literal, Plan, Step, Term, Trigger, TriggerKind, TriggerOp};

/// Binary operators written infix.
const INFIX: &[&str] = &[
    "+", "-", "*", "/", "div", "mod", "**", "<", "<=", ">", ">=", "==", "\\==", "=", "=..", "&",
    "|",
];

/// Whether `functor` is written infix when it has two arguments.
pub(crate) fn is_infix(functor: &str) -> bool {
    INFIX.contains(&functor)
}

/// A term shown with its plan's variable names (`X` rather than `_0`).
pub struct Named<'a> {
    term: &'a Term,
    names: &'a [String],
}

impl Term {
    /// Displays this term with variable names taken from `names` (a plan's `var_names`).
    pub fn named<'a>(&'a self, names: &'a [String]) -> Named<'a> {
        Named { term: self, names }
    }
}

impl Display for Term {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        write_term(f, self, &[], false)
    }
}

impl Display for Named<'_> {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        write_term(f, self.term, self.names, false)
    }
}

/// Words the parser reads as operators or statements, so atoms spelt so are quoted.
const KEYWORDS: &[&str] = &["not", "div", "mod", "if", "elif", "else", "while", "for"];

/// Whether `name` can be written as a bare atom.
fn is_plain_atom(name: &str) -> bool {
    if KEYWORDS.contains(&name) {
        return false;
    }
    let mut chars = name.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_lowercase())
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Writes `s` as a double-quoted string literal.
pub(crate) fn write_quoted(f: &mut impl Write, s: &str, quote: char) -> fmt::Result {
    f.write_char(quote)?;
    for c in s.chars() {
        match c {
            '\\' => f.write_str("\\\\")?,
            '\n' => f.write_str("\\n")?,
            '\t' => f.write_str("\\t")?,
            c if c == quote => {
                f.write_char('\\')?;
                f.write_char(c)?;
            }
            c => f.write_char(c)?,
        }
    }
    f.write_char(quote)
}

fn write_term(f: &mut Formatter<'_>, term: &Term, names: &[String], nested: bool) -> fmt::Result {
    match term {
        Term::Atom(name) if is_plain_atom(name) => f.write_str(name),
        Term::Atom(name) if is_negated_atom(name) => f.write_str(name),
        Term::Atom(name) => write_quoted(f, name, '\''),
        Term::Int(i) => write!(f, "{i}"),
        Term::Float(x) => write!(f, "{x:?}"),
        Term::Str(s) => write_quoted(f, s, '"'),
        Term::Var(i) => match names.get(*i as usize) {
            Some(name) => f.write_str(name),
            None => write!(f, "_{i}"),
        },
        Term::Compound { functor, args } if args.len() == 2 && is_infix(functor) => {
            if nested {
                f.write_char('(')?;
            }
            write_term(f, &args[0], names, true)?;
            write!(f, " {functor} ")?;
            write_term(f, &args[1], names, true)?;
            if nested {
                f.write_char(')')?;
            }
            Ok(())
        }
        Term::Compound { functor, args } if functor == "-" && args.len() == 1 => {
            f.write_char('-')?;
            write_term(f, &args[0], names, true)
        }
        Term::Compound { functor, args } if functor == "not" && args.len() == 1 => {
            f.write_str("not ")?;
            write_term(f, &args[0], names, true)
        }
        Term::Compound { args, .. } if term.as_trigger().is_some() => {
            let trigger = term.as_trigger().expect("checked");
            write!(f, "{{{}", trigger.prefix())?;
            write_term(f, &args[0], names, false)?;
            f.write_char('}')
        }
        Term::Compound { functor, args } => {
            write_term(f, &Term::Atom(functor.clone()), names, false)?;
            write_args(f, '(', args, names, ')')
        }
        Term::List(items) => write_args(f, '[', items, names, ']'),
        Term::Cons { items, tail } => {
            write_args(f, '[', items, names, '|')?;
            write_term(f, tail, names, false)?;
            f.write_char(']')
        }
        Term::Annotated { term, annots } => {
            write_term(f, term, names, false)?;
            write_args(f, '[', annots, names, ']')
        }
    }
}

/// Whether `name` is a strongly negated plain atom such as `~b`.
fn is_negated_atom(name: &str) -> bool {
    name.strip_prefix(crate::STRONG_NEGATION).is_some_and(is_plain_atom)
}

fn write_args(
    f: &mut Formatter<'_>,
    open: char,
    args: &[Term],
    names: &[String],
    close: char,
) -> fmt::Result {
    f.write_char(open)?;
    for (i, arg) in args.iter().enumerate() {
        if i > 0 {
            f.write_char(',')?;
        }
        write_term(f, arg, names, false)?;
    }
    f.write_char(close)
}

impl Trigger {
    /// The event's prefix: `+`, `-`, `+!`, `-!`, `+?` or `-?`.
    pub fn prefix(&self) -> &'static str {
        match (self.op, self.kind) {
            (TriggerOp::Add, TriggerKind::Belief) => "+",
            (TriggerOp::Del, TriggerKind::Belief) => "-",
            (TriggerOp::Add, TriggerKind::Achieve) => "+!",
            (TriggerOp::Del, TriggerKind::Achieve) => "-!",
            (TriggerOp::Add, TriggerKind::Test) => "+?",
            (TriggerOp::Del, TriggerKind::Test) => "-?",
        }
    }
}

impl Plan {
    /// This plan in AgentSpeak syntax, with `actions` and `guards` naming the agent's tables.
    pub fn to_source(&self, agent: &crate::Agent) -> String {
        let w = Writer { agent, names: &self.var_names };
        let mut out = String::new();
        if let Some(label) = &self.label {
            let _ = write!(out, "@{}", Term::Atom(label.clone()));
            if !self.annots.is_empty() {
                let annots = Term::List(self.annots.clone());
                let _ = write!(out, "{}", annots.named(w.names));
            }
            out.push(' ');
        }
        let _ = write!(out, "{}{}", self.trigger.prefix(), self.trigger.atom.named(w.names));
        if !self.context.is_empty() {
            out.push_str(" : ");
            w.conjunction(&mut out, &self.context);
        }
        out.push_str(" <- ");
        w.body(&mut out, &self.body);
        out.push('.');
        out
    }
}

impl crate::Agent {
    /// The whole agent in AgentSpeak syntax, one clause per line: initial beliefs, rules,
    /// initial goals, then plans. [`crate::parse_agent`] reads it back into the same agent
    /// (but for Rust guards, which text cannot name).
    pub fn to_source(&self) -> String {
        let mut out = String::new();
        for belief in &self.beliefs {
            let _ = writeln!(out, "{belief}.");
        }
        for rule in &self.rules {
            let _ = writeln!(out, "{}", rule.to_source(self));
        }
        for goal in &self.goals {
            let _ = writeln!(out, "!{goal}.");
        }
        for plan in &self.plans {
            let _ = writeln!(out, "{}", plan.to_source(self));
        }
        out
    }
}

impl crate::Rule {
    /// This rule in AgentSpeak syntax: `head :- body.`
    pub fn to_source(&self, agent: &crate::Agent) -> String {
        let w = Writer { agent, names: &self.var_names };
        let mut out = format!("{}", self.head.named(w.names));
        if !self.body.is_empty() {
            out.push_str(" :- ");
            w.conjunction(&mut out, &self.body);
        }
        out.push('.');
        out
    }
}

/// Writes contexts and bodies with one plan's (or rule's) names.
struct Writer<'a> {
    agent: &'a crate::Agent,
    names: &'a [String],
}

impl Writer<'_> {
    fn conjunction(&self, out: &mut String, literals: &[Literal]) {
        if literals.is_empty() {
            out.push_str("true");
        }
        for (i, literal) in literals.iter().enumerate() {
            if i > 0 {
                out.push_str(" & ");
            }
            self.literal(out, literal);
        }
    }

    fn literal(&self, out: &mut String, literal: &Literal) {
        let names = self.names;
        let _ = match literal {
            Literal::Belief(t) | Literal::Relation(t) => write!(out, "{}", t.named(names)),
            Literal::NotBelief(t) => write!(out, "not {}", t.named(names)),
            Literal::Guard { guard, args } => {
                let name = self.agent.guards.get(*guard as usize).map(|g| g.name.as_str());
                let args: Vec<Term> = args.iter().map(|v| Term::Var(*v)).collect();
                let call = Term::compound(name.unwrap_or("?guard"), args);
                write!(out, "{}", call.named(names))
            }
            Literal::Internal(call) => self.internal(out, call),
            Literal::Not(literals) => {
                out.push_str("not (");
                self.conjunction(out, literals);
                write!(out, ")")
            }
            Literal::Or(alternatives) => {
                out.push('(');
                for (i, conjunction) in alternatives.iter().enumerate() {
                    if i > 0 {
                        out.push_str(" | ");
                    }
                    let grouped = conjunction.len() > 1;
                    out.push_str(if grouped { "(" } else { "" });
                    self.conjunction(out, conjunction);
                    out.push_str(if grouped { ")" } else { "" });
                }
                write!(out, ")")
            }
        };
    }

    fn internal(&self, out: &mut String, call: &crate::InternalCall) -> fmt::Result {
        let name = Term::Atom(call.name.clone());
        write!(out, ".{name}")?;
        if !call.args.is_empty() {
            let args = Term::List(call.args.clone());
            let text = args.named(self.names).to_string();
            write!(out, "({})", &text[1..text.len() - 1])?;
        }
        Ok(())
    }

    fn body(&self, out: &mut String, steps: &[Step]) {
        if steps.is_empty() {
            out.push_str("true");
        }
        for (i, step) in steps.iter().enumerate() {
            if i > 0 {
                out.push_str("; ");
            }
            self.step(out, step);
        }
    }

    fn block(&self, out: &mut String, keyword: &str, branch: &crate::Branch) {
        out.push_str(keyword);
        out.push_str(" (");
        self.conjunction(out, &branch.condition);
        out.push_str(") { ");
        self.body(out, &branch.body);
        out.push_str(" }");
    }

    fn step(&self, out: &mut String, step: &Step) {
        let names = self.names;
        let _ = match step {
            Step::Act { action, args } => {
                let name = self.agent.actions.get(*action as usize).map(|a| a.name.as_str());
                let call = Term::compound(name.unwrap_or("?action"), args.clone());
                write!(out, "{}", call.named(names))
            }
            Step::Achieve(t) => write!(out, "!{}", t.named(names)),
            Step::AchieveNew(t) => write!(out, "!!{}", t.named(names)),
            Step::Test(t) => write!(out, "?{}", t.named(names)),
            Step::AddBelief(t) => write!(out, "+{}", t.named(names)),
            Step::AddBeliefLast(t) => write!(out, "+>{}", t.named(names)),
            Step::DelBelief(t) => write!(out, "-{}", t.named(names)),
            Step::ReplaceBelief(t) => write!(out, "-+{}", t.named(names)),
            Step::Check(t) => write!(out, "{}", t.named(names)),
            Step::Internal(call) => self.internal(out, call),
            Step::If { branches, otherwise } => {
                for (i, branch) in branches.iter().enumerate() {
                    self.block(out, if i == 0 { "if" } else { " elif" }, branch);
                }
                if !otherwise.is_empty() {
                    out.push_str(" else { ");
                    self.body(out, otherwise);
                    out.push_str(" }");
                }
                Ok(())
            }
            Step::While(branch) => {
                self.block(out, "while", branch);
                Ok(())
            }
            Step::For(branch) => {
                self.block(out, "for", branch);
                Ok(())
            }
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn terms_print_in_jason_style() {
        let t =
            Term::compound("go_to", vec![Term::Int(1), Term::Float(2.5), Term::Str("a\"b".into())]);
        assert_eq!(t.to_string(), r#"go_to(1,2.5,"a\"b")"#);
        let sum = Term::compound("+", vec![Term::Var(0), Term::Int(1)]);
        let names = vec!["N".to_string()];
        let nested = Term::compound("*", vec![sum.clone(), Term::Int(2)]);
        assert_eq!(sum.named(&names).to_string(), "N + 1");
        assert_eq!(nested.named(&names).to_string(), "(N + 1) * 2");
        assert_eq!(Term::Atom("Big".into()).to_string(), "'Big'");
        assert_eq!(Term::List(vec![Term::Int(1), Term::Atom("a".into())]).to_string(), "[1,a]");
    }

    #[test]
    fn jason_extensions_print_as_written() {
        let names = vec!["H".to_string(), "T".to_string()];
        let cons = Term::Cons { items: vec![Term::Var(0)], tail: Box::new(Term::Var(1)) };
        assert_eq!(cons.named(&names).to_string(), "[H|T]");
        let source = Term::compound("source", vec![Term::Atom("percept".into())]);
        let seen = Term::compound("~seen", vec![Term::Int(1)]);
        let annotated = Term::Annotated { term: Box::new(seen), annots: vec![source] };
        assert_eq!(annotated.to_string(), "~seen(1)[source(percept)]");
        let goal = Term::trigger(TriggerOp::Add, TriggerKind::Achieve, Term::Atom("g".into()));
        assert_eq!(goal.to_string(), "{+!g}");
        assert_eq!(goal.as_trigger().map(|t| t.prefix()), Some("+!"));
    }

    #[test]
    fn keywords_and_odd_names_are_quoted_so_they_read_back() {
        let args = vec![Term::Atom("not".into()), Term::Atom("mod".into()), Term::Atom("é".into())];
        let t = Term::compound("if", args);
        assert_eq!(t.to_string(), "'if'('not','mod','é')");
        assert_eq!(crate::parse_term(&t.to_string()).unwrap().term, t);
    }
}
