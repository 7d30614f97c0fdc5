// The array bundle the viewer sends large arrays in: what is written reads back, and bytes that are
// not a well-formed bundle are refused with the reason.

#include <gtest/gtest.h>

#include "meshfit/core/error.h"
#include "viewer/array_bundle.h"

namespace meshfit {
namespace {

using view::ArrayBundle;
using view::read_array_bundle;

std::string sample() {
  ArrayBundle b;
  const std::vector<double> xyz{1.5, -2.25, 3e10, 0.1};
  const std::vector<std::uint32_t> ids{0, 7, 4294967295u};
  const std::vector<std::int32_t> patches{-1, 2};
  b.add_float32("xyz", xyz);
  b.add_uint32("ids", ids);
  b.add_int32("patches", patches);
  b.add_int32("none", {});
  return b.bytes({{"name", "ünïcode"}, {"n", 3}});
}

TEST(ArrayBundle, what_is_written_reads_back_with_its_json_and_aligned_arrays) {
  const std::string bytes = sample();
  EXPECT_EQ(bytes.substr(0, 8), "MFBUNDLE");
  const view::ReadBundle r = read_array_bundle(bytes);
  EXPECT_EQ(r.document["name"], "ünïcode");
  EXPECT_EQ(r.document["n"], 3);
  EXPECT_EQ(r.float32("xyz"), (std::vector<float>{1.5f, -2.25f, 3e10f, 0.1f}));
  EXPECT_EQ(r.uint32("ids"), (std::vector<std::uint32_t>{0, 7, 4294967295u}));
  EXPECT_EQ(r.int32("patches"), (std::vector<std::int32_t>{-1, 2}));
  EXPECT_TRUE(r.int32("none").empty());
  // The arrays start after the padded text, at multiples of 4 bytes from the start.
  for (const auto& [name, a] : r.arrays) EXPECT_EQ(static_cast<std::size_t>(a.bytes.data() - bytes.data()) % 4, 0u) << name;
  EXPECT_EQ(bytes.size() % 4, 0u);
  EXPECT_THROW((void)r.float32("ids"), InvalidInputError);
  EXPECT_THROW((void)r.int32("missing"), InvalidInputError);
}

void expect_refused(const std::string& bytes, const std::string& words) {
  try {
    (void)read_array_bundle(bytes);
    ADD_FAILURE() << "read: " << words;
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(ArrayBundle, bytes_that_are_not_a_bundle_are_refused_with_the_reason) {
  const std::string good = sample();
  expect_refused("", "does not start with");
  expect_refused("MFBUNDLX" + good.substr(8), "does not start with");
  std::string long_text = good;
  long_text[11] = '\x7f';  // a JSON length past the end
  expect_refused(long_text, "runs past the end");
  expect_refused(good.substr(0, good.size() - 4), "not inside");
  const auto with_json = [](const std::string& json) {
    std::string b = "MFBUNDLE";
    for (int i = 0; i < 4; ++i) b.push_back(static_cast<char>((json.size() >> (8 * i)) & 0xff));
    return b + json;
  };
  expect_refused(with_json("[1]"), "not an object");
  expect_refused(with_json("{\"arrays\": {\"a\": {\"type\": \"float64\", \"offset\": 0, \"count\": 0}}}"), "float64");
  expect_refused(with_json("{\"arrays\": {\"a\": {\"type\": \"int32\", \"offset\": 2, \"count\": 0}}}"), "unaligned");
  expect_refused(with_json("{\"arrays\": {\"a\": {\"type\": \"int32\", \"offset\": 0}}}"), "no count");
  expect_refused(with_json("{\"arrays\": {\"a\": {\"type\": \"int32\", \"offset\": 0, \"count\": 4611686018427387904}}}"), "not inside");
  expect_refused(with_json("{\"arrays\": 1e999}"), "not valid JSON");
}

}  // namespace
}  // namespace meshfit
