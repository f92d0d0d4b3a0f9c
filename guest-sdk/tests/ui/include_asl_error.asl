// A plan with a missing `;` between two steps.
!start.
+!start <- .print("hello") .print("world").
