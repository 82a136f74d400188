// The crowd tracer over DDSA-ARGoS's loop functions (crowd_trace.hpp).
#include <source/DSA/DSA_loop_functions.h>

#include "crowd_trace.hpp"

using DdsaCrowdTrace = CrowdTrace<DSA_loop_functions, DSA_controller>;
REGISTER_LOOP_FUNCTIONS(DdsaCrowdTrace, "forage_ddsa_trace_loop_functions")
