// e2. fib: non-tail recursion with the results bound back through the goal's arguments.
// Each round computes fib(15) = 610 with the doubly recursive plan: 1973 executions of
// +!fib, the intention stack up to 15 deep.
// Work = N rounds * 1973 plan executions of +!fib.
// done(fib, N, S): S = 610 * N.
!start.
+!start <- .nano_time(T0); +t0(T0); !run(0, 0).
+!run(R, S) : R < 1600 <- !fib(15, F); !run(R + 1, S + F).
+!run(R, S) : t0(T0) <- .nano_time(T1); .print(elapsed_ns(T1 - T0)); .print(done(fib, R, S)); .stopMAS.
+!fib(N, F) : N > 1 <- !fib(N - 1, A); !fib(N - 2, B); F = A + B.
+!fib(N, F) <- F = N.
