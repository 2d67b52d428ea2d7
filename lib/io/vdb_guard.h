#pragma once
// The guarded VDB reader (docs/DESIGN.md §files): OpenVDB parses an untrusted file in a child
// process, `bccvol-vdb-reader`, which validates it (VdbFile) and streams the lattice, the
// metadata and the samples down a pipe; this process checks every size the child sends
// against the memory budget before allocating, and reads exactly that many bytes. A crash,
// a signal, the time limit or the memory limit in the child is one bcc::Error naming the
// file: "FILE: damaged OpenVDB file (the reader died: SIGSEGV, ...)". Nothing the child
// writes to stderr (OpenVDB's warnings) reaches ours.
#include <bccvol/lattice/volume.h>

#include <cstdint>
#include <map>
#include <string>

namespace bcc {

// What the guarded reader takes of a file's metadata: the first reader of any format and every
// writer refuse more (check_metadata_size), so that bccvol never writes a file it then cannot
// read (issue 17: an NRRD with 65,600 keys made a VDB that `info` could not open).
constexpr std::uint32_t kMaxMetaCount = 65536;
constexpr std::uint64_t kMaxMetaBytes = 64ull << 20;
// Throws bcc::Error "WHERE: expected at most 65536 metadata entries of 64 MiB in all, given N
// (B bytes)" when `meta`, with `more` entries a writer adds, is over either bound.
void check_metadata_size(const std::map<std::string, std::string>& meta, const std::string& where, std::size_t more = 0);

struct VdbGuard {
    std::string reader;         // the reader program; "" finds it (vdb_reader_path)
    double seconds = 0;         // time limit; 0: 60 s + 1 s per 16 MiB of file
    bool densify = false;       // VdbFile's densify
};

// read_vdb's work, with every limit explicit (tests run it with fake readers).
Volume read_vdb_guarded(const std::string& path, const VdbGuard& g);

// bccvol-vdb-reader next to this program (/proc/self/exe), else in the build folder it was
// built in; throws bcc::Error naming both places when neither has it.
std::string vdb_reader_path();

// The child: `bccvol-vdb-reader --protocol bccvol-vdb-1 [--max-memory BYTES] [--cpu-seconds S]
// [--densify] FILE`,
// writing the protocol of vdb_guard.cpp to file descriptor 3. Returns the exit status:
// kVdbReaderUsage when the arguments or fd 3 are not what bccvol gives it (the program
// prints vdb_reader_usage() then: the library does not talk to the terminal).
constexpr int kVdbReaderUsage = 2;
int vdb_reader_main(int argc, char** argv);
std::string vdb_reader_usage();

}  // namespace bcc
