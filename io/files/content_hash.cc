#include "io/files/content_hash.h"

#include <fcntl.h>
#include <libdeflate.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <mutex>
#include <optional>
#include <vector>

#include "core/util/error.h"
#include "io/files/output_file.h"
#include "io/files/shard_files.h"
#include "io/files/unique_fd.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;

constexpr size_t kHashBlockBytes = size_t{4} << 20;

std::string HexOf(uint32_t value) {
  std::string text(8, '0');
  for (int i = 7; i >= 0; --i, value >>= 4)
    text[static_cast<size_t>(i)] = "0123456789abcdef"[value & 0xf];
  return text;
}

std::string HashErrnoText(int error) { return std::strerror(error); }

// What names one version of a file: path, inode, size, modification and change times.
std::optional<std::string> IdentityOf(const fs::path& path, int fd) {
  struct stat s {};
  if (::fstat(fd, &s) != 0) return std::nullopt;
  return fs::absolute(path).lexically_normal().string() + "\n" + std::to_string(s.st_ino) + " " +
         std::to_string(s.st_size) + " " + std::to_string(s.st_mtim.tv_sec) + "." +
         std::to_string(s.st_mtim.tv_nsec) + " " + std::to_string(s.st_ctim.tv_sec) + "." +
         std::to_string(s.st_ctim.tv_nsec) + "\n";
}

std::string ReadAndHash(const fs::path& path, int fd) {
  std::vector<char> block(kHashBlockBytes);
  uint32_t crc = 0;
  uint64_t size = 0;
  for (;;) {
    const ssize_t n = ::read(fd, block.data(), block.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(path, "cannot read: " + HashErrnoText(errno));
    if (n == 0) break;
    crc = libdeflate_crc32(crc, block.data(), static_cast<size_t>(n));
    size += static_cast<uint64_t>(n);
  }
  return "crc32:" + HexOf(crc) + ",bytes:" + std::to_string(size);
}

std::mutex hash_memo_mutex;
std::map<std::string, std::string>& HashMemo() {
  static std::map<std::string, std::string> memo;
  return memo;
}

// The memo file holds the identity and then the hash; anything else is no memo.
std::optional<std::string> ReadMemoFile(const fs::path& file, const std::string& identity) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return std::nullopt;
  try {
    const std::string text = ReadTextFile(file);
    if (text.size() > identity.size() && text.compare(0, identity.size(), identity) == 0 &&
        text.back() == '\n') {
      return text.substr(identity.size(), text.size() - identity.size() - 1);
    }
  } catch (const InputError&) {
  }
  return std::nullopt;
}

// A memo that cannot be written (a read-only cache, a full disk) only costs the next reader time.
void WriteMemoFile(const fs::path& file, const std::string& text) {
  try {
    MakeFolders(file.parent_path());
    WriteAtomically(file, [&](const fs::path& temp) { WriteTextFile(temp, text); });
  } catch (const std::exception&) {
  }
}

}  // namespace

std::string FileContentHash(const fs::path& path, const fs::path& memo_dir) {
  const UniqueFd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0) throw InputError(path, "cannot open: " + HashErrnoText(errno));
  const std::optional<std::string> identity = IdentityOf(path, fd.get());
  if (!identity) return ReadAndHash(path, fd.get());
  {
    const std::lock_guard lock(hash_memo_mutex);
    const auto it = HashMemo().find(*identity);
    if (it != HashMemo().end()) return it->second;
  }
  const fs::path file =
      memo_dir.empty() ? fs::path() : memo_dir / ("hash-" + RunNameOf(*identity) + ".txt");
  std::optional<std::string> hash;
  if (!file.empty()) hash = ReadMemoFile(file, *identity);
  if (!hash) {
    hash = ReadAndHash(path, fd.get());
    // A file that changed while it was read has no version to remember.
    if (IdentityOf(path, fd.get()) != identity) return *hash;
    if (!file.empty()) WriteMemoFile(file, *identity + *hash + "\n");
  }
  const std::lock_guard lock(hash_memo_mutex);
  HashMemo()[*identity] = *hash;
  return *hash;
}

}  // namespace tessera
