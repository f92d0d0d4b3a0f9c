//! The plan library, compiled from a strategy's [`syntax::Agent`]: interned, with plans indexed
//! by triggering event (operation, kind, functor, arity), each index entry in source order.

use std::collections::HashMap;

use profeta_syntax::{self as syntax, ActionDecl, GuardDecl, TriggerKind, TriggerOp};

use crate::belief_base::{Signature, signature};
use crate::symbol::Symbols;
use crate::term::Term;

/// The index key of a triggering event.
pub type TriggerKey = (TriggerOp, TriggerKind, Signature);

/// A context literal.
#[derive(Debug, Clone)]
pub enum Literal {
    /// A belief that must be held.
    Belief(Term),
    /// A belief that must not be held.
    NotBelief(Term),
    /// A relational expression.
    Relation(Term),
    /// A Rust guard, with the variables it receives.
    Guard {
        /// Guard id.
        id: u32,
        /// Variable slots passed to the guard.
        args: Box<[u32]>,
    },
}

/// A body step.
#[derive(Debug, Clone)]
pub enum Step {
    /// Action `id` with arguments.
    Act {
        /// Action id.
        id: u32,
        /// Arguments.
        args: Box<[Term]>,
    },
    /// `!g`.
    Achieve(Term),
    /// `?b`.
    Test(Term),
    /// `+b`.
    AddBelief(Term),
    /// `-b`.
    DelBelief(Term),
    /// A relation that must hold.
    Check(Term),
}

/// A plan ready to run.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The trigger's operation and kind.
    pub op: TriggerOp,
    /// Belief, achievement or test.
    pub kind: TriggerKind,
    /// The trigger's atomic formula.
    pub trigger: Term,
    /// The context, a conjunction.
    pub context: Box<[Literal]>,
    /// The body.
    pub body: Box<[Step]>,
    /// How many variable slots the plan uses.
    pub vars: u32,
    /// The plan in AgentSpeak syntax, for traces and messages.
    pub source: String,
}

/// A compiled agent program.
#[derive(Debug, Clone, Default)]
pub struct Program {
    /// Plans in source order.
    pub plans: Vec<Plan>,
    index: HashMap<TriggerKey, Vec<u32>>,
    /// The action table.
    pub actions: Vec<ActionDecl>,
    /// The guard table.
    pub guards: Vec<GuardDecl>,
    /// Initial beliefs.
    pub beliefs: Vec<Term>,
    /// Initial goals.
    pub goals: Vec<Term>,
}

impl Program {
    /// Compiles a validated agent (call [`syntax::Agent::validate`] first).
    pub fn compile(agent: &syntax::Agent, symbols: &mut Symbols) -> Program {
        let mut program = Program {
            actions: agent.actions.clone(),
            guards: agent.guards.clone(),
            ..Program::default()
        };
        let mut intern = |t: &syntax::Term| Term::from_syntax(t, symbols);
        program.beliefs = agent.beliefs.iter().map(&mut intern).collect();
        program.goals = agent.goals.iter().map(&mut intern).collect();
        for plan in &agent.plans {
            let compiled = compile_plan(plan, agent, &mut intern);
            let key =
                (compiled.op, compiled.kind, signature(&compiled.trigger).expect("validated"));
            program.index.entry(key).or_default().push(program.plans.len() as u32);
            program.plans.push(compiled);
        }
        program
    }

    /// The plans relevant to an event, in source order.
    pub fn relevant(&self, key: &TriggerKey) -> &[u32] {
        self.index.get(key).map_or(&[], Vec::as_slice)
    }
}

fn compile_plan(
    plan: &syntax::Plan,
    agent: &syntax::Agent,
    intern: &mut impl FnMut(&syntax::Term) -> Term,
) -> Plan {
    let context = plan.context.iter().map(|l| match l {
        syntax::Literal::Belief(t) => Literal::Belief(intern(t)),
        syntax::Literal::NotBelief(t) => Literal::NotBelief(intern(t)),
        syntax::Literal::Relation(t) => Literal::Relation(intern(t)),
        syntax::Literal::Guard { guard, args } => {
            Literal::Guard { id: *guard, args: args.clone().into() }
        }
        other => unreachable!("refused before compiling (unsupported.rs): {other:?}"),
    });
    let context = context.collect();
    let body = plan.body.iter().map(|s| match s {
        syntax::Step::Act { action, args } => {
            Step::Act { id: *action, args: args.iter().map(&mut *intern).collect() }
        }
        syntax::Step::Achieve(t) => Step::Achieve(intern(t)),
        syntax::Step::Test(t) => Step::Test(intern(t)),
        syntax::Step::AddBelief(t) => Step::AddBelief(intern(t)),
        syntax::Step::DelBelief(t) => Step::DelBelief(intern(t)),
        syntax::Step::Check(t) => Step::Check(intern(t)),
        other => unreachable!("refused before compiling (unsupported.rs): {other:?}"),
    });
    let body = body.collect();
    Plan {
        op: plan.trigger.op,
        kind: plan.trigger.kind,
        trigger: intern(&plan.trigger.atom),
        context,
        body,
        vars: plan.var_names.len() as u32,
        source: plan.to_source(agent),
    }
}
