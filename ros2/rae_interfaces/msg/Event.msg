# A domain event, generic: an event task of the domain (its name and JSON
# arguments; empty task for observations only) and the observations that
# come with it (a JSON array of the domain's observations).
string task
string args_json
string observations_json
