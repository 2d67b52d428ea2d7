#pragma once
// File-system helpers for outputs and inputs (docs/DESIGN.md §files and §errors-and-outputs): every output goes to
// a temporary name in the target's own folder and is renamed into place, so a crash or an
// error never leaves a half-written file under the real name; and both ends are checked
// up front, so a bad path fails before minutes of computation rather than after.
//
// The temporary file is `.<name>.bccvol.tmp.XXXXXX` next to the target (mode 0600, attribute
// user.bccvol where the file system has them: bccvol's mark). While it is being written
// the writer holds an flock on it, and SIGINT, SIGTERM, SIGHUP and SIGQUIT unlink it before
// the process dies of the signal; a temporary file that nobody holds is what a killed or
// crashed run left, and the next write to that folder removes it. A target that exists
// keeps its permission bits; a target that is a symbolic link is written through: the file
// it points to is replaced, the link stays.
#include <string>

namespace bcc {

class AtomicFile {
public:
    // Creates an empty temporary file next to `target` (next to the file a symbolic link
    // `target` points to), so that the final rename stays on one file system and is
    // atomic. Throws bcc::Error if it cannot.
    explicit AtomicFile(const std::string& target);
    ~AtomicFile();  // removes the temporary file unless commit() succeeded
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    const std::string& path() const { return tmp_; }  // where the writer writes (by name)
    const std::string& target() const { return target_; }
    void commit();  // renames path() onto the target; throws bcc::Error on failure

private:
    std::string target_;    // as given, for messages
    std::string resolved_;  // what is replaced: target_, or the end of its symbolic links
    std::string tmp_;
    int fd_ = -1;           // holds the flock that marks tmp_ as in use
    int slot_ = -1;         // in the signal handler's list of names to unlink
    unsigned mode_ = 0;     // given to the file at commit (0600 while written: a 0444 target stays writable)
    bool committed_ = false;
};

// Unlinks every temporary file being written now and returns how many; async-signal-safe
// (no lock, no allocation). For a program that handles SIGINT or SIGTERM itself (the CLI's
// cancellation, cli/main.cpp) and so keeps this file's handler off them: a signal during a
// write still ends the run at once, through this and death by the signal.
int unlink_temporaries_in_signal_handler();

// The file a write to `path` replaces: `path`, or where the chain of symbolic links that
// `path` is ends (a dangling link: the file it names). bcc::Error for a loop of links.
std::string output_target(const std::string& path);

// Whether writing `a` and writing `b` would put both in one file: the same canonical path
// (folders and links resolved), or the same existing file (hard links included).
bool same_output(const std::string& a, const std::string& b);

// Removes every `.<name>.bccvol.tmp.XXXXXX` in `folder` that carries bccvol's mark (a regular
// file of this user, mode 0600, the user.bccvol attribute unless the file system has none) and
// is not held by a writer (its flock can be taken). Returns how many it removed.
int remove_stale_temporaries(const std::string& folder);

// Throws bcc::Error ("cannot write 'out/x.vdb': No such file or directory (folder 'out')")
// when target's folder is missing or not writable, or target is a directory.
void check_writable(const std::string& target);

// Throws bcc::Error ("cannot read 'x.nrrd': No such file or directory") when path is not
// a readable regular file.
void check_readable(const std::string& path);

}  // namespace bcc
