//! A hand-written Rust action (raw bindings, no SDK glue) that answers the host's call by
//! sending garbage back through the `knowledge.add-belief` import:
//!
//! - goal `malformed` runs `send_malformed`: a compound node `p/2` with no children;
//! - goal `unground` runs `send_unground`: `p(X)`, a belief with a variable in it;
//! - goal `huge_var` runs `query_huge_var`: queries `p(V)` with variable number 4294967295
//!   (which must not size anything in the host) and 10,000 queries on names no belief has
//!   (which must not grow the host's name table), then succeeds;
//! - goal `big_atom` runs `send_big_atom`: a belief whose atom is 16 MiB long, over the
//!   `term-bytes` limit, sent again and again;
//! - goal `many_atoms` runs `query_many_atoms`: 200 queries, each with an atom of 512 KiB,
//!   within `term-bytes`, which together cost more host work than a call may spend.
//!
//! Each runs `warm_up` (an environment action) first. The host must refuse the malformed and
//! unground terms inside the import, stop the strategy with a fault naming the action, and
//! keep what ran before; the queries are answered (with nothing) and the run goes on.
//! The scenario picks the goal (`strategies/hostile/scenarios/{malformed,unground}-term.json`).

use hostile_raw::{Functor, Node, Program, Value, achieve, act, atom, program};
use profeta_sdk::bindings::profeta::strategy::knowledge;
use profeta_sdk::bindings::profeta::strategy::types::ActionDecl;

/// `+!goal <- warm_up; action.`
fn plan(goal: &str, action: u32) -> hostile_raw::Plan {
    achieve(atom(goal), vec![act(0, Vec::new()), act(action, Vec::new())], &[])
}

fn load() -> Program {
    let decl = |name: &str, rust| ActionDecl { name: name.into(), arity: 0, rust };
    let actions = vec![
        decl("warm_up", false),
        decl("send_malformed", true),
        decl("send_unground", true),
        decl("query_huge_var", true),
        decl("send_big_atom", true),
        decl("query_many_atoms", true),
    ];
    program(
        Vec::new(),
        vec![
            plan("malformed", 1),
            plan("unground", 2),
            plan("huge_var", 3),
            plan("big_atom", 4),
            plan("many_atoms", 5),
        ],
        actions,
    )
}

/// The Rust actions: each sends its garbage through an import.
fn send(id: u32, _args: Vec<Value>) -> Result<(), String> {
    let term = match id {
        1 => vec![Node::Compound(Functor { name: "p".into(), arity: 2 })],
        2 => vec![Node::Compound(Functor { name: "p".into(), arity: 1 }), Node::Var(0)],
        3 => {
            let p = || Node::Compound(Functor { name: "p".into(), arity: 1 });
            if knowledge::query(&[p(), Node::Var(u32::MAX)]).is_some() {
                return Err("found a belief that does not exist".into());
            }
            for i in 0..10_000 {
                let unknown = [p(), Node::Atom(format!("never_seen_{i}"))];
                if !knowledge::query_all(&unknown).is_empty() {
                    return Err("found a belief that does not exist".into());
                }
            }
            return Ok(());
        }
        4 => {
            let p = Node::Compound(Functor { name: "p".into(), arity: 1 });
            let term = [p, Node::Atom("a".repeat(16 << 20))];
            for _ in 0..1000 {
                knowledge::add_belief(&term);
            }
            return Ok(());
        }
        5 => {
            let p = || Node::Compound(Functor { name: "p".into(), arity: 1 });
            let name = "a".repeat(512 << 10);
            for _ in 0..200 {
                knowledge::query_all(&[p(), Node::Atom(name.clone())]);
            }
            return Ok(());
        }
        _ => return Err(format!("no action #{id}")),
    };
    knowledge::add_belief(&term);
    Ok(())
}

hostile_raw::raw_strategy!(load, send);
