// Lists with a tail: take lists apart and build them.
!start.
+!start <- !sum([1, 2, 3, 4], 0); L = [0 | [1, 2]]; .print(L); [H | T] = L; .print(H, " ", T).
+!sum([], S) <- .print(sum(S)).
+!sum([H | T], S) <- !sum(T, S + H).
