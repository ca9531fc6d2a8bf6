// libFuzzer target: one of deform's file readers (DEFORM_FUZZ_FORMAT: obj, off, ply, dmat, tgf) on
// arbitrary bytes. The readers take paths, so each input is written to a per-process file in
// /dev/shm (or $TMPDIR) with the format's extension. Bad files must end in a deform::Error; a crash,
// a sanitizer report or another exception type is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/error.hpp"
#include "mesh/dmat_io.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/tgf_io.hpp"

namespace {
std::string scratch_path() {
  const char* dir = std::getenv("DEFORM_FUZZ_TMP");
  std::string d = dir ? dir : (access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp");
  return d + "/deform-fuzz-" + std::to_string(getpid()) + "." + DEFORM_FUZZ_FORMAT;
}

void read_one(const std::string& path) {
  const std::string format = DEFORM_FUZZ_FORMAT;
  if (format == "dmat") {
    deform::read_dmat(path);
  } else if (format == "tgf") {
    deform::read_tgf(path);
  } else {
    deform::read_mesh(path);
    deform::MeshReadOptions unchecked;  // diff's path: no checks, every mesh read as it is
    unchecked.check = false;
    deform::read_mesh(path, unchecked);
    deform::MeshReadOptions repair;
    repair.repair = true;
    deform::read_mesh(path, repair);
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = scratch_path();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size) std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    read_one(path);
  } catch (const deform::Error&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "non-deform exception from the %s reader: %s\n", DEFORM_FUZZ_FORMAT, e.what());
    std::abort();
  }
  return 0;
}
