// Feature correspondence files for `boneless crossparam`: {"pairs": [[a, b], ...]} JSON, or
// two landmark files with one vertex id per line (SHREC'07 .vts, optionally "id x y z").
#include <nlohmann/json.hpp>

#include <charconv>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "offline/crossparam/crossparam.h"

namespace boneless::crossparam {
namespace {

std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot open file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::uint32_t> read_ids(const std::filesystem::path& path, std::uint32_t base) {
  const std::string text = read_all(path);
  std::vector<std::uint32_t> ids;
  std::istringstream in(text);
  std::string line;
  for (std::int64_t n = 1; std::getline(in, line); ++n) {
    std::istringstream fields(line);
    std::string first;
    if (!(fields >> first) || first[0] == '#') continue;
    long long id = -1;
    const auto [end, ec] = std::from_chars(first.data(), first.data() + first.size(), id);
    if (ec != std::errc() || end != first.data() + first.size())
      throw InputError(path.string(), at_line(n), "expected a vertex id, got '" + first + "'");
    if (id < static_cast<long long>(base) || id > 0xfffffff0LL)
      throw InputError(path.string(), at_line(n), "vertex id " + first + " out of range (ids start at " +
                                                      std::to_string(base) + ")");
    ids.push_back(static_cast<std::uint32_t>(id - base));
  }
  return ids;
}

}  // namespace

std::vector<FeaturePair> read_features_json(const std::filesystem::path& path) {
  const std::string text = read_all(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path.string(), at_byte(e.byte), "not valid JSON");
  }
  if (!j.is_object() || !j.contains("pairs") || !j["pairs"].is_array())
    throw InputError(path.string(), "", "expected {\"pairs\": [[a_vertex, b_vertex], ...]}");
  std::vector<FeaturePair> out;
  for (std::size_t k = 0; k < j["pairs"].size(); ++k) {
    const auto& p = j["pairs"][k];
    if (!p.is_array() || p.size() != 2 || !p[0].is_number_integer() || !p[1].is_number_integer() ||
        p[0].get<long long>() < 0 || p[1].get<long long>() < 0 || p[0].get<long long>() > 0xfffffff0LL ||
        p[1].get<long long>() > 0xfffffff0LL)
      throw InputError(path.string(), "pair " + std::to_string(k), "expected [a_vertex, b_vertex] with ids >= 0");
    out.push_back({p[0].get<std::uint32_t>(), p[1].get<std::uint32_t>()});
  }
  return out;
}

std::vector<FeaturePair> read_features_vts(const std::filesystem::path& a_path, const std::filesystem::path& b_path,
                                           std::uint32_t base) {
  const auto a = read_ids(a_path, base), b = read_ids(b_path, base);
  if (a.size() != b.size())
    throw InputError(a_path.string() + "," + b_path.string(), "",
                     "landmark files differ in length (" + std::to_string(a.size()) + " and " +
                         std::to_string(b.size()) + " ids)");
  std::vector<FeaturePair> out;
  for (std::size_t k = 0; k < a.size(); ++k) out.push_back({a[k], b[k]});
  return out;
}

}  // namespace boneless::crossparam
