// SPDX-License-Identifier: BSD-3-Clause
// What the checks of a run's inputs (dataset, calibration, config) found before the first frame:
// each finding one line naming the file and the field, an error or a warning. Some errors are
// "forcible": a user can have a reason for them, and `--force` turns them into warnings.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace vkvio {

struct InputFinding {
  enum class Level { Warning, Error };
  Level level = Level::Error;
  bool forcible = false;  ///< an error that --force turns into a warning
  std::string message;    ///< one line: file, field, the numbers, what happens
};

class InputFindings {
 public:
  void error(std::string message) { items_.push_back({InputFinding::Level::Error, false, std::move(message)}); }
  /// An error a user can have a reason for (e.g. a principal point outside the image of a crop).
  void forcible_error(std::string message) { items_.push_back({InputFinding::Level::Error, true, std::move(message)}); }
  void warning(std::string message) { items_.push_back({InputFinding::Level::Warning, false, std::move(message)}); }
  void append(const InputFindings& other) { items_.insert(items_.end(), other.items_.begin(), other.items_.end()); }

  [[nodiscard]] const std::vector<InputFinding>& items() const { return items_; }
  [[nodiscard]] bool empty() const { return items_.empty(); }
  /// The messages of the errors left after `force` (forcible errors then count as warnings).
  [[nodiscard]] std::vector<std::string> errors(bool force = false) const { return select(true, force); }
  /// The messages of the warnings, with the forcible errors when `force`, marked as forced.
  [[nodiscard]] std::vector<std::string> warnings(bool force = false) const { return select(false, force); }

 private:
  [[nodiscard]] std::vector<std::string> select(bool want_errors, bool force) const {
    std::vector<std::string> out;
    for (const InputFinding& f : items_) {
      const bool is_error = f.level == InputFinding::Level::Error && !(force && f.forcible);
      if (is_error != want_errors) continue;
      out.push_back(f.level == InputFinding::Level::Error && !is_error ? f.message + " (accepted: --force)"
                                                                       : f.message);
    }
    return out;
  }

  std::vector<InputFinding> items_;
};

}  // namespace vkvio
