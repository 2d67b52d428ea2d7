#pragma once
// File-system helpers for outputs and inputs (docs/DESIGN.md §3): every output goes to a
// temporary name in the target's own folder and is renamed into place, so a crash or an
// error never leaves a half-written file under the real name; and both ends are checked
// up front, so a bad path fails before minutes of computation rather than after.
#include <string>

namespace bcc {

class AtomicFile {
public:
    // Creates an empty temporary file next to `target` (same folder, so that the final
    // rename stays on one file system and is atomic). Throws bcc::Error if it cannot.
    explicit AtomicFile(const std::string& target);
    ~AtomicFile();  // removes the temporary file unless commit() succeeded
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    const std::string& path() const { return tmp_; }  // where the writer writes
    const std::string& target() const { return target_; }
    void commit();  // renames path() onto target(); throws bcc::Error on failure

private:
    std::string target_;
    std::string tmp_;
    bool committed_ = false;
};

// Throws bcc::Error ("cannot write 'out/x.vdb': No such file or directory (folder 'out')")
// when target's folder is missing or not writable, or target is a directory.
void check_writable(const std::string& target);

// Throws bcc::Error ("cannot read 'x.nrrd': No such file or directory") when path is not
// a readable regular file.
void check_readable(const std::string& path);

}  // namespace bcc
