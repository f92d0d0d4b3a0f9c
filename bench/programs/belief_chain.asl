// e5. belief chain: +e(N) removes e(N) and posts !relay(N), which adds f(N); the +f(N) plan
// removes f(N) and adds e(N+1); each belief event starts an intention of its own.
// Work = N links (each: 3 plan executions, 2 additions and 2 removals of beliefs).
// done(belief_chain, N, C, D): C = 1 (only e(N) is left), D = 0 (no f/1 left).
!start.
+!start <- .nano_time(T0); +t0(T0); +e(0).
+e(N) : N < 18000 <- -e(N); !relay(N).
+e(N) : t0(T0) <- .nano_time(T1); .print(elapsed_ns(T1 - T0)); .count(e(_), C); .count(f(_), D); .print(done(belief_chain, N, C, D)); .stopMAS.
+!relay(N) <- +f(N).
+f(N) <- -f(N); +e(N + 1).
