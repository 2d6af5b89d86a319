// The libFuzzer entry point of one target; TAKO_FUZZ_TARGET names its function.
#include "FuzzTargets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return tako::fuzz::TAKO_FUZZ_TARGET(data, size);
}
