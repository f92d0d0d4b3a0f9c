// e1. findall over rules: 300 facts item(K, W) with W = 7*K mod 100, and Prolog-style rules
// over them (heavy/1, light/1, pick/1 through heavy/1); each round collects heavy/1 with
// .findall, counts light/1 and pick/1 with .count, and walks the list found with a
// recursive plan that sums it.
// Work = N rounds (each: 900 rule tries, a 150-step walk); setup excluded from elapsed_ns.
// done(findall_rules, N, S): S = N * (23025 + 150 + 150 + 75), the sum over the rounds of
// (sum of the heavy K) + (number of heavy K) + (number of light K) + (number of even heavy K).
heavy(K) :- item(K, W) & W >= 50.
light(K) :- item(K, W) & W < 50.
pick(K) :- heavy(K) & K mod 2 == 0.
!start.
+!start <- !mk(0); .nano_time(T0); +t0(T0); !run(0, 0).
+!mk(K) : K < 300 <- +item(K, (7 * K) mod 0); !mk(K + 1).
+!mk(K).
+!run(R, S) : R < 3000 <- .findall(K, heavy(K), L); .count(light(_), C); .count(pick(_), P); !walk(L, 0, W); .length(L, N); !run(R + 1, S + W + N + C + P).
+!run(R, S) : t0(T0) <- .nano_time(T1); .print(elapsed_ns(T1 - T0)); .print(done(findall_rules, R, S)); .stopMAS.
+!walk([K | T], A, W) <- !walk(T, A + K, W).
+!walk([], A, W) <- W = A.
