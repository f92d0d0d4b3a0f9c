//! Jason's library of internal actions, as the engine runs it (`docs/agentspeak.md`): one
//! function per action, so a misspelt name or a wrong number of arguments is a compile error.
//!
//! Questions ([`Query`]: `member`, `findall`, ...) are conditions in a context and steps in a
//! body; the others ([`Command`]: `print`, `wait`, ...) are body steps only. Where Jason takes
//! a varying number of arguments the function takes one argument or a tuple of them:
//! `ia::print(("count: ", n))`, `ia::wait(500)`, `ia::wait((event(b()), 500))`,
//! `ia::drop_intention(())`.

#![allow(non_snake_case)] // `stopMAS` keeps Jason's name, so `agentspeak!` can call it.

use crate::term::{Expr, IntoArgs, IntoExpr};

/// An internal action as a body step: `.print(..)`, `.wait(..)`, ...
pub struct Command {
    pub(crate) name: &'static str,
    pub(crate) args: Vec<Expr>,
}

/// An internal action that answers a question, as a condition or a body step: `.member(..)`.
pub struct Query(pub(crate) Command);

fn command(name: &'static str, args: impl IntoArgs) -> Command {
    Command { name, args: args.into_args() }
}

fn query(name: &'static str, args: impl IntoArgs) -> Query {
    Query(command(name, args))
}

/// `.print(..)`: the arguments one after the other (strings unquoted), then a line break.
pub fn print(args: impl IntoArgs) -> Command {
    command("print", args)
}

/// `.println(..)`: as [`print`].
pub fn println(args: impl IntoArgs) -> Command {
    command("println", args)
}

/// `.stopMAS`: the agent stops reasoning (`profeta run` ends).
pub fn stopMAS() -> Command {
    command("stopMAS", ())
}

/// `.wait(MS)`, `.wait({+e})` or `.wait({+e}, MS)` (the event as [`crate::event`]): sleeps
/// until the time has passed or a matching event comes; the `.wait` fails on the timeout.
pub fn wait(args: impl IntoArgs) -> Command {
    command("wait", args)
}

/// `.fail`: fails the plan (`error(ia_failed)`).
pub fn fail() -> Command {
    command("fail", ())
}

/// `.drop_intention` (this intention, with `()`) or `.drop_intention(G)` (those for goal `G`).
pub fn drop_intention(args: impl IntoArgs) -> Command {
    command("drop_intention", args)
}

/// `.succeed_goal(G)`: goal `G` counts as achieved wherever it is pursued.
pub fn succeed_goal(goal: impl IntoExpr) -> Command {
    command("succeed_goal", goal)
}

/// `.fail_goal(G)`: goal `G` fails wherever it is pursued.
pub fn fail_goal(goal: impl IntoExpr) -> Command {
    command("fail_goal", goal)
}

/// `.abolish(P)`: removes every belief unifying with `P`.
pub fn abolish(pattern: impl IntoExpr) -> Command {
    command("abolish", pattern)
}

/// `.member(X, L)`: `X` is an item of list `L` (one solution per item).
pub fn member(item: impl IntoExpr, list: impl IntoExpr) -> Query {
    query("member", (item, list))
}

/// `.length(L, N)`: `N` is the length of list or string `L`.
pub fn length(list: impl IntoExpr, n: impl IntoExpr) -> Query {
    query("length", (list, n))
}

/// `.concat(A, B, .., R)`: `R` is the lists (or strings) joined; the last argument is `R`.
pub fn concat(args: impl IntoArgs) -> Query {
    query("concat", args)
}

/// `.nth(I, L, X)`: `X` is item `I` of `L`, from 0.
pub fn nth(index: impl IntoExpr, list: impl IntoExpr, item: impl IntoExpr) -> Query {
    query("nth", (index, list, item))
}

/// `.min(L, X)`: `X` is the least item of `L` in the standard order of terms.
pub fn min(list: impl IntoExpr, item: impl IntoExpr) -> Query {
    query("min", (list, item))
}

/// `.max(L, X)`: `X` is the greatest item of `L` in the standard order of terms.
pub fn max(list: impl IntoExpr, item: impl IntoExpr) -> Query {
    query("max", (list, item))
}

/// `.sort(L, S)`: `S` is `L` in the standard order of terms, duplicates kept.
pub fn sort(list: impl IntoExpr, sorted: impl IntoExpr) -> Query {
    query("sort", (list, sorted))
}

/// `.count(Q, N)`: `N` is the number of solutions of query `Q` (a belief pattern).
pub fn count(pattern: impl IntoExpr, n: impl IntoExpr) -> Query {
    query("count", (pattern, n))
}

/// `.findall(T, Q, L)`: `L` is `T` for each solution of `Q`, in the order they come.
pub fn findall(template: impl IntoExpr, pattern: impl IntoExpr, list: impl IntoExpr) -> Query {
    query("findall", (template, pattern, list))
}

/// `.my_name(N)`: the agent's name.
pub fn my_name(name: impl IntoExpr) -> Query {
    query("my_name", name)
}

/// `.random(R)`: `R` in [0, 1), from the agent's seeded generator.
pub fn random(r: impl IntoExpr) -> Query {
    query("random", r)
}

/// `.time(H, M, S)` or `.time(H, M, S, MS)`: the engine's clock (a tuple of three or four).
pub fn time(args: impl IntoArgs) -> Query {
    query("time", args)
}

/// `.nano_time(T)`: nanoseconds (see `docs/agentspeak.md` on time).
pub fn nano_time(t: impl IntoExpr) -> Query {
    query("nano_time", t)
}

/// `.intend(G)`: an intention pursues goal `G`.
pub fn intend(goal: impl IntoExpr) -> Query {
    query("intend", goal)
}

/// `.desire(G)`: goal `G` is an event or intended.
pub fn desire(goal: impl IntoExpr) -> Query {
    query("desire", goal)
}
