// Each goal makes the engine itself do unbounded work in one reasoning cycle, with no wasm
// code running: fuel does not see it, the engine's own quotas must.

// `shared`: X30 = f(X29, X29), ... built by unification is a term of 2^30 nodes sharing its
// parts. Building it to print it would never end.
+!shared <- X1 = f(X0, X0); X2 = f(X1, X1); X3 = f(X2, X2); X4 = f(X3, X3); X5 = f(X4, X4);
    X6 = f(X5, X5); X7 = f(X6, X6); X8 = f(X7, X7); X9 = f(X8, X8); X10 = f(X9, X9);
    X11 = f(X10, X10); X12 = f(X11, X11); X13 = f(X12, X12); X14 = f(X13, X13);
    X15 = f(X14, X14); X16 = f(X15, X15); X17 = f(X16, X16); X18 = f(X17, X17);
    X19 = f(X18, X18); X20 = f(X19, X19); X21 = f(X20, X20); X22 = f(X21, X21);
    X23 = f(X22, X22); X24 = f(X23, X23); X25 = f(X24, X24); X26 = f(X25, X25);
    X27 = f(X26, X26); X28 = f(X27, X27); X29 = f(X28, X28); X30 = f(X29, X29);
    .print(X30).

// `same`: two such terms built by rules, then unified: a walk of 2^60 pairs.
d(0, a).
d(N, f(X, X)) :- N > 0 & d(N - 1, X).
same(X, X) :- true.
+!same : d(60, X) & d(60, Y) & same(X, Y) <- .print(same).

// `cross`: ten beliefs tried ten deep, 10^10 combinations, none of which applies.
b(1). b(2). b(3). b(4). b(5). b(6). b(7). b(8). b(9). b(10).
+!cross : b(A) & b(B) & b(C) & b(D) & b(E) & b(F) & b(G) & b(H) & b(I) & b(J) & A > 10
    <- .print(never).
+!cross <- .print(none).

// `deep(N)`: a rule of 12 literals that calls itself N deep. At 999 it runs (a solver that
// recursed natively once a literal would have overflowed the host's stack); at a million it
// goes past the rule-depth quota.
r(0).
r(N) :- N > 0 & M = N - 1 & M >= 0 & M < N & true & true & true & true & true & true & true & r(M).
+!deep(N) : r(N) <- .print(deep(N)).

// `descend`: a rule that calls itself forever, one level deeper each time.
down(N) :- down(N + 1).
+!descend : down(0) <- .print(never).

// `nest`: a goal that wraps its argument once more each time.
+!nest(T) <- !nest(s(T)).

// `double`: a list and a string that double at each step.
+!double(L, S) <- .concat(L, L, L2); .concat(S, S, S2); !double(L2, S2).
