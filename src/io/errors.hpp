#pragma once
#include <stdexcept>
#include <string>

namespace hexmpc::io {

/// Bad input: names the file, the JSON path and what was expected, e.g.
/// "case4.json: /cost/state_weights: expected 13 numbers, got 12".
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string path, std::string message)
      : std::runtime_error(compose(file, path, message)),
        file_(std::move(file)), path_(std::move(path)), message_(std::move(message)) {}
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  const std::string& message() const { return message_; }

 private:
  static std::string compose(const std::string& f, const std::string& p, const std::string& m) {
    std::string s = f;
    if (!p.empty()) s += (s.empty() ? "" : ": ") + p;
    return s.empty() ? m : s + ": " + m;
  }
  std::string file_, path_, message_;
};

/// An output file or directory could not be written.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace hexmpc::io
