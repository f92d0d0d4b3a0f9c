// A failure plan that fails: nothing handles that, not even -!a below it; the intention is
// dropped with a warning.
!a.
+!a <- !b; .print(unreached).
+!b <- .fail.
-!b <- .print("b failed"); .fail.
-!a <- .print("a recovered").
