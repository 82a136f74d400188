#include "evaluators/backend.hpp"

namespace forage::evaluators {

std::unique_ptr<TrialRunner> make_trial_runner(int threads) { return std::make_unique<OpenMpTrialRunner>(threads); }

}  // namespace forage::evaluators
