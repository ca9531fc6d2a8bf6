#pragma once
// Errors carry a user-facing message and the exit code the CLI returns (docs/DESIGN.md section 4).
// They are thrown where the problem is found and caught once, in cli/.
#include <stdexcept>
#include <string>

namespace deform {

/// Process exit codes of `deform run|precompute|anchors|solve|validate|export`.
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,     ///< the work failed (I/O error, numerical failure)
  kExitBadJob = 2,      ///< bad usage, bad job file, bad input data
  kExitFramesFailed = 3 ///< some frames failed, the others were written
};

/// Base of every error deform throws on purpose.
class Error : public std::runtime_error {
 public:
  Error(const std::string& message, int exit_code)
      : std::runtime_error(message), exit_code_(exit_code) {}
  int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

/// A bad field of a job file: prints `FILE: /json/path: message`, exit 2.
class JobError : public Error {
 public:
  JobError(const std::string& file, const std::string& json_path, const std::string& message)
      : Error(file + ": " + (json_path.empty() ? std::string() : json_path + ": ") + message,
              kExitBadJob),
        file_(file), json_path_(json_path) {}
  const std::string& file() const { return file_; }
  const std::string& json_path() const { return json_path_; }

 private:
  std::string file_, json_path_;
};

/// Bad input data (a mesh, image, cage or matrix file that cannot be used): `FILE: message`, exit 2.
class InputError : public Error {
 public:
  InputError(const std::string& file, const std::string& message)
      : Error(file.empty() ? message : file + ": " + message, kExitBadJob) {}
};

/// A failure while doing the work (cannot write, solver failed): exit 1.
class RuntimeFailure : public Error {
 public:
  explicit RuntimeFailure(const std::string& message) : Error(message, kExitFailure) {}
};

/// A broken internal contract (a caller passed sizes or values the callee documents as impossible):
/// a bug in deform, never the user's input, so exit 1 and a message that says so. Checks of what a
/// user gave throw JobError / InputError instead.
class InternalError : public Error {
 public:
  /// @param where  the function whose contract was broken, e.g. "PoissonStitcher::solve"
  InternalError(const std::string& where, const std::string& message)
      : Error("internal error in " + where + ": " + message + " (this is a bug in deform; please report it)",
              kExitFailure) {}
};

}  // namespace deform
