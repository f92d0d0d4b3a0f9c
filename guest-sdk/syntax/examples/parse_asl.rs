//! Parses an `.asl` file and prints the agent back, or the first syntax error.
fn main() {
    let path = std::env::args().nth(1).expect("usage: parse_asl FILE.asl");
    let text = std::fs::read_to_string(&path).expect("readable file");
    match profeta_syntax::parse_agent(&text) {
        Ok(agent) => print!("{}", agent.to_source()),
        Err(e) => {
            eprintln!("{path}:{}:{}: {}", e.line, e.column, e.message);
            std::process::exit(1);
        }
    }
}
