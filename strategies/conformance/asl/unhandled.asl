// A failure no goal has a failure plan for: the intention is dropped, and stderr says so as
// Jason does; other intentions go on.
!start.
!other.
+!start <- !a; .print(unreached).
+!a <- .fail.
+!other <- .print("still here").
