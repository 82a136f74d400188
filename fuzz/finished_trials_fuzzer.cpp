// libFuzzer target: the finished-trials reader (forage compare --resume).
#include "fuzz/fuzz_entries.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  forage::fuzz::finished_trials(data, size);
  return 0;
}
