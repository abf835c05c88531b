#pragma once
// An output folder that a dzbrief command shares with the user. The command
// owns exactly the files it wrote there, listed in a manifest
// (.dzbrief-manifest.json, one list per command), and the subfolders it
// created (removed only when empty); it never touches another file.
//
// Lifetime: construct it before any input is read, so that a failure at any
// later point (bad input, no safe plan, a full disk) still retracts what the
// same command wrote into the folder on an earlier run; no stale "verified"
// result ever sits beside a failure. While it lives it holds an exclusive lock
// on the folder (.dzbrief.lock), so a second run into the same folder fails
// clearly instead of mixing files.

#include <string>
#include <vector>

#include "core/file_io.h"

namespace dzbrief {

class OutputFolder {
 public:
  /// Creates `dir` if needed, locks it and removes the temporaries of dead
  /// runs. Throws InputError when `dir` is not a folder, EnvironmentError when
  /// it cannot be created or written, or another run holds it.
  OutputFolder(std::string dir, std::string command);
  /// Without commit(): removes the files this command wrote on an earlier run
  /// (and the folder itself if this object created it and it is empty).
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::string& dir() const { return dir_; }
  /// `name` inside the folder.
  std::string path(const std::string& name) const;

  /// Writes every file added to `files` (names relative to the folder: NAME,
  /// or SUB/NAME one folder down, which is created when missing) so that
  /// each appears whole, then removes this command's files from an earlier run
  /// that this run did not write, and records the new list in the manifest.
  void commit(std::vector<std::pair<std::string, std::string>> files);

 private:
  void retract(const std::vector<std::string>& keep);
  std::vector<std::string> owned() const;
  void writeManifest(const std::vector<std::string>& files);

  std::string dir_, command_;
  int lock_fd_ = -1;
  bool created_ = false;
  bool committed_ = false;
};

}  // namespace dzbrief
