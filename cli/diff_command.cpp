#include <cstdio>

#include "cli/commands.hpp"
#include "core/log.hpp"
#include "diff/diff_pictures.hpp"
#include "diff/diff_verdict.hpp"

namespace deform::cli {

int diff_command(const std::string& a, const std::string& b, const DiffOptions& options) {
  DiffThresholds t;
  t.fail = options.fail;
  t.warn = options.warn;
  t.failpercent = options.failpercent;
  t.warnpercent = options.warnpercent;
  t.hardfail = options.hardfail;
  t.hardwarn = options.hardwarn;
  // An unwritable picture folder is refused before anything is compared.
  if (!options.image_dir.empty()) prepare_picture_folder(options.image_dir);
  const DiffReport report = diff_paths(a, b, t);
  // The pictures come after the verdict and never change it (nor the figures).
  std::vector<DiffPicture> pictures;
  if (!options.image_dir.empty()) pictures = write_diff_pictures(report, {options.image_dir, options.scale});
  for (const DiffPicture& p : pictures)
    if (!p.path.empty()) log_info("wrote " + p.path);
    else log_warning(p.name + ": no picture (" + p.skipped + ")");
  if (options.json) {
    nlohmann::json j = to_json(report);
    if (!options.image_dir.empty()) {
      j["pictures"] = nlohmann::json::array();
      for (const DiffPicture& p : pictures) {
        nlohmann::json e{{"name", p.name}};
        if (!p.path.empty()) e["path"] = p.path;
        else e["skipped"] = p.skipped;
        j["pictures"].push_back(e);
      }
    }
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("%s", to_text(report).c_str());
  }
  return report.exit_code();
}

}  // namespace deform::cli
