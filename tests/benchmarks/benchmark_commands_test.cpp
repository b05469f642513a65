// Every command that BENCHMARKS.md gives runs as written: each Google Benchmark or GoogleTest
// binary it names exists in this build, accepts the flags given, and its --benchmark_filter or
// --gtest_filter selects at least one registered benchmark or test (`--benchmark_list_tests`,
// `--gtest_list_tests`). A filter given without its binary is an error too: the reader cannot run
// it. Commands are read from fenced blocks and from inline code spans (which may wrap lines).
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "support/run_command.h"

namespace boneless::test {
namespace {

namespace fs = std::filesystem;

struct Snippet {
  std::string text;
  int line = 0;  // where it starts in BENCHMARKS.md
};

// Code spans and fenced lines of a markdown text.
std::vector<Snippet> code_snippets(const std::string& md) {
  std::vector<Snippet> out;
  std::string prose;  // text outside fences, newlines kept for the line numbers
  std::vector<int> prose_line;
  int line = 1;
  bool fenced = false;
  std::size_t at = 0;
  while (at < md.size()) {
    std::size_t end = md.find('\n', at);
    if (end == std::string::npos) end = md.size();
    const std::string l = md.substr(at, end - at);
    if (l.rfind("```", 0) == 0) {
      fenced = !fenced;
    } else if (fenced) {
      out.push_back({l, line});
    } else {
      for (char c : l) prose += c, prose_line.push_back(line);
      prose += ' ';
      prose_line.push_back(line);
    }
    at = end + 1;
    ++line;
  }
  for (std::size_t i = 0; i < prose.size(); ++i) {
    if (prose[i] != '`') continue;
    const std::size_t j = prose.find('`', i + 1);
    if (j == std::string::npos) break;
    out.push_back({prose.substr(i + 1, j - i - 1), prose_line[i]});
    i = j;
  }
  return out;
}

// Shell-like words: whitespace separates, single and double quotes group.
std::vector<std::string> words(const std::string& s) {
  std::vector<std::string> out;
  std::string w;
  bool have = false;
  char q = 0;
  for (char c : s) {
    if (q) {
      if (c == q) q = 0;
      else w += c;
    } else if (c == '\'' || c == '"') {
      q = c, have = true;
    } else if (c == ' ' || c == '\t') {
      if (have) out.push_back(w);
      w.clear(), have = false;
    } else {
      w += c, have = true;
    }
  }
  if (have) out.push_back(w);
  return out;
}

struct Command {
  std::string binary;  // file name, e.g. solver_benchmark
  bool benchmark = false;
  std::vector<std::string> args;
  int line = 0;
  std::string text;
};

std::vector<Command> commands(const std::string& md, std::vector<std::string>& orphan_filters) {
  static const std::regex kBinary("^(.*/)?([a-z0-9_]+_(benchmark|test))$");
  std::vector<Command> out;
  for (const Snippet& s : code_snippets(md)) {
    const auto w = words(s.text);
    bool found = false;
    for (std::size_t i = 0; i < w.size(); ++i) {
      std::smatch m;
      if (!std::regex_match(w[i], m, kBinary)) continue;
      Command c;
      c.binary = m[2].str();
      c.benchmark = m[3].str() == "benchmark";
      c.line = s.line;
      c.text = s.text;
      for (std::size_t k = i + 1; k < w.size(); ++k) {
        if (w[k] == "|" || w[k] == ";" || w[k] == "&&" || w[k].rfind(">", 0) == 0 || w[k].rfind("2>", 0) == 0) break;
        c.args.push_back(w[k]);
      }
      out.push_back(c);
      found = true;
      break;  // one command per snippet
    }
    if (!found && s.text.find("_filter") != std::string::npos)
      orphan_filters.push_back("line " + std::to_string(s.line) + ": `" + s.text + "`");
  }
  return out;
}

// The built binary of that name: benchmarks/ or anywhere under tests/ of the build dir.
fs::path find_binary(const std::string& name) {
  const fs::path build = BONELESS_BINARY_DIR;
  if (fs::exists(build / "benchmarks" / name)) return build / "benchmarks" / name;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(build / "tests", ec); it != fs::recursive_directory_iterator(); ++it)
    if (it->is_regular_file() && it->path().filename() == name) return it->path();
  return {};
}

bool optional_binary(const std::string& name) {
#ifdef BONELESS_HAVE_CGAL
  (void)name;
  return false;
#else
  return name == "arap_comparison_benchmark";  // CGAL baselines are built only with libcgal-dev
#endif
}

TEST(BenchmarkCommands, EveryCommandInBenchmarksMdSelectsSomething) {
  const std::string md = read_text(fs::path(BONELESS_SOURCE_DIR) / "BENCHMARKS.md");
  ASSERT_FALSE(md.empty());
  std::vector<std::string> orphans;
  const std::vector<Command> cmds = commands(md, orphans);
  ASSERT_GT(cmds.size(), 20u) << "the parser found too few commands";
  for (const std::string& o : orphans) ADD_FAILURE() << "a filter without the binary it belongs to, " << o;
  std::size_t checked = 0;
  for (const Command& c : cmds) {
    const fs::path bin = find_binary(c.binary);
    if (bin.empty()) {
      if (!optional_binary(c.binary))
        ADD_FAILURE() << "line " << c.line << ": no binary " << c.binary << " in this build: `" << c.text << "`";
      continue;
    }
    std::string cmd = quote(bin.string());
    bool filtered = false;
    for (const std::string& a : c.args) {
      cmd += " " + quote(a);
      filtered |= a.rfind("--benchmark_filter", 0) == 0 || a.rfind("--gtest_filter", 0) == 0;
    }
    cmd += c.benchmark ? " --benchmark_list_tests=true" : " --gtest_list_tests";
    const CommandResult r = run_command(cmd);
    ++checked;
    EXPECT_EQ(r.exit_code, 0) << "line " << c.line << ": `" << c.text << "` does not run: " << r.err;
    std::size_t listed = 0;
    std::size_t at = 0;
    while (at < r.out.size()) {
      std::size_t end = r.out.find('\n', at);
      if (end == std::string::npos) end = r.out.size();
      const std::string l = r.out.substr(at, end - at);
      // Benchmarks: one name per line. Tests: suite lines end in '.', test lines are indented.
      if (c.benchmark ? !l.empty() : l.rfind("  ", 0) == 0) ++listed;
      at = end + 1;
    }
    EXPECT_GT(listed, 0u) << "line " << c.line << ": `" << c.text << "` selects nothing"
                          << (filtered ? " (check the filter against --benchmark_list_tests / --gtest_list_tests)" : "");
  }
  std::cout << "[ BENCHMARKS.md ] " << cmds.size() << " commands, " << checked << " run with their flags\n";
}

// The parser itself: a wrapped code span, quotes, a pipe, and an orphan filter.
TEST(BenchmarkCommands, ParserReadsWrappedSpansQuotesAndOrphans) {
  const std::string md =
      "x `build/benchmarks/solver_benchmark --benchmark_filter='BM_Decode/100000/'\n"
      "--benchmark_min_time=0.5` y `--benchmark_filter=BM_X` z\n"
      "```\nBONELESS_DATA=d build/tests/eval/eval_fold_count_test --gtest_filter=\"A*\" | tee x\n```\n";
  std::vector<std::string> orphans;
  const auto cmds = commands(md, orphans);
  ASSERT_EQ(cmds.size(), 2u);
  EXPECT_EQ(cmds[1].binary, "solver_benchmark");  // fenced lines first, then prose spans
  EXPECT_TRUE(cmds[1].benchmark);
  EXPECT_EQ(cmds[1].args, (std::vector<std::string>{"--benchmark_filter=BM_Decode/100000/", "--benchmark_min_time=0.5"}));
  EXPECT_EQ(cmds[1].line, 1);
  EXPECT_EQ(cmds[0].binary, "eval_fold_count_test");
  EXPECT_FALSE(cmds[0].benchmark);
  EXPECT_EQ(cmds[0].args, (std::vector<std::string>{"--gtest_filter=A*"}));
  ASSERT_EQ(orphans.size(), 1u);
  EXPECT_NE(orphans[0].find("line 2"), std::string::npos) << orphans[0];
}

}  // namespace
}  // namespace boneless::test
