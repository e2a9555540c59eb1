// Errors vpbench reports to users. InputError means "the input is wrong" and maps
// to exit status 2 (docs/cli.md); everything else is an internal failure.
#pragma once
#include <stdexcept>
#include <string>

namespace vp {

class InputError : public std::runtime_error {
 public:
  // file: path of the offending input ("" when not a file, e.g. a CLI option);
  // position: "line 12", "byte 345", "" when the whole file is at fault.
  InputError(std::string file, std::string position, std::string reason);
  const std::string& file() const { return file_; }
  const std::string& position() const { return position_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_, position_, reason_;
};

// Exit statuses of the vpbench command (documented in docs/cli.md).
enum ExitCode : int {
  kExitOk = 0,
  kExitFailed = 1,    // the command ran but its check failed (e.g. verify)
  kExitBadInput = 2,  // bad input file, option or value
  kExitInternal = 3,  // a bug or an environment failure
};

}  // namespace vp
