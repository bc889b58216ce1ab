#pragma once

namespace ugm {
// `git describe` of the tree this binary was built from, taken at build time.
const char* build_version();
}  // namespace ugm
