#include <cerrno>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "cli.h"
#include "omnisim/config/input_error.h"
#include "omnisim/runner/outputs.h"

namespace omnisim::cli {

int RunWithExitCodes(const std::string& command, const std::function<int(const Args&)>& run, const Args& args,
                     const char* usage) {
  const char* name = command.c_str();
  try {
    return run(args);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "omnisim %s: %s\n\n%s", name, e.message.c_str(), usage);
    return kBadInput;
  } catch (const config::InputError& e) {
    std::fprintf(stderr, "omnisim %s: error: %s\n", name, e.what());
    return kBadInput;
  } catch (const runner::OutputWriteError& e) {
    std::fprintf(stderr, "omnisim %s: error: %s; the output was not written\n", name, e.what());
    return kOutputError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "omnisim %s: internal error: %s\n", name, e.what());
    return kInternalError;
  }
}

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

void CheckOutputFile(const std::string& path, const std::string& option) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(path, ec);
  if (ec || !fs::exists(status)) return;
  if (fs::is_directory(status)) {
    throw config::InputError(path, 0, option, "is an existing folder: name a file to write (a new one, or one to replace)");
  }
  if (!fs::is_regular_file(status)) {
    throw config::InputError(path, 0, option, "exists and is not a regular file (a link, a device, a FIFO or a socket): name a file to write");
  }
}

bool WantsHelp(const Args& args) {
  for (const auto& a : args) {
    if (a == "-h" || a == "--help") return true;
  }
  return false;
}

}  // namespace omnisim::cli
