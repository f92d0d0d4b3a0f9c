// Failure goes down to the nearest goal with a failure plan; bindings the failure plan makes
// flow back to the caller, which goes on after the goal.
!start.
+!start <- !get(X); .print("got ", X).
+!get(X) <- !deeper(X).
+!deeper(_) <- .fail.
-!get(42).
