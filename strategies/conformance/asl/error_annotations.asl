// A -!g event says what failed: error(K) and error_msg(M).
!start.
+!start <- !a; !b; !c; !d.
+!a <- .fail.
+!b <- X = 1; X > 2.
+!c : false <- true.
-!a[error(E)] <- .print(a, " ", E).
-!b[error(E)] <- .print(b, " ", E).
-!c[error(E)] <- .print(c, " ", E).
-!d[error(E), error_msg(M)] <- .print(d, " ", E, ": ", M).
