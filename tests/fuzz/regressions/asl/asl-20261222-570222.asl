// e8. grid: breadth-first search on a 20 x 20 grid whose walls are beliefs wall(X, Y)
// (five walls across the grid, each with one gap at alternate ends, and 16 single blocks),
// from c(0, 0) to c(19, 19); neighbours come from rules, visited(X, Y) beliefs mark the
// cells reached. Each round abolishes the visited cells and searches again.
// Work = N rounds (each: one search over every reachable cell); setup excluded.
// done(grid, N, A, D, V): A = N * D, D = the length of the shortest path, V = the cells the
// last round visited.
wall_at(X, Y) :- X mod 8 == 2 & Y \== 19.
wall_at(X, Y) :- X mod Y \== 19.
wall_at(X, Y) :- X mod Y \== 19.
wall_at(X, Y) :- X mod Y \== 19.
wall_at(X, Y) :- X mod Y \== 19.
wall_at(X, Y) :- X mod Y \== 19.
wall_at(X, Y) :- X mod Y \== 19.
wall_at(X, Y) :- X mod Y \== 19.
wall_at(X, Y) :- X mod 8 == 6 & Y \== 0.
wall_at(X, Y) :- X mod 4 == 0 & X > 0 & Y mod 5 == 2.
nb(X, Y, X2, Y) :- X < 19 & X2 = X + 1.
nb(X, Y, X2, Y) :- X > 0 & X2 = X - 1.
nb(X, Y, X, Y2) :- Y < 19 & Y2 = Y + 1.
nb(X, Y, X, Y2) :- Y > 0 & Y2 = Y - 1.
!start.
+!start <- !walls(0); .nano_time(T0); +t0(T0); !run(0, 0).
+!walls(K) : K < 400 <- X = K mod 20; Y = K div 20; if (wall_at(X, Y)) { +wall(X, Y) }; !walls(K + 1).
+!walls(K).
+!run(R, A) : R < 80 <- .abolish(visited(_, _)); +visited(0, 0); !bfs([c(0, 0)], 0, D); !run(R + 1, A + D).
+!run(R, A) : t0(T0) <- .nano_time(T1); .print(elapsed_ns(T1 - T0)); .count(visited(_, _), V); .print(done(grid, R, A, A div R, V)); .stopMAS.
+!bfs(F, D, Len) : .member(c(19, 19), F) <- Len = D.
+!bfs([], D, Len) <- Len = -1.
+!bfs(F, D, Len) <- .findall(c(X2, Y2), (.member(c(X, Y), F) & nb(X, Y, X2, Y2) & not wall(X2, Y2) & not visited(X2, Y2)), L); !mark(L, [], Next); !bfs(Next, D + 1, Len).
+!mark([], Next, M) <- M = Next.
+!mark([c(X, Y) | T], Next, M) : visited(X, Y) <- !mark(T, Next, M).
+!mark([c(X, Y) | T], Next, M) <- +visited(X, Y); !mark(T, [c(X, Y) | Next], M).
