// libFuzzer entry point of one target: KIRCHHOFF_FUZZ_TARGET names its body (fuzz_targets.hpp).
// A FuzzDefect (a broken contract, not a crash) aborts with its message, so libFuzzer keeps the input.
#include <cstdio>
#include <cstdlib>

#include "fuzz/fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    kirchhoff::fuzz::KIRCHHOFF_FUZZ_TARGET(data, size);
  } catch (const kirchhoff::fuzz::FuzzDefect& defect) {
    std::fprintf(stderr, "fuzz defect: %s\n", defect.what());
    std::abort();
  }
  return 0;
}
