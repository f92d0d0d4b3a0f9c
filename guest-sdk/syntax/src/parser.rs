//! The AgentSpeak parser: recursive descent over [`Token`]s into the parse tree of module
//! `ast`. It is generic over the span type, so the same grammar serves `.asl` text (spans are
//! line and column) and `agentspeak!` (spans are Rust spans).
//!
//! Operators, loosest first: `|`, `&`, `not` (prefix), the relations (`< <= > >= == \== = =..`,
//! not associative), `+ -`, `* / div mod`, `**` (right associative), unary `-`.

use crate::ast::{Block, Clause, Expr, ExprKind, Plan, Prefix, RELATIONS, Step};
use crate::lex::{Tok, Token};
use crate::{TriggerKind, TriggerOp};

/// A syntax error at a span.
#[derive(Clone, Debug, PartialEq)]
pub struct SyntaxError<S> {
    /// What was expected, and what was found.
    pub message: String,
    /// Where.
    pub span: S,
}

/// How deeply expressions and blocks may nest (the parser recurses; the text is user input).
pub const MAX_DEPTH: usize = 100;

/// How deep the parse tree may get, counting each operator of a chain such as `a & b & c`
/// as a level: later passes (lowering, printing, dropping) recurse on the tree.
pub const MAX_TREE_DEPTH: usize = 1000;

const TRIGGER: &str = "expected a trigger (`+!g`, `-!g`, `+b`, `-b`, `+?g`, `-?g`)";
const CLAUSE: &str = "expected an initial belief (`b.`), a rule (`b :- c.`), an initial goal \
                      (`!g.`) or a plan (`+!g <- body.`)";
const TERM: &str = "expected a term: a variable, an atom, a number, a string, a list or `f(args)`";

/// Parses a whole program. Each clause reports its own first error; after an error, parsing
/// resumes at the next clause.
pub fn clauses<S: Copy>(tokens: &[Token<S>]) -> (Vec<Clause<S>>, Vec<SyntaxError<S>>) {
    let mut p = Parser::new(tokens);
    let (mut clauses, mut errors) = (Vec::new(), Vec::new());
    while p.peek() != &Tok::End {
        match p.clause() {
            Ok(clause) => clauses.push(clause),
            Err(e) => {
                errors.push(e);
                p.recover();
            }
        }
    }
    (clauses, errors)
}

/// Parses tokens holding exactly one expression (a term or a formula).
pub fn expression<S: Copy>(tokens: &[Token<S>]) -> Result<Expr<S>, SyntaxError<S>> {
    let mut p = Parser::new(tokens);
    let expr = p.expr()?;
    if p.peek() != &Tok::End {
        return Err(p.error("expected the end of the term"));
    }
    Ok(expr)
}

struct Parser<'t, S> {
    tokens: &'t [Token<S>],
    at: usize,
    /// Nesting of the parser's own recursion.
    depth: usize,
    /// Depth of the tree being built (see [`MAX_TREE_DEPTH`]).
    tree: usize,
}

type PResult<T, S> = Result<T, SyntaxError<S>>;

impl<'t, S: Copy> Parser<'t, S> {
    fn new(tokens: &'t [Token<S>]) -> Self {
        assert!(matches!(tokens.last(), Some(Token { tok: Tok::End, .. })), "tokens end with End");
        Parser { tokens, at: 0, depth: 0, tree: 0 }
    }

    fn token(&self, ahead: usize) -> &'t Token<S> {
        let last = self.tokens.len() - 1;
        &self.tokens[(self.at + ahead).min(last)]
    }

    fn peek(&self) -> &'t Tok {
        &self.token(0).tok
    }

    fn span(&self) -> S {
        self.token(0).span
    }

    fn bump(&mut self) -> &'t Token<S> {
        let token = self.token(0);
        self.at = (self.at + 1).min(self.tokens.len() - 1);
        token
    }

    fn is(&self, punct: &str) -> bool {
        matches!(self.peek(), Tok::Punct(p) if *p == punct)
    }

    fn is_word(&self, ahead: usize, word: &str) -> bool {
        matches!(&self.token(ahead).tok, Tok::Name(n) if n == word)
    }

    fn eat(&mut self, punct: &str) -> Option<S> {
        self.is(punct).then(|| self.bump().span)
    }

    fn expect(&mut self, punct: &str, expected: &str) -> PResult<S, S> {
        self.eat(punct).ok_or_else(|| self.error(expected))
    }

    /// `expected`, and what was found instead, at the current token.
    fn error(&self, expected: &str) -> SyntaxError<S> {
        let found = match self.peek() {
            Tok::Name(s) | Tok::Var(s) => format!("`{s}`"),
            Tok::Quoted(s) => format!("`'{s}'`"),
            Tok::Internal(s) => format!("`.{s}`"),
            Tok::Int(i) => format!("`{i}`"),
            Tok::Float(x) => format!("`{x}`"),
            Tok::Str(_) => "a string".to_string(),
            Tok::Punct(p) => format!("`{p}`"),
            Tok::End => "the end of the input".to_string(),
        };
        SyntaxError { message: format!("{expected}, found {found}"), span: self.span() }
    }

    /// Skips to just after the `.` that most likely ends the broken clause: the current token
    /// if it is a `.`, else the next `.` outside brackets that follows the end of a term
    /// (a `.` after an operator starts an internal action such as `.print`).
    fn recover(&mut self) {
        let mut depth = 0usize;
        let start = self.at;
        while self.peek() != &Tok::End {
            let ends_clause = self.at == start || ends_term(&self.tokens[self.at - 1].tok);
            match self.peek() {
                Tok::Punct("(" | "[" | "{") => depth += 1,
                Tok::Punct(")" | "]" | "}") => depth = depth.saturating_sub(1),
                Tok::Punct(".") if depth == 0 && ends_clause => {
                    self.bump();
                    return;
                }
                _ => {}
            }
            self.bump();
        }
    }

    /// Counts one level of nesting, refusing to go past [`MAX_DEPTH`].
    fn nest<T>(&mut self, parse: impl FnOnce(&mut Self) -> PResult<T, S>) -> PResult<T, S> {
        if self.depth >= MAX_DEPTH || self.tree >= MAX_TREE_DEPTH {
            return Err(SyntaxError { message: "nested too deeply".into(), span: self.span() });
        }
        (self.depth, self.tree) = (self.depth + 1, self.tree + 1);
        let result = parse(self);
        (self.depth, self.tree) = (self.depth - 1, self.tree - 1);
        result
    }

    fn clause(&mut self) -> PResult<Clause<S>, S> {
        if self.is("@") || self.is("+") || self.is("-") {
            return self.plan().map(Clause::Plan);
        }
        if self.eat("!").is_some() {
            let goal = self.literal()?;
            self.end("initial goal")?;
            return Ok(Clause::InitialGoal(goal));
        }
        let start = self.span();
        if !matches!(self.peek(), Tok::Name(_) | Tok::Quoted(_) | Tok::Punct("~")) {
            return Err(self.error(CLAUSE));
        }
        let head = self.literal()?;
        if self.eat(":-").is_some() {
            let body = self.expr()?;
            self.end("rule")?;
            return Ok(Clause::Rule { head, body });
        }
        if self.is(":") || self.is("<-") {
            return Err(SyntaxError { message: TRIGGER.into(), span: start });
        }
        self.end("initial belief")?;
        Ok(Clause::InitialBelief(head))
    }

    fn end(&mut self, what: &str) -> PResult<S, S> {
        self.expect(".", &format!("expected `.` at the end of the {what}"))
    }

    fn plan(&mut self) -> PResult<Plan<S>, S> {
        let (mut label, mut annots) = (None, Vec::new());
        if self.eat("@").is_some() {
            label = Some(match self.peek() {
                Tok::Name(name) | Tok::Quoted(name) => (name.clone(), self.bump().span),
                _ => return Err(self.error("expected a label after `@`")),
            });
            if self.eat("[").is_some() {
                annots = self.items("]", "expected `,` or `]` after the annotation")?;
            }
        }
        let trigger_span = self.span();
        let (op, kind) = self.trigger_prefix()?;
        let atom = self.literal()?;
        let context = match self.eat(":") {
            Some(_) => Some(self.expr()?),
            None => None,
        };
        let arrow = self.eat("<-");
        let body = if arrow.is_some() { self.body()? } else { Vec::new() };
        let expected = if arrow.is_some() { "`;` or `.`" } else { "`:`, `<-` or `.`" };
        self.expect(".", &format!("expected {expected} at the end of the plan"))?;
        Ok(Plan { label, annots, op, kind, trigger_span, atom, context, arrow, body })
    }

    /// `+`, `-`, `+!`, `-!`, `+?` or `-?`.
    fn trigger_prefix(&mut self) -> PResult<(TriggerOp, TriggerKind), S> {
        let op = if self.eat("+").is_some() {
            TriggerOp::Add
        } else if self.eat("-").is_some() {
            TriggerOp::Del
        } else {
            return Err(self.error(TRIGGER));
        };
        let kind = if self.eat("!").is_some() {
            TriggerKind::Achieve
        } else if self.eat("?").is_some() {
            TriggerKind::Test
        } else {
            TriggerKind::Belief
        };
        Ok((op, kind))
    }

    /// Steps joined by `;` (optional after a block's `}`).
    fn body(&mut self) -> PResult<Vec<Step<S>>, S> {
        let mut steps = vec![self.step()?];
        loop {
            let after_block = matches!(steps.last(), Some(Step::If { .. } | Step::While(..)))
                || matches!(steps.last(), Some(Step::For(..)));
            if self.eat(";").is_some()
                || (after_block && !matches!(self.peek(), Tok::Punct("." | "}") | Tok::End))
            {
                steps.push(self.step()?);
            } else {
                return Ok(steps);
            }
        }
    }

    fn step(&mut self) -> PResult<Step<S>, S> {
        self.nest(Self::step_inner)
    }

    fn step_inner(&mut self) -> PResult<Step<S>, S> {
        let span = self.span();
        let numeric = matches!(self.token(1).tok, Tok::Int(_) | Tok::Float(_));
        let prefix = if self.eat("!").is_some() {
            Some(if self.eat("!").is_some() { Prefix::AchieveNew } else { Prefix::Achieve })
        } else if self.eat("?").is_some() {
            Some(Prefix::Test)
        } else if !numeric && self.eat("+").is_some() {
            Some(if self.eat(">").is_some() {
                Prefix::AddLast
            } else {
                self.eat("<");
                Prefix::Add
            })
        } else if !numeric && self.eat("-").is_some() {
            Some(if self.eat("+").is_some() { Prefix::Replace } else { Prefix::Del })
        } else {
            None
        };
        if let Some(prefix) = prefix {
            return Ok(Step::Prefixed(prefix, span, self.literal()?));
        }
        let block = matches!(self.token(1).tok, Tok::Punct("("));
        if block && self.is_word(0, "if") {
            return self.if_step();
        }
        if block && self.is_word(0, "while") {
            self.bump();
            return Ok(Step::While(self.block()?, span));
        }
        if block && self.is_word(0, "for") {
            self.bump();
            return Ok(Step::For(self.block()?, span));
        }
        Ok(Step::Expr(self.expr()?))
    }

    fn if_step(&mut self) -> PResult<Step<S>, S> {
        let span = self.bump().span;
        let mut branches = vec![self.block()?];
        while self.is_word(0, "elif") {
            self.bump();
            branches.push(self.block()?);
        }
        let mut otherwise = None;
        if self.is_word(0, "else") {
            self.bump();
            otherwise = Some(self.braces()?);
        }
        Ok(Step::If { branches, otherwise, span })
    }

    /// `(condition) { body }`.
    fn block(&mut self) -> PResult<Block<S>, S> {
        self.expect("(", "expected `(` before the condition")?;
        let condition = self.expr()?;
        self.expect(")", "expected `)` after the condition")?;
        Ok(Block { condition, body: self.braces()? })
    }

    /// `{ steps }`, possibly empty.
    fn braces(&mut self) -> PResult<Vec<Step<S>>, S> {
        self.expect("{", "expected `{`")?;
        if self.eat("}").is_some() {
            return Ok(Vec::new());
        }
        let body = self.body()?;
        self.expect("}", "expected `;` or `}` after the step")?;
        Ok(body)
    }

    /// A full expression, with `|` and `&`.
    fn expr(&mut self) -> PResult<Expr<S>, S> {
        self.nest(|p| p.left(&["|"], Self::conjunction))
    }

    fn conjunction(&mut self) -> PResult<Expr<S>, S> {
        self.left(&["&"], Self::negation)
    }

    fn negation(&mut self) -> PResult<Expr<S>, S> {
        if !self.is_word(0, "not") {
            return self.relation();
        }
        let span = self.bump().span;
        let arg = self.nest(Self::negation)?;
        Ok(Expr { kind: ExprKind::Unary { op: "not", arg: Box::new(arg) }, span })
    }

    fn relation(&mut self) -> PResult<Expr<S>, S> {
        let lhs = self.sum()?;
        match self.operator(RELATIONS) {
            Some((op, op_span)) => {
                let rhs = self.sum()?;
                Ok(binary(op, op_span, lhs, rhs))
            }
            None => Ok(lhs),
        }
    }

    fn sum(&mut self) -> PResult<Expr<S>, S> {
        self.left(&["+", "-"], Self::product)
    }

    fn product(&mut self) -> PResult<Expr<S>, S> {
        self.left(&["*", "/", "div", "mod"], Self::power)
    }

    fn power(&mut self) -> PResult<Expr<S>, S> {
        let base = self.unary()?;
        match self.operator(&["**"]) {
            Some((op, op_span)) => {
                let exponent = self.nest(Self::power)?;
                Ok(binary(op, op_span, base, exponent))
            }
            None => Ok(base),
        }
    }

    fn unary(&mut self) -> PResult<Expr<S>, S> {
        let Some(span) = self.eat("-") else {
            return self.primary();
        };
        let arg = self.nest(Self::unary)?;
        Ok(Expr { kind: ExprKind::Unary { op: "-", arg: Box::new(arg) }, span })
    }

    /// `operand (op operand)*`, left associative.
    fn left(
        &mut self,
        ops: &[&'static str],
        operand: fn(&mut Self) -> PResult<Expr<S>, S>,
    ) -> PResult<Expr<S>, S> {
        let (mut lhs, outer) = (operand(self)?, self.tree);
        while let Some((op, op_span)) = self.operator(ops) {
            self.tree += 1;
            if self.tree >= MAX_TREE_DEPTH {
                self.tree = outer;
                let message = format!("too many `{op}` in a row");
                return Err(SyntaxError { message, span: op_span });
            }
            let rhs = operand(self);
            lhs = binary(op, op_span, lhs, rhs.inspect_err(|_| self.tree = outer)?);
        }
        self.tree = outer;
        Ok(lhs)
    }

    /// Consumes one of `ops` (punctuation, or a word such as `mod`) if it comes next.
    fn operator(&mut self, ops: &[&'static str]) -> Option<(&'static str, S)> {
        let op = ops.iter().find(|op| match self.peek() {
            Tok::Punct(p) => p == *op,
            Tok::Name(word) => word == *op,
            _ => false,
        })?;
        Some((op, self.bump().span))
    }

    fn primary(&mut self) -> PResult<Expr<S>, S> {
        let span = self.span();
        let kind = match self.peek() {
            Tok::Punct("(") => {
                self.bump();
                let inner = self.expr()?;
                self.expect(")", "expected `)`")?;
                return Ok(inner);
            }
            Tok::Punct("[") => return self.list(),
            Tok::Punct("{") => return self.trigger_term(),
            Tok::Internal(_) => return self.internal(),
            Tok::Punct(".") if matches!(self.token(1).tok, Tok::Name(_)) => {
                return self.internal();
            }
            Tok::Punct("~") | Tok::Name(_) | Tok::Quoted(_) => return self.literal(),
            Tok::Var(name) if name == "_" => ExprKind::Anon,
            Tok::Var(name) => ExprKind::Var(name.clone()),
            Tok::Int(i) => ExprKind::Int(*i),
            Tok::Float(x) => ExprKind::Float(*x),
            Tok::Str(s) => ExprKind::Str(s.clone()),
            _ => return Err(self.error(TERM)),
        };
        self.bump();
        Ok(Expr { kind, span })
    }

    /// An atomic formula: `[~]name[(args)][[annots]]`.
    fn literal(&mut self) -> PResult<Expr<S>, S> {
        let span = self.span();
        let negated = self.eat("~").is_some();
        let (name, quoted) = match self.peek() {
            Tok::Name(name) => (name.clone(), false),
            Tok::Quoted(name) => (name.clone(), true),
            Tok::Var(var) => {
                let message = format!("`{var}` is a variable; expected a name");
                return Err(SyntaxError { message, span: self.span() });
            }
            _ => return Err(self.error("expected a name (a lower-case identifier)")),
        };
        self.bump();
        let functor = if negated { format!("{}{name}", crate::STRONG_NEGATION) } else { name };
        let kind = if let Some(parens) = self.eat("(") {
            let args = self.items(")", "expected `,` or `)` after the argument")?;
            ExprKind::Compound { functor, args, parens }
        } else if quoted && !negated {
            ExprKind::Quoted(functor)
        } else {
            ExprKind::Atom(functor)
        };
        let mut expr = Expr { kind, span };
        if self.eat("[").is_some() {
            let annots = self.items("]", "expected `,` or `]` after the annotation")?;
            expr = Expr { kind: ExprKind::Annotated { term: Box::new(expr), annots }, span };
        }
        Ok(expr)
    }

    /// Comma-separated expressions up to `close` (the opening bracket is already consumed).
    fn items(&mut self, close: &str, expected: &str) -> PResult<Vec<Expr<S>>, S> {
        let mut items = Vec::new();
        if self.eat(close).is_some() {
            return Ok(items);
        }
        loop {
            items.push(self.expr()?);
            if self.eat(close).is_some() {
                return Ok(items);
            }
            self.expect(",", expected)?;
        }
    }

    /// `[a, b]` or `[a, b | T]`; items are parsed without `|`, which ends them.
    fn list(&mut self) -> PResult<Expr<S>, S> {
        let span = self.bump().span;
        let (mut items, mut tail) = (Vec::new(), None);
        if self.eat("]").is_none() {
            loop {
                items.push(self.nest(Self::conjunction)?);
                if self.eat(",").is_none() {
                    break;
                }
            }
            if self.eat("|").is_some() {
                tail = Some(Box::new(self.nest(Self::conjunction)?));
            }
            self.expect("]", "expected `,`, `|` or `]` in the list")?;
        }
        Ok(Expr { kind: ExprKind::List { items, tail }, span })
    }

    /// `{+!g}` and the like.
    fn trigger_term(&mut self) -> PResult<Expr<S>, S> {
        let span = self.bump().span;
        let (op, kind) = self.trigger_prefix()?;
        let atom = Box::new(self.literal()?);
        self.expect("}", "expected `}` after the trigger")?;
        Ok(Expr { kind: ExprKind::Trigger { op, kind, atom }, span })
    }

    /// `.name` or `.name(args)`.
    fn internal(&mut self) -> PResult<Expr<S>, S> {
        let span = self.span();
        let name = match &self.bump().tok {
            Tok::Internal(name) => name,
            _ => match &self.bump().tok {
                Tok::Name(name) => name,
                _ => unreachable!("checked by the caller"),
            },
        };
        let args = match self.eat("(") {
            Some(_) => self.items(")", "expected `,` or `)` after the argument")?,
            None => Vec::new(),
        };
        Ok(Expr { kind: ExprKind::Internal { name: name.clone(), args }, span })
    }
}

/// Whether a token can end a term (so a `.` after it ends a clause).
fn ends_term(tok: &Tok) -> bool {
    !matches!(tok, Tok::Punct(p) if !matches!(*p, ")" | "]" | "}"))
}

fn binary<S: Copy>(op: &'static str, op_span: S, lhs: Expr<S>, rhs: Expr<S>) -> Expr<S> {
    let span = lhs.span;
    let (lhs, rhs) = (Box::new(lhs), Box::new(rhs));
    Expr { kind: ExprKind::Binary { op, op_span, lhs, rhs }, span }
}
