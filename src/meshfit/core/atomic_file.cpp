#include "meshfit/core/atomic_file.h"

#include <atomic>
#include <fstream>
#include <unistd.h>

#include "meshfit/core/error.h"

namespace meshfit {
namespace fs = std::filesystem;

void write_path_atomically(const fs::path& path, const std::function<void(const fs::path&)>& write) {
  static std::atomic<unsigned> counter{0};
  fs::path tmp = path;
  tmp += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  auto remove_tmp = [&] {
    std::error_code ec;
    fs::remove(tmp, ec);
  };
  try {
    write(tmp);
  } catch (...) {
    remove_tmp();
    throw;
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    remove_tmp();
    throw IoError(path.string() + ": cannot move the finished file into place: " + ec.message());
  }
}

void write_file_atomically(const fs::path& path, const std::function<void(std::ostream&)>& write) {
  write_path_atomically(path, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(path.string() + ": cannot create the file");
    write(out);
    out.flush();
    if (!out) throw IoError(path.string() + ": write failed");
    out.close();
    if (!out) throw IoError(path.string() + ": write failed on close");
  });
}

void write_file_atomically(const fs::path& path, std::string_view content) {
  write_file_atomically(path, [&](std::ostream& out) { out.write(content.data(), static_cast<std::streamsize>(content.size())); });
}

}  // namespace meshfit
