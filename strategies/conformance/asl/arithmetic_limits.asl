// Arithmetic at its limits, as Jason computes it (in doubles) and shows it (Java's
// Double.toString, whole numbers within a long as integers): a division by zero is infinite or
// not a number, so is `mod 0`, and a power past the largest double is infinite.
!start.
+!start <- .print(7 / 0, " ", -7 / 0, " ", 0 / 0);
           .print(7 mod 0, " ", 2 ** 100000, " ", 0 - 2 ** 100000);
           .print(9223372036854775807 + 1, " ", 2 ** 62, " ", 2 ** 64, " ", 1.0e16);
           .print(12345678.5, " ", 0.0001, " ", 0.00001, " ", 123456789012.5, " ", 1.5e300);
           .print(0.001, " ", 9999999.5, " ", 10000000.5, " ", 1 / 3, " ", -1.0e19, " ", 0 - 0.0);
           .stopMAS.
