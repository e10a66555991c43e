#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace tessera {

// Temporary outputs are written beside their final name and renamed into place when complete
// (docs/RELIABILITY.md, "Killed jobs"). A killed job leaves them behind; their names say so and
// say who wrote them, so the next run can tell a dead writer's leftovers from a live one's work:
//
//   <folder>/.<final name>.<what>-<host>-<pid>-<random><extension>
//
// The extension is kept because writers such as OpenCV pick the format from it.
std::filesystem::path TemporarySibling(const std::filesystem::path& target, const std::string& what,
                                       const std::string& extension = "");

// Removes the temporaries of `target` (files or folders) left by writers that are no longer
// running on this host; those of live writers, and of other hosts sharing the folder, stay.
// Returns what it removed.
std::vector<std::filesystem::path> RemoveStaleTemporaries(const std::filesystem::path& target);

// `<out>.partial`, the folder a job fills before renaming it to `out` (synth, the SRL export).
std::filesystem::path PartialFolder(const std::filesystem::path& out);

// Creates `<out>.partial` for this process and marks it as this process's (a `.writer` file
// naming host and pid). One left by an earlier run is never removed unasked, since it may be a
// running job's work or the only copy of hours of rendering: it is refused with one line naming
// `discard_option`; with `discard` it is removed, unless its writer still runs.
std::filesystem::path ClaimPartialFolder(const std::filesystem::path& out, bool discard,
                                         const std::string& discard_option);

// Renames the finished `partial` folder to `out`, without its `.writer` mark.
void FinishPartialFolder(const std::filesystem::path& partial, const std::filesystem::path& out);

// Replaces `target` by `replacement` (both folders, or both files, in one folder) in one step
// where the filesystem can, so that no moment exists without a complete `target`; the old
// content is removed afterwards. Where it cannot (e.g. NFS), the old one is moved aside first.
void ReplaceWith(const std::filesystem::path& replacement, const std::filesystem::path& target);

}  // namespace tessera
