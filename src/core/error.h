#pragma once
/// skinbot's error type. Library code throws skinbot::Error with a message that names
/// the file, key, element or frame at fault and what was expected; only src/cli turns
/// it into an exit code.
#include <stdexcept>
#include <string>

namespace skinbot {

/// What kind of failure, so the CLI can pick the exit code and callers can react.
enum class ErrorKind {
  kBadInput,     ///< user input is wrong (file, key, value, mesh): exit code 2
  kIo,           ///< a file could not be read or written: exit code 2
  kNumerical,    ///< a solver failed (not converged, NaN, infeasible): exit code 2
  kInternal,     ///< a broken invariant inside skinbot: exit code 2
  kCheckFailed,  ///< a requested check failed (e.g. image diff): exit code 1
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  [[nodiscard]] ErrorKind kind() const { return kind_; }

 private:
  ErrorKind kind_;
};

/// Shorthands that read well at the throw site.
[[noreturn]] inline void throwBadInput(const std::string& m) {
  throw Error(ErrorKind::kBadInput, m);
}
[[noreturn]] inline void throwIo(const std::string& m) { throw Error(ErrorKind::kIo, m); }
[[noreturn]] inline void throwNumerical(const std::string& m) {
  throw Error(ErrorKind::kNumerical, m);
}
[[noreturn]] inline void throwInternal(const std::string& m) {
  throw Error(ErrorKind::kInternal, m);
}

}  // namespace skinbot
