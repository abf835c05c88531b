#pragma once
// Small helpers shared by the tests: scratch folders and files.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace dzbrief::testing {

/// A fresh folder under the system temp dir, removed at scope exit.
class ScratchDir {
 public:
  ScratchDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "dzbrief-test-XXXXXX").string();
    path_ = ::mkdtemp(tmpl.data());
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::permissions(path_, std::filesystem::perms::owner_all, ec);
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (std::filesystem::path(path_) / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::string p = file(name);
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

inline std::string sourcePath(const std::string& relative) { return std::string(DZBRIEF_SOURCE_DIR) + "/" + relative; }

inline std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

#ifdef DZBRIEF_EXE
/// The dzbrief executable run with `args`: its exit status (-1 if it died
/// from a signal), the signal, and everything it printed (stdout, then stderr).
struct CommandResult {
  int status;
  int signal;
  std::string err;  ///< stdout and stderr, in that order
  std::string out;  ///< stdout alone
};

inline CommandResult runDzbrief(const std::string& args) {
  ScratchDir logs;
  std::string cmd = std::string(DZBRIEF_EXE) + " " + args + " >" + logs.file("out") + " 2>" + logs.file("err");
  int raw = std::system(cmd.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, WIFSIGNALED(raw) ? WTERMSIG(raw) : 0,
          readAll(logs.file("out")) + readAll(logs.file("err")), readAll(logs.file("out"))};
}
#endif

}  // namespace dzbrief::testing
