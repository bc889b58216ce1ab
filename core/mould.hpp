#pragma once
// The rigid walls of the test (MODEL.md §1): the bottom plate at z = 0, the mould cylinder about
// the z axis, and the flat loading head, which moves in displacement control.

namespace ugm {

enum class ContactKind : int { particle = 0, plate = 1, cylinder = 2, head = 3 };
const char* contact_kind_name(ContactKind kind);

struct Mould {
  double inner_radius_m = 0.05;
  double head_z_m = 1e9;              // far away until the test places it
  double head_velocity_m_per_s = 0.0; // negative moves down, into the specimen
  bool head_present = false;
};

}  // namespace ugm
