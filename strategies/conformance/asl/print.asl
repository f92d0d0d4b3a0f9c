// .print and .println: the arguments one after the other, strings without their quotes
// (but quoted inside terms), whole numbers without a fraction.
!start.
+!start <- .print("x = ", 1 + 1, ", half = ", 1 / 2, ", ", f("s", 2.0), " ", [a, "b"]);
           .println("done").
