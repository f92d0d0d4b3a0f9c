// e6. alternatives: 8 plans for the same trigger +!alt(I, X), tried in source order; the
// contexts of the first seven fail (beliefs not held, arithmetic, negation, a disjunction)
// and only the last one's applies.
// Work = N calls of !alt (each: 8 contexts tried, 1 plan executed).
// done(alternatives, N, A): A = the sum of I mod 8 for I from 0 to N-1.
kind(h).
!start.
+!start <- .nano_time(T0); +t0(T0); !run(0, 0).
+!run(I, A) : I < 800000 <- !alt(I, X); !run(I + 1, A + X).
+!run(I, A) : t0(T0) <- .nano_time(T1); .print(elapsed_ns(T1 - T0)); .print(done(alternatives, I, A)); .stopMAS.
+!alt(I, X) : kind(a) <- X = 10.
+!alt(I, X) : kind(b) & I >= 0 <- X = 20.
+!alt(I, X) : I == -1 <- X = 30.
+!alt(I, X) : kind(K) & K == c <- X = 40.
+!alt(I, X) : I mod 8 == 8 <- X = 50.
+!alt(I, X) : not kind(h) <- X = 60.
+!alt(I, X) : kind(d) | kind(e) <- X = 70.
+!alt(I, X) : kind(h) & I >= 0 <- X = I mod 8.
