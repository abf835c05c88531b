#pragma once
// File reading with clear reasons, and atomic writes (temporary file + rename).

#include <string>
#include <vector>

namespace dzbrief {

/// Reads a regular file of at most max_bytes. On failure returns false and
/// sets `error` to a message naming the file and the reason.
bool readTextFile(const std::string& path, std::string& out, std::string& error,
                  size_t max_bytes = 256u << 20);

/// Checks that `dir` exists (creating it if needed) and is writable; throws
/// InputError naming it otherwise.
void prepareOutputDir(const std::string& dir);

/// Writes files so that each appears whole or not at all: all contents go to
/// temporary files in the same folder first, then each is renamed into place.
class AtomicFileSet {
 public:
  ~AtomicFileSet();
  void add(const std::string& path, std::string contents);
  /// Writes everything; throws std::runtime_error (and leaves no temporary
  /// files and no new file) if any write fails.
  void commit();

 private:
  struct Pending {
    std::string path, contents, temp;
  };
  std::vector<Pending> pending_;
};

/// Removes a file if it exists (stale output from an earlier run).
void removeIfExists(const std::string& path);

}  // namespace dzbrief
