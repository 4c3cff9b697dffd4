#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "cli.h"

namespace omnisim::cli {

double ParseNumber(const std::string& text, const std::string& what) {
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE ||
      !std::isfinite(value)) {
    throw UsageError{what + " must be a finite number, but it is '" + text + "'"};
  }
  return value;
}

const std::string& OptionValue(const Args& args, std::size_t* i, const char* what) {
  if (*i + 1 >= args.size()) throw UsageError{args[*i] + " needs " + what};
  return args[++*i];
}

bool WantsHelp(const Args& args) {
  for (const auto& a : args) {
    if (a == "-h" || a == "--help") return true;
  }
  return false;
}

}  // namespace omnisim::cli
