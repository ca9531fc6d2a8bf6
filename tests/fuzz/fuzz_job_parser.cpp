// libFuzzer target: the job parser (JSON text -> Job) on arbitrary bytes. A user's bad job must end
// in a deform::Error (a message naming the file and JSON path), never a crash, a sanitizer report or
// another exception type (which the CLI would report as an internal error).
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <string>

#include "core/error.hpp"
#include "job/job.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    deform::parse_job(text, "fuzz.json", "/nonexistent-fuzz-dir");
  } catch (const deform::Error&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "non-deform exception from parse_job: %s\n", e.what());
    std::abort();
  }
  return 0;
}
