// The module rules of DESIGN.md, checked on the source tree: every `#include "folder/..."` of a
// module's file names its own folder or one its DEPENDS file lists, and `internal/` headers are
// included only from their own module (and that module's tests). A folder is a module when it
// holds a DEPENDS file; offline stages are modules of their own (offline/<stage>/DEPENDS).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace boneless::test {
namespace {

namespace fs = std::filesystem;

struct Violation {
  std::string file;  // relative to the root
  int line = 0;
  std::string include, why;
};

// Module (relative folder) -> folders it may include, read from every DEPENDS file under root.
std::map<std::string, std::set<std::string>> read_depends(const fs::path& root) {
  std::map<std::string, std::set<std::string>> out;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory() && (name.rfind("build", 0) == 0 || name == ".git" || name == "tests")) {
      it.disable_recursion_pending();
      continue;
    }
    if (name != "DEPENDS") continue;
    const std::string module = fs::relative(it->path().parent_path(), root).generic_string();
    std::set<std::string>& allowed = out[module];
    std::ifstream in(it->path());
    std::string line;
    while (std::getline(in, line)) {
      line.erase(std::find(line.begin(), line.end(), '#'), line.end());
      std::istringstream words(line);
      std::string w;
      while (words >> w) allowed.insert(w);
    }
  }
  return out;
}

// The module an include path or a file path belongs to: the longest module folder it lies in.
std::string module_of(const std::string& path, const std::map<std::string, std::set<std::string>>& modules) {
  std::string best;
  for (const auto& [m, _] : modules)
    if (path.size() > m.size() && path.compare(0, m.size(), m) == 0 && path[m.size()] == '/' && m.size() > best.size())
      best = m;
  return best;
}

std::vector<Violation> check_tree(const fs::path& root) {
  const auto modules = read_depends(root);
  std::vector<Violation> out;
  const std::regex include_re(R"re(^\s*#\s*include\s*"([^"]+)")re");
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory() && (name.rfind("build", 0) == 0 || name == ".git")) {
      it.disable_recursion_pending();
      continue;
    }
    const std::string ext = it->path().extension().string();
    if (!it->is_regular_file() || (ext != ".cpp" && ext != ".h")) continue;
    const std::string file = fs::relative(it->path(), root).generic_string();
    const bool is_test = file.rfind("tests/", 0) == 0;
    const std::string own = module_of(is_test ? file.substr(6) : file, modules);
    std::ifstream in(it->path());
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      std::smatch m;
      if (!std::regex_search(line, m, include_re)) continue;
      const std::string inc = m[1];
      const std::string target = module_of(inc, modules);
      if (target.empty()) continue;  // a header of no module (a test helper, a system-style path)
      if (inc.find("/internal/") != std::string::npos && target != own) {
        out.push_back({file, n, inc, "an internal/ header of " + target + " included from outside it"});
        continue;
      }
      if (is_test || own.empty() || target == own) continue;
      if (!modules.at(own).count(target))
        out.push_back({file, n, inc, own + "/DEPENDS does not list " + target});
    }
  }
  return out;
}

std::string describe(const std::vector<Violation>& v) {
  std::string s;
  for (const Violation& x : v) s += x.file + ":" + std::to_string(x.line) + ": \"" + x.include + "\": " + x.why + "\n";
  return s;
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

TEST(IncludeGraph, EveryIncludeIsAllowedByItsFoldersDepends) {
  const fs::path root = BONELESS_SOURCE_DIR;
  ASSERT_TRUE(fs::exists(root / "core" / "DEPENDS")) << root;
  const auto modules = read_depends(root);
  for (const char* m : {"core", "meshio", "assets", "mocap_io", "solver", "runtime", "pipeline", "eval", "cli",
                        "offline/markers", "offline/preview"})
    EXPECT_TRUE(modules.count(m)) << m << " has no DEPENDS file";
  const auto violations = check_tree(root);
  EXPECT_TRUE(violations.empty()) << describe(violations);
}

// The checker itself, on a small tree with one allowed include and each kind of wrong one.
TEST(IncludeGraph, FlagsAnUpwardIncludeAndAForeignInternalHeader) {
  const fs::path root = fs::temp_directory_path() / ("boneless_layout_" + std::to_string(::getpid()));
  fs::remove_all(root);
  write(root / "core/DEPENDS", "# nothing\n");
  write(root / "solver/DEPENDS", "core\n");
  write(root / "runtime/DEPENDS", "core\n");
  write(root / "core/a.h", "#include \"solver/rig.h\"\n");                       // core may see nothing
  write(root / "solver/rig.h", "#include \"core/a.h\"\n#include \"solver/internal/x.h\"\n");  // allowed
  write(root / "solver/internal/x.h", "\n");
  write(root / "runtime/r.cpp", "#include <vector>\n#include \"solver/rig.h\"\n");  // runtime may not see solver
  write(root / "tests/solver/t.cpp", "#include \"solver/internal/x.h\"\n");         // a module's own tests: allowed
  write(root / "tests/runtime/t.cpp", "#include \"solver/internal/x.h\"\n");        // another's internals: not
  const auto v = check_tree(root);
  fs::remove_all(root);
  ASSERT_EQ(v.size(), 3u) << describe(v);
  std::set<std::string> files;
  for (const Violation& x : v) files.insert(x.file + ":" + std::to_string(x.line));
  EXPECT_EQ(files, (std::set<std::string>{"core/a.h:1", "runtime/r.cpp:2", "tests/runtime/t.cpp:1"})) << describe(v);
}

}  // namespace
}  // namespace boneless::test
