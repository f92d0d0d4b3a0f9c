// For tests/include_asl.rs.
count(0).
!start.
+!start : count(N) <- .print("hello", N); log(N + 1); wave(N).
-!start.
