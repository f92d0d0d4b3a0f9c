// e10. test goals: each round asks ?val(V), answered by a belief; ?twice(V, W), answered by
// a rule; and ?derived(R, D), which no belief or rule answers, so its +? plan runs and binds
// D; the answers flow back and are summed.
// Work = N rounds (each: 3 test goals, one through a +? plan).
// done(testgoals, N, A): A = the sum of 3 + 6 + R mod 7 for R from 0 to N-1.
val(3).
twice(X, Y) :- Y = 2 * X.
!start.
+!start <- .nano_time(T0); +t0(T0); !run(0, 0).
+!run(R, A) : R < 800000 <- ?val(V); ?twice(V, W); ?derived(R, D); !run(R + 1, A + V + W + D).
+!run(R, A) : t0(T0) <- .nano_time(T1); .print(elapsed_ns(T1 - T0)); .print(done(testgoals, R, A)); .stopMAS.
+?derived(R, D) <- D = R mod 7.
