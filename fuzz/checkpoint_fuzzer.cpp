// libFuzzer target: the checkpoint reader.
#include "fuzz/fuzz_entries.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  forage::fuzz::checkpoint(data, size);
  return 0;
}
