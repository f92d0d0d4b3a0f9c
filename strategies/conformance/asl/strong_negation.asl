// ~p is its own belief, with its own events.
~raining.
!start.
+!start : ~raining & not raining <- .print(dry); -~raining; +raining.
-~raining <- .print("no longer not raining").
+raining <- .print(wet).
