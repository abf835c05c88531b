#pragma once
// File reading with clear reasons, and atomic writes (temporary file + rename).

#include <string>
#include <vector>

namespace dzbrief {

/// Reads a regular file of at most max_bytes (devices, FIFOs and sockets are
/// refused without blocking; the cap holds whatever size the file reports).
/// A leading UTF-8 byte-order mark is dropped. On failure returns false and
/// sets `error` to a message naming the file and the reason.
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

/// A fresh folder under the system's temporary directory, removed with
/// everything in it when this goes out of scope. Throws EnvironmentError
/// when it cannot be made.
class TemporaryFolder {
 public:
  explicit TemporaryFolder(const std::string& prefix);
  ~TemporaryFolder();
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace dzbrief
