//! The reference's plan library: terms interned, plans indexed by trigger, contexts kept as
//! literals and bodies as a flat list of steps, `if`, `while` and `for` as jumps.

use rustc_hash::FxHashMap as HashMap;
use std::sync::Arc;

use profeta_syntax::{self as syntax, ActionDecl, GuardDecl, TriggerKind, TriggerOp};

use crate::belief_base::{Signature, signature};
use crate::symbol::Symbols;
use crate::term::Term;

/// The index key of a triggering event.
pub type TriggerKey = (TriggerOp, TriggerKind, Signature);

/// A conjunction of literals, shared.
pub type Conjunction = Arc<[Literal]>;

/// A context literal.
#[derive(Debug, Clone)]
pub enum Literal {
    Belief(Term),
    NotBelief(Term),
    Relation(Term),
    Guard { id: u32, args: Box<[u32]> },
    Internal { name: Arc<str>, args: Box<[Term]> },
    Not(Conjunction),
    Or(Box<[Conjunction]>),
}

/// One instruction of a compiled plan body.
#[derive(Debug, Clone)]
pub enum Step {
    Act { id: u32, args: Box<[Term]> },
    Achieve(Term),
    AchieveNew(Term),
    Test(Term),
    AddBelief { belief: Term, last: bool },
    DelBelief(Term),
    ReplaceBelief(Term),
    Check(Term),
    Internal { name: Arc<str>, args: Box<[Term]> },
    Branch { condition: Conjunction, otherwise: usize },
    Jump(usize),
    LoopEnter,
    WhileTest { condition: Conjunction, exit: usize },
    ForSolve { condition: Conjunction, exit: usize },
    ForNext { exit: usize },
    LoopExit,
}

impl Step {}

/// A plan ready to run.
#[derive(Debug, Clone)]
pub struct Plan {
    pub op: TriggerOp,
    pub kind: TriggerKind,
    pub trigger: Term,
    pub trigger_annots: Box<[Term]>,
    pub context: Conjunction,
    pub body: Arc<[Step]>,
    pub vars: u32,
    pub atomic: bool,
    pub source: String,
}

impl Plan {
    /// Whether the goal at step `pc` is the plan's last step: only jumps to the end follow.
    pub fn last_step(&self, pc: usize) -> bool {
        let mut at = pc + 1;
        for _ in 0..=self.body.len() {
            match self.body.get(at) {
                None => return true,
                Some(Step::Jump(to)) if *to > at => at = *to,
                Some(Step::LoopExit) => at += 1,
                Some(_) => return false,
            }
        }
        false
    }
}

/// A rule ready to use.
#[derive(Debug, Clone)]
pub struct Rule {
    pub head: Term,
    pub body: Conjunction,
    pub vars: u32,
}

/// A compiled agent program.
#[derive(Debug, Clone, Default)]
pub struct Program {
    pub plans: Vec<Plan>,
    by_key: HashMap<TriggerKey, Vec<u32>>,
    rules: HashMap<Signature, Vec<Rule>>,
    pub actions: Vec<ActionDecl>,
    pub guards: Vec<GuardDecl>,
    pub beliefs: Vec<Term>,
    pub goals: Vec<Term>,
    pub has_atomic: bool,
}

impl Program {
    /// Compiles a validated agent.
    pub fn compile(agent: &syntax::Agent, symbols: &mut Symbols) -> Program {
        let mut program = Program {
            actions: agent.actions.clone(),
            guards: agent.guards.clone(),
            ..Program::default()
        };
        let mut c = Compiler { symbols };
        program.beliefs = agent.beliefs.iter().map(|t| c.term(t)).collect();
        program.goals = agent.goals.iter().map(|t| c.term(t)).collect();
        for rule in &agent.rules {
            let head = c.term(&rule.head);
            let sig = signature(&head).expect("validated");
            let body = c.conjunction(&rule.body);
            let vars = rule.var_names.len() as u32;
            program.rules.entry(sig).or_default().push(Rule { head, body, vars });
        }
        for plan in &agent.plans {
            let compiled = c.plan(plan, agent);
            let key =
                (compiled.op, compiled.kind, signature(&compiled.trigger).expect("validated"));
            program.by_key.entry(key).or_default().push(program.plans.len() as u32);
            program.has_atomic |= compiled.atomic;
            program.plans.push(compiled);
        }
        program
    }

    /// The plans relevant to an event, in source order.
    pub fn relevant(&self, key: &TriggerKey) -> &[u32] {
        self.by_key.get(key).map_or(&[], Vec::as_slice)
    }

    /// The rules whose head has signature `sig`, in source order.
    pub fn rules(&self, sig: Signature) -> &[Rule] {
        self.rules.get(&sig).map_or(&[], Vec::as_slice)
    }
}

struct Compiler<'a> {
    symbols: &'a mut Symbols,
}

impl Compiler<'_> {
    fn term(&mut self, term: &syntax::Term) -> Term {
        Term::from_syntax(term, self.symbols)
    }

    fn terms(&mut self, terms: &[syntax::Term]) -> Box<[Term]> {
        terms.iter().map(|t| self.term(t)).collect()
    }

    fn conjunction(&mut self, literals: &[syntax::Literal]) -> Conjunction {
        literals.iter().map(|l| self.literal(l)).collect()
    }

    fn literal(&mut self, literal: &syntax::Literal) -> Literal {
        match literal {
            syntax::Literal::Belief(t) => Literal::Belief(self.term(t)),
            syntax::Literal::NotBelief(t) => Literal::NotBelief(self.term(t)),
            syntax::Literal::Relation(t) => Literal::Relation(self.term(t)),
            syntax::Literal::Guard { guard, args } => {
                Literal::Guard { id: *guard, args: args.clone().into() }
            }
            syntax::Literal::Internal(call) => {
                Literal::Internal { name: call.name.as_str().into(), args: self.terms(&call.args) }
            }
            syntax::Literal::Not(literals) => Literal::Not(self.conjunction(literals)),
            syntax::Literal::Or(alternatives) => {
                Literal::Or(alternatives.iter().map(|c| self.conjunction(c)).collect())
            }
        }
    }

    fn plan(&mut self, plan: &syntax::Plan, agent: &syntax::Agent) -> Plan {
        let mut body = Vec::new();
        self.body(&plan.body, &mut body);
        let atomic = plan.annots.iter().any(|a| *a == syntax::Term::Atom("atomic".into()));
        let trigger = self.term(&plan.trigger.atom);
        let (trigger, trigger_annots) = trigger.split_annots();
        Plan {
            op: plan.trigger.op,
            kind: plan.trigger.kind,
            trigger: trigger.clone(),
            trigger_annots: trigger_annots.into(),
            context: self.conjunction(&plan.context),
            body: body.into(),
            vars: plan.var_names.len() as u32,
            atomic,
            source: plan.to_source(agent),
        }
    }

    fn body(&mut self, steps: &[syntax::Step], out: &mut Vec<Step>) {
        for step in steps {
            self.step(step, out);
        }
    }

    fn step(&mut self, step: &syntax::Step, out: &mut Vec<Step>) {
        let simple = match step {
            syntax::Step::Act { action, args } => Step::Act { id: *action, args: self.terms(args) },
            syntax::Step::Achieve(t) => Step::Achieve(self.term(t)),
            syntax::Step::AchieveNew(t) => Step::AchieveNew(self.term(t)),
            syntax::Step::Test(t) => Step::Test(self.term(t)),
            syntax::Step::AddBelief(t) => Step::AddBelief { belief: self.term(t), last: false },
            syntax::Step::AddBeliefLast(t) => Step::AddBelief { belief: self.term(t), last: true },
            syntax::Step::DelBelief(t) => Step::DelBelief(self.term(t)),
            syntax::Step::ReplaceBelief(t) => Step::ReplaceBelief(self.term(t)),
            syntax::Step::Check(t) => Step::Check(self.term(t)),
            syntax::Step::Internal(call) => {
                Step::Internal { name: call.name.as_str().into(), args: self.terms(&call.args) }
            }
            syntax::Step::If { branches, otherwise } => {
                let mut to_end = Vec::new();
                for branch in branches {
                    let test = out.len();
                    let condition = self.conjunction(&branch.condition);
                    out.push(Step::Branch { condition, otherwise: usize::MAX });
                    self.body(&branch.body, out);
                    to_end.push(out.len());
                    out.push(Step::Jump(usize::MAX));
                    let next = out.len();
                    if let Step::Branch { otherwise, .. } = &mut out[test] {
                        *otherwise = next;
                    }
                }
                self.body(otherwise, out);
                let end = out.len();
                for jump in to_end {
                    out[jump] = Step::Jump(end);
                }
                return;
            }
            syntax::Step::While(branch) => {
                out.push(Step::LoopEnter);
                let test = out.len();
                let condition = self.conjunction(&branch.condition);
                out.push(Step::WhileTest { condition, exit: usize::MAX });
                self.body(&branch.body, out);
                out.push(Step::Jump(test));
                let exit = out.len();
                if let Step::WhileTest { exit: e, .. } = &mut out[test] {
                    *e = exit;
                }
                out.push(Step::LoopExit);
                return;
            }
            syntax::Step::For(branch) => {
                out.push(Step::LoopEnter);
                let solve = out.len();
                let condition = self.conjunction(&branch.condition);
                out.push(Step::ForSolve { condition, exit: usize::MAX });
                let first = out.len();
                self.body(&branch.body, out);
                let next = out.len();
                out.push(Step::ForNext { exit: usize::MAX });
                out.push(Step::Jump(first));
                let exit = out.len();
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
}
