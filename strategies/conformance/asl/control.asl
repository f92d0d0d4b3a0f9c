// if / elif / else, while, for.
n(0).
!start.
+!start <-
    if (3 < 2) { .print(first) } elif (n(0)) { .print(second) } else { .print(third) };
    while (n(I) & I < 3) { .print(I); -+n(I + 1) };
    for (.member(X, [a, b, c])) { .print(X) };
    .print(end).
