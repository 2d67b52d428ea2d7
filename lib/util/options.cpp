#include <bccvol/util/options.h>

namespace bcc {

namespace {
LibraryOptions g_options;
}

const LibraryOptions& options() { return g_options; }
void set_options(const LibraryOptions& o) { g_options = o; }

}  // namespace bcc
