#pragma once
// File reading with clear reasons, and atomic writes (temporary file + rename).

#include <string>
#include <vector>

namespace dzbrief {

/// Reads a regular file of at most max_bytes (devices, FIFOs and sockets are
/// refused without blocking; the cap holds whatever size the file reports).
/// On failure returns false and sets `error` to a message naming the file and the reason.
bool readTextFile(const std::string& path, std::string& out, std::string& error,
                  size_t max_bytes = 256u << 20);

/// Writes files so that each appears whole or not at all: all contents go to
/// temporary files in the same folder first, then each is renamed into place.
class AtomicFileSet {
 public:
  ~AtomicFileSet();
  void add(const std::string& path, std::string contents);
  /// Writes everything; throws EnvironmentError (and leaves no temporary
  /// files and no new file) if any write fails.
  void commit();

 private:
  struct Pending {
    std::string path, contents, temp;
  };
  std::vector<Pending> pending_;
};

}  // namespace dzbrief
