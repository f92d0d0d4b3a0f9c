// Every construct of the Jason dialect the parser reads, once at least.
/* A block comment
   over several lines. */

// Initial beliefs: ground, possibly annotated, strongly negated, quoted.
corns(0).
at(home)[source(self), certainty(0.9)].
~door_open.
name('Big Robot', "say \"hi\"\n\ttab").
limits([1, 2.5, -3], [a | [b, c]]).
big(1e3, 7E-2).

// Rules.
parent(tom, bob).
ancestor(X, Y) :- parent(X, Y).
ancestor(X, Z) :- parent(X, Y) & ancestor(Y, Z).
lonely(X) :- person(X) & not friend(X, _) & not (busy(X) & tired(X)).
either(X) :- (red(X) | blue(X) & X \== sky) & true.
arith(X, Y) :- Y = X * 2 + 1 - X / 3 div 2 mod 5 ** 2 & Y >= -X & Y <= 10 & Y < 11 & Y > -1.5.
unpack(T, L) :- T =.. L & X == 1 & (not X = 2).

// Initial goals.
!start.
!go(home, 3).

// Plans: labels, annotations, every trigger.
@first[atomic, priority(2)] +!start : corns(N) & N < 3 <- !go(home, N + 1); !!spawn; ?at(P); +at(P).
@second +!start <- true.
+!go(P, N) : not at(P) | N == 0 <- move(P); -+at(P); +>log(N); +<log(N); -log(_).
-!go(P, _)[error(no_applicable), error_msg(M)] <- .print("failed: ", M); .fail.
+?at(P) <- ?where(P).
-?at(_) <- .print("no position").
+corns(N)[source(percept)] : N > 5 & .count(corn(_), 3) <- .drop_intention; stop.
-corns(_).
+~door_open <- .print(closed).
-~door_open : true.
+!spawn.

// Bodies: internal actions, relations, conditionals and loops.
+!loop(N) <- X = N + 1; X > 0; .wait(100); .wait({+ready}, 500);
    if (X > 10) { .print(big) } elif (X > 5 & not small) { .print(medium); +seen(X) } else { .print(small) };
    while (counter(C) & C < 10) { -+counter(C + 1) };
    for (.member(Y, [1, 2, 3])) { .print(Y); !work(Y) };
    .findall(K, finished(_, K) & K > 1, L);
    .findall(K, finished(_, K) | failed(K), L2);
    .wait({-!go(_, _)}, 10); .wait({+?at(_)}, 1); .wait({-?at(_)}, 1); .wait({-b}, 1); .wait({+!g}, 1);
    unify_step(L, L2); Z = [H | T]; Z = [f(H)[a] | _]; Y2 = -(X + 1); !done(-X, - 2, 3 - -4).
+!empty_blocks <- if (a) { } else { } while (b) { }; .stopMAS.
+!'Quoted Goal'('A b') <- 'Quoted Action'(1).
