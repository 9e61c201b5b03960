# The actor's progress on one root task, published on every change.
# The RunTask goal id (hex), empty for a root started by an event.
string goal_id
# The root task's index in the actor's run.
uint32 root
string task
# "queued", "running", "paused", "succeeded", "failed" or "cancelled".
string state
# The refinement stack, outermost first.
string[] stack
string last_command
string last_outcome
float64 utility_so_far
# The actor's clock (robot seconds since the actor started).
float64 time
