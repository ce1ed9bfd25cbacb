#pragma once
// The one exception type for problems with what a user sent, and one for internal failures.
#include <stdexcept>
#include <string>

namespace tpps {

/// A request or input the user can fix: carries the JSON path of the offending field
/// (e.g. "solids[0].weights.A") so CLI (exit 2) and HTTP (400/422) can point at it.
class UserError : public std::runtime_error {
 public:
  /// kind is a stable machine-readable code ("invalid_scene", "not_renderable", ...).
  UserError(std::string path, std::string message, std::string kind = "invalid_scene")
      : std::runtime_error(path.empty() ? message : path + ": " + message),
        path_(std::move(path)), message_(std::move(message)), kind_(std::move(kind)) {}
  const std::string& path() const { return path_; }
  const std::string& message() const { return message_; }
  const std::string& kind() const { return kind_; }

 private:
  std::string path_, message_, kind_;
};

/// A failure of the machinery (GL context lost, driver refused a validated shader, ...).
class InternalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tpps
