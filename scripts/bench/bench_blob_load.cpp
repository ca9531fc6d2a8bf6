// Loading a warm stage-cache entry (issue 10: per-task overhead). A 150 MB coordinate entry (62,721
// points x 150 cage vertices, complex double, the 2048 x 2048 Cauchy-Green job's K) is loaded, with
// the file in the page cache, by:
//   copy     the former path: read the file into a string, copy it into the blob's entries, copy the
//            entry into a matrix (three copies, each into freshly faulted pages)
//   map      Blob::load_file: mmap with MAP_POPULATE, checksum pass over the mapping, views
// and the parts of the mapped path apart, to see whether the checksum or the page faults dominate:
//   fault    mmap without MAP_POPULATE, touch one byte per 4 KB page (minor faults only)
//   populate mmap with MAP_POPULATE, nothing read
//   checksum hash_bytes over an already mapped, already faulted file (the pure checksum pass)
// Prints a markdown table of medians over 7 runs.   Usage: bench_blob_load [MB]
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/blob.hpp"
#include "core/content_hash.hpp"

using namespace deform;

namespace {
double median_ms(const std::function<void()>& f, int runs = 7) {
  std::vector<double> t;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}
volatile uint64_t sink;
}  // namespace

int main(int argc, char** argv) {
  const double mb = argc > 1 ? std::atof(argv[1]) : 150.5;
  const Eigen::Index n = 150, m = static_cast<Eigen::Index>(mb * 1e6 / (16.0 * n));
  Eigen::MatrixXcd K = Eigen::MatrixXcd::Random(m, n);
  Blob b;
  b.put("K", K);
  const std::string file = (std::filesystem::temp_directory_path() / "deform-bench-blob.deformcache").string();
  write_text_atomic(file, b.serialize());
  const size_t size = std::filesystem::file_size(file);
  { std::string warm = read_file_bytes(file); sink = warm.size(); }  // into the page cache

  const double copy = median_ms([&] {
    const std::string bytes = read_file_bytes(file);
    Blob r;
    r.deserialize(bytes);  // (one aligned copy now; the former format made one per entry)
    Eigen::MatrixXcd k = r.get_cd("K");
    sink = static_cast<uint64_t>(k.size());
  });
  const double map = median_ms([&] {
    Blob r;
    if (r.load_file(file) != BlobLoad::kOk) std::abort();
    sink = static_cast<uint64_t>(r.view<Eigen::MatrixXcd>("K").size());
  });
  auto with_map = [&](int flags, const std::function<void(const char*)>& body) {
    const int fd = ::open(file.c_str(), O_RDONLY);
    void* p = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | flags, fd, 0);
    ::close(fd);
    if (p == MAP_FAILED) std::abort();
    body(static_cast<const char*>(p));
    ::munmap(p, size);
  };
  const double fault = median_ms([&] {
    with_map(0, [&](const char* p) {
      uint64_t s = 0;
      for (size_t i = 0; i < size; i += 4096) s += static_cast<unsigned char>(p[i]);
      sink = s;
    });
  });
  const double populate = median_ms([&] { with_map(MAP_POPULATE, [](const char*) {}); });
  double checksum = 0;
  with_map(MAP_POPULATE, [&](const char* p) { checksum = median_ms([&] { sink = hash_bytes(p, size - 8); }); });
  std::filesystem::remove(file);
  std::printf("| load of a %.0f MB entry (warm page cache) | median ms |\n|---|---|\n", size / 1e6);
  std::printf("| copy: read + deserialize + matrix copy (former path) | %.1f |\n", copy);
  std::printf("| map: Blob::load_file (mmap + MAP_POPULATE + checksum) + view | %.1f |\n", map);
  std::printf("| part: page faults alone (mmap, one touch per 4 KB page) | %.1f |\n", fault);
  std::printf("| part: MAP_POPULATE alone | %.1f |\n", populate);
  std::printf("| part: checksum pass alone (mapped, faulted) | %.1f (%.1f GB/s) |\n", checksum, size / checksum / 1e6);
  return 0;
}
