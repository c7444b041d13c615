#pragma once
// One error seam (see docs/errors.md): core/ throws these on caller mistakes, with what was expected
// and what was given; server/ turns each class into one gRPC status code in one place.

#include <stdexcept>
#include <string>

namespace synergos {

/// A caller-supplied value is malformed: NaN, wrong size, out of range, unparsable file.
/// `field()` names the offending input (a request field, a file:line, a joint name).
class InvalidArgument : public std::invalid_argument {
 public:
  InvalidArgument(std::string field, const std::string& message)
      : std::invalid_argument(field.empty() ? message : field + ": " + message),
        field_(std::move(field)) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

/// A name (group, joint, link, object, model, file) that does not exist.
class NotFound : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The input is well-formed but the state of the world forbids the operation
/// (start in collision, model learned on another robot description).
class FailedPrecondition : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace synergos
