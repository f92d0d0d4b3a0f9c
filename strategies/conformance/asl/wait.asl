// .wait(ms) sleeps; .wait({+e}) waits for an event and takes its bindings; .wait({+e}, ms)
// fails when the time runs out.
!start.
+!start <- !!listen; !!impatient; .wait(100); .print(slept); +go(7).
+!listen <- .wait({+go(X)}); .print("heard ", X).
+!impatient <- .wait({+never}, 50).
-!impatient <- .print("gave up").
