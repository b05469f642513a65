// Marker-map JSON: round trip, and every defect is a located InputError.
#include "core/marker_map.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace boneless {
namespace {

TEST(MarkerMap, RoundTrip) {
  MarkerMap m;
  m.markers = {{"LFHD", 12}, {"RFHD", 7}, {"C7", 0}};
  const MarkerMap back = parse_marker_map(marker_map_to_json(m), "m.json", 13);
  ASSERT_EQ(back.markers.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back.markers[i].name, m.markers[i].name);
    EXPECT_EQ(back.markers[i].vertex, m.markers[i].vertex);
  }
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
  EXPECT_EQ(error_of("{\"markers\": [{\"name\": \"A\", \"vertex\": 150}]}", std::nullopt), "");
  EXPECT_THROW(read_marker_map("/nonexistent/m.json"), InputError);
}

}  // namespace
}  // namespace boneless
