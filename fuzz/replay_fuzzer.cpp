// libFuzzer target: the replay reader (forage view, render).
#include "fuzz/fuzz_entries.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  forage::fuzz::replay(data, size);
  return 0;
}
