// Annotations: sources, patterns asking for them, triggers asking for them.
weather(sun)[source(radio)].
!start.
+!start : weather(W)[source(S)] <-
    .print(W, " from ", S);
    +weather(rain);
    .findall(F, weather(F)[source(self)], Mine); .print(Mine);
    -weather(sun)[source(radio)];
    .count(weather(_), N); .print(N).
+weather(X)[source(self)] <- .print("I said ", X).
