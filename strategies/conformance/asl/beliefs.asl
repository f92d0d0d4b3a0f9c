// -+b replaces, +>b adds last, +b adds first, -b removes.
c(1).
c(2).
!start.
+!start <- -+c(5); .findall(X, c(X), A); .print(A);
           +>c(9); +c(0); .findall(X, c(X), B); .print(B);
           -c(2); .findall(X, c(X), D); .print(D).
