// e4. rules over a list: length, sum, last element and membership written as Prolog-style
// rules over a 30-element list, all asked in one plan context (7 found by mem/2 at the 14th
// place, 0 not found after a full scan). The facts are ground (last/2 and the first mem/2
// clause are rules), since profeta refuses initial beliefs with variables.
// Work = N rounds (each: 5 rule queries, about 150 rule calls).
// done(rules_list, N, A): A = N * (30 + 141 + 7), the sum over the rounds of length + sum + last.
digits([3, 1, 4, 1, 5, 9, 2, 6, 5, 3, 5, 8, 9, 7, 9, 3, 2, 3, 8, 4, 6, 2, 6, 4, 3, 3, 8, 3, 2, 7]).
len([], 0).
len([_ | T], N) :- len(T, M) & N = M + 1.
sum([], 0).
sum([H | T], S) :- sum(T, M) & S = M + H.
last([X], Y) :- Y = X.
last([_ | T], X) :- last(T, X).
mem(X, [Y | _]) :- X = Y.
mem(X, [_ | T]) :- mem(X, T).
!start.
+!start <- .nano_time(T0); +t0(T0); !run(0, 0).
+!run(R, A) : R < 10000 & digits(L) & len(L, N) & sum(L, S) & last(L, X) & mem(7, L) & not mem(0, L) <- !run(R + 1, A + N + S + X).
+!run(R, A) : t0(T0) <- .nano_time(T1); .print(elapsed_ns(T1 - T0)); .print(done(rules_list, R, A)); .stopMAS.
