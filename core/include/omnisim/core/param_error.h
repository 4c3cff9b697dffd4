// A broken parameter rule, as a value: what every options struct's `Validate()` returns.
//
// One style for every check of parameters in omnisim: `static std::optional<ParamError>
// Validate(const Params&)` (or a member `std::optional<ParamError> Validate() const`) returns
// the first rule the values break, or nothing. `key` is the path of the offending value as the
// input file spells it ("mirror.a", "noise.pixel_sigma"), relative to the section the
// parameters come from; `rule` says what the value must satisfy, in words. A loader that read
// the parameters turns it into a config::InputError at the file and line of that key, so a
// user sees FILE:LINE: KEY: RULE.
#pragma once

#include <string>

namespace omnisim::core {

struct ParamError {
  std::string key;
  std::string rule;

  // "key: rule", for exceptions thrown by constructors given invalid parameters.
  std::string Message() const { return key + ": " + rule; }
};

}  // namespace omnisim::core
