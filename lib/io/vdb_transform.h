#pragma once
// The steps OpenVDB would refuse as a "nearly singular" transform (a box 1e-9 wide), as one
// bcc::Error naming `path` and the steps. write_vdb checks them; callers that know the
// output lattice check first, before the work (issue 17).
#include <bccvol/lattice/volume.h>

#include <string>

namespace bcc {

void check_vdb_transform(const LatticeSpec& s, const WorldFrame& f, const std::string& path);

}  // namespace bcc
