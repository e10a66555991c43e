#include "io/files/temporary_files.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <random>
#include <system_error>

#include "core/util/error.h"
#include "io/files/output_file.h"

namespace tessera {
namespace fs = std::filesystem;
namespace {

std::string HostName() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "host";
  return name;
}

// A killed process stays a zombie until its parent reaps it, and kill(pid, 0) still finds it.
bool IsZombie(long pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  std::getline(stat, line);
  const size_t name_end = line.rfind(')');
  return name_end != std::string::npos && name_end + 2 < line.size() && line[name_end + 2] == 'Z';
}

bool ProcessIsRunning(long pid) {
  if (pid <= 0) return false;
  // EPERM: it exists but belongs to someone else, which is still a live writer.
  const bool exists = ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
  return exists && !IsZombie(pid);
}

// The pid in "<pid>-<random>..." after our host's prefix, or -1 when the name is not ours.
long PidOfOurs(const std::string& rest, const std::string& host) {
  const std::string prefix = host + "-";
  if (rest.compare(0, prefix.size(), prefix) != 0) return -1;
  size_t end = prefix.size();
  long pid = 0;
  while (end < rest.size() && rest[end] >= '0' && rest[end] <= '9' && pid < 1'000'000'000) {
    pid = pid * 10 + (rest[end] - '0');
    ++end;
  }
  if (end == prefix.size() || end >= rest.size() || rest[end] != '-') return -1;
  return pid;
}

void MarkWriter(const fs::path& folder) {
  std::ofstream out(folder / ".writer");
  out << HostName() << " " << ::getpid() << "\n";
  out.close();
  if (!out) throw InputError(folder / ".writer", "cannot write (disk full?)");
}

bool WriterIsRunning(const fs::path& folder) {
  std::ifstream in(folder / ".writer");
  std::string host;
  long pid = -1;
  if (!(in >> host >> pid)) return false;
  // Another host's writer cannot be asked; treat it as running, the safe side.
  return host != HostName() || ProcessIsRunning(pid);
}

fs::path ParentOf(const fs::path& target) {
  return target.has_parent_path() ? target.parent_path() : fs::path(".");
}

}  // namespace

fs::path TemporarySibling(const fs::path& target, const std::string& what,
                          const std::string& extension) {
  std::random_device random;
  return ParentOf(target) /
         ("." + target.filename().string() + "." + what + "-" + HostName() + "-" +
          std::to_string(::getpid()) + "-" + std::to_string(random()) + extension);
}

std::vector<fs::path> RemoveStaleTemporaries(const fs::path& target) {
  std::vector<fs::path> removed;
  const std::string prefix = "." + target.filename().string() + ".";
  const std::string host = HostName();
  std::error_code ec;
  for (fs::directory_iterator it(ParentOf(target), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const size_t dash = name.find('-', prefix.size());
    if (dash == std::string::npos) continue;
    const long pid = PidOfOurs(name.substr(dash + 1), host);
    if (pid < 0 || ProcessIsRunning(pid)) continue;
    std::error_code remove_error;
    fs::remove_all(it->path(), remove_error);
    if (!remove_error) removed.push_back(it->path());
  }
  return removed;
}

fs::path PartialFolder(const fs::path& out) { return out.string() + ".partial"; }

fs::path ClaimPartialFolder(const fs::path& out, bool discard, const std::string& discard_option) {
  const fs::path partial = PartialFolder(out);
  std::error_code ec;
  if (fs::exists(partial, ec)) {
    if (!discard) {
      throw InputError(partial, "exists, left by an interrupted or running job; " + discard_option +
                                    " removes it, or choose another name");
    }
    if (WriterIsRunning(partial)) {
      throw InputError(partial,
                       "is being written by a running job; wait for it or choose another name");
    }
    fs::remove_all(partial, ec);
    if (ec) throw InputError(partial, "cannot be removed: " + ec.message());
  }
  MakeFolders(partial);
  try {
    MarkWriter(partial);
  } catch (...) {
    fs::remove_all(partial, ec);
    throw;
  }
  return partial;
}

void FinishPartialFolder(const fs::path& partial, const fs::path& out) {
  std::error_code ec;
  fs::remove(partial / ".writer", ec);
  fs::rename(partial, out);
}

void ReplaceWith(const fs::path& replacement, const fs::path& target) {
  std::error_code ec;
  if (!fs::exists(target, ec)) {
    fs::rename(replacement, target);
    return;
  }
  if (::renameat2(AT_FDCWD, replacement.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
    fs::remove_all(replacement, ec);  // now the old content
    return;
  }
  const fs::path old = TemporarySibling(target, "old");
  fs::rename(target, old);
  try {
    fs::rename(replacement, target);
  } catch (...) {
    fs::rename(old, target, ec);
    throw;
  }
  fs::remove_all(old, ec);
}

}  // namespace tessera
