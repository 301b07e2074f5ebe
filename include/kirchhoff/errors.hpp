#pragma once
/// \file
/// Errors the library raises. Bad input is an `InvalidInput` that names the offending field, so
/// that the program can print a one-line message and exit with status 2.

#include <stdexcept>
#include <string>

namespace kirchhoff {

/// Bad input, with the dotted path of the field at fault; what() is "field: message".
class InvalidInput : public std::invalid_argument {
 public:
  /// `field`: dotted path of the offending input ("rod.length", "integrals.F", "left.d1").
  InvalidInput(std::string field, const std::string& what)
      : std::invalid_argument(field + ": " + what), field_(std::move(field)) {}
  /// The dotted path of the offending input.
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

}  // namespace kirchhoff
