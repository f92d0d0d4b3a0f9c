// .intend, .desire, .drop_intention, .succeed_goal, .fail_goal.
!start.
+!start <- !!forever; !!doomed; !check; .print(end).
+!forever <- .wait(1000); .print(unreached).
+!doomed <- .wait(1000); .print(unreached).
-!doomed <- .print("doomed failed").
+!check <-
    if (.intend(forever)) { .print("intends forever") };
    .drop_intention(forever);
    if (not .intend(forever)) { .print("forever dropped") };
    .fail_goal(doomed);
    !finish;
    .print(unreached).
+!finish <- .succeed_goal(check).
