#include "core/file_io.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "core/diagnostics.h"

namespace dzbrief {

namespace fs = std::filesystem;

bool readTextFile(const std::string& path, std::string& out, std::string& error, size_t max_bytes) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) {
    error = path + ": cannot read: " + std::strerror(errno);
    return false;
  }
  if (S_ISDIR(st.st_mode)) {
    error = path + ": is a directory, not a file";
    return false;
  }
  if (static_cast<size_t>(st.st_size) > max_bytes) {
    error = path + ": is too large (" + std::to_string(st.st_size) + " bytes)";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (in.bad()) {
    error = path + ": read error";
    return false;
  }
  return true;
}

void prepareOutputDir(const std::string& dir) {
  if (dir.empty()) throw InputError("--out: an output directory is required");
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError("--out " + dir + ": exists and is not a directory");
  if (!fs::exists(dir, ec)) {
    fs::create_directories(dir, ec);
    if (ec) throw InputError("--out " + dir + ": cannot create the directory: " + ec.message());
  }
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError("--out " + dir + ": the directory is not writable: " + std::strerror(errno));
}

AtomicFileSet::~AtomicFileSet() {
  for (const auto& p : pending_)
    if (!p.temp.empty()) std::remove(p.temp.c_str());
}

void AtomicFileSet::add(const std::string& path, std::string contents) {
  pending_.push_back({path, std::move(contents), {}});
}

void AtomicFileSet::commit() {
  for (auto& p : pending_) {
    fs::path target(p.path);
    std::string temp = (target.parent_path() / ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()))).string();
    FILE* f = std::fopen(temp.c_str(), "wb");
    if (!f) throw std::runtime_error(p.path + ": cannot write: " + std::strerror(errno));
    p.temp = temp;
    bool ok = std::fwrite(p.contents.data(), 1, p.contents.size(), f) == p.contents.size();
    ok = (std::fflush(f) == 0) && ok;
    ok = (::fsync(fileno(f)) == 0) && ok;
    ok = (std::fclose(f) == 0) && ok;
    if (!ok) throw std::runtime_error(p.path + ": write failed: " + std::strerror(errno));
  }
  for (auto& p : pending_) {
    if (std::rename(p.temp.c_str(), p.path.c_str()) != 0)
      throw std::runtime_error(p.path + ": cannot rename into place: " + std::strerror(errno));
    p.temp.clear();
  }
  pending_.clear();
}

void removeIfExists(const std::string& path) {
  std::error_code ec;
  fs::remove(path, ec);
}

}  // namespace dzbrief
