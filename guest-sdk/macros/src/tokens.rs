//! Rust tokens as AgentSpeak tokens, for the parser `profeta_syntax` shares with `.asl`
//! files. Each token keeps its Rust span, so syntax errors point at the user's code.
//!
//! Rust splits operators into single-character puncts marked `Joint` when another follows
//! without space; a run of joint puncts is split again by longest match against AgentSpeak's
//! operators, so `<-`, `:-`, `>=` and `=..` come out whole while `X < -1` (with a space) stays
//! a `<` and a `-`. Rust has no `\==`: `!=` stands for it. Groups become their brackets:
//! an opening parenthesis gets the span of the whole group, which is where rustc reports a
//! wrong number of arguments.

use proc_macro2::{Delimiter, Literal, Span, TokenStream, TokenTree};
use profeta_syntax::lex::{PUNCTS, Tok, Token};
use syn::{Error, Lit};

/// The tokens of `input`, ending with [`Tok::End`] at the last token's span.
pub fn tokens(input: TokenStream) -> syn::Result<Vec<Token<Span>>> {
    let mut out = Vec::new();
    push_stream(input, &mut out)?;
    let end = out.last().map_or_else(Span::call_site, |t| t.span);
    out.push(Token { tok: Tok::End, span: end });
    Ok(out)
}

fn push_stream(input: TokenStream, out: &mut Vec<Token<Span>>) -> syn::Result<()> {
    let mut puncts: Vec<(char, Span)> = Vec::new();
    for tree in input {
        if let TokenTree::Punct(p) = &tree {
            puncts.push((p.as_char(), p.span()));
            if p.spacing() == proc_macro2::Spacing::Joint {
                continue;
            }
        }
        split_puncts(&std::mem::take(&mut puncts), out)?;
        match tree {
            TokenTree::Punct(_) => {}
            TokenTree::Ident(ident) => out.push(word(&ident.to_string(), ident.span())),
            TokenTree::Literal(lit) => literal(lit, out)?,
            TokenTree::Group(group) => {
                let (open, close) = match group.delimiter() {
                    Delimiter::Parenthesis => ("(", ")"),
                    Delimiter::Bracket => ("[", "]"),
                    Delimiter::Brace => ("{", "}"),
                    Delimiter::None => {
                        push_stream(group.stream(), out)?;
                        continue;
                    }
                };
                let span = if open == "(" { group.span() } else { group.span_open() };
                out.push(Token { tok: Tok::Punct(open), span });
                push_stream(group.stream(), out)?;
                out.push(Token { tok: Tok::Punct(close), span: group.span_close() });
            }
        }
    }
    split_puncts(&puncts, out)
}

/// An identifier: a variable if it starts upper-case or with `_`, else a name (`r#type` is
/// the name `type`).
fn word(text: &str, span: Span) -> Token<Span> {
    let text = text.strip_prefix("r#").unwrap_or(text);
    let tok = if text.starts_with(|c: char| c == '_' || c.is_uppercase()) {
        Tok::Var(text.to_string())
    } else {
        Tok::Name(text.to_string())
    };
    Token { tok, span }
}

/// A run of joint puncts, by longest match.
fn split_puncts(run: &[(char, Span)], out: &mut Vec<Token<Span>>) -> syn::Result<()> {
    let mut i = 0;
    while i < run.len() {
        let rest: String = run[i..].iter().map(|(c, _)| c).collect();
        let punct = if rest.starts_with("!=") {
            Some(("\\==", 2))
        } else {
            PUNCTS.iter().find(|p| rest.starts_with(**p)).map(|p| (*p, p.len()))
        };
        let Some((punct, len)) = punct else {
            return Err(Error::new(run[i].1, format!("unexpected `{}`", run[i].0)));
        };
        out.push(Token { tok: Tok::Punct(punct), span: run[i].1 });
        i += len;
    }
    Ok(())
}

/// A number or a string. Rust reads `X = 3.` as the float `3.`; AgentSpeak as the integer 3
/// and the end of the clause.
fn literal(lit: Literal, out: &mut Vec<Token<Span>>) -> syn::Result<()> {
    let span = lit.span();
    let text = lit.to_string();
    if let Some(digits) =
        text.strip_suffix('.').filter(|d| d.chars().all(|c| c.is_ascii_digit() || c == '_'))
    {
        let value: i64 =
            digits.replace('_', "").parse().map_err(|_| Error::new(span, "number out of range"))?;
        out.push(Token { tok: Tok::Int(value), span });
        out.push(Token { tok: Tok::Punct("."), span });
        return Ok(());
    }
    let tok = match Lit::new(lit) {
        Lit::Int(i) => Tok::Int(i.base10_parse()?),
        Lit::Float(x) => Tok::Float(x.base10_parse()?),
        Lit::Str(s) => Tok::Str(s.value()),
        _ => {
            let message = "expected a number or a string (quoted atoms such as 'Big' are for \
                           `include_asl!` files)";
            return Err(Error::new(span, message));
        }
    };
    out.push(Token { tok, span });
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    fn toks(input: TokenStream) -> Vec<Tok> {
        tokens(input).unwrap().into_iter().map(|t| t.tok).collect()
    }

    #[test]
    fn joint_puncts_become_agentspeak_operators() {
        use Tok::Punct as P;
        let name = |s: &str| Tok::Name(s.into());
        let var = |s: &str| Tok::Var(s.into());
        assert_eq!(
            toks(quote!(+!go : X < -1 & X != Y <- -+b.)),
            [
                P("+"),
                P("!"),
                name("go"),
                P(":"),
                var("X"),
                P("<"),
                P("-"),
                Tok::Int(1),
                P("&"),
                var("X"),
                P("\\=="),
                var("Y"),
                P("<-"),
                P("-"),
                P("+"),
                name("b"),
                P("."),
                Tok::End
            ]
        );
    }

    #[test]
    fn a_dotted_integer_ends_the_clause() {
        assert_eq!(
            toks(quote!(X = 3. b(1_000.). c(2.5).)),
            [
                Tok::Var("X".into()),
                Tok::Punct("="),
                Tok::Int(3),
                Tok::Punct("."),
                Tok::Name("b".into()),
                Tok::Punct("("),
                Tok::Int(1000),
                Tok::Punct("."),
                Tok::Punct(")"),
                Tok::Punct("."),
                Tok::Name("c".into()),
                Tok::Punct("("),
                Tok::Float(2.5),
                Tok::Punct(")"),
                Tok::Punct("."),
                Tok::End
            ]
        );
    }

    #[test]
    fn what_rust_can_write_but_agentspeak_cannot_is_an_error() {
        assert_eq!(tokens(quote!(+!go <- a $ b.)).unwrap_err().to_string(), "unexpected `$`");
        assert!(tokens(quote!(p('c').)).unwrap_err().to_string().contains("quoted atoms"));
    }
}
