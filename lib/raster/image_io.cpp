// Loading the image I/O plugin (image_io.hpp).
#include "raster/image_io.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>

#include "core/error.hpp"

namespace deform {

std::vector<std::string> image_io_plugin_candidates() {
  static const char* kName = "libdeform_image_io.so";
  std::vector<std::string> c;
  if (const char* env = std::getenv("DEFORM_IMAGE_IO"); env && *env) return {env};  // the one place asked for
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) c.push_back((exe.parent_path() / kName).string());
#ifdef DEFORM_IMAGE_IO_BUILD_PATH
  // Executables built outside the build folder's top (benchmarks, fuzzers) find it where it was built.
  c.push_back(DEFORM_IMAGE_IO_BUILD_PATH);
#endif
  return c;
}

namespace {

const ImageIoPlugin* open_plugin(std::string& tried) {
  for (const std::string& path : image_io_plugin_candidates()) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      tried += "\n  " + path + ": not found";
      continue;
    }
    // RTLD_LOCAL: OpenImageIO's symbols stay the plugin's; the handle is kept for the process.
    void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) {
      const char* e = dlerror();
      tried += "\n  " + path + ": " + (e ? e : "cannot be loaded");
      continue;
    }
    using Entry = const ImageIoPlugin* (*)();
    const auto entry = reinterpret_cast<Entry>(dlsym(h, "deform_image_io_plugin"));
    const ImageIoPlugin* p = entry ? entry() : nullptr;
    if (p && p->version == kImageIoPluginVersion) return p;
    tried += "\n  " + path + (p ? ": plugin version " + std::to_string(p->version) + ", this deform needs " +
                                      std::to_string(kImageIoPluginVersion)
                                : std::string(": no deform_image_io_plugin entry"));
    dlclose(h);
  }
  return nullptr;
}

}  // namespace

const ImageIoPlugin& image_io_plugin() {
  static std::once_flag once;
  static const ImageIoPlugin* plugin = nullptr;
  static std::string tried;
  std::call_once(once, [] { plugin = open_plugin(tried); });
  if (!plugin)
    throw RuntimeFailure("cannot load the image I/O plugin libdeform_image_io.so (OpenImageIO), needed to read or "
                         "write images; install it beside the deform executable or name it in DEFORM_IMAGE_IO. "
                         "Tried:" + tried);
  return *plugin;
}

}  // namespace deform
