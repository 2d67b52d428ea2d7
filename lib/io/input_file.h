#pragma once
// How every reader opens its input (docs/DESIGN.md §3, "Hostile inputs"): regular files only,
// decided without blocking, so a FIFO, a device such as /dev/zero or a folder is one error line
// at once instead of a hang or an endless read; and the file's size, which bounds every length
// a header may claim before anything is allocated for it.
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

namespace bcc {

using FilePtr = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;

struct InputFile {
    FilePtr file{nullptr, &std::fclose};  // blocking reads, positioned at 0
    std::uint64_t size = 0;               // from fstat of the opened file
};

// Opens `path` with O_NONBLOCK (so opening a FIFO with no writer returns at once), checks with
// fstat that it is a regular file, then reads in blocking mode. Throws bcc::Error
// "cannot read 'PATH': No such file or directory" or
// "cannot read 'PATH': expected a regular file, given a FIFO" (a character device, ...).
InputFile open_input_file(const std::string& path);

// The same test by stat, without opening: for inputs another program opens (the VDB reader's
// child) and for checks before the work. Throws what open_input_file throws.
void check_input_file(const std::string& path);

// The canonical path of the file `f` is open on (/proc/self/fd, else realpath of `path`);
// "" when neither resolves.
std::string resolved_path(std::FILE* f, const std::string& path);

// `--allow-external-data` (a global option, like --max-memory): an NRRD header's `data file`
// may then name a file outside the header's folder (an absolute path, `..`, or a symbolic link
// that resolves outside). Off by default: a header names its own data, not /etc/passwd.
void set_allow_external_data(bool on);
bool allow_external_data();

}  // namespace bcc
