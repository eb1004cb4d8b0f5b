#include "output.h"

#include <fstream>

#include "ge/core/error.h"

namespace ge::app {

void PrepareOutputDir(const std::filesystem::path& dir, const std::string& marker) {
  std::error_code ec;
  if (std::filesystem::exists(dir / marker)) {
    ThrowInputError({dir.string()}, "--out already holds a finished run (" + marker +
                                        "); choose another folder or remove it");
  }
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    ThrowInputError({dir.string()}, "--out cannot be created: " + ec.message());
  }
  // A run that died before its marker was written left a store that we start afresh.
  std::filesystem::remove(dir / "study.sqlite", ec);
  std::filesystem::remove(dir / "study.sqlite-wal", ec);
  std::filesystem::remove(dir / "study.sqlite-shm", ec);
}

void WriteFileAtomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace ge::app
