//! From the builder's values to the abstract syntax: variables numbered per plan or rule in
//! the order the parser numbers them (annotations, trigger, context, then the body in source
//! order), actions and guards registered in the agent's tables.

use profeta_syntax as syntax;
use syntax::{Branch, InternalCall, Literal};

use crate::body::Step;
use crate::context::{Condition, Context};
use crate::ia::Command;
use crate::plan::Plan;
use crate::strategy::Tables;
use crate::term::{Expr, VarTable, to_terms};

/// Compiles one plan or rule: its variables, and the agent's tables.
struct Compiler<'a> {
    vars: VarTable,
    tables: &'a mut Tables,
}

/// Numbers a plan's variables and actions, registering guards and actions in `tables`.
pub(crate) fn plan(plan: Plan, tables: &mut Tables) -> syntax::Plan {
    let mut c = Compiler { vars: VarTable::default(), tables };
    let annots = to_terms(&plan.annots, &mut c.vars);
    let trigger = plan.head.trigger;
    let atom = trigger.atom.to_term(&mut c.vars);
    let trigger = syntax::Trigger { op: trigger.op, kind: trigger.kind, atom };
    let context = c.context(plan.head.context);
    let body = c.body(plan.body);
    let var_names = c.vars.names();
    syntax::Plan { label: plan.label, annots, trigger, context, body, var_names }
}

/// Numbers a rule's variables, registering its guards in `tables`.
pub(crate) fn rule(head: Expr, body: Context, tables: &mut Tables) -> syntax::Rule {
    let mut c = Compiler { vars: VarTable::default(), tables };
    let head = head.to_term(&mut c.vars);
    let body = c.context(body);
    syntax::Rule { head, body, var_names: c.vars.names() }
}

impl Compiler<'_> {
    fn context(&mut self, context: Context) -> Vec<Literal> {
        context.0.into_iter().map(|c| self.literal(c)).collect()
    }

    fn literal(&mut self, condition: Condition) -> Literal {
        let vars = &mut self.vars;
        match condition {
            Condition::Belief(e) => Literal::Belief(e.to_term(vars)),
            Condition::NotBelief(e) => Literal::NotBelief(e.to_term(vars)),
            Condition::Relation(e) => Literal::Relation(e.to_term(vars)),
            Condition::Guard(g) => Literal::Guard {
                args: g.vars.iter().map(|v| vars.index(v)).collect(),
                guard: self.tables.guard(g.name, g.vars.len() as u32, g.code),
            },
            Condition::Internal(query) => Literal::Internal(self.internal(query.0)),
            Condition::Not(conditions) => Literal::Not(self.context(Context(conditions))),
            Condition::Or(alternatives) => {
                let alternatives = alternatives.into_iter().map(|a| self.context(Context(a)));
                Literal::Or(alternatives.collect())
            }
        }
    }

    fn internal(&mut self, command: Command) -> InternalCall {
        InternalCall {
            name: command.name.to_string(),
            args: to_terms(&command.args, &mut self.vars),
        }
    }

    fn body(&mut self, steps: Vec<Step>) -> Vec<syntax::Step> {
        steps.into_iter().map(|s| self.step(s)).collect()
    }

    fn step(&mut self, step: Step) -> syntax::Step {
        let vars = &mut self.vars;
        match step {
            Step::Act(a) => syntax::Step::Act {
                args: to_terms(&a.args, vars),
                action: self.tables.action(a.name, a.args.len() as u32, a.code),
            },
            Step::Achieve(e) => syntax::Step::Achieve(e.to_term(vars)),
            Step::AchieveNew(e) => syntax::Step::AchieveNew(e.to_term(vars)),
            Step::Test(e) => syntax::Step::Test(e.to_term(vars)),
            Step::AddBelief(e) => syntax::Step::AddBelief(e.to_term(vars)),
            Step::AddBeliefLast(e) => syntax::Step::AddBeliefLast(e.to_term(vars)),
            Step::DelBelief(e) => syntax::Step::DelBelief(e.to_term(vars)),
            Step::ReplaceBelief(e) => syntax::Step::ReplaceBelief(e.to_term(vars)),
            Step::Check(e) => syntax::Step::Check(e.to_term(vars)),
            Step::Internal(command) => syntax::Step::Internal(self.internal(command)),
            Step::If(block) => {
                let branches = block.branches.into_iter().map(|(c, body)| self.branch(c, body));
                let branches = branches.collect();
                syntax::Step::If { branches, otherwise: self.body(block.otherwise) }
            }
            Step::While(condition, body) => syntax::Step::While(self.branch(condition, body)),
            Step::For(condition, body) => syntax::Step::For(self.branch(condition, body)),
        }
    }

    fn branch(&mut self, condition: Context, body: Vec<Step>) -> Branch {
        let condition = self.context(condition);
        Branch { condition, body: self.body(body) }
    }
}
