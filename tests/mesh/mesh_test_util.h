#pragma once
// Helpers for the mesh reader/writer tests.

#include <functional>
#include <string>
#include <string_view>

#include <gtest/gtest.h>

#include "meshfit/core/error.h"
#include "meshfit/mesh/polygon_soup.h"

namespace meshfit::test {

// Two triangles and a quad over 6 vertices, with coordinates that need all 17 digits.
inline PolygonSoup small_soup() {
  PolygonSoup soup;
  soup.source = "small";
  soup.positions = {Vec3(0, 0, 0), Vec3(1.0 / 3.0, 0, 0.1), Vec3(0, 2.0 / 7.0, -1e-300),
                    Vec3(1, 1, 12345.678901234567), Vec3(-0.1, 1e20, 3), Vec3(2, 0.5, -7.25)};
  const std::int64_t t0[] = {0, 1, 2};
  const std::int64_t t1[] = {1, 3, 2};
  const std::int64_t q[] = {1, 5, 4, 3};
  soup.add_face(t0);
  soup.add_face(t1);
  soup.add_face(q);
  return soup;
}

// Runs fn, expects an exception of type E whose message contains every part.
template <class E>
void expect_error(const std::function<void()>& fn, std::initializer_list<std::string_view> parts) {
  try {
    fn();
    ADD_FAILURE() << "no exception thrown";
  } catch (const E& e) {
    const std::string what = e.what();
    for (std::string_view part : parts) {
      EXPECT_NE(what.find(part), std::string::npos) << "message \"" << what << "\" does not contain \"" << part << "\"";
    }
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
}

// Positions equal bit for bit, faces equal in order.
inline void expect_same_soup(const PolygonSoup& expected, const PolygonSoup& actual) {
  ASSERT_EQ(expected.n_vertices(), actual.n_vertices());
  for (std::size_t v = 0; v < expected.n_vertices(); ++v) {
    EXPECT_EQ(expected.positions[v], actual.positions[v]) << "vertex " << v;
  }
  ASSERT_EQ(expected.n_faces(), actual.n_faces());
  for (std::size_t f = 0; f < expected.n_faces(); ++f) {
    const auto a = expected.face(f);
    const auto b = actual.face(f);
    EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin(), b.end())) << "face " << f;
  }
  EXPECT_EQ(actual.face_lines.size(), actual.n_faces());
}

}  // namespace meshfit::test
