// libFuzzer target: the YAML readers (scenario, strategy, GA settings, --set).
#include "fuzz/fuzz_entries.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  forage::fuzz::yaml_inputs(data, size);
  return 0;
}
