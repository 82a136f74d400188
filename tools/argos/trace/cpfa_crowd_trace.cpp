// The crowd tracer over CPFA-ARGoS's loop functions (crowd_trace.hpp).
#include <source/CPFA/CPFA_loop_functions.h>

#include "crowd_trace.hpp"

using CpfaCrowdTrace = CrowdTrace<CPFA_loop_functions, CPFA_controller>;
REGISTER_LOOP_FUNCTIONS(CpfaCrowdTrace, "forage_crowd_trace_loop_functions")
