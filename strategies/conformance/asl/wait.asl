// .wait(ms) sleeps; .wait({+e}) waits for an event and takes its bindings; .wait({+e}, ms)
// fails when the time runs out (error(wait_timeout)); .wait({+e}, ms, T) does not, and tells
// how long it waited.
!start.
+!start <- !!listen; !!impatient; !!patient; .wait(100); .print(slept); +go(7).
+!listen <- .wait({+go(X)}); .print("heard ", X).
+!impatient <- .wait({+never}, 50).
-!impatient[error(E)] <- .print("gave up: ", E).
+!patient <- .wait({+never}, 30, T); .print("waited ", T).
