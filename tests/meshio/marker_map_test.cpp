// Marker-map JSON: round trip, and every defect is a located InputError.
#include "meshio/marker_map.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace boneless {
namespace {

TEST(MarkerMap, RoundTrip) {
  MarkerMap m;
  m.markers = {{"LFHD", 12}, {"RFHD", 7}, {"C7", 0}};
  const MarkerMap back = parse_marker_map(marker_map_to_json(m), "m.json", 13);
  EXPECT_EQ(back.markers, m.markers);
  EXPECT_FALSE(back.mesh_up);
  EXPECT_FALSE(back.align_frame);
  // The mesh's up and the fitted frame travel with the map.
  m.mesh_up = SignedAxis{2, 1};
  m.align_frame = 75;
  const std::string json = marker_map_to_json(m);
  EXPECT_NE(json.find("\"mesh_up\": \"+Z\""), std::string::npos) << json;
  const MarkerMap again = parse_marker_map(json, "m.json", 13);
  EXPECT_EQ(again.markers, m.markers);
  EXPECT_EQ(again.mesh_up, m.mesh_up);
  EXPECT_EQ(again.align_frame, std::optional<std::int64_t>(75));
}

std::string error_of(const std::string& json, std::optional<std::size_t> n = 100) {
  try {
    parse_marker_map(json, "m.json", n);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "m.json");
    return e.where() + " | " + e.reason();
  }
  return "";
}

TEST(MarkerMap, DefectsAreClearErrors) {
  EXPECT_NE(error_of("{\"markers\": [{\"name\": \"A\", \"vertex\": 1}").find("byte"), std::string::npos);
  EXPECT_NE(error_of("{\"markers\": [{\"name\": \"A\", \"vertex\": 100}]}").find("100 vertices"), std::string::npos);
  EXPECT_NE(error_of("{\"markers\": [{\"name\": \"A\", \"vertex\": 1}, {\"name\": \"A\", \"vertex\": 2}]}").find("twice"),
            std::string::npos);
  EXPECT_NE(error_of("{\"markers\": [{\"name\": \"A\", \"vertex\": 1}, {\"name\": \"B\", \"vertex\": 1}]}").find("two markers"),
            std::string::npos);
  EXPECT_FALSE(error_of("{\"markers\": [{\"name\": \"A\", \"vertex\": -1}]}").empty());
  EXPECT_FALSE(error_of("{\"markers\": [{\"name\": \"A\", \"vertex\": 1.5}]}").empty());
  EXPECT_FALSE(error_of("{\"markers\": [{\"name\": \"\", \"vertex\": 1}]}").empty());
  EXPECT_FALSE(error_of("{\"markers\": {}}").empty());
  EXPECT_FALSE(error_of("[]").empty());
  EXPECT_FALSE(error_of("").empty());
  // Found by fuzz/marker_map_fuzz: a number past a double's range made the JSON parser throw
  // out_of_range, which escaped as a crash instead of a one-line error.
  EXPECT_NE(error_of("888888888e8800wwww").find("number overflow"), std::string::npos);
  EXPECT_NE(error_of("{\"markers\": [{\"name\": \"A\", \"vertex\": 1e99999}]}").find("malformed JSON"), std::string::npos);
  EXPECT_EQ(error_of("{\"markers\": [{\"name\": \"A\", \"vertex\": 150}]}", std::nullopt), "");
  EXPECT_THROW(read_marker_map("/nonexistent/m.json"), InputError);
  const std::string one = "{\"markers\": [{\"name\": \"A\", \"vertex\": 1}], ";
  EXPECT_NE(error_of(one + "\"mesh_up\": \"up\"}").find("mesh_up"), std::string::npos);
  EXPECT_NE(error_of(one + "\"mesh_up\": 2}").find("mesh_up"), std::string::npos);
  EXPECT_NE(error_of(one + "\"align_frame\": -3}").find("align_frame"), std::string::npos);
  EXPECT_NE(error_of(one + "\"align_frame\": \"75\"}").find("align_frame"), std::string::npos);
}

// Counted as `inspect` counts (issue 17): with the file's position records given (OBJ `v` lines,
// fewer than the render vertices where corners are split by UV), the error names those as the
// mesh's vertices and the render count as what the ids reach; ids between the two still load.
TEST(MarkerMap, BadIdCountsTheFilesVerticesApartFromRenderVertices) {
  auto error = [](std::uint32_t v) {
    try {
      parse_marker_map("{\"markers\": [{\"name\": \"A\", \"vertex\": " + std::to_string(v) + "}]}", "m.json", 21833,
                       19158);
    } catch (const InputError& e) {
      return e.reason();
    }
    return std::string();
  };
  EXPECT_EQ(error(21833), "marker 'A' uses vertex 21833 but the mesh has 19158 vertices (ids up to 21832 name its 21833 "
                          "render vertices, corners split where UVs or normals differ)");
  EXPECT_EQ(error(20000), "");  // a render vertex past the positions: a split corner, still valid
  EXPECT_EQ(error(19157), "");
  // Without the file's count, or when the two agree, one count.
  try {
    parse_marker_map("{\"markers\": [{\"name\": \"A\", \"vertex\": 7}]}", "m.json", 7, 7);
    ADD_FAILURE() << "vertex 7 of 7 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.reason(), "marker 'A' uses vertex 7 but the mesh has 7 vertices");
  }
}

}  // namespace
}  // namespace boneless
