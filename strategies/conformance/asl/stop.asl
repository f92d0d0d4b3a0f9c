// .stopMAS ends the run at once.
!start.
+!start <- !!other; .print(one); .stopMAS; .print(unreached).
+!other <- .wait(10); .print(unreached).
