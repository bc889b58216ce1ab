#include "core/mould.hpp"

namespace ugm {

const char* contact_kind_name(ContactKind kind) {
  switch (kind) {
    case ContactKind::particle: return "particle";
    case ContactKind::plate: return "plate";
    case ContactKind::cylinder: return "cylinder";
    case ContactKind::head: return "head";
  }
  return "unknown";
}

}  // namespace ugm
