// libFuzzer target: the case-file parser must either accept a case or throw InputError, for any
// bytes. Any other exception, a crash or a sanitizer report is a bug.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "sandglass/core/error.hpp"
#include "sandglass/run/load_case.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // a small particle budget keeps each execution fast; the limit itself is tested elsewhere
    (void)sg::load_case_text(text, "fuzz.yaml", "/nonexistent", 2000);
  } catch (const sg::InputError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "non-InputError exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}
