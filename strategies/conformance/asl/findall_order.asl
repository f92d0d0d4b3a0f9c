// .findall gives solutions in belief-base order: initial beliefs as written, a belief
// added with +b first, one added with +>b last; rules after beliefs.
p(1).
p(2).
p(3).
p(X) :- q(X).
q(9).

!start.
+!start <- +p(4); +>p(0); .findall(X, p(X), L); .print(L).
