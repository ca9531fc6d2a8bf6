// Rig import and animation sampling (issue 16: "importing and sampling 1,000 frames of a 54-bone
// animation takes under 0.2 s"): read_rig of Debian's X/BCN_Epileptic.X (3 meshes, 54 bones) and
// sample_rig_frames at 1,000 times spread over its animation (bone transforms and unwrapped relative
// rotation vectors). Prints the medians over 7 runs of import, sampling and both together (wall),
// and of the process CPU time of both (one thread: the shared machine's load disturbs it less).
//   Usage: bench_rig [FILE] [FRAMES]
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_clock.hpp"
#include "rig/rig_asset.hpp"
#include "rig/rig_pose.hpp"

using namespace deform;

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : "/usr/share/assimp/models/X/BCN_Epileptic.X";
  const int frames = argc > 2 ? std::atoi(argv[2]) : 1000;
  std::vector<double> imp, smp, all, cpu;
  size_t checksum = 0;
  for (int run = 0; run < 7; ++run) {
    const double c0 = bench::cpu_now();
    const double t0 = bench::now();
    const RigAsset a = read_rig(path);
    const double t1 = bench::now();
    const RigAnimation& an = a.animations.at(0);
    std::vector<double> times(static_cast<size_t>(frames));
    for (int i = 0; i < frames; ++i) times[static_cast<size_t>(i)] = an.duration_seconds() * i / std::max(frames - 1, 1);
    const RigFrames f = sample_rig_frames(a, an, times);
    const double t2 = bench::now();
    checksum += f.transforms.size() * static_cast<size_t>(a.bone_count());
    imp.push_back(t1 - t0), smp.push_back(t2 - t1), all.push_back(t2 - t0), cpu.push_back(bench::cpu_now() - c0);
  }
  std::printf("| %s, %d frames | import %.1f ms | sampling %.1f ms | total %.1f ms wall, %.1f ms CPU | (%zu transforms) |\n",
              path.c_str(), frames, 1e3 * bench::median(imp), 1e3 * bench::median(smp), 1e3 * bench::median(all),
              1e3 * bench::median(cpu), checksum / 7);
  return 0;
}
