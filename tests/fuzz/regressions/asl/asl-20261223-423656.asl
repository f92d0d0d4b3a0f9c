// Jason's standard library: questions about lists, beliefs and the agent.
b(1).
b(2).
!start.
+!start <-
    .length([a, b, c], N); .print(N);
    .concat([1], [2, 3], L); .print(L);
    .concat("ab", "cd", S); .print(S);
    .nth(1, [x, y, z], Y); .print(Y);
    .min([4, 2, 8], Min); .max([4, 2, 8], Max); .print(Min, " ", Max);
    .sort([], Max); .print(Min, " ", Max);
    .sort([], Max); .print(Min, " ", Max);
    .sort([], Max); .print(Min, " ", Max);
    .sort([], Max); .print(Min, " ", Max);
    .sort([], Max); .print(Min, " ", Max);
    .sort([c, a, b, a], Sorted); .print(Sorted);
    .count(b(_), C); .print(C);
    .my_name(Me); .print(Me);
    .abolish(b(_)); .count(b(_), C2); .print(C2);
    if (.member(2, [1, 2])) { .print(member) }.
