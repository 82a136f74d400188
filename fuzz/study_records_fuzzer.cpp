// libFuzzer target: the readers of the study's records (forage reproduce).
#include "fuzz/fuzz_entries.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  forage::fuzz::study_records(data, size);
  return 0;
}
