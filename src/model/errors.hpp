#pragma once
// Typed errors of the core. Only app/ turns them into messages on stderr and exit codes.
#include <stdexcept>
#include <string>

namespace hexmpc {

/// A parameter that fails validation. `field` is a JSON-pointer-like path relative to the object
/// being validated (e.g. "/inertia"); the io layer prefixes it with the section's path.
class ParameterError : public std::invalid_argument {
 public:
  ParameterError(std::string field, const std::string& what)
      : std::invalid_argument(what), field_(std::move(field)) {}
  const std::string& field() const noexcept { return field_; }

 private:
  std::string field_;
};

}  // namespace hexmpc
