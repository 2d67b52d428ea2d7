// bccvol-vdb-reader: the child process in which bccvol's VDB reader lets OpenVDB parse an
// untrusted file (docs/DESIGN.md §files). Not for users: bccvol starts it with a pipe on fd 3.
#include <bccvol/io/vdb_guard.h>

#include <cstdio>

int main(int argc, char** argv) {
    const int rc = bcc::vdb_reader_main(argc, argv);
    if (rc == bcc::kVdbReaderUsage) std::fprintf(stderr, "%s\n", bcc::vdb_reader_usage().c_str());
    return rc;
}
