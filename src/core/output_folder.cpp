#include "core/output_folder.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <optional>
#include <regex>

#include "core/diagnostics.h"
#include "core/json_reader.h"

namespace dzbrief {

namespace fs = std::filesystem;

namespace {
constexpr const char* kManifest = ".dzbrief-manifest.json";
constexpr const char* kLock = ".dzbrief.lock";

// The manifest is our own JSON; a damaged one owns nothing (so nothing is deleted on its word).
nlohmann::json readManifest(const std::string& dir) {
  std::string text, error;
  if (!readTextFile((fs::path(dir) / kManifest).string(), text, error, 4u << 20)) return nlohmann::json::object();
  nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
  return doc.is_object() && doc.value("files", nlohmann::json()).is_object() ? doc : nlohmann::json::object();
}

// A plain file name written by us: no folder part, not hidden.
bool plainName(const std::string& name) {
  return !name.empty() && name[0] != '.' && name.find('/') == std::string::npos;
}
// The folder part of "SUB/NAME" ("" for a plain name); nullopt for any other form.
std::optional<std::string> subfolderOf(const std::string& name) {
  const size_t slash = name.find('/');
  if (slash == std::string::npos) return plainName(name) ? std::optional<std::string>("") : std::nullopt;
  const std::string sub = name.substr(0, slash), file = name.substr(slash + 1);
  if (!plainName(sub) || !(file.empty() || plainName(file))) return std::nullopt;
  return sub;
}
// A folder we made is listed in the manifest as "SUB/".
bool isFolderEntry(const std::string& name) { return !name.empty() && name.back() == '/'; }
}  // namespace

OutputFolder::OutputFolder(std::string dir, std::string command) : dir_(std::move(dir)), command_(std::move(command)) {
  if (dir_.empty()) throw InputError("an output folder is required");
  std::error_code ec;
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec))
    throw InputError(dir_ + ": exists and is not a directory");
  if (!fs::exists(dir_, ec)) {
    created_ = fs::create_directories(dir_, ec);
    // A path through a file is the user's to fix; no permission or space is the machine's.
    if (ec == std::errc::not_a_directory || ec == std::errc::file_exists || ec == std::errc::filename_too_long ||
        ec == std::errc::no_such_file_or_directory)
      throw InputError(dir_ + ": cannot create the directory: " + ec.message());
    if (ec) throw EnvironmentError(dir_ + ": cannot create the directory: " + ec.message());
  }
  if (::access(dir_.c_str(), W_OK | X_OK) != 0)
    throw EnvironmentError(dir_ + ": the directory is not writable: " + std::strerror(errno));
  // The lock file is removed when a run ends, so after taking the lock check
  // that the name still leads to the file locked (else another run removed it
  // in between, and we try again with the new one).
  for (int attempt = 0; lock_fd_ < 0 && attempt < 5; ++attempt) {
    const int fd = ::open(path(kLock).c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw EnvironmentError(dir_ + ": cannot create its lock file: " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd);
      throw EnvironmentError(dir_ + ": another dzbrief run is writing to this folder; wait for it to "
                             "finish or choose another --out");
    }
    struct stat held, named;
    if (::fstat(fd, &held) == 0 && ::stat(path(kLock).c_str(), &named) == 0 && held.st_ino == named.st_ino &&
        held.st_dev == named.st_dev)
      lock_fd_ = fd;
    else
      ::close(fd);
  }
  if (lock_fd_ < 0) throw EnvironmentError(dir_ + ": cannot take the folder's lock");
  // Temporaries of AtomicFileSet (".NAME.tmp.PID") whose run has died. We
  // hold the lock, so no live run of ours is writing here.
  static const std::regex kTemp(R"(\..+\.tmp\.(\d+))");
  for (const auto& entry : fs::directory_iterator(dir_, ec)) {
    const std::string name = entry.path().filename().string();
    std::smatch m;
    if (!std::regex_match(name, m, kTemp) || !entry.is_regular_file(ec)) continue;
    const long pid = std::stol(m[1]);
    if (pid != ::getpid() && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) fs::remove(entry.path(), ec);
  }
}

OutputFolder::~OutputFolder() {
  if (!committed_) {
    try {
      retract({});
    } catch (...) {  // a destructor must not throw; the lock is still released below
    }
  }
  std::error_code ec;
  fs::remove(path(kLock), ec);  // while still holding it (see the constructor)
  ::close(lock_fd_);
  if (created_ && !committed_) fs::remove(dir_, ec);  // only if empty
}

std::string OutputFolder::path(const std::string& name) const { return (fs::path(dir_) / name).string(); }

std::vector<std::string> OutputFolder::owned() const {
  std::vector<std::string> out;
  const nlohmann::json doc = readManifest(dir_);
  if (!doc.contains("files") || !doc["files"].contains(command_) || !doc["files"][command_].is_array()) return out;
  for (const auto& f : doc["files"][command_])
    if (f.is_string() && subfolderOf(f.get<std::string>())) out.push_back(f.get<std::string>());
  return out;
}

void OutputFolder::writeManifest(const std::vector<std::string>& files) {
  nlohmann::json doc = readManifest(dir_);
  if (!doc.contains("files")) doc = {{"about", "files written here by dzbrief, by command; dzbrief removes only these"},
                                     {"files", nlohmann::json::object()}};
  if (files.empty())
    doc["files"].erase(command_);
  else
    doc["files"][command_] = files;
  std::error_code ec;
  if (doc["files"].empty() && (fs::remove(path(kManifest), ec) || !ec)) return;  // nothing of ours is left
  AtomicFileSet set;
  set.add(path(kManifest), jsonFileText(doc, 1));
  set.commit();
}

void OutputFolder::retract(const std::vector<std::string>& keep) {
  const std::vector<std::string> before = owned();
  if (before.empty()) return;
  // Files first, then our folders, each removed only if empty by then (a
  // file the user put in one keeps it, and it stays listed).
  std::vector<std::string> kept = keep;
  for (bool folders : {false, true})
    for (const std::string& name : before)
      if (isFolderEntry(name) == folders && std::find(keep.begin(), keep.end(), name) == keep.end()) {
        std::error_code ec;
        const bool removed = fs::remove(path(folders ? name.substr(0, name.size() - 1) : name), ec);
        if (folders && !removed && fs::exists(path(name.substr(0, name.size() - 1)), ec)) kept.push_back(name);
      }
  writeManifest(kept);
}

void OutputFolder::commit(std::vector<std::pair<std::string, std::string>> files) {
  std::vector<std::string> names;
  AtomicFileSet set;
  const std::vector<std::string> before = owned();
  for (auto& [name, contents] : files) {
    const std::optional<std::string> sub = subfolderOf(name);
    if (!sub || isFolderEntry(name))
      throw std::logic_error("OutputFolder: \"" + name + "\" is not a plain file name or SUB/NAME");
    if (!sub->empty() && std::find(names.begin(), names.end(), *sub + "/") == names.end()) {
      // A folder of ours is listed, so that a later run may remove it once
      // empty; one that was there before (the user's) is used and never listed.
      std::error_code ec;
      const std::string folder = path(*sub);
      if (fs::exists(folder, ec) && !fs::is_directory(folder, ec))
        throw InputError(folder + ": exists and is not a folder; this run writes a folder of that name there. Move "
                         "the file away or choose another --out");
      const bool ours = std::find(before.begin(), before.end(), *sub + "/") != before.end();
      if (fs::create_directory(folder, ec) || ours) names.push_back(*sub + "/");
      if (ec) throw EnvironmentError(folder + ": cannot create the folder: " + ec.message());
    }
    names.push_back(name);
    set.add(path(name), std::move(contents));
  }
  // Record the union first: if the writes fail half-way, the manifest still
  // owns every file that may now be there, and the destructor removes them.
  std::vector<std::string> both = before;
  for (const auto& n : names)
    if (std::find(both.begin(), both.end(), n) == both.end()) both.push_back(n);
  writeManifest(both);
  set.commit();
  retract(names);
  committed_ = true;
}

}  // namespace dzbrief
