// ?g looks at the beliefs first, then +?g plans; with neither it fails.
at(door).
!start.
+!start <- ?at(P); .print(P); ?where(W); .print(W); ?nowhere(N); .print(N).
+?where(kitchen).
-!start[error(E)] <- .print("failed: ", E).
