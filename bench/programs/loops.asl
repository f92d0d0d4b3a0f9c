// e9. loops: a while loop builds a 40-element list with .concat, then .length, a for loop
// over .member sums it, and .nth reads two elements; the loops keep their state in beliefs
// (acc/1, i/1, s/1), since a Jason loop starts each iteration from the bindings it began with.
// Work = N rounds (each: 40 while iterations, 40 for iterations, about 170 belief updates).
// done(loops, N, T): T = N * (40 + 20540 + 0 + 1521), the sum over the rounds of the length,
// the sum of the squares below 40, the first and the last element.
!start.
+!start <- +total(0); .nano_time(T0); +t0(T0); !run(0).
+!run(R) : R < 6000 <-
    -+acc([]); -+i(0);
    while (i(I) & I < 40) { ?acc(L); .concat(L, [I * I], L2); -+acc(L2); -+i(I + 1) };
    ?acc(L);
    .length(L, N);
    -+s(0);
    for (.member(Y, L)) { ?s(S); -+s(S + Y) };
    .nth(0, L, A); .nth(39, L, B); ?s(S); ?total(T);
    -+total(T + N + S + A + B);
    !run(R + 1).
+!run(R) : total(T) & t0(T0) <- .nano_time(T1); .print(elapsed_ns(T1 - T0)); .print(done(loops, R, T)); .stopMAS.
