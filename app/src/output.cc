#include "output.h"

#include <cerrno>
#include <cstring>
#include <fstream>

#include "ge/core/error.h"

namespace ge::app {

void PrepareOutputDir(const std::filesystem::path& dir, const std::string& marker) {
  std::error_code ec;
  if (std::filesystem::exists(dir / marker, ec)) {
    ThrowInputError({dir.string()}, "--out already holds a finished run (" + marker +
                                        "); choose another folder or remove it");
  }
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir, ec)) {
    ThrowInputError({dir.string()}, "--out cannot be created: " + ec.message());
  }
  // A run that died before its marker was written left a store that we start afresh.
  std::filesystem::remove(dir / "study.sqlite", ec);
  std::filesystem::remove(dir / "study.sqlite-wal", ec);
  std::filesystem::remove(dir / "study.sqlite-shm", ec);
}

std::filesystem::path MakeOutputDir(const std::string& out) {
  std::filesystem::path dir(out);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir, ec)) {
    ThrowInputError({out}, "--out cannot be created: " + ec.message());
  }
  return dir;
}

void WriteFileAtomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    errno = 0;
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    // A full disk or a file size limit is the user's to mend; the file is left unwritten.
    if (!out) {
      const int error = errno;
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      ThrowInputError({path.string()}, std::string("cannot be written: ") +
                                           (error ? std::strerror(error) : "the write failed"));
    }
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace ge::app
