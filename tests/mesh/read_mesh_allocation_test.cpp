// Readers never reserve more than the file size justifies, whatever the header claims.
// This executable replaces the global operator new to record the largest single allocation.

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>

#include "meshfit/mesh/read_mesh.h"
#include "mesh_test_util.h"

namespace {
std::atomic<std::size_t> largest_allocation{0};
}  // namespace

void* operator new(std::size_t size) {
  std::size_t seen = largest_allocation.load();
  while (size > seen && !largest_allocation.compare_exchange_weak(seen, size)) {
  }
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace meshfit {
namespace {

// Reads `data` (expected to fail) and returns the largest allocation made meanwhile.
std::size_t largest_allocation_reading(const std::string& data, MeshFormat format) {
  largest_allocation = 0;
  try {
    read_mesh_buffer(data, format, "claim");
  } catch (const InvalidInputError&) {
  }
  return largest_allocation.load();
}

std::string binary_ply(const std::string& counts_and_props) {
  return "ply\nformat binary_little_endian 1.0\n" + counts_and_props + "end_header\n" + std::string(64, '\0');
}

TEST(ReadMeshAllocation, header_claims_do_not_drive_allocations) {
  // Given headers claiming from a few times the file's capacity up to 10^12 elements.
  for (const std::string count : {"100", "1000", "100000", "1000000000000"}) {
    SCOPED_TRACE(count);
    const std::string off = "OFF\n" + count + " " + count + " 0\n" + std::string(40, '1') + "\n0 0 0\n3 0 0 0\n";
    const std::string ply_ascii = "ply\nformat ascii 1.0\nelement vertex " + count +
                                  "\nproperty float x\nproperty float y\nproperty float z\nelement face " + count +
                                  "\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n3 0 0 0\n";
    const std::string ply_binary = binary_ply("element vertex " + count +
                                              "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                                              count + "\nproperty list uchar int vertex_indices\n");
    const std::pair<const std::string*, MeshFormat> cases[] = {
        {&off, MeshFormat::off}, {&ply_ascii, MeshFormat::ply_ascii}, {&ply_binary, MeshFormat::ply_binary_le}};
    for (const auto& [data, format] : cases) {
      // When read, then no single allocation is much larger than the file itself
      // (a position takes 24 bytes in memory and at least 6 in a text file).
      EXPECT_LE(largest_allocation_reading(*data, format), 16 * data->size() + 4096) << format_name(format);
    }
  }
}

}  // namespace
}  // namespace meshfit
