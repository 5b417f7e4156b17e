#pragma once
// Output files that either are complete or are not there: the bytes go to a temporary file in the same
// folder, every write, the fsync and the close are checked, and only then is the file renamed to its
// name. A failure (disk full, no permission, read-only file system) removes the temporary file and throws
// with the path and the OS reason, so that no caller prints "wrote X" for a file that was not written.
#include <string>
#include <string_view>

namespace humanpt {

/// Writes `bytes` to `path` atomically (temporary "<path>.tmp-<pid>-<n>" in the same folder, fsync,
/// rename over `path`). An existing `path` is replaced only when the new content is complete.
/// @throws InputError "<path>: cannot write: <strerror>" (or "cannot create", "cannot rename") on any
/// failure; the temporary file is removed and an earlier `path` is left as it was.
void write_file_atomic(const std::string& path, std::string_view bytes);

}  // namespace humanpt
