#pragma once
// How every reader opens its input (docs/DESIGN.md §files, "Hostile inputs"): regular files only,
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

// The whole of a small input (a shader, a transfer function, FFTW wisdom) through
// open_input_file's checks, refused over `most` bytes before anything is read:
// "cannot read 'PATH': expected at most 16 MiB (WHAT), given 2147483648 bytes". A file that
// grows while it is read is cut at `most` + 1 bytes and refused the same way.
std::string read_small_file(const std::string& path, std::uint64_t most, const std::string& what);

// One line of `f` into `line` (without its '\n'), false at the end of the file; a line longer
// than `most` bytes throws bcc::Error "WHERE: expected lines of at most MOST bytes, given a
// longer one", so an endless line (a pipe from /dev/zero) never fills the memory.
bool read_bounded_line(std::FILE* f, std::string& line, std::size_t most, const std::string& where);

// What the gzip data on `f` from its position on (concatenated members) decompress to,
// counted with a 1 MiB buffer and no further than `most` bytes; damaged data ends the count.
// The position is restored. For a header whose claim is far beyond its compressed bytes
// (issue 17: 100 bytes of data claiming 1000^3 samples), so that the memory is asked for only
// once the data are known to be there.
std::uint64_t gzip_length_upto(std::FILE* f, std::uint64_t most);

// Whether a claim of `need` decompressed bytes from `compressed` bytes is checked by
// gzip_length_upto first: over 64 MiB and over 8 times the compressed size (image data
// compress 2 to 5 times; a counting pass over them would cost time for nothing).
inline bool gzip_claim_suspect(std::uint64_t need, std::uint64_t compressed) {
    return need > (std::uint64_t(64) << 20) && need / 8 > compressed;
}

// The same test by stat, without opening: for inputs another program opens (the VDB reader's
// child) and for checks before the work. Throws what open_input_file throws.
void check_input_file(const std::string& path);

// The canonical path of the file `f` is open on (/proc/self/fd, else realpath of `path`);
// "" when neither resolves.
std::string resolved_path(std::FILE* f, const std::string& path);

// LibraryOptions::allow_external_data (util/options.h, the CLI's global --allow-external-data):
// an NRRD header's `data file` may then name a file outside the header's folder (an absolute
// path, `..`, or a symbolic link that resolves outside). Off by default: a header names its
// own data, not /etc/passwd.

}  // namespace bcc
