// e11. strings: each round builds a string piece by piece with .concat in a tail-recursive
// goal (30 pieces, "ab" and "c" in turn: 45 characters), measures it with .length, and
// keeps the last one built.
// Work = N rounds (each: 30 .concat, 31 plan executions of +!build).
// done(strings, N, A, S): A = 45 * N, S = the last string ("abcabc...", 45 characters).
!start.
+!start <- .nano_time(T0); +t0(T0); !run(0, 0, "").
+!run(R, A, _) : R < 50000 <- !build(0, "", S); .length(S, N); !run(R + 1, A + N, S).
+!run(R, A, S) : t0(T0) <- .nano_time(T1); .print(elapsed_ns(T1 - T0)); .print(done(strings, R, A, S)); .stopMAS.
+!build(K, S0, S) : K < 30 & K mod 2 == 0 <- .concat(S0, "ab", S1); !build(K + 1, S1, S).
+!build(K, S0, S) : K < 30 <- .concat(S0, "c", S1); !build(K + 1, S1, S).
+!build(K, S0, S) <- S = S0.
