// render lands with its own issue; until then it says so and exits 2.
#include "commands.h"

#include <util/error.h>

namespace bcc::cli {

static void pending(CLI::App& app, const char* name, const char* what) {
    auto* sub = app.add_subcommand(name, what);
    sub->allow_extras();
    sub->callback([name] {
        throw UsageError(std::string("'") + name + "' is not yet implemented in this version of bccvol");
    });
}

void add_render(CLI::App& app) {
    pending(app, "render", "headless GLSL ray casting - not yet implemented");
}

}  // namespace bcc::cli
