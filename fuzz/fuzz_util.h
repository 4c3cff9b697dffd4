// Shared by the libFuzzer harnesses (fuzz/README.md): the input as a temporary regular file,
// for loaders that take a path, and the rule every harness checks.
//
// A loader may refuse its input only with config::InputError (the program's exit 2, "bad
// input"); any other exception, a crash, a hang, a sanitizer report or running out of memory
// is a finding. An exception other than InputError escapes the harness, and libFuzzer reports
// it as a crash ("deadly signal" from std::terminate), with the input that caused it.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace omnisim::fuzz {

// A file in $TMPDIR (or /tmp), named once per process and rewritten for every input; `suffix`
// keeps the loaders' name rules happy (".yaml").
class TempFile {
 public:
  explicit TempFile(const char* suffix) {
    const char* dir = std::getenv("TMPDIR");
    path_ = std::string(dir && *dir ? dir : "/tmp") + "/omnisim-fuzz-" +
            std::to_string(static_cast<long>(getpid())) + suffix;
  }
  ~TempFile() { std::remove(path_.c_str()); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;

  // Writes data into the file (replacing it) and returns its path.
  const std::string& Write(const std::uint8_t* data, std::size_t size) {
    std::FILE* f = std::fopen(path_.c_str(), "wb");
    if (!f) std::abort();
    if (size && std::fwrite(data, 1, size, f) != size) std::abort();
    if (std::fclose(f) != 0) std::abort();
    return path_;
  }

 private:
  std::string path_;
};

}  // namespace omnisim::fuzz
