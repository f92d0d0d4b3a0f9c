// A greeting agent in Jason's AgentSpeak, compiled into a strategy by `include_asl!`.
// `log_count` is implemented in Rust by the crate; `wave` is left to the environment.

greeting("hello").
count(0).
done(N) :- count(C) & C >= N.

!start.

+!start : greeting(G) <- .print(G, ", world"); !count(3).
+!count(N) : done(N) & count(C) <- .print("counted ", C); wave(C).
+!count(N) : count(C) <- -+count(C + 1); log_count(C + 1); !count(N).
