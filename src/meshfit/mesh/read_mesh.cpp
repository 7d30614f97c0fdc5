#include "meshfit/mesh/read_mesh.h"

#include <cerrno>
#include <cstring>
#include <limits>
#include <memory>
#include <string>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "meshfit/core/error.h"
#include "meshfit/mesh/detail/mesh_readers.h"

namespace meshfit {
namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  for (char& c : s) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return s;
}

// The whole file in memory, read (not mapped: a mapped file that another process truncates would
// end the reader with SIGBUS). Regular files are read into one buffer of their size, which grows if
// the file does; whatever the file holds when the reading ends is what is parsed.
class FileData {
 public:
  explicit FileData(const fs::path& path) : name_(path.string()) {
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (status.type() == fs::file_type::not_found) throw IoError(name_ + ": no such file");
    if (ec) throw IoError(name_ + ": cannot read: " + ec.message());
    if (status.type() == fs::file_type::directory) throw IoError(name_ + ": is a directory, not a mesh file");
    // Devices (/dev/zero) would never end; pipes are fine.
    if (status.type() != fs::file_type::regular && status.type() != fs::file_type::fifo) {
      throw IoError(name_ + ": is not a regular file");
    }

    fd_ = ::open(name_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) throw IoError(name_ + ": cannot open: " + std::strerror(errno));
    struct stat st {};
    std::size_t expected = 1 << 16;
    if (::fstat(fd_, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) expected = static_cast<std::size_t>(st.st_size);
    // One byte more than expected, so that a file of the expected size ends with a read of 0 bytes.
    capacity_ = expected + 1;
    data_ = std::make_unique_for_overwrite<char[]>(capacity_);
    for (;;) {
      if (size_ == capacity_) grow();
      const ssize_t n = ::read(fd_, data_.get() + size_, capacity_ - size_);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw IoError(name_ + ": read failed: " + std::strerror(errno));
      if (n == 0) break;
      size_ += static_cast<std::size_t>(n);
    }
  }
  ~FileData() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileData(const FileData&) = delete;
  FileData& operator=(const FileData&) = delete;

  std::string_view view() const { return {data_.get(), size_}; }

 private:
  void grow() {
    if (capacity_ > std::numeric_limits<std::size_t>::max() / 2) throw IoError(name_ + ": file too large to read");
    auto bigger = std::make_unique_for_overwrite<char[]>(2 * capacity_);
    std::memcpy(bigger.get(), data_.get(), size_);
    data_ = std::move(bigger);
    capacity_ *= 2;
  }

  std::string name_;
  int fd_ = -1;
  std::unique_ptr<char[]> data_;
  std::size_t size_ = 0, capacity_ = 0;
};

// The format from the first bytes, for files without a known extension.
std::optional<MeshFormat> sniff_format(std::string_view data) {
  if (data.starts_with("ply\n") || data.starts_with("ply\r\n")) return MeshFormat::ply_ascii;
  if (data.size() >= 84) {
    unsigned char b[4];
    std::memcpy(b, data.data() + 80, 4);
    const std::uint64_t n = std::uint64_t{b[0]} | std::uint64_t{b[1]} << 8 | std::uint64_t{b[2]} << 16 |
                            std::uint64_t{b[3]} << 24;
    if (data.size() == 84 + 50 * n) return MeshFormat::stl_binary;
  }
  // First word of the first line that is not blank or a comment.
  std::size_t i = 0;
  for (;;) {
    while (i < data.size() && (data[i] == ' ' || data[i] == '\t' || data[i] == '\r' || data[i] == '\n')) ++i;
    if (i < data.size() && data[i] == '#') {
      const std::size_t end = data.find('\n', i);
      if (end == std::string_view::npos) return std::nullopt;
      i = end + 1;
      continue;
    }
    break;
  }
  std::size_t j = i;
  while (j < data.size() && data[j] != ' ' && data[j] != '\t' && data[j] != '\r' && data[j] != '\n') ++j;
  const std::string_view word = data.substr(i, j - i);
  if (word.ends_with("OFF") && word.size() <= 7) return MeshFormat::off;
  if (word == "solid") return MeshFormat::stl_ascii;
  if (word == "v" || word == "vn" || word == "vt" || word == "o" || word == "g" || word == "mtllib" || word == "f") {
    return MeshFormat::obj;
  }
  return std::nullopt;
}

}  // namespace

std::optional<MeshFormat> format_from_extension(const fs::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".obj") return MeshFormat::obj;
  if (ext == ".off") return MeshFormat::off;
  if (ext == ".ply") return MeshFormat::ply_ascii;
  if (ext == ".stl") return MeshFormat::stl_binary;
  return std::nullopt;
}

PolygonSoup read_mesh_buffer(std::string_view data, MeshFormat format, std::string source) {
  // A UTF-8 byte order mark before an OBJ or OFF text carries no meaning.
  if ((format == MeshFormat::obj || format == MeshFormat::off) && data.starts_with("\xEF\xBB\xBF")) {
    data.remove_prefix(3);
  }
  switch (format) {
    case MeshFormat::obj: return detail::read_obj(data, std::move(source));
    case MeshFormat::off: return detail::read_off(data, std::move(source));
    case MeshFormat::ply_ascii:
    case MeshFormat::ply_binary_le:
    case MeshFormat::ply_binary_be: return detail::read_ply(data, std::move(source));
    case MeshFormat::stl_ascii:
    case MeshFormat::stl_binary: return detail::read_stl(data, std::move(source));
    case MeshFormat::generated: break;
  }
  throw InvalidInputError(source + ": cannot read a mesh of format '" + format_name(format) + "'");
}

PolygonSoup read_mesh(const fs::path& path, const ReadOptions& options) {
  const std::string name = path.string();
  const FileData file(path);
  const std::string_view data = file.view();
  if (data.empty()) throw InvalidInputError(name + ": file is empty");
  std::optional<MeshFormat> format = options.format;
  if (!format) format = format_from_extension(path);
  if (!format) format = sniff_format(data);
  if (!format) throw InvalidInputError(name + ": unknown mesh format (expected .obj, .off, .ply or .stl)");
  return read_mesh_buffer(data, *format, name);
}

}  // namespace meshfit
