// While an atomic plan runs, no other intention advances.
!start.
+!start <- !!a; !!b.
@long[atomic] +!a <- .print(a1); .print(a2); .print(a3).
+!b <- .print(b1); .print(b2).
