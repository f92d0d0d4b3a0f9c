// !!g starts a new intention; intentions take turns, one step each, and each cycle also
// handles one event.
!start.
+!start <- !!a; !!b; .print(s1); .print(s2).
+!a <- .print(a1); .print(a2); .print(a3).
+!b <- .print(b1); .print(b2); .print(b3).
