// A million-step tail-recursive count: the intention's stack stays one plan deep (the
// stack-depth limit is 10,000 plans).
!count(0).
+!count(N) : N < 1000000 <- !count(N + 1).
+!count(N) <- .print(done(N)).
