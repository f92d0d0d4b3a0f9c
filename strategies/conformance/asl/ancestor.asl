// Rules with recursion, used in a context, a test goal and .findall.
parent(tom, bob).
parent(bob, ann).
parent(ann, joe).
ancestor(X, Y) :- parent(X, Y).
ancestor(X, Y) :- parent(X, Z) & ancestor(Z, Y).

!start.
+!start : ancestor(tom, joe) & not ancestor(joe, tom) <-
    ?ancestor(bob, A); .print(first, " ", A);
    .findall(D, ancestor(tom, D), L); .print(L).
