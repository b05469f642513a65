// PSB .seg reading and writing.
#include "offline/shuffler/seg_file.h"

#include <string>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text_reader.h"

namespace boneless::shuffler {

std::vector<std::uint32_t> read_seg(const std::filesystem::path& file, std::size_t expected_faces) {
  std::string text = detail::read_whole_file(file);
  std::vector<std::uint32_t> labels;
  std::size_t pos = 0;
  std::int64_t line = 0;
  bool blank_seen = false;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view s(text.data() + pos, end - pos);
    ++line;
    pos = end + 1;
    while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    if (s.empty()) {
      blank_seen = true;
      continue;
    }
    if (blank_seen) throw InputError(file.string(), at_line(line), "a label after a blank line");
    std::int64_t v = 0;
    if (!detail::parse_int(s, v)) throw InputError(file.string(), at_line(line), "not an integer label: '" + std::string(s.substr(0, 40)) + "'");
    if (v < 0 || v > 0x7fffffff) throw InputError(file.string(), at_line(line), "label out of range: " + std::to_string(v));
    labels.push_back(static_cast<std::uint32_t>(v));
  }
  if (expected_faces != kNoCount && labels.size() != expected_faces)
    throw InputError(file.string(), at_line(line),
                     std::to_string(labels.size()) + " labels for a mesh of " + std::to_string(expected_faces) + " faces");
  return labels;
}

void write_seg(const std::filesystem::path& file, const std::vector<std::uint32_t>& labels) {
  std::string out;
  out.reserve(labels.size() * 3);
  for (std::uint32_t l : labels) {
    out += std::to_string(l);
    out += '\n';
  }
  write_file_atomically(file, out);
}

}  // namespace boneless::shuffler
