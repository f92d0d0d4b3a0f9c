// e7. 200 intentions: !!w(I) starts 200 intentions that run interleaved, each counting to
// N with its own tail-recursive goal; each one that finishes adds finished(I, K) and posts
// !check, whose atomic plan reports once all 200 are there.
// Work = 200 * N plan executions of +!cnt.
// done(intentions200, L, Min, Max): L = 200 finished intentions, Min = Max = N.
!start.
+!start <- .nano_time(T0); +t0(T0); !spawn(0).
+!spawn(I) : I < 200 <- !!w(I); !spawn(I + 1).
+!spawn(I).
+!w(I) <- !cnt(I, 0).
+!cnt(I, K) : K < 35000 <- !cnt(I, K + 1).
+!cnt(I, K) <- +finished(I, K); !check.
@check[atomic] +!check : .count(finished(_, _), 200) & not reported & t0(T0) <- +reported; .nano_time(T1); .print(elapsed_ns(T1 - T0)); .findall(K, finished(_, K), L); .length(L, N); .min(L, Min); .max(L, Max); .print(done(intentions200, N, Min, Max)); .stopMAS.
+!check.
