# The emergency stop was engaged (true) or released (false).
bool engaged
# Who or what reports it (a button, a safety scanner, an operator).
string source
