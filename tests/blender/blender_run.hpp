#pragma once
// Running Blender headless from tests/blender: whether it starts, and a script of this folder run in it.
#include <cstdio>
#include <filesystem>
#include <string>

#include "support/run_deform.hpp"

namespace deform_test {

/// The folder of this test's Blender scripts.
inline const std::filesystem::path kBlenderScripts = std::filesystem::path(DEFORM_SOURCE_DIR) / "tests" / "blender";

/// Empty if `blender -b --factory-startup` starts and runs Python here; else why not (printed by
/// the caller as the reason of a skip).
inline std::string blender_unavailable() {
  static const std::string why = [] {
    const CliResult r = run_shell("blender -b --factory-startup --python-expr \"import bpy; print('BPY_OK', bpy.app.version)\"");
    if (r.code == 0 && has(r.out, "BPY_OK")) return std::string();
    return "blender -b --factory-startup did not start (exit " + std::to_string(r.code) + "): " +
           r.out.substr(0, 300) + " -- install Debian's `blender` (scripts/install_deps.sh)";
  }();
  return why;
}

/// Print a skip so that it cannot be missed in ctest's output.
inline void print_skip(const std::string& test, const std::string& why) {
  std::printf("\n*** SKIPPED: %s: %s ***\n\n", test.c_str(), why.c_str());
  std::fflush(stdout);
}

/// Run tests/blender/SCRIPT in Blender with ARGS after `--`. @return the run (exit code, output)
inline CliResult run_blender_script(const std::string& script, const std::string& args) {
  return run_shell("blender -b --factory-startup --python '" + (kBlenderScripts / script).string() + "' -- " + args);
}

}  // namespace deform_test
