// e3. failure: a goal fails three levels down, by .fail or for want of an applicable plan,
// and a -!mid plan two levels up recovers it; the callers go on.
// Round R: !top -> !mid -> !low -> !deep; !deep fails when R mod 3 is 0 (.fail, error
// ia_failed) or 1 (no applicable plan, error no_applicable), and succeeds when it is 2.
// Work = N rounds.
// done(failure, N, A, F, G): A = N (!top went on after !mid every round), F = rounds
// recovered from .fail (ceil(N/3)), G = rounds recovered from no applicable plan.
!start.
+!start <- +fails(0, 0); .nano_time(T0); +t0(T0); !run(0, 0).
+!run(R, A) : R < 200000 <- !top(R, A, B); !run(R + 1, B).
+!run(R, A) : fails(F, G) & t0(T0) <- .nano_time(T1); .print(elapsed_ns(T1 - T0)); .print(done(failure, R, A, F, G)); .stopMAS.
+!top(R, A, B) <- !mid(R); B = A + 1.
+!mid(R) <- !low(R).
+!low(R) <- !deep(R).
+!deep(R) : R mod 3 == 0 <- .fail.
+!deep(R) : R mod 3 == 2.
-!mid(R)[error(ia_failed)] : fails(F, G) <- -+fails(F + 1, G).
-!mid(R)[error(no_applicable)] : fails(F, G) <- -+fails(F, G + 1).
