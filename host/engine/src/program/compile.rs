//! From a strategy's [`syntax::Agent`] to a [`Program`]: terms interned, plan bodies to
//! [`Step`]s, contexts, conditions and rules to blocks of [`Op`]s.
//!
//! The same [`Emit`] turns a term standing for a formula into ops when the solver meets one
//! at run time (`.findall(X, Q, L)` with `Q` bound), so a formula means one thing wherever it
//! is written.

use profeta_syntax as syntax;

use super::code::{ArgMatch, Ia, Op, Operand, Query, Step, Template};
use super::{Plan, Program, Rule};
use crate::belief_base::{Signature, signature};
use crate::symbol::{Symbols, op};
use crate::term::Term;
use crate::unify::{Bindings, deref_at};

/// One literal of a conjunction, as the emitter takes it.
#[derive(Debug, Clone)]
enum Lit {
    /// A term in a literal's place: a belief, or a formula (`a & b`, `not a`, `X > 1`,
    /// `.member(X, L)`) taken apart when emitted.
    Term(Term),
    NotBelief(Term),
    Relation(Term),
    Guard {
        id: u32,
        args: Box<[u32]>,
    },
    Internal {
        name: String,
        args: Vec<Term>,
    },
    Not(Vec<Lit>),
    Or(Vec<Vec<Lit>>),
}

/// Where a block's first instruction goes once it is emitted.
#[derive(Clone, Copy)]
enum Patch {
    /// Nowhere: the block asked for.
    Root,
    /// `Op::Not` at this index.
    Not(usize),
    /// Alternative `.1` of `Op::Or` at `.0`.
    Or(usize, usize),
    /// The query of `Op::Collect` at this index.
    Query(usize),
}

/// Emits blocks of logic code into `out`, whose first op has pc `origin`.
pub(crate) struct Emit<'a> {
    pub out: &'a mut Vec<Op>,
    pub origin: u32,
    pub symbols: &'a Symbols,
    /// Whether rules define a signature.
    pub rules: &'a dyn Fn(Signature) -> bool,
    /// At run time, the cells a term's variables are followed in (values are absolute).
    pub cells: Option<&'a Bindings>,
}

impl Emit<'_> {
    /// Emits the block for a term standing for a formula; its pc.
    pub fn formula(&mut self, term: Term) -> u32 {
        self.blocks(vec![Lit::Term(term)])
    }

    /// Emits the block for `lits` and every block nested in it, one after the other: the pc
    /// of the first. Iterative, whatever the nesting.
    fn blocks(&mut self, lits: Vec<Lit>) -> u32 {
        let mut work: Vec<(Patch, Vec<Lit>)> = vec![(Patch::Root, lits)];
        let mut root = None;
        while let Some((patch, lits)) = work.pop() {
            let pc = self.origin + self.out.len() as u32;
            match patch {
                Patch::Root => root = Some(pc),
                Patch::Not(at) => self.out[at] = Op::Not(pc),
                Patch::Or(at, i) => {
                    if let Op::Or(alts) = &mut self.out[at] {
                        alts[i] = pc;
                    }
                }
                Patch::Query(at) => {
                    if let Op::Collect { query, .. } = &mut self.out[at] {
                        *query = Query::Block(pc);
                    }
                }
            }
            // The conjunction, flattened in order: the last literal deepest in the stack.
            let mut todo: Vec<Lit> = lits.into_iter().rev().collect();
            while let Some(lit) = todo.pop() {
                self.literal(lit, &mut todo, &mut work);
            }
            self.out.push(Op::Return);
        }
        root.expect("the root block")
    }

    /// Emits one literal; conjunctions it holds go back on `todo`, nested blocks on `work`.
    fn literal(&mut self, lit: Lit, todo: &mut Vec<Lit>, work: &mut Vec<(Patch, Vec<Lit>)>) {
        let here = self.out.len();
        match lit {
            Lit::Term(term) => self.term(term, todo, work),
            Lit::NotBelief(t) => {
                self.out.push(Op::Not(u32::MAX));
                work.push((Patch::Not(here), vec![Lit::Term(t)]));
            }
            Lit::Relation(t) => self.relation(t),
            Lit::Guard { id, args } => self.out.push(Op::Guard { id, args }),
            Lit::Internal { name, args } => self.internal(&name, args, work),
            Lit::Not(lits) => {
                self.out.push(Op::Not(u32::MAX));
                work.push((Patch::Not(here), lits));
            }
            Lit::Or(alternatives) => {
                self.out.push(Op::Or(vec![u32::MAX; alternatives.len()].into()));
                for (i, alternative) in alternatives.into_iter().enumerate().rev() {
                    work.push((Patch::Or(here, i), alternative));
                }
            }
        }
    }

    /// A term in a literal's place.
    fn term(&mut self, term: Term, todo: &mut Vec<Lit>, work: &mut Vec<(Patch, Vec<Lit>)>) {
        // At run time a bound variable stands for its value.
        let term = match (&term, self.cells) {
            (Term::Var(_), Some(cells)) => deref_at(&term, 0, cells).0.clone(),
            _ => term,
        };
        let here = self.out.len();
        let Term::Struct(s) = &term else {
            match term {
                Term::Atom(_) | Term::Annotated(_) => self.belief(term),
                other => self.out.push(Op::Call(other)),
            }
            return;
        };
        let name = self.symbols.name(s.functor);
        match (s.functor, s.args()) {
            (op::AND, [a, b]) => {
                todo.push(Lit::Term(b.clone()));
                todo.push(Lit::Term(a.clone()));
            }
            (op::OR, [a, b]) => {
                self.out.push(Op::Or(vec![u32::MAX; 2].into()));
                work.push((Patch::Or(here, 1), vec![Lit::Term(b.clone())]));
                work.push((Patch::Or(here, 0), vec![Lit::Term(a.clone())]));
            }
            (op::NOT, [a]) => {
                self.out.push(Op::Not(u32::MAX));
                work.push((Patch::Not(here), vec![Lit::Term(a.clone())]));
            }
            (f, [_, _]) if op::is_relation(f) => self.relation(term.clone()),
            _ if name.starts_with('.')
                && Ia::lookup(&name[1..], s.args().len(), false).is_some() =>
            {
                let name = name[1..].to_string();
                self.internal(&name, s.args().to_vec(), work)
            }
            _ => self.belief(term.clone()),
        }
    }

    fn belief(&mut self, pattern: Term) {
        let Some(sig) = signature(&pattern) else {
            self.out.push(Op::Call(pattern));
            return;
        };
        let formula = pattern.split_annots().0;
        let eval = formula.args().iter().any(
            |a| matches!(a, Term::Struct(s) if s.args().len() <= 2 && op::is_arithmetic(s.functor)),
        );
        let rules = (self.rules)(sig);
        self.out.push(Op::Belief { pattern, sig, rules, eval });
    }

    fn relation(&mut self, term: Term) {
        let Term::Struct(s) = &term else { unreachable!("a relation") };
        let [lhs, rhs] = s.args() else { unreachable!("two operands") };
        if op::is_comparison(s.functor) {
            let (lhs, rhs) = (Operand::compile(lhs), Operand::compile(rhs));
            self.out.push(Op::Compare { rel: s.functor, lhs, rhs });
        } else {
            self.out.push(Op::Relation(term));
        }
    }

    fn internal(&mut self, name: &str, args: Vec<Term>, work: &mut Vec<(Patch, Vec<Lit>)>) {
        let here = self.out.len();
        let ia = Ia::lookup(name, args.len(), false).expect("checked at load");
        let query = |term: &Term| match term {
            Term::Var(_) => Query::Term(term.clone()),
            _ => Query::Block(u32::MAX),
        };
        match (ia, &args[..]) {
            (Ia::Findall, [template, q, result]) => {
                let query = query(q);
                let block = matches!(query, Query::Block(_)).then(|| q.clone());
                self.out.push(Op::Collect {
                    query,
                    template: Some(template.clone()),
                    result: result.clone(),
                });
                work.extend(block.map(|q| (Patch::Query(here), vec![Lit::Term(q)])));
            }
            (Ia::Count, [q, result]) => {
                let query = query(q);
                let block = matches!(query, Query::Block(_)).then(|| q.clone());
                self.out.push(Op::Collect { query, template: None, result: result.clone() });
                work.extend(block.map(|q| (Patch::Query(here), vec![Lit::Term(q)])));
            }
            _ => self.out.push(Op::Internal { ia, args: args.into() }),
        }
    }
}

/// Interns and compiles one program.
struct Compiler<'a> {
    symbols: &'a mut Symbols,
    code: Vec<Op>,
    rule_heads: Vec<Signature>,
}

/// Compiles a validated agent; the plan index is built by the caller.
pub(super) fn compile(agent: &syntax::Agent, symbols: &mut Symbols) -> Program {
    let mut c = Compiler { symbols, code: Vec::new(), rule_heads: Vec::new() };
    let heads: Vec<Term> = agent.rules.iter().map(|r| c.term(&r.head)).collect();
    c.rule_heads = heads.iter().map(|h| signature(h).expect("validated")).collect();
    let mut program = Program {
        actions: agent.actions.clone(),
        guards: agent.guards.clone(),
        ..Program::default()
    };
    program.beliefs = agent.beliefs.iter().map(|t| c.term(t)).collect();
    program.goals = agent.goals.iter().map(|t| c.term(t)).collect();
    for (rule, head) in agent.rules.iter().zip(heads) {
        let body = c.conjunction(&rule.body);
        let sig = signature(&head).expect("validated");
        let vars = rule.var_names.len() as u32;
        program.rules_by_head.entry(sig).or_default().push(program.rules.len() as u32);
        program.rules.push(Rule { head, body, vars });
    }
    program.plans = agent.plans.iter().map(|plan| c.plan(plan, agent)).collect();
    program.code = c.code;
    program
}

impl Compiler<'_> {
    fn term(&mut self, term: &syntax::Term) -> Term {
        Term::from_syntax(term, self.symbols)
    }

    fn terms(&mut self, terms: &[syntax::Term]) -> Vec<Term> {
        terms.iter().map(|t| self.term(t)).collect()
    }

    fn lit(&mut self, literal: &syntax::Literal) -> Lit {
        match literal {
            syntax::Literal::Belief(t) => Lit::Term(self.term(t)),
            syntax::Literal::NotBelief(t) => Lit::NotBelief(self.term(t)),
            syntax::Literal::Relation(t) => Lit::Relation(self.term(t)),
            syntax::Literal::Guard { guard, args } => {
                Lit::Guard { id: *guard, args: args.clone().into() }
            }
            syntax::Literal::Internal(call) => {
                Lit::Internal { name: call.name.clone(), args: self.terms(&call.args) }
            }
            syntax::Literal::Not(literals) => {
                Lit::Not(literals.iter().map(|l| self.lit(l)).collect())
            }
            syntax::Literal::Or(alternatives) => Lit::Or(
                alternatives.iter().map(|c| c.iter().map(|l| self.lit(l)).collect()).collect(),
            ),
        }
    }

    /// The block of `literals`; its pc.
    fn conjunction(&mut self, literals: &[syntax::Literal]) -> u32 {
        let lits: Vec<Lit> = literals.iter().map(|l| self.lit(l)).collect();
        let heads = std::mem::take(&mut self.rule_heads);
        let rules = |sig: Signature| heads.contains(&sig);
        let mut emit = Emit {
            out: &mut self.code,
            origin: 0,
            symbols: self.symbols,
            rules: &rules,
            cells: None,
        };
        let pc = emit.blocks(lits);
        self.rule_heads = heads;
        pc
    }

    fn plan(&mut self, plan: &syntax::Plan, agent: &syntax::Agent) -> Plan {
        let atomic = plan.annots.iter().any(|a| *a == syntax::Term::Atom("atomic".into()));
        let trigger = self.term(&plan.trigger.atom);
        let (trigger, trigger_annots) = trigger.split_annots();
        let (trigger, trigger_annots): (Term, Box<[Term]>) =
            (trigger.clone(), trigger_annots.into());
        let mut seen = Vec::new();
        let head = trigger
            .args()
            .iter()
            .map(|arg| match arg {
                Term::Var(v) if !seen.contains(v) => {
                    seen.push(*v);
                    ArgMatch::Bind(*v)
                }
                other => {
                    other.map_vars(&mut |v| {
                        seen.push(v);
                        Term::Var(v)
                    });
                    ArgMatch::Unify(other.clone())
                }
            })
            .collect();
        let context = (!plan.context.is_empty()).then(|| self.conjunction(&plan.context));
        let mut body = Vec::new();
        self.body(&plan.body, &mut body);
        mark_tails(&mut body);
        Plan {
            op: plan.trigger.op,
            kind: plan.trigger.kind,
            trigger,
            head,
            trigger_annots,
            context,
            body: body.into(),
            vars: plan.var_names.len() as u32,
            atomic,
            source: plan.to_source(agent),
        }
    }

    /// Appends `steps` to `out`, blocks as jumps.
    fn body(&mut self, steps: &[syntax::Step], out: &mut Vec<Step>) {
        for step in steps {
            self.step(step, out);
        }
    }

    fn template(&mut self, term: &syntax::Term) -> Template {
        Template::compile(&self.term(term))
    }

    fn step(&mut self, step: &syntax::Step, out: &mut Vec<Step>) {
        let simple = match step {
            syntax::Step::Act { action, args } => {
                let args = self.terms(args).iter().map(Operand::compile).collect();
                Step::Act { id: *action, args }
            }
            syntax::Step::Achieve(t) => Step::Achieve { goal: self.template(t), tail: false },
            syntax::Step::AchieveNew(t) => Step::AchieveNew(self.template(t)),
            syntax::Step::Test(t) => {
                let literal = syntax::Literal::Belief(t.clone());
                let query = self.conjunction(std::slice::from_ref(&literal));
                Step::Test { pattern: self.template(t), query, tail: false }
            }
            syntax::Step::AddBelief(t) => Step::AddBelief { belief: self.template(t), last: false },
            syntax::Step::AddBeliefLast(t) => {
                Step::AddBelief { belief: self.template(t), last: true }
            }
            syntax::Step::DelBelief(t) => Step::DelBelief(self.term(t)),
            syntax::Step::ReplaceBelief(t) => Step::ReplaceBelief(self.template(t)),
            syntax::Step::Check(t) => Step::Check(self.term(t)),
            syntax::Step::Internal(call) => {
                let ia = Ia::lookup(&call.name, call.args.len(), true).expect("checked at load");
                let args: Vec<Term> = self.terms(&call.args);
                // `.findall` and `.count` as steps run as the solver runs them in a context.
                let block = matches!(ia, Ia::Findall | Ia::Count).then(|| {
                    let literal = syntax::Literal::Internal(call.clone());
                    self.conjunction(std::slice::from_ref(&literal))
                });
                Step::Internal { ia, args: args.into(), block }
            }
            syntax::Step::If { branches, otherwise } => {
                return self.if_block(branches, otherwise, out);
            }
            syntax::Step::While(branch) => {
                out.push(Step::LoopEnter);
                let test = out.len();
                let condition = self.conjunction(&branch.condition);
                out.push(Step::WhileTest { condition, exit: u32::MAX });
                self.body(&branch.body, out);
                out.push(Step::Jump(test as u32));
                let exit = out.len() as u32;
                if let Step::WhileTest { exit: e, .. } = &mut out[test] {
                    *e = exit;
                }
                out.push(Step::LoopExit);
                return;
            }
            syntax::Step::For(branch) => {
                out.push(Step::LoopEnter);
                let condition = self.conjunction(&branch.condition);
                let solve = out.len();
                out.push(Step::ForSolve { condition, exit: u32::MAX });
                let first = out.len();
                self.body(&branch.body, out);
                let next = out.len();
                out.push(Step::ForNext { exit: u32::MAX });
                out.push(Step::Jump(first as u32));
                let exit = out.len() as u32;
                if let Step::ForSolve { exit: e, .. } = &mut out[solve] {
                    *e = exit;
                }
                out[next] = Step::ForNext { exit };
                out.push(Step::LoopExit);
                return;
            }
        };
        out.push(simple);
    }

    fn if_block(
        &mut self,
        branches: &[syntax::Branch],
        otherwise: &[syntax::Step],
        out: &mut Vec<Step>,
    ) {
        let mut to_end = Vec::new();
        for branch in branches {
            let test = out.len();
            let condition = self.conjunction(&branch.condition);
            out.push(Step::Branch { condition, otherwise: u32::MAX });
            self.body(&branch.body, out);
            to_end.push(out.len());
            out.push(Step::Jump(u32::MAX));
            let next = out.len() as u32;
            if let Step::Branch { otherwise, .. } = &mut out[test] {
                *otherwise = next;
            }
        }
        self.body(otherwise, out);
        let end = out.len() as u32;
        for jump in to_end {
            out[jump] = Step::Jump(end);
        }
    }
}

/// Marks each goal after which only jumps to the end of the body follow: Jason's "the plan
/// below is finished" for its tail recursion optimisation (it expands `if` into the body, so
/// a goal last in a branch that ends the body is last too).
fn mark_tails(body: &mut [Step]) {
    let ends_after = |body: &[Step], from: usize| -> bool {
        let mut at = from;
        // Jumps only go forward out of an `if`; a loop's jump goes back to its test, a step.
        for _ in 0..=body.len() {
            match body.get(at) {
                None => return true,
                Some(Step::Jump(to)) if (*to as usize) > at => at = *to as usize,
                Some(Step::LoopExit) => at += 1,
                Some(_) => return false,
            }
        }
        false
    };
    for i in 0..body.len() {
        let last = ends_after(body, i + 1);
        match &mut body[i] {
            Step::Achieve { tail, .. } | Step::Test { tail, .. } => *tail = last,
            _ => {}
        }
    }
}
