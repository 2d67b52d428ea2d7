#include <bccvol/lattice/boundary.h>
#include <bccvol/util/error.h>

namespace bcc {

const char* to_string(Boundary b) {
    switch (b) {
        case Boundary::Mirror: return "mirror";
        case Boundary::Periodic: return "periodic";
        case Boundary::Reflect: return "reflect";
        default: return "clamp";
    }
}

Boundary parse_boundary(const std::string& s) {
    if (s == "reflect") return Boundary::Reflect;
    if (s == "clamp") return Boundary::Clamp;
    if (s == "periodic") return Boundary::Periodic;
    if (s == "mirror") return Boundary::Mirror;
    throw UsageError("unknown boundary '" + s + "' (expected reflect, clamp, periodic or mirror)");
}

}  // namespace bcc
