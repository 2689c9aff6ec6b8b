#pragma once
// Errors that reach the user. InputError names the file, line and key of a bad case-file entry;
// (a `--set PATH` override has no line: line 0, and the message omits it).
// RunError carries a diagnosis of a run that had to stop.
#include <stdexcept>
#include <string>

namespace sg {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string key, std::string reason)
      : std::runtime_error(message(file, line, key, reason)),
        file_(std::move(file)),
        line_(line),
        key_(std::move(key)),
        reason_(std::move(reason)) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }

 private:
  static std::string message(const std::string& file, int line, const std::string& key,
                             const std::string& reason) {
    std::string m = file;
    if (line > 0 || file.rfind("--set ", 0) != 0) m.append(":").append(std::to_string(line));
    m.append(": key '").append(key).append("': ").append(reason);
    return m;
  }
  std::string file_;
  int line_;
  std::string key_;
  std::string reason_;
};

class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sg
