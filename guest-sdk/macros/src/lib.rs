//! The `agentspeak!` macro: AgentSpeak source (Jason's dialect) expanded into profeta's
//! operator builder, and `include_asl!`, which reads an `.asl` file at compile time.
//!
//! Both read with `profeta_syntax`'s one parser. `agentspeak!` adapts Rust tokens to it
//! (module `tokens`) and generates ordinary builder calls on the functions the strategy
//! declared with `profeta_sdk::declare!` (module `expand`), so the Rust type checker does the
//! semantic checks: names, arities, and what each functor may be used as. `include_asl!`
//! (module `asl`) writes the parsed agent out as data.

mod asl;
mod expand;
mod tokens;

use proc_macro::TokenStream;

/// Writes a strategy in AgentSpeak (the Jason dialect) and evaluates to a
/// `profeta_sdk::Strategy`.
///
/// The names are the functions declared with `profeta_sdk::declare!`: the macro expands into the
/// operator builder, so an undeclared belief, goal or action, a wrong number of arguments, or a
/// goal used where a belief belongs is a compile error at the name.
///
/// ```
/// profeta_sdk::declare! {
///     belief corns(n);
///     belief goal at(place);
///     goal collect;
///     action pick;
///     action go_to(place);
/// }
///
/// let strategy = profeta_sdk::agentspeak! {
///     corns(0).
///     !collect.
///
///     @full +!collect : corns(N) & N >= 3 <- !at(depot).
///     +!collect : corns(N) <- pick; -corns(N); +corns(N + 1); !collect.
///     +!at(P) : at(P) <- true.
///     +!at(P) <- go_to(P); +at(P).
/// };
/// assert_eq!(strategy.compile().to_source(), "\
/// corns(0).
/// !collect.
/// @full +!collect : corns(N) & N >= 3 <- !at(depot).
/// +!collect : corns(N) <- pick; -corns(N); +corns(N + 1); !collect.
/// +!at(P) : at(P) <- true.
/// +!at(P) <- go_to(P); +at(P).
/// ");
/// ```
///
/// # Grammar
///
/// The macro reads its input with the same parser as `include_asl!` (`profeta_syntax::parser`,
/// fed Rust tokens with their spans) and expands every clause into the builder, so the
/// program is the one `profeta_syntax::parse_agent` reads from the same text:
///
/// | clause                                   | expands to                            |
/// |------------------------------------------|---------------------------------------|
/// | `b(args).` (initial belief, ground)      | `.belief(b(args))`                    |
/// | `head :- body.` (rule)                   | `.rule(head, body)`                   |
/// | `!g(args).` (initial goal, ground)       | `.goal(g(args))`                      |
/// | `[@label[annots]] trigger [: context] [<- body].` | `.plan(...)`, `Plan::label`, `Plan::annotated` |
///
/// - **trigger**: `+!g`, `-!g`, `+b`, `-b`, `+?b`, `-?b`, with annotations (`+b[source(S)]`).
/// - **context** (and rule bodies, `if`/`while`/`for` conditions): `true`, or literals joined
///   by `&` and `|`: a belief `b(args)` (annotated, strongly negated `~b`), a declared guard
///   `g(Vars)`, `not` a literal or a parenthesised formula, a relation (`>`, `>=`, `<`, `<=`,
///   `==`, `!=` for AgentSpeak's `\==`, `=`, `=..`), or a query internal action
///   (`.member(X, L)`).
/// - **body**: `true`, or steps joined by `;`: `!g`, `!!g`, `?b`, `+b` (`+<b`), `+>b`, `-b`,
///   `-+b`, an action `act(args)`, an internal action `.name(args)`, a relation (`X = N + 1`),
///   `if (c) {..} elif (c) {..} else {..}`, `while (c) {..}`, `for (c) {..}`.
/// - **terms**: variables (`X`, `_Tmp`; `_` is a fresh variable at each occurrence), atoms
///   (`ball`, `~p`), integers and floats (`-1`, `2.5`), strings (`"c0"`), lists (`[a, 1]`,
///   `[H | T]`), compound terms (`pos(1, 2)`, annotated `p[a]`), trigger terms `{+b}`, and
///   arithmetic with `+ - * / div mod **`, unary `-` and parentheses.
///
/// Beliefs, goals and actions are the functions `declare!` made; internal actions are the
/// functions of `profeta_sdk::ia`, so `.prnt(X)` or `.member(X)` is a compile error too.
/// Compound terms inside arguments are data (`pos(1, 2)` need not be declared), except the
/// formula arguments of `.findall`, `.count`, `.abolish`, `.intend`, `.desire`,
/// `.drop_intention`, `.succeed_goal`, `.fail_goal` and the atom of a trigger term, which
/// name declared beliefs or goals.
///
/// ```
/// use profeta_sdk::syntax::parse_agent;
/// profeta_sdk::declare! {
///     belief parent(a, b);
///     belief ancestor(a, b);
///     belief count(n);
///     goal start;
/// }
/// let jason = r#"
///     parent(ann, bob). parent(bob, cy).
///     ancestor(X, Y) :- parent(X, Y) | parent(X, Z) & ancestor(Z, Y).
///     !start.
///     @s[atomic] +!start : .findall(Y, ancestor(ann, Y), L) & .length(L, N) <-
///         if (N > 1) { .print("descendants: ", L) } else { .print("few") };
///         for (.member(Y, L)) { +>count(1) };
///         !!start.
/// "#;
/// let strategy = profeta_sdk::agentspeak! {
///     parent(ann, bob). parent(bob, cy).
///     ancestor(X, Y) :- parent(X, Y) | parent(X, Z) & ancestor(Z, Y).
///     !start.
///     @s[atomic] +!start : .findall(Y, ancestor(ann, Y), L) & .length(L, N) <-
///         if (N > 1) { .print("descendants: ", L) } else { .print("few") };
///         for (.member(Y, L)) { +>count(1) };
///         !!start.
/// };
/// assert_eq!(strategy.compile().program, parse_agent(jason).unwrap());
/// ```
///
/// A functor without arguments may drop its parentheses (`+!go`). A clause's variables are its
/// own. Write `X < -1` with a space: `<-` always starts the body (Rust joins `<` and `-`).
/// What Rust's tokenizer cannot express is the one limit: quoted atoms (`'Big'` is a char
/// literal) and `\==` (write `!=`); programs with quoted atoms go in an `.asl` file read with
/// [`include_asl!`].
#[proc_macro]
pub fn agentspeak(input: TokenStream) -> TokenStream {
    expand::expand(input.into()).into()
}

/// Includes a strategy written in an `.asl` file (Jason's dialect of AgentSpeak), parsed at
/// compile time, and evaluates to a `profeta_sdk::Strategy`.
///
/// The path is relative to the crate's `CARGO_MANIFEST_DIR` (else to the directory of the
/// file calling the macro). A syntax error is a compile error naming `file:line:column`; the
/// file is tracked, so cargo rebuilds the crate when it changes. The parsed agent is written
/// out as Rust code, so the component does no parsing at load: the program the host gets is
/// exactly the parsed one. Every action the file calls that is not internal (`.print`) is an
/// environment action, unless the strategy gives it Rust code with
/// `Strategy::rust_action`:
///
/// ```ignore
/// fn strategy() -> profeta_sdk::Strategy {
///     profeta_sdk::include_asl!("hello.asl")
///         .rust_action("log_count", 1, |args| Ok(profeta_sdk::host::info(&format!("{args:?}"))))
/// }
/// ```
///
/// Unlike `agentspeak!`, names are not checked against `declare!`: the file is plain
/// AgentSpeak, and it may use all of it (rules, annotations, `if`/`while`/`for`, internal
/// actions, `!!`, `-+`, strong negation, quoted atoms).
#[proc_macro]
pub fn include_asl(input: TokenStream) -> TokenStream {
    asl::expand(input.into()).into()
}
