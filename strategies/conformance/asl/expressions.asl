// A relation given to .print is not evaluated: it prints as Jason prints an expression, in
// parentheses, its operator between spaces.
!start.
+!start <- .print(1 < 2, " ", 3 \== 2, " ", a = b, " ", a >= b, " ", "x" == "y");
           .stopMAS.
