// Shared helpers for the mesh readers: reading a whole file into memory, and a cursor over
// text that parses numbers with std::from_chars and reports errors as "file:line N: reason".
// No iostreams per token; every loop advances or throws, so a bad file can never hang it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace boneless::detail {

// The file's bytes. Throws InputError(file, "", reason) when it cannot be opened or read.
std::string read_whole_file(const std::filesystem::path& path);

// A file's bytes, memory-mapped read-only (no copy), or read into memory where mapping is
// not possible (pipes, empty files). Throws like read_whole_file. Not copyable. Caller's
// rule: the file must not be truncated by another process while it is mapped (the mapping
// would fault); output files are replaced by rename (atomic_file.h), which is safe.
class FileBytes {
 public:
  explicit FileBytes(const std::filesystem::path& path);
  ~FileBytes();
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;
  std::string_view view() const { return map_ ? std::string_view(static_cast<const char*>(map_), size_) : copy_; }

 private:
  void* map_ = nullptr;
  std::size_t size_ = 0;
  std::string copy_;
};

// Cursor over text. Blanks are space, tab, '\r', '\v', '\f' ('\n' ends a line). In token
// mode (`skip_newlines` true, used by OFF and ASCII PLY) newlines count as blanks and '#'
// starts a comment to the end of the line; in line mode (OBJ) the caller walks lines.
class TextCursor {
 public:
  TextCursor(std::string_view text, std::string file, std::size_t offset = 0, std::int64_t first_line = 1);

  std::int64_t line() const { return line_; }
  std::size_t offset() const { return pos_; }
  bool at_end() const { return pos_ >= text_.size(); }
  const std::string& file() const { return file_; }

  // Line mode: skips blanks (not newlines). True when the line has no more tokens
  // (end of file, '\n', or a '#' comment).
  bool line_done();
  // Line mode: moves past the next '\n' (or to the end of the file).
  void next_line();
  // The rest of the current line without leading/trailing blanks or the newline; moves to
  // the line's end (not past the '\n').
  std::string_view rest_of_line();

  // Token mode: skips blanks, newlines and '#' comments. False at end of file.
  bool skip_to_token();

  // Next run of non-blank characters on the current line (line mode) or in the file (token
  // mode); empty when none. Does not consume a '\n'.
  std::string_view token(bool skip_newlines);

  // Parse the next token as a number; `what` names the value in the error ("x of vertex 7").
  // Throws InputError at the current line when the token is missing, malformed or out of range.
  double read_double(bool skip_newlines, const char* what);
  float read_float(bool skip_newlines, const char* what);
  std::int64_t read_int(bool skip_newlines, const char* what);

  // Fast variants for hot loops: false when the next token is missing or malformed; the
  // caller then calls fail_expected("y of vertex 7"), which says which of the two it was.
  bool next_float(bool skip_newlines, float& out);
  bool next_int(bool skip_newlines, std::int64_t& out);
  [[noreturn]] void fail_expected(const std::string& what) const;

  [[noreturn]] void fail(const std::string& reason) const;

 private:
  void skip_blanks();
  std::string_view text_;
  std::string file_;
  std::size_t pos_;
  std::int64_t line_;
  std::string_view last_token_;
};

// Whole-token parsers: false when `s` is not exactly one number of that kind (floating
// point: also when it is NaN, infinite or beyond the float / double range).
bool parse_double(std::string_view s, double& out);
bool parse_float(std::string_view s, float& out);
bool parse_int(std::string_view s, std::int64_t& out);

// Appends the shortest decimal form of `v` that parses back to the same float / integer.
void append_number(std::string& out, float v);
void append_number(std::string& out, std::uint64_t v);

// Lower-case ASCII copy.
std::string to_lower(std::string_view s);

}  // namespace boneless::detail
