#include <bccvol/lattice/volume.h>
#include <bccvol/util/error.h>

namespace bcc {

Volume::Volume(const LatticeSpec& s) : spec(s) {
    validate_spec(spec);
    const auto d = spec.stored_dims();
    const std::size_t n = std::size_t(d[0]) * d[1] * d[2];
    for (int c = 0; c < spec.coset_count(); ++c) coset[c].assign(n, 0.0f);
}

std::size_t Volume::index(int i, int j, int k) const {
    const auto d = spec.stored_dims();
    const int p = spec.pad;
    return (std::size_t(k + p) * d[1] + std::size_t(j + p)) * d[0] + std::size_t(i + p);
}

CosetView Volume::view(int c) const {
    CosetView v;
    v.data = coset[c].data();
    v.lo = -spec.pad;
    v.n = spec.stored_dims();
    const auto d = spec.coset_dims();
    for (int a = 0; a < 3; ++a) v.hi[a] = d[a] - 1 + spec.pad;
    return v;
}

double Volume::bcc(int u, int v, int w) const {
    const CosetView cs[2] = {view(0), view(1)};
    return bcc_fetch(cs, u, v, w);
}

}  // namespace bcc
