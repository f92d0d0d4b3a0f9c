// if, while and for take turns with other intentions as Jason's do: a condition is one step,
// an iteration's first step the next, a loop that does not run costs its test alone.
c(0).
!a.
!b.
+!a <- while (c(N) & N < 3) { -+c(N+1); .print(w(N)) }; if (false) { .print(no) } else { if (c(3)) { .print(third) } else { .print(other) } }; if (false) { .print(no) }; .print(a2); for (.member(X, [1,2,3])) { if (X > 1) { .print(f(X)) } }; .print(a3); while (false) { .print(n) }; while (false) { .print(n) }; .print(a4).
+!b <- .print(b1); .print(b2); .print(b3); .print(b4); .print(b5); .print(b6); .print(b7); .print(b8); .print(b9); .print(b10); .print(b11); .print(b12); .print(b13); .print(b14); .print(b15); .print(b16); .print(b17); .print(b18); .print(b19); .print(b20).
